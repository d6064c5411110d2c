"""The scenario file reader: ``parse_scenario`` (a mapping loaded from YAML) and
``load_scenario`` (a file) validate every field and raise ``ScenarioFileError`` listing
every problem as ``file: field: message``. The arms' own keys are read by their modes
(``arm_modes``). The format: docs/scenario-file.md."""
from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

import uvmms_physics as up
from uvmms_physics import coarse, plausibility
from uvmms_physics.approach import COSIM_APPROACHES, Approach
from uvmms_physics.current import CurrentSpecError, make_current
from uvmms_physics.system_file import FieldReader

from .arm_modes import ALL_OPTIONS, PassiveMode, arm_mode, arm_mode_names
from .feedforward import FEEDFORWARDS, STARTS, equilibrium_integral
from .joint_pid import GAIN_PRESETS
from .references import Constant, Reference, ReferenceSpecError, make_reference
from .scenario_spec import (DEFAULT_INTEGRATION_STEP, DEFAULT_STEP_SIZE, FORMAT, SIGNALS, VEHICLE_DOFS,
                            ArmControlSpec, InitialStateSpec, RecordSpec, Scenario, ScenarioFileError,
                            VehicleControlSpec)
from .thruster_spec import read_thrusters
from .vehicle_pd import ALLOCATIONS, MODES, TABLE4_KD, TABLE4_KP


class _Reader(FieldReader):
    """The system files' reader (numbers, expressions, vectors, mappings) plus booleans
    and reference signals."""

    base_dir: Path | None = None  # where a reference table's CSV path is resolved (the scenario file's folder)

    def boolean(self, obj, path, default: bool) -> bool:
        if obj is None:
            return default
        if not isinstance(obj, bool):
            self.bad(path, f"expected true or false, got {obj!r}")
            return default
        return obj

    def reference(self, obj, path) -> Reference:
        try:
            return make_reference(obj, path, self.base_dir)
        except ReferenceSpecError as exc:
            for f, m in exc.problems:
                self.bad(f, m)
            return Constant(0.0)


_TOP_REQUIRED = {"format", "system", "stop_time"}
_TOP_OPTIONAL = {"name", "description", "start_time", "step_size", "integration_step", "initial_state",
                 "vehicle_controller", "vehicle_reference", "arms", "record", "definitions", "units",
                 "current", "thrusters", "approach", "payload", "disturbance", "flow", "sensors", "estimator", "fmi",
                 "tether", "seabed"}


