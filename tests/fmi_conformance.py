"""A strict, adversarial FMI 2.0 co-simulation host for the FMI contract of our units.

FMI 2.0 promises a host that an output is current whenever it is read, whatever was read
or set before and in whichever order, in initialization mode and after fmi2DoStep, as
its declared dependencies say. Our own master reads and sets in bulk, in one order (the
state outputs after a step, then the inputs, then the rest), which can hide a unit that
is only right in that order. This host drives a built FMU through fmpy's low-level
``FMU2Slave`` as a foreign host may:

* every output read one at a time, in random orders, and random subsets in bulk;
* inputs set one at a time in random orders, some first to a wrong value and again;
* an output read before and after each set;
* the FMU state saved (and once serialised and read back) at random points and
  restored at random later points;
* all of it in initialization mode and after each doStep.

Every value read is compared, exactly, with a reference instance of the same FMU driven
as our master drives it: the same inputs set in one bulk call, all outputs read in one
bulk call (a full evaluation). Exact, because both instances run the same code on the
same numbers: the cheaper evaluations an adapter chooses (the state outputs alone, the
partial evaluation after a change of aA) are promised equal to the full one, bit for bit.

``python -m tests.fmi_conformance [KIND ...]`` runs it on the units of this tree (the
tree on PYTHONPATH: so it also checks another commit's FMUs) and prints one line per unit.
"""
from __future__ import annotations

import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]


# ---------------------------------------------------------------------------------------------- units
def unit_specs() -> dict:
    """One UnitSpec of every unit kind (and variant): name -> UnitSpec."""
    from fmus.build import plant_units, refined_units
    from uvmms_control.scenario_reader import load_scenario
    from uvmms_cosim import payload_wiring
    from uvmms_cosim.scenario_run import controller_units

    paper = ROOT / "systems" / "paper_uvmms.yaml"
    out = {}
    plant = plant_units(paper, n_substeps=2)
    out["vehicle"], out["manipulator"] = plant[0], plant[1]
    links = refined_units(paper, n_substeps=2)
    out["link"] = next(u for u in links if u.kind == "link" and u.defaults["ports"])  # a link with a port
    out["last_link"] = next(u for u in reversed(links) if u.kind == "link")  # the last one: no port
    sc = load_scenario(ROOT / "scenarios" / "paper_6_5.yaml")
    ctrl = controller_units(sc)
    for kind in ("references", "vehicle_controller", "joint_controller"):
        out[kind] = next(u for u in ctrl if u.kind == kind)
    pick = load_scenario(ROOT / "scenarios" / "payload_pickup.yaml")
    with_p = payload_wiring.with_payload(plant_units(pick.system_path), pick, False)
    out["payload"] = next(u for u in with_p if u.kind == "payload")
    out["carrier"] = next(u for u in with_p if u.kind == "manipulator" and u.defaults.get("ports"))
    from uvmms_control import ScenarioBuilder  # an arm played open-loop torques (a step, a constant, a sine)

    torque = (ScenarioBuilder(paper, stop_time=1.0, step_size=0.01).vehicle_controller(enabled=False)
              .arm("arm1", "torque", reference={"tau1": {"type": "step", "value": 0.05, "start": 0.02}, "tau2": 0.1,
                                                "tau3": {"type": "sine", "amplitude": 0.2, "period": 0.05}}))
    out["torque_profile"] = next(u for u in controller_units(torque.build()) if u.kind == "torque_profile")
    from fmus.build import UnitSpec  # the disturbance: a constant wrench in the world frame (turned by QA)
    out["disturbance"] = UnitSpec("disturbance", "disturbance",
                                  {"force": [3.0, -2.0, 1.0], "moment": [0.1, 0.2, -0.3], "frame": "world"})
    for kind, scen in (("current", "bluerov2_station_keeping.yaml"), ("thrusters", "bluerov2_t200_steps.yaml"),
                       ("fluid", "bluerov2_waves.yaml")):
        out[kind] = next(u for u in controller_units(load_scenario(ROOT / "scenarios" / scen)) if u.kind == kind)
    from uvmms_cosim import sensor_wiring  # the sensors and the estimator of the estimated station keeping

    nav = load_scenario(ROOT / "scenarios" / "bluerov2_station_keeping_estimated.yaml")
    out["navigation"] = next(u for u in sensor_wiring.with_navigation(controller_units(nav), nav)
                             if u.kind == "navigation")
    from uvmms_cosim import environment_wiring  # the tether and the seabed of the tethered BlueROV2's scenario

    ts = load_scenario(ROOT / "scenarios" / "bluerov2_tether_seabed.yaml")
    env = environment_wiring.with_environment(plant_units(ts.system_path), ts)
    for kind in ("tether", "seabed"):
        out[kind] = next(u for u in env if u.kind == kind)
    return out


