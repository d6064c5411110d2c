"""The sampled loops' stability check of ``uvmms validate`` (uvmms_control/gain_check.py):
against the simulated onset of instability, the single-loop formula, the new user's
unstable wrist gain, and the project's own scenarios (which must pass)."""
from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml

from uvmms_control import ScenarioBuilder, load_scenario
from uvmms_control.gain_check import check_scenario, kd_bound
from tests.conftest import ROOT

# one link on a fixed vehicle, joint axis vertical (no gravity torque), damped by the paper's
# angular damping only: J = I_zz + m r^2 = 2e-3 + 0.5 * 0.1^2 = 7e-3 kg m^2, c = 1e-4 N m s
SINGLE = {
    "format": "uvmms-system/1", "name": "single_joint",
    "environment": {"fluid_density": 0.0},
    "vehicle": {"fixed": True, "body": {"mass": 10.0, "inertia": [0.2, 0.3, 0.3], "center_of_gravity": [0, 0, 0],
                                        "volume": 0.0}},
    "manipulators": [{"name": "arm", "end_effector": [0.2, 0, 0], "joints": [{
        "type": "revolute",
        "link": {"mass": 0.5, "inertia": [1e-4, 2e-3, 2e-3], "center_of_gravity": [0.1, 0, 0], "volume": 0.0,
                 "angular_damping": [0, 0, 1e-4]}}]}],
}
J, C, KP = 7e-3, 1e-4, 1.0


def _single(tmp_path, h, kd, n_steps=300):
    sysf = tmp_path / "single.yaml"
    sysf.write_text(yaml.safe_dump(SINGLE))
    b = (ScenarioBuilder(sysf, stop_time=n_steps * h, step_size=h, integration_step=h / 10)
         .vehicle_controller(enabled=False)
         .initial_state(arms={"arm": {"q": [0.05]}})
         .arm("arm", "joint", gains={"kp": [KP], "ki": [0.0], "kd": [kd]}, reference={"q1": 0.0}))
    return b


def _grows(b) -> bool:
    res = b.run()
    q = np.abs(res.x[:, 13])
    n = len(q) // 5
    return q[-n:].max() > q[:n].max()


@pytest.mark.parametrize("h", [0.001, 0.005, 0.01])
def test_bound_matches_the_simulated_onset(tmp_path, h):
    """The K_D bound of a joint under PD (the single-loop formula, and the whole-system
    check flipping there) against the monolithic run: stable at 0.9 x the bound, unstable
    at 1.1 x (the onset within 10 %)."""
    _, kd_hi = kd_bound(KP, 0.0, J, h, 0.0, C)
    assert 1.9 < kd_hi * h / J < 2.1  # about the K_D h / J < 2 of the docs
    for factor, errs in ((0.97, False), (1.03, True)):  # the whole-system check flips at the same K_D (3 %)
        fs = check_scenario(_single(tmp_path, h, factor * kd_hi).build())
        assert any(f.severity == "error" for f in fs) == errs, (factor, fs)
    assert not _grows(_single(tmp_path, h, 0.9 * kd_hi))
    assert _grows(_single(tmp_path, h, 1.1 * kd_hi))


def _station_keeping_with_wrist_kd(tmp_path, kd):
    d = yaml.safe_load((ROOT / "scenarios" / "bluerov2_station_keeping.yaml").read_text())
    d["system"] = str(ROOT / "systems" / "bluerov2_heavy.yaml")
    d["arms"]["alpha"]["gains"]["kd"][3] = float(kd)
    path = tmp_path / "wrist.yaml"
    path.write_text(yaml.safe_dump(d))
    return path


def _validate(path):
    return subprocess.run([sys.executable, "-m", "uvmms", "validate", str(path)], capture_output=True, text=True,
                          timeout=300, cwd=ROOT)


def test_the_new_users_unstable_wrist_gain_is_refused_and_a_near_one_warned(tmp_path):
    """K_D h/J = 483 on the wrist roll: refused with the bound and the margin; at 0.8 x the
    bound: a warning, exit 0."""
    sc = load_scenario(ROOT / "scenarios" / "bluerov2_station_keeping.yaml")
    from uvmms_control.gain_check import _quat_level
    from uvmms_physics.linearise import linearised
    M, _, _ = linearised(sc.model, _quat_level(sc.initial_state.rpy), np.asarray(sc.initial_state.q))
    J4 = 1.0 / np.linalg.inv(M)[-1, -1]
    kd = 483 * J4 / sc.step_size
    r = _validate(_station_keeping_with_wrist_kd(tmp_path, kd))
    assert r.returncode == 1, r.stderr
    line = [ln for ln in r.stderr.splitlines() if "arms.alpha.gains.kd[3]" in ln]
    assert len(line) == 1 and "unstable" in line[0] and "K_D h/J = 48" in line[0], r.stderr
    assert "stable for" in line[0] and "K_D < " in line[0] and "gain margin" in line[0] and "Traceback" not in r.stderr
    hi = float(line[0].split("K_D < ")[1].split(" ")[0])
    r = _validate(_station_keeping_with_wrist_kd(tmp_path, 0.8 * hi))
    assert r.returncode == 0, r.stderr
    assert "warning: arms.alpha.gains.kd[3]" in r.stderr and "close to instability" in r.stderr


