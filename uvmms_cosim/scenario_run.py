"""A scenario file run through the FMUs: build (cached) the units, wire them, run them.

Units of a scenario: the vehicle and one manipulator per arm (plant, from the system
file), the references, the vehicle controller (if enabled) and one joint controller per
controlled arm (from the scenario). The system file is parsed once, with the scenario; each
unit's FMU is the one of its structure (``fmus.build``: built once, cached), and every
number of the unit reaches it as a start value set before initialisation
(``unit_start_values``), as do the initial state and the RK4 substeps.
"""
from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from fmus.build import UnitSpec, cached_fmu, plant_units, refined_units, standalone_fmu
from fmus.manipulator.slave import NO_LIMIT as BIG  # "no limit" in FMI start values (XML doubles cannot be inf)
from uvmms_control.allocation import ALLOC_ROWS
from uvmms_control import signal_names as sn
from uvmms_physics.approach import COSIM_APPROACHES, Approach
from uvmms_physics.system_file import spec_to_dict

from orchestrator.fmu_files import variables
from orchestrator.ports import PortBoard
from orchestrator.run import CosimResult, record_every, run_system
from orchestrator.system import Component, Connection, ConnectorMismatch, SystemStructure, replacement_problems

from . import (disturbance_wiring, environment_wiring, flow_field_wiring, fmi_version, payload_wiring, refined,
               sensor_wiring)
from .wiring import current_connections, plant_connections, table_ports, vehicle_controller_connections

ROOT = Path(__file__).resolve().parents[1]
DOFS = ("x", "y", "z", "roll", "pitch", "yaw")
# with a thruster model: (unit, variable) of the demanded force (N) and the normalised command (1)
THRUSTER_SIGNALS = (("vehicle_controller", "u"), ("thrusters", "cmd"))


def _finite(a):
    return [max(-BIG, min(BIG, float(x))) for x in a]


def controller_units(scenario) -> list[UnitSpec]:
    """References, vehicle controller and joint controllers of a scenario."""
    m = scenario.model
    sd = spec_to_dict(m.spec)
    arms = []
    units = []
    x0 = scenario.x0()
    for a in scenario.arms:
        entry = a.control.references_entry(a, m, x0)
        if entry is not None:
            arms.append(entry)
        units += [UnitSpec(*u) for u in a.control.controller_units(a, m, x0, sd)]
    refs = {"vehicle": {d: scenario.vehicle_reference[d].to_dict() for d in DOFS}, "arms": arms}
    if any(a.control.task_space for a in scenario.arms):  # the references unit runs the IK
        refs["system"] = sd
    units.insert(0, UnitSpec("references", "references", refs))
    if scenario.current is not None:
        units.append(UnitSpec("current", "current", {"current": scenario.current.to_dict(),
                                                     "step_size": scenario.step_size}))
    units += [u for u in (flow_field_wiring.fluid_unit(scenario),) if u is not None]  # a flow field's unit
    vc = scenario.vehicle_controller
    if vc.enabled:
        units.insert(1, UnitSpec("vehicle_controller", "vehicle_controller", {
            "thruster_matrix": m.thruster_matrix.tolist(), "kp": vc.kp.tolist(), "kd": vc.kd.tolist(),
            "dof_mask": [bool(x) for x in vc.dof_mask], "mode": vc.mode, "allocation": vc.allocation,
            "thrust_min": _finite(vc.thrust_min), "thrust_max": _finite(vc.thrust_max)}))
    if scenario.thrusters is not None:
        units.insert(2, UnitSpec("thrusters", "thrusters", scenario.thrusters.to_dict()))
    return units




@dataclass
class ScenarioSystem:
    system: SystemStructure
    signals: list[str]
    step_size: float
    n_substeps: int
    units: dict = field(default_factory=dict)  # name -> fmu path
    aliases: dict = field(default_factory=dict)  # recorded variable -> column name (refined approach)
    specs: dict = field(default_factory=dict)  # name -> UnitSpec of the units built here (not a user's FMU)

    def standalone_units(self, out_dir) -> dict:
        """name -> FMU carrying this system's numbers as its own start values (for a host
        that runs it as it is): per-system copies of the cached FMUs written into
        ``out_dir`` (``fmus.build.standalone_fmu``); a user's FMU as it is."""
        return {n: standalone_fmu(self.specs[n], p, Path(out_dir) / f"{n}.fmu") if n in self.specs else p
                for n, p in self.units.items()}


