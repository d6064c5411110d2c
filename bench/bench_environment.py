"""Cost per macro step of the tether and the seabed contact (the models of the tether and
seabed units, ``uvmms_environment.attached``) on scenarios/bluerov2_tether_seabed.yaml's
numbers: one tether step (its midpoint substeps over the scenario's step) plus its
output, one evaluation of the contact wrench on the vehicle's eight contact points, the
arm unit's step without and with contact spheres on its links; and,
with ``--run``, the whole scenario through the FMUs (real-time factor, of the wall time
and of the process's CPU time: the FMUs run in this process).

    python bench/bench_environment.py [--repeat 7] [--n 500] [--segments 50] [--run]

Prints the minimum over the repeats of the CPU time (thread_time) per macro step in
microseconds, and the macro step's real time for comparison."""
from __future__ import annotations

import argparse
import dataclasses
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
SCENARIO = ROOT / "scenarios" / "bluerov2_tether_seabed.yaml"


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=7)
    ap.add_argument("--n", type=int, default=500)
    ap.add_argument("--segments", type=int, default=50)
    ap.add_argument("--run", action="store_true", help="also run the scenario through the FMUs (20 s)")
    a = ap.parse_args(argv)
    from uvmms_control import load_scenario
    from uvmms_cosim.environment_wiring import attachment_start, start_flow
    from uvmms_environment.attached import SeabedRun, TetherRun

    sc = load_scenario(SCENARIO)
    te = dataclasses.replace(sc.tether, model=dataclasses.replace(sc.tether.model, n_segments=a.segments))
    h = sc.step_size
    run = TetherRun(te, sc.start_time)
    pA, vf = attachment_start(sc), start_flow(sc)
    run.start(pA, vf)
    Q, vA = np.array([1.0, 0, 0, 0]), np.array([0, 0, 0, 0.01, 0, 0.005])
    bed = SeabedRun(sc.seabed)
    p_bed = np.array([0.0, 0.0, 10.126])
    n_sub = int(np.ceil(h / te.model.dt() - 1e-9))

    def tether_step(k):
        run.wrench(Q)
        run.advance(k * h, h, pA + k * h * vA[3:], Q, vA, vf)

    cases = {f"tether step ({a.segments} segments, {n_sub} substeps)": tether_step,
             "seabed contact wrench (8 points)": lambda k: bed.wrench(p_bed, Q, vA),
             **link_contact_cases(sc)}
    for f in cases.values():
        f(0)
    print(f"macro step {h * 1e6:.0f} us of simulated time")
    for name, f in cases.items():
        best = np.inf
        for _ in range(a.repeat):
            t0 = time.thread_time()
            for k in range(a.n):
                f(k)
            best = min(best, (time.thread_time() - t0) / a.n)
        print(f"{name:45s} {best * 1e6:8.1f} us per macro step")
    if a.run:
        from uvmms_cosim.scenario_run import run_scenario_cosim
        t0, c0 = time.perf_counter(), time.process_time()
        co = run_scenario_cosim(sc)
        wall, cpu = time.perf_counter() - t0, time.process_time() - c0
        print(f"scenario through the FMUs: {sc.stop_time:g} s in {wall:.2f} s wall (RTF {sc.stop_time / wall:.2f}, "
              f"start-up included), {cpu:.2f} s CPU (RTF {sc.stop_time / cpu:.2f} on one free core: the wall "
              f"time of a loaded machine is not the run's), {len(co.column('time'))} rows")


def link_contact_cases(sc) -> dict:
    """The arm unit's step (alpha, the scenario's substeps) without and with contact spheres
    on its links (link 4's shape: two spheres; sampled at every substep): their difference
    is the link contact's cost per macro step."""
    import yaml

    from uvmms_environment.link_contact import LinkContact
    from uvmms_physics.system_file import parse_system
    from uvmms_physics.units import ArmUnit

    d = yaml.safe_load((ROOT / "systems" / "bluerov2_heavy.yaml").read_text())
    d["manipulators"][0]["contacts"] = [{"link": 4}]
    spec = parse_system(d, "bluerov2_heavy.yaml")
    c = spec.arms[0].contacts
    n_sub = int(round(sc.step_size / sc.integration_step))
    x0 = np.concatenate([[0.0, 0.1, -1.55, 0.0], np.zeros(4)])  # the jaw 2.5 mm into the bottom
    units = {}
    for name, on in (("arm unit step, no contact", False), (f"arm unit step, {len(c)} link spheres", True)):
        u = ArmUnit(spec, 0, x0, n_substeps=n_sub)
        u.QA[:], u.pA[:] = [1.0, 0, 0, 0], [0.0, 0.0, 10.126]
        if on:
            u.set_contact(LinkContact(sc.seabed.seabed, sc.seabed.contact, u.lo + c.link - 1, c.points, c.radii))
        units[name] = u

    def step(u):
        def f(k):
            u.set_state(x0)
            u.update_contact()
            u.evaluate()
            u.step(sc.step_size)
        return f
    return {name: step(u) for name, u in units.items()}


if __name__ == "__main__":
    sys.exit(main())