def parse_scenario(data: Any, source: str = "<scenario>", base_dir: str | Path | None = None) -> Scenario:
    """Validate a scenario already loaded from YAML. ``system`` is resolved relative to
    ``base_dir`` (default: the directory of ``source``). Raises :class:`ScenarioFileError`
    listing every problem."""
    rd = _Reader(source)
    base = Path(base_dir) if base_dir is not None else Path(source).resolve().parent
    rd.base_dir = base
    top = rd.mapping(data, "", _TOP_REQUIRED, _TOP_OPTIONAL)
    if top is None:
        raise ScenarioFileError(source, rd.problems)
    if "format" in top and top["format"] != FORMAT:
        rd.bad("format", f"expected {FORMAT!r}, got {top['format']!r}")
    name = top.get("name", Path(source).stem)
    description = top.get("description", "")
    for key, val in (("name", name), ("description", description)):
        if not isinstance(val, str):
            rd.bad(key, f"expected a string, got {val!r}")

    # -- system --------------------------------------------------------------------------
    model = None
    sys_path = Path()
    sp = top.get("system")
    if sp is not None and not isinstance(sp, str):
        rd.bad("system", f"expected a path (string) to a system file, got {sp!r}")
    elif isinstance(sp, str):
        sys_path = (base / sp).resolve() if not Path(sp).is_absolute() else Path(sp)
        try:
            model = up.load_model(sys_path)
        except up.SystemFileError as exc:
            first = str(exc).splitlines()
            rd.bad("system", f"system file {sp!r} is invalid ({len(exc.problems)} problem(s)): "
                             + (first[0] if first else ""))

    # -- times ---------------------------------------------------------------------------
    t0 = rd.number(top.get("start_time"), "start_time", default=0.0)
    t1 = rd.number(top.get("stop_time"), "stop_time")
    h = rd.number(top.get("step_size"), "step_size", positive=True, default=DEFAULT_STEP_SIZE)
    h_ok = math.isfinite(h) and h > 0
    dt_default = min(DEFAULT_INTEGRATION_STEP, h) if h_ok else DEFAULT_INTEGRATION_STEP
    dt = rd.number(top.get("integration_step"), "integration_step", positive=True, default=dt_default)
    if math.isfinite(t0) and math.isfinite(t1) and t1 <= t0 and "stop_time" in top:
        rd.bad("stop_time", f"stop_time ({t1:g} s) must be after start_time ({t0:g} s)")

    # -- record --------------------------------------------------------------------------
    rec_obj = top.get("record")
    rec = rd.mapping({} if rec_obj is None else rec_obj, "record", (), ("interval", "signals")) or {}
    interval = rd.number(rec.get("interval"), "record.interval", positive=True,
                         default=h if h_ok else DEFAULT_STEP_SIZE)
    sig = rec.get("signals")
    if sig is None:
        signals = SIGNALS
    elif not isinstance(sig, list) or not all(isinstance(s, str) for s in sig):
        rd.bad("record.signals", f"expected a list of signal names from {list(SIGNALS)}, got {sig!r}")
        signals = SIGNALS
    else:
        for i, s in enumerate(sig):
            if s not in SIGNALS:
                rd.bad(f"record.signals[{i}]", f"unknown signal {s!r}; expected one of {list(SIGNALS)}")
        signals = tuple(s for s in sig if s in SIGNALS)

    if model is None:  # the rest needs the system's arms and thrusters
        if not rd.problems:
            rd.bad("system", "missing required key")
        raise ScenarioFileError(source, rd.problems)

    thrusters = read_thrusters(rd, top.get("thrusters"), model.thruster_matrix.shape[1])
    vc = _vehicle_controller(rd, top.get("vehicle_controller"), model, thrusters)
    if thrusters is not None and not vc.enabled:
        rd.bad("thrusters", "a thruster model needs the vehicle controller (enabled) to command it")
    vref = _vehicle_reference(rd, top.get("vehicle_reference"), vc)
    arms = _arms(rd, top.get("arms"), model)
    init = _initial_state(rd, top.get("initial_state"), model)
    if not rd.problems:  # what a mode derives from the initial state (e.g. the pose it holds)
        x0 = coarse.initial_state(model, p=init.position, rpy=init.rpy, nu=init.twist, q=init.q, qd=init.qd)
        arms = tuple(a.control.complete(a, model, x0) for a in arms)
        _check_equilibrium_starts(rd, arms, model, init)
    current = None
    if top.get("current") is not None:
        try:
            current = make_current(top["current"], "current")
        except CurrentSpecError as exc:
            for f, msg in exc.problems:
                rd.bad(f, msg)
    from uvmms_environment.flow_spec import read_flow
    flow = read_flow(rd, top, model.gravity, init.position)  # docs/environment.md

    replaceable = ["references"] + (["vehicle_controller"] if vc.enabled else []) + \
        (["thrusters"] if thrusters is not None else []) + \
        [n for a in arms for n in a.control.unit_names(a)] + (["current"] if current is not None else []) \
        + (["payload"] if top.get("payload") is not None else [])
    unit_fmus = {}
    uo = top.get("units")
    if uo is not None:
        um = rd.mapping(uo, "units", (), tuple(replaceable))
        for k, v in (um or {}).items():
            if k not in replaceable:
                continue
            if not isinstance(v, str) or not v.endswith(".fmu"):
                rd.bad(f"units.{k}", f"expected the path of an FMU file (.fmu), got {v!r}")
                continue
            fp = (base / v).resolve() if not Path(v).is_absolute() else Path(v)
            if not fp.is_file():
                rd.bad(f"units.{k}", f"FMU file {v!r} does not exist (looked for {fp})")
                continue
            unit_fmus[k] = fp

    payload = None
    if top.get("payload") is not None:
        from uvmms_physics.payload import PayloadSpecError, parse_payload
        try:
            payload = parse_payload(top["payload"], model, "payload")
        except PayloadSpecError as exc:
            for f, msg in exc.problems:
                rd.bad(f, msg)
        if payload is not None:
            for f in plausibility.payload_findings(model.spec, payload.arm, payload.body, "payload.body"):
                rd.bad(f.field, f.message)
            if math.isfinite(payload.pickup_time) and math.isfinite(t1) and payload.pickup_time >= t1:
                rd.bad("payload.pickup_time", f"{payload.pickup_time:g} s is not before stop_time ({t1:g} s): the "
                                              "payload would never be picked up")
    disturbance = None
    if top.get("disturbance") is not None:
        from uvmms_physics.disturbance import DisturbanceSpecError, parse_disturbance

        from .references import ReferenceSpecError, make_reference

        def component(obj, field):  # an open-loop input: a reference shape (step, ramp, sine, table ...)
            try:
                return make_reference(obj, field, base_dir)
            except ReferenceSpecError as exc:
                raise DisturbanceSpecError(exc.problems) from None
        try:
            disturbance = parse_disturbance(top["disturbance"], "disturbance", component)
        except DisturbanceSpecError as exc:
            for f, msg in exc.problems:
                rd.bad(f, msg)
    from uvmms_sensors.config import read_navigation  # sensors, estimator, vehicle_controller.feedback
    navigation = read_navigation(rd, top, model, h)
    tether = seabed = None  # the environment's tether and seabed contact (uvmms_environment)
    if (top.get("tether") is not None or top.get("seabed") is not None) and init is not None:
        from uvmms_environment.scenario_keys import read_environment
        tether, seabed = read_environment(rd.bad, top, model, init)
    approach = Approach.INTERMEDIATE  # a scenario's co-simulation approach; coarse: run_monolithic
    try:
        approach = Approach.parse(top.get("approach", approach), allowed=COSIM_APPROACHES)
    except ValueError as exc:
        rd.bad("approach", str(exc).split(": ", 1)[1])
    fmi = None
    if "fmi" in top:  # the FMI version of the units (fmi_choice.py; applied by uvmms_cosim/fmi_version.py)
        from .fmi_choice import parse_fmi
        try:
            fmi = parse_fmi(top["fmi"])
        except ValueError as exc:
            rd.bad("fmi", str(exc).split(": ", 1)[1])
    if rd.problems:
        raise ScenarioFileError(source, rd.problems)
    sc = Scenario(name=str(name), description=str(description), source=source, system_path=sys_path, model=model,
                  start_time=t0, stop_time=t1, step_size=h, integration_step=dt, initial_state=init,
                  vehicle_controller=vc, vehicle_reference=vref, arms=arms,
                  record=RecordSpec(interval=interval, signals=signals), unit_fmus=unit_fmus, current=current,
                  thrusters=thrusters, approach=approach, payload=payload, disturbance=disturbance, flow=flow,
                  navigation=navigation, fmi=fmi, tether=tether, seabed=seabed)
    grid = sc.timing_problems()
    if grid:
        raise ScenarioFileError(source, grid)
    return sc