_JOINT_VAR = re.compile(r"(q|qd|tau)_(\d+)")


def _on_links(arm: str, con: tuple) -> tuple:
    """A connection (src, var, dst, var) naming an arm's joint variable (``arm.q_l``,
    ``qd_l``, ``tau_l``) as the refined approach's link unit that carries that joint."""
    def end(comp, var):
        m = _JOINT_VAR.fullmatch(var)
        return refined.joint_variable(arm, int(m[2]), m[1]) if comp == arm and m else (comp, var)

    return (*end(con[0], con[1]), *end(con[2], con[3]))


def scenario_system(scenario, *, step_size: float | None = None, coupling: str = "articulated",
                    cache_dir: Path | None = None, signals: list[str] | None = None,
                    units: dict | None = None, approach: str | None = None,
                    master_events: bool = True) -> ScenarioSystem:
    """The SystemStructure of a scenario at a macro step (default: the scenario's step).

    ``units`` (and the scenario file's ``units``): a user's FMU in place of any controller
    unit or of the payload. Its connectors are checked before anything runs; a mismatch raises
    ConnectorMismatch naming each connector. Recorded signals of a replaced unit that its
    FMU does not have are left out. ``approach`` (default: the scenario's): an Approach (or
    its value), INTERMEDIATE (one unit per arm) or REFINED (one unit per link, ``refined``)."""
    H = float(scenario.step_size if step_size is None else step_size)
    dt = min(scenario.integration_step, H)
    n_sub = int(round(H / dt))
    if abs(n_sub * dt - H) > 1e-9 * H:
        raise ValueError(f"step size {H} is not a multiple of the integration step {dt}")
    m = scenario.model
    approach = Approach.parse(approach or getattr(scenario, "approach", Approach.INTERMEDIATE),
                              allowed=COSIM_APPROACHES)
    fine = approach is Approach.REFINED
    plant = refined_units(m.spec) if fine else plant_units(m.spec)
    plant = disturbance_wiring.with_disturbance(payload_wiring.with_payload(plant, scenario, fine, master_events),
                                                scenario)
    plant = environment_wiring.with_environment(plant, scenario)  # tether, seabed (none: unchanged)
    plant = payload_wiring.with_fixture_port(plant, scenario)  # a vehicle fixture's port, the vehicle's last
    ctrl = sensor_wiring.with_navigation(payload_wiring.with_payload_feedforward(controller_units(scenario), scenario),
                                         scenario)
    plant, ctrl = fmi_version.choice(scenario, plant + ctrl, plant, ctrl)  # FMI 2.0 / 3.0 per unit
    replace = {**scenario.unit_fmus, **{k: Path(v) for k, v in (units or {}).items()}}
    known = [u.name for u in ctrl] + ([payload_wiring.NAME] if scenario.payload is not None else [])
    bad = [k for k in replace if k not in known]
    if bad:
        raise ValueError(f"cannot replace {', '.join(map(repr, bad))}: the replaceable units of scenario "
                         f"{scenario.name!r} are {', '.join(known)}")
    for k, v in replace.items():
        if not Path(v).is_file():
            raise ValueError(f"unit {k!r}: FMU file {v} does not exist")
    paths = {u.name: Path(replace[u.name]) if u.name in replace else cached_fmu(u, cache_dir) for u in plant + ctrl}
    # the units' ports: the wiring connects port to port (a user's FMU without declared ports:
    # those of the unit it replaces)
    board = PortBoard(paths, {u.name: table_ports(u) for u in plant + ctrl if u.name in replace})
    s = scenario.initial_state
    arm_names = [a.name for a in m.spec.arms]
    comps = [Component("vehicle", str(paths["vehicle"]), {
        **{f"p0_{i + 1}": float(s.position[i]) for i in range(3)},
        **{f"rpy0_{i + 1}": float(s.rpy[i]) for i in range(3)},
        **{f"nu0_{i + 1}": float(s.twist[i]) for i in range(6)},
        "n_substeps": n_sub, "coupling": 0 if coupling == "articulated" else 1})]
    for k, name in enumerate([] if fine else arm_names):
        sl = m.arm_slice(k)
        q0, qd0 = s.q[sl], s.qd[sl]
        comps.append(Component(name, str(paths[name]), {
            **{f"q0_{l + 1}": float(q0[l]) for l in range(len(q0))},
            **{f"qd0_{l + 1}": float(qd0[l]) for l in range(len(qd0))}, "n_substeps": n_sub}))
    if fine:
        if coupling != "articulated":
            raise ValueError("the refined approach couples its units by articulated inertia only")
        comps += refined.link_components(m, paths, s.q, s.qd, n_sub)
        cons = refined.link_connections(board, m)
    else:
        cons = plant_connections(board, "vehicle", arm_names, coupling=coupling)
    pl_comps, pl_cons, pl_signals = payload_wiring.payload_system(scenario, board, fine, n_sub,
                                                                  payload_wiring.NAME in replace)
    comps += pl_comps
    cons += pl_cons
    dist_comps, dist_cons, dist_signals = disturbance_wiring.disturbance_system(scenario, board, coupling=coupling)
    comps += dist_comps
    cons += dist_cons
    nav_comps, nav_cons, nav_signals = sensor_wiring.navigation_system(scenario, board, paths, refined=fine)
    comps += nav_comps
    cons += nav_cons
    env_comps, env_cons, env_signals = environment_wiring.environment_system(
        scenario, board, plant, coupling=coupling, current="current" if "current" in paths else None)
    comps += env_comps
    cons += env_cons
    if "current" in paths:
        comps.append(Component("current", str(paths["current"]), {"step_size": H}))
        cons += current_connections(board, "current", ["vehicle", *(refined.plant_names(m) if fine else arm_names),
                                                *(c.name for c in pl_comps)])
    fl_comps, fl_cons, fl_signals = flow_field_wiring.fluid_system(
        scenario, board, ["vehicle", *(refined.plant_names(m) if fine else arm_names), *(c.name for c in pl_comps)], H)
    comps += fl_comps
    cons += fl_cons
    comps.append(Component("references", str(paths["references"])))
    if "vehicle_controller" in paths:
        comps.append(Component("vehicle_controller", str(paths["vehicle_controller"])))
        if "thrusters" in paths:  # demand -> thrusters -> force on the vehicle
            comps.append(Component("thrusters", str(paths["thrusters"])))
        state = sensor_wiring.state_source(scenario)
        cons += vehicle_controller_connections(board, references=sn.REFERENCES,
                                               thrusters="thrusters" if "thrusters" in paths else None,
                                               state=None if state == "vehicle" else state)
    for a in scenario.arms:
        comps += [Component(n, str(paths[n])) for n in a.control.unit_names(a)]
        L = m.arm_slice(a.index).stop - m.arm_slice(a.index).start
        # the measured joints to the references unit (task arms' end-effector tracking error; monitoring
        # only: a user's references unit without these inputs goes without)
        measured = "references" not in replace or sn.measured_joint(a.name, 1) in variables(replace["references"])
        cons += [Connection(*(_on_links(a.name, c) if fine else c)) for c in sensor_wiring.arm_feedback(
            scenario, a.name, a.control.connections(a, L, measured_to_references=measured))]  # (feedback: estimated)
    if scenario.payload is not None:  # released on another unit's output
        cons += payload_wiring.release_connection(scenario, comps,
                                                  by_master=master_events and payload_wiring.NAME not in replace) \
            + payload_wiring.feedforward_connection(scenario, ctrl)
    specs = {u.name: u for u in plant + ctrl}
    for c in comps:  # the unit's numbers, then what the wiring set (initial state, substeps)
        if c.name in specs and c.name not in replace:
            c.parameters = {**unit_start_values(specs[c.name], paths[c.name]), **c.parameters}
    system = SystemStructure(scenario.name, comps, cons)
    problems = [p for name in replace for p in replacement_problems(system, name)]
    if problems:
        raise ConnectorMismatch(problems)
    if signals is None:
        signals = default_signals(scenario, "vehicle_controller" in paths) + pl_signals + dist_signals + fl_signals \
            + nav_signals + env_signals
        if replace:
            have = {k: variables(p) for k, p in replace.items()}
            signals = [s for s in signals if s.split(".")[0] not in have or s.split(".", 1)[1] in have[s.split(".")[0]]]
    alias = {}
    if fine:
        signals, alias = refined.refined_signals(m, signals)
    return ScenarioSystem(system, signals, H, n_sub, paths, alias,
                          {n: u for n, u in specs.items() if n not in replace})