# ---------------------------------------------------------------------------------------------- host
class _Instance:
    """One instance of an FMU through fmpy's low-level API."""

    def __init__(self, fmu: Path, unzip: str, name: str):
        from fmpy import read_model_description
        from fmpy.fmi2 import FMU2Slave

        md = read_model_description(str(fmu))
        self.md = md
        self.reals = [v for v in md.modelVariables if v.type == "Real"]
        self.fmu = FMU2Slave(guid=md.guid, unzipDirectory=unzip, modelIdentifier=md.coSimulation.modelIdentifier,
                             instanceName=name)
        self.fmu.instantiate(loggingOn=True)
        self.fmu.setupExperiment(startTime=0.0)
        self.fmu.enterInitializationMode()

    def close(self):
        try:
            self.fmu.terminate()
        finally:
            self.fmu.freeInstance()


@dataclass
class Finding:
    unit: str
    where: str
    variable: str
    got: float
    want: float

    def __str__(self):
        return f"{self.unit}: {self.where}: {self.variable} = {self.got!r}, a bulk read gives {self.want!r}"


def _random_inputs(rng, names, start):
    """Start values perturbed (5 % of max(1, |start|)); quaternion inputs kept unit."""
    x = start + 0.05 * np.maximum(1.0, np.abs(start)) * rng.standard_normal(start.size)
    groups: dict = {}
    for i, n in enumerate(names):
        pre, _, last = n.rpartition("_")
        if n.startswith("Q") and "rate" not in n and last in "1234":
            groups.setdefault(pre, []).append(i)
    for idx in groups.values():
        if len(idx) == 4:
            x[idx] /= np.linalg.norm(x[idx])
    return x