def _gains6(rd, obj, path, preset, default):
    if obj is None:
        return default.copy()
    if obj == "table4":
        return preset.copy()
    if isinstance(obj, (list, tuple)):
        return rd.vector(obj, path, 6, nonneg=True)
    rd.bad(path, f"expected 'table4' or a list of 6 gains [x, y, z, roll, pitch, yaw], got {obj!r}")
    return default.copy()


def _vehicle_controller(rd, obj, model, thrusters=None) -> VehicleControlSpec:
    n = model.thruster_matrix.shape[1]
    if obj is None:
        return VehicleControlSpec(enabled=False, mode="full", dof_mask=np.zeros(6, bool), kp=TABLE4_KP.copy(),
                                  kd=TABLE4_KD.copy(), thrust_min=model.thruster_min.copy(),
                                  thrust_max=model.thruster_max.copy())
    m = rd.mapping(obj, "vehicle_controller", (), ("enabled", "mode", "dof_mask", "kp", "kd", "thrust_limits",
                                                     "allocation", "feedback")) or {}
    enabled = rd.boolean(m.get("enabled"), "vehicle_controller.enabled", True)
    mode = m.get("mode", "full")
    if mode not in MODES:
        rd.bad("vehicle_controller.mode", f"unknown mode {mode!r}; expected one of {list(MODES)}")
        mode = "full"
    allocation = m.get("allocation", "pseudo-inverse")
    if allocation not in ALLOCATIONS:
        rd.bad("vehicle_controller.allocation", f"unknown value {allocation!r}; expected one of {list(ALLOCATIONS)}")
        allocation = "pseudo-inverse"
    z_only = np.array([False, False, True, False, False, False])
    dm = m.get("dof_mask")
    if dm is None:
        mask = z_only.copy() if mode == "world_depth" else np.ones(6, bool)
    elif not isinstance(dm, list) or len(dm) != 6 or not all(isinstance(b, bool) for b in dm):
        rd.bad("vehicle_controller.dof_mask", f"expected a list of 6 booleans [x, y, z, roll, pitch, yaw], got {dm!r}")
        mask = np.ones(6, bool)
    else:
        mask = np.array(dm, dtype=bool)
        if mode == "world_depth" and not np.array_equal(mask, z_only):
            rd.bad("vehicle_controller.dof_mask",
                   "mode 'world_depth' controls z only; omit dof_mask or give [false, false, true, false, false, false]")
    if not n:
        if enabled:
            rd.bad("vehicle_controller", "the system has no thrusters")
    elif n and np.linalg.matrix_rank(model.thruster_matrix) < 6:
        if enabled:
            rd.bad("vehicle_controller", "the system's thruster matrix has rank < 6 (cannot allocate every wrench)")
    kp = _gains6(rd, m.get("kp"), "vehicle_controller.kp", TABLE4_KP, TABLE4_KP)
    kd = _gains6(rd, m.get("kd"), "vehicle_controller.kd", TABLE4_KD, TABLE4_KD)
    lim = m.get("thrust_limits", "paper" if thrusters is None else "thrusters")
    tmin, tmax = model.thruster_min.copy(), model.thruster_max.copy()
    if lim == "paper":
        pass
    elif lim == "thrusters" and thrusters is not None:  # the thruster model's (asymmetric) limits
        tmin, tmax = thrusters.f_min.copy(), thrusters.f_max.copy()
    elif isinstance(lim, dict):
        lm = rd.mapping(lim, "vehicle_controller.thrust_limits", ("min", "max"), ()) or {}

        def side(key):
            v = lm.get(key)
            p = f"vehicle_controller.thrust_limits.{key}"
            if isinstance(v, list):
                return rd.vector(v, p, n)
            return np.full(n, rd.number(v, p)) if v is not None else np.full(n, np.nan)
        tmin, tmax = side("min"), side("max")
        if np.all(np.isfinite(tmin)) and np.all(np.isfinite(tmax)) and np.any(tmin > tmax):
            rd.bad("vehicle_controller.thrust_limits", "min must not exceed max")
    else:
        rd.bad("vehicle_controller.thrust_limits",
               f"expected 'paper' (the system file's limits), 'thrusters' (the thruster model's, with a "
               f"'thrusters' entry) or a mapping {{min: N, max: N}}, got {lim!r}")
    return VehicleControlSpec(enabled=enabled, mode=mode, dof_mask=mask,
                              kp=kp, kd=kd, thrust_min=tmin, thrust_max=tmax, allocation=allocation)