def unit_start_values(u: UnitSpec, fmu) -> dict:
    """The start values that give the FMU ``fmu`` of ``u``'s structure ``u``'s numbers: every
    parameter (so the system's numbers are in the run's parameters and an SSP export's
    parameter set, whatever system the cached FMU was first built for), and each input whose
    start value differs from the one the FMU declares (the fluid's velocity...)."""
    declared = variables(fmu)
    out = {}
    for name, value in u.start_values().items():
        v = declared[name]
        if v.causality == "parameter" or v.start is None or float(v.start) != float(value):
            out[name] = value
    return out


def default_signals(scenario, with_vehicle_controller: bool) -> list[str]:
    """The FMU variables recorded for the scenario's ``record.signals`` groups (see
    docs/scenario-file.md); end-effector positions are always recorded."""
    m = scenario.model
    groups = set(scenario.record.signals)
    sig = []
    if "vehicle.position" in groups:
        sig += [f"vehicle.p_{i}" for i in (1, 2, 3)]
    if "vehicle.rpy" in groups:
        sig += ["vehicle.roll", "vehicle.pitch", "vehicle.yaw"]
    if "vehicle.twist" in groups:
        sig += [f"vehicle.nu_{i}" for i in range(1, 7)]
    if "references" in groups:
        sig += [sn.column(sn.REFERENCES, sn.vehicle_reference(d)) for d in DOFS]
    for k, arm in enumerate(m.spec.arms):
        L = range(1, len(arm.joints) + 1)
        for grp, var in (("arms.q", "q"), ("arms.qd", "qd"), ("arms.tau", "tau")):
            if grp in groups:
                sig += [f"{arm.name}.{var}_{l}" for l in L]
        if "reactions" in groups:
            sig += [f"{arm.name}.w_{i}" for i in range(1, 7)]
        sig += [f"{arm.name}.p_ee_{i}" for i in (1, 2, 3)]
        if "references" in groups:
            a = scenario.arms[k]
            sig += [sn.column(sn.REFERENCES, n) for n in a.control.reference_signals(a, len(L))]
    if with_vehicle_controller and "thrust" in groups:
        sig += [f"vehicle.u_{j}" for j in range(1, m.thruster_matrix.shape[1] + 1)]
        if scenario.thrusters is not None:  # the demand and the command besides the force
            sig += [f"{unit}.{v}_{j}" for unit, v in THRUSTER_SIGNALS for j in range(1, scenario.thrusters.n + 1)]
    if with_vehicle_controller and scenario.vehicle_controller.allocation == "bounded":
        sig += [f"vehicle_controller.alloc_residual_{r}" for r in ALLOC_ROWS]
    if "thrust_wrench" in groups:
        sig += [f"vehicle.w_thr_{i}" for i in range(1, 7)]
    if "current" in groups and scenario.current is not None:
        sig += [f"current.{v}_{i}" for v in ("v_f", "a_f") for i in (1, 2, 3)]
    return sig