def check_unit(name: str, fmu: Path, *, seed: int = 0, steps: int = 6, h: float = 0.01,
               max_findings: int = 20) -> list[Finding]:
    """Drive ``fmu`` as a strict host (module doc) against a reference instance; the
    values that differ (empty: the unit keeps the contract)."""
    from fmpy import extract

    rng = np.random.default_rng(seed)
    unzip = extract(str(fmu))
    A, B = _Instance(fmu, unzip, f"{name}_strict"), _Instance(fmu, unzip, f"{name}_reference")
    try:
        ins = [v for v in A.reals if v.causality == "input"]
        outs = [v for v in A.reals if v.causality == "output"]
        in_vr = [v.valueReference for v in ins]
        out_vr = [v.valueReference for v in outs]
        in_names = [v.name for v in ins]
        start = np.array([float(v.start or 0.0) for v in ins])
        cur = start.copy()  # A's inputs as the strict host set them
        findings: list[Finding] = []
        ref_cache: dict = {}

        def reference():
            """All outputs of B with A's current inputs, set and read in bulk."""
            key = cur.tobytes()
            if key not in ref_cache:
                ref_cache.clear()
                if in_vr:
                    B.fmu.setReal(in_vr, list(cur))
                ref_cache[key] = np.array(B.fmu.getReal(out_vr))
            return ref_cache[key]

        def check(where, picks, bulk=False):
            want = reference()
            if bulk:
                got = A.fmu.getReal([out_vr[k] for k in picks])
            else:
                got = [A.fmu.getReal([out_vr[k]])[0] for k in picks]
            for k, g in zip(picks, got):
                if not (g == want[k] or (np.isnan(g) and np.isnan(want[k]))) and len(findings) < max_findings:
                    findings.append(Finding(name, where, outs[k].name, g, float(want[k])))

        def read_all_one_by_one(where):
            check(where, list(rng.permutation(len(outs))))

        def set_inputs_adversarially(where, new):
            nonlocal cur
            order = rng.permutation(len(ins))
            for j in order:
                if rng.random() < 0.3:  # a wrong value first, then the right one
                    cur[j] = new[j] + 1.0
                    A.fmu.setReal([in_vr[j]], [cur[j]])
                    check(f"{where}, after setting {in_names[j]} to a value set again next", [rng.integers(len(outs))])
                check(f"{where}, before setting {in_names[j]}", [rng.integers(len(outs))])
                cur[j] = new[j]
                A.fmu.setReal([in_vr[j]], [cur[j]])
                check(f"{where}, after setting {in_names[j]}", [rng.integers(len(outs))])
            picks = list(rng.choice(len(outs), size=min(len(outs), 7), replace=False))
            check(f"{where}, a bulk read in random order", picks, bulk=True)

        # initialization mode: outputs before any input is set, then while the inputs are set
        read_all_one_by_one("initialization mode, before any input is set")
        if ins:
            set_inputs_adversarially("initialization mode", _random_inputs(rng, in_names, start))
        read_all_one_by_one("initialization mode, after the inputs were set")
        A.fmu.exitInitializationMode()
        B.fmu.exitInitializationMode()
        read_all_one_by_one("after exit initialization mode")
        saved = None
        t = 0.0
        for n in range(steps):
            if ins:
                set_inputs_adversarially(f"step {n} at t = {t:g}", _random_inputs(rng, in_names, start))
            if saved is None and rng.random() < 0.5 or n == 1:
                sa, sb = A.fmu.getFMUstate(), B.fmu.getFMUstate()
                if n == 1:  # once through the serialised form
                    blob = A.fmu.serializeFMUstate(sa)
                    A.fmu.freeFMUstate(sa)
                    sa = A.fmu.deSerializeFMUstate(blob)
                saved = (sa, sb, t, cur.copy())
                read_all_one_by_one(f"after saving the state at t = {t:g}")
            if in_vr:
                B.fmu.setReal(in_vr, list(cur))  # the step sees the inputs A has
            A.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)
            B.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)
            t = round(t + h, 12)
            ref_cache.clear()
            read_all_one_by_one(f"after doStep to t = {t:g}, inputs as they were")
            if saved is not None and (rng.random() < 0.4 or n == steps - 2):
                sa, sb, t_saved, cur_saved = saved
                A.fmu.setFMUstate(sa)
                B.fmu.setFMUstate(sb)
                A.fmu.freeFMUstate(sa)
                B.fmu.freeFMUstate(sb)
                saved = None
                cur[:] = cur_saved
                t = t_saved
                ref_cache.clear()
                read_all_one_by_one(f"after restoring the state of t = {t:g}")
        return findings
    finally:
        A.close()
        B.close()


def main(argv=None) -> int:
    from fmus.build import cached_fmu

    names = list(argv if argv is not None else sys.argv[1:])
    specs = unit_specs()
    bad = 0
    for name in names or specs:
        found = check_unit(name, cached_fmu(specs[name]))
        bad += bool(found)
        print(f"{name}: {'ok' if not found else f'{len(found)} stale or wrong values, first: {found[0]}'}")
        for f in found[1:4]:
            print(f"    {f}")
    return 1 if bad else 0


if __name__ == "__main__":
    raise SystemExit(main())