def _vehicle_reference(rd, obj, vc: VehicleControlSpec) -> dict:
    m = rd.mapping({} if obj is None else obj, "vehicle_reference", (), VEHICLE_DOFS) or {}
    refs = {}
    for i, d in enumerate(VEHICLE_DOFS):
        if d in m:
            refs[d] = rd.reference(m[d], f"vehicle_reference.{d}")
        else:
            if vc.enabled and vc.dof_mask[i]:
                rd.bad(f"vehicle_reference.{d}", f"missing reference for {d!r}, a DOF the vehicle controller "
                                                 f"controls (mode {vc.mode!r}, dof_mask)")
            refs[d] = Constant(0.0)
    return refs


def _arm_index(rd, key, model, path) -> int | None:
    names = list(model.arm_names)
    if isinstance(key, bool):
        key = str(key)
    if isinstance(key, int):
        if 1 <= key <= model.n_arms:
            return key - 1
        rd.bad(path, f"arm index {key} out of range; arms are counted from 1 to {model.n_arms} ({', '.join(names)})")
        return None
    if key in names:
        return names.index(key)
    rd.bad(path, f"unknown arm {key!r}; the system's arms are {names} (or their index counted from 1)")
    return None


def _gains_arm(rd, obj, path, L):
    if obj is None:
        obj = "table5_q1_pd"
    if isinstance(obj, str):
        if obj not in GAIN_PRESETS:
            rd.bad(path, f"unknown gain preset {obj!r}; expected one of {list(GAIN_PRESETS)} or {{kp, ki, kd}}")
            return None
        if L != 3:
            rd.bad(path, f"preset {obj!r} is for 3-joint arms, this arm has {L} joints; give {{kp, ki, kd}}")
            return None
        return tuple(g.copy() for g in GAIN_PRESETS[obj])
    m = rd.mapping(obj, path, ("kp", "ki", "kd"), ())
    if m is None:
        return None
    return tuple(rd.vector(m.get(k), f"{path}.{k}", L, nonneg=True) for k in ("kp", "ki", "kd"))