def run_scenario_cosim(scenario, *, algorithm: str = "predictor-corrector", step_size: float | None = None,
                       corrections: int = 1, coupling: str = "articulated", stop_time: float | None = None,
                       record_interval: float | None = None, csv_path=None, cache_dir=None,
                       progress=None, units: dict | None = None,
                       system: ScenarioSystem | None = None, approach: str | None = None,
                       keep_rows: bool = True, observers=(), parallel: str = "auto",
                       options: dict | None = None) -> CosimResult:
    """Run a scenario through the FMUs. A failure raises SimulationError after the rows
    recorded so far were written (csv_path) and kept (``exc.partial``). ``units``: a user's
    FMU for any controller unit (name -> path), besides the scenario file's own.
    ``system``: the scenario_system already built for these settings (else built here).
    ``keep_rows=False`` (with csv_path): the rows only in the file (orchestrator.run_system).
    ``parallel``: "auto", "on" or "off" (orchestrator.parallel). ``options``: the algorithm's
    options (e.g. {"interpolation": "quadratic"})."""
    ss = system or scenario_system(scenario, step_size=step_size, coupling=coupling, cache_dir=cache_dir,
                                   units=units, approach=approach)
    rec_dt = scenario.record.interval if record_interval is None else record_interval
    t_end = scenario.stop_time if stop_time is None else stop_time
    info = {"n_substeps": ss.n_substeps, "coupling": coupling, "scenario": scenario.name,
            "units": {k: str(v) for k, v in ss.units.items()}}
    if ss.aliases:
        info["approach"] = Approach.REFINED.value
    peaks = control_peak_signals(scenario)
    if ss.aliases:  # the refined approach's units carry the joints: their names for the plant inputs
        fwd = {v: k for k, v in ss.aliases.items()}
        peaks = {fwd.get(s, s): b for s, b in peaks.items()}
    events = payload_wiring.events(scenario, ss, info)  # the pick-up and the release, at communication points
    return payload_wiring.finished(events, run_system(
        ss.system, step_size=ss.step_size, stop_time=t_end, start_time=scenario.start_time, signals=ss.signals,
        algorithm=algorithm, corrections=corrections, record_interval=rec_dt, csv_path=csv_path, progress=progress,
        info=info, peaks=peaks, rename=ss.aliases, keep_rows=keep_rows, observers=observers, events=events,
        parallel=parallel, options=options), t_end)


