"""Carried payload in free motion through the FMUs: the coupling's accuracy (issue 24).

The paper system without gravity, damping or current (added mass kept: conservative),
no controllers (vehicle and arms passive), a 1 kg tool carried at arm 1's end effector,
everything moving at t = 0. The total spatial momentum and kinetic energy of the wet
system (the merged model: the tool part of arm 1's last link) are invariants of the
exact flow; their drift over the run measures the coupling (RK4 alone keeps them to
~1e-12). The same run without the tool is the yardstick. ``--compare``: also the FMUs
against the monolithic reference at H and H/2 (the ratio of the errors: 4 for second
order).

``--interpolation``: the predictor-corrector's (``orchestrator.algorithms``): "linear"
(second order: energy drift 1.1e-7 over 5 s at 2 ms, the same without the payload) or
"quadratic" (third order).

    python scripts/payload_free_motion.py [--seconds 5] [--step 0.002] [--no-payload] [--compare]
        [--interpolation quadratic]
"""
from __future__ import annotations

import argparse
import copy
import dataclasses
import sys
import tempfile
from pathlib import Path

import numpy as np
import yaml

ROOT = Path(__file__).resolve().parents[1]

TOOL = {"mass": 1.0, "inertia": [[2.0e-3, 0, 0], [0, 2.0e-3, 0], [0, 0, 5.0e-4]], "center_of_gravity": [0, 0, 0.05],
        "shape": {"type": "cylinder", "radius": 0.03, "length": 0.12, "axis": "z", "center": [0, 0, 0.06],
                  "drag_coefficient": 0.0, "axial_drag_coefficient": 0.0}}


def conservative_system(path: Path) -> Path:
    d = yaml.safe_load((ROOT / "systems" / "paper_uvmms.yaml").read_text())
    d["environment"].update(gravity=0.0, fluid_velocity=[0.0] * 3, fluid_acceleration=[0.0] * 3)
    for b in [d["vehicle"]["body"]] + [j["link"] for a in d["manipulators"] for j in a["joints"]]:
        b["linear_damping"] = [0.0, 0.0, 0.0]
        b["angular_damping"] = [0.0, 0.0, 0.0]
    out = path / "conservative_uvmms.yaml"
    out.write_text(yaml.safe_dump(d))
    return out


def free_motion_scenario(tmp: Path, seconds: float, step: float, payload: bool, tool=None):
    from uvmms_control import load_scenario

    sysp = conservative_system(tmp)
    sc = {"format": "uvmms-scenario/1", "name": "payload_free_motion", "system": str(sysp), "start_time": 0.0,
          "stop_time": seconds, "step_size": step, "integration_step": step / 2,
          "initial_state": {"vehicle": {"position": [0, 0, 0], "rpy": [0.1, -0.05, 0.2],
                                        "twist": [0.05, -0.04, 0.03, 0.1, 0.05, -0.05]},
                            "arms": {f"arm{k}": {"q": [0.3 * k, -0.4, 0.5], "qd": [0.3, -0.2 * k, 0.25]}
                                     for k in (1, 2, 3, 4)}},
          "vehicle_controller": {"enabled": False},
          "arms": {f"arm{k}": {"mode": "passive"} for k in (1, 2, 3, 4)},
          "record": {"interval": step}}
    if payload:
        sc["payload"] = {"arm": "arm1", "body": copy.deepcopy(tool or TOOL)}
    p = tmp / "free_motion.yaml"
    p.write_text(yaml.safe_dump(sc))
    return load_scenario(p)


def whole_states(sc, co) -> np.ndarray:
    """(N, 13 + 2 nq) whole-system states from a co-simulation's record."""
    from uvmms_physics import spatial

    cols = lambda names: np.column_stack([co.column(n) for n in names])  # noqa: E731
    p = cols([f"vehicle.p_{i}" for i in (1, 2, 3)])
    rpy = cols(["vehicle.roll", "vehicle.pitch", "vehicle.yaw"])
    nu = cols([f"vehicle.nu_{i}" for i in range(1, 7)])
    arms = sc.model.spec.arms
    q = cols([f"{a.name}.q_{l}" for a in arms for l in range(1, len(a.joints) + 1)])
    qd = cols([f"{a.name}.qd_{l}" for a in arms for l in range(1, len(a.joints) + 1)])
    Q = np.array([spatial.quat_from_rpy(*r) for r in rpy])
    return np.hstack([p, Q, nu, q, qd])


def invariants(model, X) -> tuple[np.ndarray, np.ndarray]:
    from uvmms_physics.impulse import system_energy_momentum

    out = [system_energy_momentum(model, x) for x in X]
    return np.array([o[0] for o in out]), np.array([o[1] for o in out])


def drift(sc, co) -> tuple[float, float]:
    """(max |h - h0| / |h0|, max |E - E0| / E0) over the run."""
    import uvmms_physics as up
    from uvmms_physics.payload import merged_last_link

    p = sc.payload
    spec = sc.model.spec if p is None else merged_last_link(sc.model.spec, p.arm, p.body, p.port(sc.model)[1:])
    E, h = invariants(up.build_model(spec), whole_states(sc, co))
    return (float(np.max(np.linalg.norm(h - h[0], axis=1)) / np.linalg.norm(h[0])),
            float(np.max(np.abs(E - E[0])) / E[0]))


def fmu_vs_monolithic(sc, algorithm="predictor-corrector", options=None) -> float:
    """max |q_fmu - q_mono| (rad) over the joints at the scenario's step."""
    from uvmms_control.payload_reference import run_monolithic_payload
    from uvmms_cosim.scenario_run import compare, monolithic_columns, run_scenario_cosim

    co = run_scenario_cosim(sc, algorithm=algorithm, options=options)
    res = run_monolithic_payload(sc)[0] if sc.payload is not None else None
    if res is None:
        from uvmms_control.monolithic import run_monolithic
        res = run_monolithic(sc)
    return compare(sc, co, monolithic_columns(sc, res))["joints_rad"]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seconds", type=float, default=5.0)
    ap.add_argument("--step", type=float, default=0.002)
    ap.add_argument("--algorithm", default="predictor-corrector")
    ap.add_argument("--no-payload", action="store_true")
    ap.add_argument("--interpolation", default="linear", choices=("linear", "quadratic"),
                    help="the predictor-corrector's corrector slope (orchestrator.algorithms)")
    ap.add_argument("--compare", action="store_true", help="FMUs vs monolithic at H and H/2")
    a = ap.parse_args(argv)
    from uvmms_cosim.scenario_run import run_scenario_cosim

    with tempfile.TemporaryDirectory() as tmp:
        sc = free_motion_scenario(Path(tmp), a.seconds, a.step, not a.no_payload)
        opts = {"interpolation": a.interpolation}
        co = run_scenario_cosim(sc, algorithm=a.algorithm, options=opts)
        dh, dE = drift(sc, co)
        print(f"{'no payload' if a.no_payload else 'carried payload'}, {a.seconds:g} s at {a.step * 1e3:g} ms, "
              f"{a.algorithm} ({a.interpolation}): momentum drift {dh:.2e}, energy drift {dE:.2e}")
        if a.compare:
            e = []
            for h in (a.step, a.step / 2):
                s = dataclasses.replace(sc, step_size=h, integration_step=h / 2,
                                        record=dataclasses.replace(sc.record, interval=a.step))
                e.append(fmu_vs_monolithic(s, a.algorithm, opts))
            print(f"FMUs vs monolithic (joints): {e[0]:.3e} rad at H, {e[1]:.3e} rad at H/2, ratio {e[0] / e[1]:.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