def _arms(rd, obj, model) -> tuple[ArmControlSpec, ...]:
    specs: list[ArmControlSpec | None] = [None] * model.n_arms
    if obj is None:
        obj = {}
    if not isinstance(obj, dict):
        rd.bad("arms", f"expected a mapping from arm name (or index counted from 1) to its controller, got {obj!r}")
        obj = {}
    for key, ao in obj.items():
        path = f"arms.{key}"
        k = _arm_index(rd, key, model, path)
        if k is None:
            continue
        name = model.arm_names[k]
        if specs[k] is not None:
            rd.bad(path, f"arm {name!r} is given twice (by name and by index)")
            continue
        sl = model.arm_slice(k)
        L = sl.stop - sl.start
        am = rd.mapping(ao, path, ("mode",), ALL_OPTIONS)
        if am is None:
            continue
        try:
            mode = arm_mode(am.get("mode"))
        except (ValueError, TypeError):
            if "mode" in am:
                rd.bad(f"{path}.mode", f"unknown arm mode {am.get('mode')!r}; expected one of {arm_mode_names()}")
            continue
        for extra in ALL_OPTIONS:
            if extra in am and extra not in mode.options:
                rd.bad(f"{path}.{extra}", mode.unused(extra))
        if not mode.controlled:
            specs[k] = ArmControlSpec(name=name, index=k, mode=mode.name)
            continue
        gains = _gains_arm(rd, am.get("gains"), f"{path}.gains", L) if "gains" in mode.options else None
        eff_obj = am.get("effort_limit", "system")
        if eff_obj == "system":
            eff = model.effort_limit[sl].copy()
        elif isinstance(eff_obj, list):
            eff = rd.vector(eff_obj, f"{path}.effort_limit", L, positive=True)
        else:
            eff = np.full(L, rd.number(eff_obj, f"{path}.effort_limit", positive=True))
        fields = mode.read(rd, am, path, name, L)
        kp, ki, kd = gains if gains is not None else (np.zeros(L),) * 3
        choice = {}
        for key, allowed, default in (("feedforward", FEEDFORWARDS, "none"), ("start", STARTS, "rest")):
            v = am.get(key, default)
            if v not in allowed:
                rd.bad(f"{path}.{key}", f"unknown value {v!r}; expected one of {list(allowed)}")
                v = default
            choice[key] = v
        specs[k] = ArmControlSpec(name=name, index=k, mode=mode.name, kp=kp, ki=ki, kd=kd, effort_limit=eff,
                                  **fields, **choice)
    return tuple(s if s is not None else ArmControlSpec(name=model.arm_names[k], index=k, mode=PassiveMode.name)
                 for k, s in enumerate(specs))