def control_peak_signals(scenario) -> dict:
    """The controller outputs whose peaks a summary reports over every control sample:
    {"vehicle.u_j": (thrust_min, thrust_max), "<arm>.tau_l": (-limit, limit)} (the plant's
    inputs, so a user's replacement controller is covered too)."""
    m = scenario.model
    out: dict = {}
    vc = scenario.vehicle_controller
    if vc.enabled:
        for j in range(m.thruster_matrix.shape[1]):
            out[f"vehicle.u_{j + 1}"] = (float(vc.thrust_min[j]), float(vc.thrust_max[j]))
    for a in scenario.arms:
        if not a.control.controlled:
            continue
        L = m.arm_slice(a.index).stop - m.arm_slice(a.index).start
        lim = np.full(L, np.inf) if a.effort_limit is None else np.asarray(a.effort_limit, float)
        for l in range(L):
            out[f"{a.name}.tau_{l + 1}"] = (-float(lim[l]), float(lim[l])) if np.isfinite(lim[l]) else None
    return out


def monolithic_control_peaks(scenario, res) -> dict:
    """control_peak_signals' peaks from a monolithic run's every control sample, in the
    form of orchestrator.peaks.PeakObserver.summary()."""
    from orchestrator.peaks import at_bound

    cs = res.info.get("control_samples")
    if cs is None or not len(cs["t"]):
        return {}
    m = scenario.model
    cols = {}
    for j in range(cs["thrust"].shape[1] if cs["thrust"].ndim == 2 else 0):
        cols[f"vehicle.u_{j + 1}"] = cs["thrust"][:, j]
    for k, arm in enumerate(m.spec.arms):
        sl = m.arm_slice(k)
        for l in range(sl.stop - sl.start):
            cols[f"{arm.name}.tau_{l + 1}"] = cs["tau"][:, sl.start + l]
    out = {}
    for s, b in control_peak_signals(scenario).items():
        v = cols[s]
        i = int(np.argmax(np.abs(v)))
        at = None if b is None else int(np.sum(at_bound(v, *b)))
        out[s] = {"peak": float(abs(v[i])), "time": float(cs["t"][i]), "samples": int(len(v)), "at_bound": at}
    return out


def export_scenario_ssp(scenario, path, *, step_size: float | None = None, algorithm: str = "predictor-corrector",
                        corrections: int = 1, coupling: str = "articulated", cache_dir=None,
                        units: dict | None = None, osp_config: bool = True, approach: str | None = None) -> Path:
    """Write a scenario's whole system (FMUs, parameters, connections, experiment) as an
    SSP 1.0 package; the recorded signals and run settings go in the uvmms annotation.
    ``approach``: as for ``scenario_system`` (the refined package records the link units'
    own variable names). A payload's pick-up and release are the master's events
    (``orchestrator.events``), which a package does not carry: its payload unit switches
    by itself at the stated times (a pick-up without the system's impulse and without the
    tolerance check; a release on the signal connected to its input)."""
    import tempfile

    from orchestrator.ssp import write_ssp

    ss = scenario_system(scenario, step_size=step_size, coupling=coupling, cache_dir=cache_dir, units=units,
                         approach=approach, master_events=False)  # a package has no master's events
    with tempfile.TemporaryDirectory(prefix="uvmms-ssp-fmus-") as tmp:
        own = ss.standalone_units(tmp)  # the package's FMUs carry this system's numbers, as its parameter set does
        for c in ss.system.components:
            c.fmu = str(own[c.name])
        return write_ssp(ss.system, path, step_size=ss.step_size, start_time=scenario.start_time,
                         stop_time=scenario.stop_time, signals=ss.signals,
                         record_interval=record_every(scenario.record.interval, ss.step_size), algorithm=algorithm,
                         corrections=corrections, osp_config=osp_config, parameter_set="initial",
                         description=scenario.description.strip().splitlines()[0] if scenario.description.strip()
                         else None)