@pytest.mark.parametrize("name", ["paper_6_4", "paper_6_5", "paper_6_6", "bluerov2_station_keeping",
                                  "bluerov2_steps", "bluerov2_t200_steps", "payload_pickup"])
def test_the_projects_scenarios_pass(name):
    from uvmms_control.limit_checks import check_limits
    sc = load_scenario(ROOT / "scenarios" / f"{name}.yaml")
    fs = check_scenario(sc) + check_limits(sc)
    assert not [f for f in fs if f.severity == "error"], fs
    assert not [f for f in check_limits(sc)], check_limits(sc)  # nor a limit warning


def test_6_6_at_10_ms_is_refused():
    """docs/scenario-file.md: 6.6 diverges at a 10 ms step (its attitude K_D h/J)."""
    import dataclasses
    sc = load_scenario(ROOT / "scenarios" / "paper_6_6.yaml")
    fs = check_scenario(dataclasses.replace(sc, step_size=0.01, integration_step=0.001))
    errs = {f.field for f in fs if f.severity == "error"}
    assert errs & {"vehicle_controller.kd[3]", "vehicle_controller.kd[4]", "vehicle_controller.kd[5]"}, fs


# --- the scenario's demands against the hardware's limits (uvmms_control/limit_checks.py) ---
def _with(d, **joint_extra):
    import copy
    d = copy.deepcopy(d)
    d["manipulators"][0]["joints"][0].update(joint_extra)
    return d


def test_a_reference_past_a_stop_is_refused(tmp_path):
    from uvmms_control.limit_checks import check_limits
    sysf = tmp_path / "single.yaml"
    sysf.write_text(yaml.safe_dump(_with(SINGLE, limits={"lower": -0.5, "upper": 0.5, "stiffness": 50.0})))
    b = (ScenarioBuilder(sysf, stop_time=4.0, step_size=0.01).vehicle_controller(enabled=False)
         .arm("arm", "joint", gains={"kp": [1.0], "ki": [0.0], "kd": [0.5]},
              reference={"q1": {"type": "sine", "amplitude": 0.8, "period": 4.0}}))
    fs = check_limits(b.build())
    assert [f.field for f in fs] == ["arms.arm.reference.q1", "arms.arm.reference.q1"]
    lower, upper = sorted(fs, key=lambda f: "upper" in f.message)
    assert "past the lower stop -0.5" in lower.message and "limits.lower" in lower.message
    assert "past the upper stop 0.5" in upper.message and "limits.upper" in upper.message
    b.arm("arm", "joint", gains={"kp": [1.0], "ki": [0.0], "kd": [0.5]},
          reference={"q1": {"type": "sine", "amplitude": 0.4, "period": 4.0}})
    assert check_limits(b.build()) == []


def test_a_pose_the_joint_cannot_hold_is_refused(tmp_path):
    """A horizontal link (its joint axis horizontal) needs (m - rho V) g r = 0.5 * 9.81 * 0.1
    = 0.49 N m to be held at q = 0 (fluid density 0 here); an effort limit of 0.3 N m cannot."""
    from uvmms_control.limit_checks import check_limits
    d = _with(SINGLE, dh={"alpha": "pi/2"}, effort_limit=0.3)
    sysf = tmp_path / "single.yaml"
    sysf.write_text(yaml.safe_dump(d))
    b = (ScenarioBuilder(sysf, stop_time=1.0, step_size=0.01).vehicle_controller(enabled=False)
         .arm("arm", "joint", gains={"kp": [1.0], "ki": [0.0], "kd": [0.5]}, reference={"q1": 0.0}))
    fs = check_limits(b.build())
    assert len(fs) == 1 and fs[0].field == "arms.arm.effort_limit", fs
    assert "takes 0.4905 N m, above its effort limit 0.3 N m" in fs[0].message


def test_thrust_that_cannot_hold_against_a_current_is_warned(tmp_path):
    """The BlueROV2 Heavy against a 3 m/s surge current: drag 13.7 U + 141 U^2 = 1310 N, its
    thrusters give 113 N in surge."""
    from uvmms_control.limit_checks import check_limits
    d = yaml.safe_load((ROOT / "scenarios" / "bluerov2_station_keeping.yaml").read_text())
    d["system"] = str(ROOT / "systems" / "bluerov2_heavy.yaml")
    d["current"] = {"type": "constant", "velocity": [3.0, 0.0, 0.0]}
    path = tmp_path / "current.yaml"
    path.write_text(yaml.safe_dump(d))
    fs = [f for f in check_limits(load_scenario(path)) if "surge" in f.message]
    assert len(fs) == 1 and fs[0].severity == "warning" and fs[0].field == "vehicle_controller.thrust_limits"
    assert "113.1 N" in fs[0].message