def _check_equilibrium_starts(rd, arms, model, init) -> None:
    """``start: equilibrium`` without feed-forward holds the pose through the integrator:
    every joint with a static torque at the initial state needs K_I > 0."""
    x0 = coarse.initial_state(model, p=init.position, rpy=init.rpy, nu=init.twist, q=init.q, qd=init.qd)
    for a in arms:
        if not a.control.controlled or a.start != "equilibrium" or a.feedforward == "gravity":
            continue
        tau = a.static_torque(model, x0)
        _, bad = equilibrium_integral(a.ki, tau, False)
        if bad:
            j = bad[0]
            rd.bad(f"arms.{a.name}.start", f"'equilibrium' presets the integrators, but q{j + 1} has ki = 0 and a "
                                           f"static torque of {tau[j]:.3g} at the initial state; give it ki > 0 or "
                                           "set feedforward: gravity")


def _initial_state(rd, obj, model) -> InitialStateSpec:
    m = rd.mapping({} if obj is None else obj, "initial_state", (), ("vehicle", "arms")) or {}
    vo = m.get("vehicle")
    vm = rd.mapping({} if vo is None else vo, "initial_state.vehicle", (), ("position", "rpy", "twist")) or {}
    pos = rd.vector(vm.get("position"), "initial_state.vehicle.position", 3, default=[0, 0, 0])
    rpy = rd.vector(vm.get("rpy"), "initial_state.vehicle.rpy", 3, default=[0, 0, 0])
    tw = rd.vector(vm.get("twist"), "initial_state.vehicle.twist", 6, default=np.zeros(6))
    q, qd = np.zeros(model.nq), np.zeros(model.nq)
    ao = m.get("arms")
    if ao is None:
        ao = {}
    if not isinstance(ao, dict):
        rd.bad("initial_state.arms", f"expected a mapping from arm name (or index counted from 1) to {{q, qd}}, got {ao!r}")
        ao = {}
    seen = set()
    for key, so in ao.items():
        path = f"initial_state.arms.{key}"
        k = _arm_index(rd, key, model, path)
        if k is None:
            continue
        if k in seen:
            rd.bad(path, f"arm {model.arm_names[k]!r} is given twice (by name and by index)")
            continue
        seen.add(k)
        sl = model.arm_slice(k)
        L = sl.stop - sl.start
        sm = rd.mapping(so, path, (), ("q", "qd")) or {}
        q[sl] = rd.vector(sm.get("q"), f"{path}.q", L, default=np.zeros(L))
        qd[sl] = rd.vector(sm.get("qd"), f"{path}.qd", L, default=np.zeros(L))
        for j, jt in enumerate(model.spec.arms[k].joints):
            qj = float(q[sl.start + j])
            if math.isfinite(qj) and not jt.lower <= qj <= jt.upper:  # (NaN: a vector rd.vector refused)
                unit = "rad" if jt.type == "revolute" else "m"
                rd.bad(f"{path}.q[{j}]", f"{qj:g} {unit} is outside joint {j + 1}'s stops [{jt.lower:g}, "
                                         f"{jt.upper:g}] {unit} (the system file's limits)")
    return InitialStateSpec(position=pos, rpy=rpy, twist=tw, q=q, qd=qd)


def load_scenario(path: str | Path) -> Scenario:
    """Read and validate a scenario YAML file. Raises :class:`ScenarioFileError`."""
    from uvmms_physics.system_file import read_yaml_file

    path = Path(path)
    data = read_yaml_file(path, ScenarioFileError)
    return parse_scenario(data, str(path), base_dir=path.resolve().parent)