def monolithic_columns(scenario, res) -> dict[str, np.ndarray]:
    """The monolithic result under the co-simulation's column names (for comparisons)."""
    m = scenario.model
    out = {"time": res.t}
    for i in range(3):
        out[f"vehicle.p_{i + 1}"] = res.x[:, i]
    for i, n in enumerate(("roll", "pitch", "yaw")):
        out[f"vehicle.{n}"] = res.rpy[:, i]
    for i in range(6):
        out[f"vehicle.nu_{i + 1}"] = res.x[:, 7 + i]
    nq = m.nq
    for k, arm in enumerate(m.spec.arms):
        sl = m.arm_slice(k)
        for l in range(sl.stop - sl.start):
            out[f"{arm.name}.q_{l + 1}"] = res.x[:, 13 + sl.start + l]
            out[f"{arm.name}.qd_{l + 1}"] = res.x[:, 13 + nq + sl.start + l]
            out[f"{arm.name}.tau_{l + 1}"] = res.tau[:, sl.start + l]
    return out


def compare(scenario, cosim: CosimResult, mono: dict[str, np.ndarray], t_max: float | None = None) -> dict:
    """Max |cosim - mono| over time (up to t_max): joints, attitude, position."""
    t = cosim.column("time")
    tm = mono["time"]
    n = min(len(t), len(tm))
    if not np.allclose(t[:n], tm[:n], rtol=0, atol=1e-9):
        raise ValueError("co-simulation and monolithic results are not on the same time grid")
    sel = np.ones(n, bool) if t_max is None else t[:n] <= t_max + 1e-12
    m = scenario.model
    joints = [f"{a.name}.q_{l + 1}" for a in m.spec.arms for l in range(len(a.joints))]
    att = ["vehicle.roll", "vehicle.pitch", "vehicle.yaw"]
    pos = ["vehicle.p_1", "vehicle.p_2", "vehicle.p_3"]

    def err(names, wrap=False):
        e = 0.0
        for c in names:
            d = cosim.column(c)[:n][sel] - mono[c][:n][sel]
            if wrap:
                d = (d + math.pi) % (2 * math.pi) - math.pi
            e = max(e, float(np.max(np.abs(d))) if d.size else 0.0)
        return e

    return {"joints_rad": err(joints), "attitude_rad": err(att, wrap=True), "position_m": err(pos)}


def monolithic_record(scenario, res) -> tuple[list[str], list[str], np.ndarray]:
    """A monolithic (coarse) result as a record with the co-simulation's column names and
    units: (columns, units, data) with column 0 = time. Reaction wrenches are given at the
    attachment point A_k in A_k axes, like the manipulator FMUs' w_* outputs."""
    import uvmms_physics as up

    m = scenario.model
    cols: dict[str, np.ndarray] = {"time": res.t}
    units: dict[str, str] = {"time": "s"}

    def put(name, values, unit):
        cols[name] = np.asarray(values, float)
        units[name] = unit

    for i in range(3):
        put(f"vehicle.p_{i + 1}", res.x[:, i], "m")
    for i, n in enumerate(("roll", "pitch", "yaw")):
        put(f"vehicle.{n}", res.rpy[:, i], "rad")
    tw_units = ("rad/s",) * 3 + ("m/s",) * 3
    for i in range(6):
        put(f"vehicle.nu_{i + 1}", res.x[:, 7 + i], tw_units[i])
    refs = res.info.get("references", {})
    for d, unit in zip(DOFS, ("m", "m", "m", "rad", "rad", "rad")):
        if sn.info_vehicle(d) in refs:
            put(sn.column(sn.REFERENCES, sn.vehicle_reference(d)), refs[sn.info_vehicle(d)], unit)
    data = up.create_data(m)
    nq = m.nq
    p_ee = np.array([up.forward_kinematics(m, data, x[0:3], x[3:7], x[7:13], x[13:13 + nq], x[13 + nq:]).p_ee
                     for x in res.x])
    for k, arm in enumerate(m.spec.arms):
        sl = m.arm_slice(k)
        for l, j in enumerate(arm.joints):
            u = "rad" if j.type == "revolute" else "m"
            put(f"{arm.name}.q_{l + 1}", res.x[:, 13 + sl.start + l], u)
            put(f"{arm.name}.qd_{l + 1}", res.x[:, 13 + nq + sl.start + l], u + "/s")
            put(f"{arm.name}.tau_{l + 1}", res.tau[:, sl.start + l], "N.m" if u == "rad" else "N")
        w_A = np.linalg.solve(m.XA[k].T, res.w_arm_on_vehicle[:, k, :].T).T  # at O_0 -> at A_k
        for i, unit in enumerate(("N.m",) * 3 + ("N",) * 3):
            put(f"{arm.name}.w_{i + 1}", w_A[:, i], unit)
        for i in range(3):
            put(f"{arm.name}.p_ee_{i + 1}", p_ee[:, k, i], "m")
        for l in range(1, len(arm.joints) + 1):  # the controlled arms' joint references
            if sn.info_joint(arm.name, l) in refs:
                put(sn.column(sn.REFERENCES, sn.joint_reference(arm.name, l)), refs[sn.info_joint(arm.name, l)],
                    units[f"{arm.name}.q_{l}"])
        ts = res.info.get("task_space", {}).get(arm.name)
        if ts is not None:
            names = sn.task_signals(arm.name, ts["rpy_ref"] is not None)
            for key, arr, unit in (("p_ee_d", ts["p_ref"], "m"), ("e_ee", ts["error"], "m"),
                                   ("ik_residual", ts["residual"], "m"), ("rpy_ee_d", ts["rpy_ref"], "rad"),
                                   ("e_ee_rot", ts["error_rotation"], "rad"),
                                   ("ik_residual_rot", ts["residual_rotation"], "rad")):
                if key in names:
                    a2 = np.asarray(arr, float).reshape(len(res.t), -1)
                    for i, n in enumerate(names[key]):
                        put(sn.column(sn.REFERENCES, n), a2[:, i], unit)
    thrust = res.info.get("thrust")
    if thrust is not None and scenario.vehicle_controller.enabled:
        for j in range(thrust.shape[1]):
            put(f"vehicle.u_{j + 1}", thrust[:, j], "N")
    for (unit, v), key, u in zip(THRUSTER_SIGNALS, ("thrust_demand", "thrust_command"), ("N", "1")):
        if res.info.get(key) is not None:
            for j in range(res.info[key].shape[1]):
                put(f"{unit}.{v}_{j + 1}", res.info[key][:, j], u)
    ares = res.info.get("alloc_residual")
    if ares is not None:
        for i, r in enumerate(ALLOC_ROWS):
            put(f"vehicle_controller.alloc_residual_{r}", ares[:, i], "N" if i < 3 else "N.m")
    for i, unit in enumerate(("N.m",) * 3 + ("N",) * 3):
        put(f"vehicle.w_thr_{i + 1}", res.w_thr[:, i], unit)
    cur = res.info.get("current")
    if cur is not None:
        for v, unit in (("v_f", "m/s"), ("a_f", "m/s2")):
            for i in range(3):
                put(f"current.{v}_{i + 1}", cur[v][:, i], unit)
    fl = res.info.get("flow")  # the flow field at every body and end effector (flow_field_wiring's columns)
    if fl is not None:
        for name, values, unit in flow_field_wiring.monolithic_flow_columns(scenario, fl, p_ee):
            put(name, values, unit)
    from uvmms_sensors.feedback import navigation_columns
    for name, (values, unit) in navigation_columns(res.info.get("navigation")).items():
        put(name, values, unit)
    for name, values, unit in environment_wiring.environment_columns(scenario, res):  # tether, seabed
        put(name, values, unit)
    wanted = default_signals(scenario, scenario.vehicle_controller.enabled) + ([] if fl is None else [
        c for c in cols if c.startswith(f"{flow_field_wiring.NAME}.")]) + sensor_wiring.navigation_signals(scenario) \
        + environment_wiring.environment_signals(scenario)
    names = ["time"] + [n for n in wanted if n in cols]
    return names, [units[n] for n in names], np.column_stack([cols[n] for n in names])
