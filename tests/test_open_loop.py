"""Open-loop inputs: the disturbance's components as reference shapes (a step, a sine ...),
the same in the FMUs and the monolithic reference, against an analytic terminal speed."""
import math

import numpy as np
import pytest
import yaml

from tests.conftest import ROOT
from uvmms_control import ScenarioBuilder

F = 30.0  # N, the surge thrust step
X_U, X_UU = 13.7, 141.0  # the BlueROV2 Heavy's linear and quadratic surge damping (systems/bluerov2_heavy.yaml)


def _vehicle_alone(tmp_path):
    d = yaml.safe_load((ROOT / "systems" / "bluerov2_heavy.yaml").read_text())
    d.pop("manipulators")
    d["accept_warnings"] = []
    # neutrally buoyant (rho V = m): no heave, so no Munk moment (Z_wdot - X_udot) u w turns it
    d["vehicle"]["body"]["volume"] = d["vehicle"]["body"]["mass"] / 1000.0
    p = tmp_path / "bluerov2_alone.yaml"
    p.write_text(yaml.safe_dump(d))
    return p


def _surge_step(tmp_path, stop=5.0):
    return (ScenarioBuilder(_vehicle_alone(tmp_path), stop_time=stop, step_size=0.01, integration_step=0.001)
            .vehicle_controller(enabled=False)
            .set("disturbance", {"force": [{"type": "step", "value": F, "start": 0.5}, 0.0, 0.0], "frame": "body"}))


@pytest.mark.integration
def test_open_loop_surge_step_fmus_equal_monolithic_and_the_terminal_speed(tmp_path):
    """A 30 N surge step at 0.5 s on the BlueROV2 Heavy (no arm, no controller, neutrally
    buoyant): through the
    FMUs equal to the monolithic run to 1e-6; the speed after 5 s is the root of
    X_u u + X_u|u| u^2 = F (the transient's time constant is about 0.16 s: settled)."""
    from uvmms_control import run_monolithic
    from uvmms_cosim.scenario_run import run_scenario_cosim
    sc = _surge_step(tmp_path).build()
    mono = run_monolithic(sc)
    co = run_scenario_cosim(sc)
    u_mono = mono.x[:, 10]  # nu = [omega; v]: surge is nu_4 (state column 7 + 3)
    u_co = co.column("vehicle.nu_4")
    n = min(len(u_mono), len(u_co))
    assert np.max(np.abs(u_co[:n] - u_mono[:n])) < 1e-6
    assert np.max(np.abs(co.column("vehicle.p_1")[:n] - mono.x[:n, 0])) < 1e-6
    root = (-X_U + math.sqrt(X_U ** 2 + 4 * X_UU * F)) / (2 * X_UU)
    assert u_mono[-1] == pytest.approx(root, rel=1e-9)
    assert abs(u_mono[np.searchsorted(mono.t, 0.5) - 1]) < 1e-12  # nothing before the step


def test_the_profile_is_read_and_named(tmp_path):
    b = _surge_step(tmp_path)
    sc = b.build()
    f, m = sc.disturbance.wrench_at(0.4)
    assert f.tolist() == [0.0, 0.0, 0.0]
    f, m = sc.disturbance.wrench_at(0.6)
    assert f.tolist() == [F, 0.0, 0.0] and m.tolist() == [0.0, 0.0, 0.0]
    b.set("disturbance", {"force": [{"type": "stp", "value": 1}, 0, 0]})
    probs = b.validate()
    assert probs and probs[0][0] == "disturbance.force[0].type" and "unknown reference type" in probs[0][1]
    b.set("disturbance", {"force": [{"type": "step"}, "x", 0]})
    fields = [f for f, _ in b.validate()]
    assert "disturbance.force[0].value" in fields and "disturbance.force[1]" in fields


def _pendulum_torque(tmp_path, stop=2.0):
    """One link on a fixed vehicle, its axis vertical (no gravity torque), in no fluid: a
    torque step tau gives q = tau (t - t0)^2 / (2 J), J = I_zz + m r^2."""
    sys_ = {"format": "uvmms-system/1", "environment": {"fluid_density": 0.0},
            "vehicle": {"fixed": True, "body": {"mass": 10.0, "inertia": [0.2, 0.3, 0.3],
                                                "center_of_gravity": [0, 0, 0], "volume": 0.0}},
            "manipulators": [{"name": "arm", "end_effector": [0.2, 0, 0], "joints": [{
                "type": "revolute", "effort_limit": 1.0,
                "link": {"mass": 0.5, "inertia": [1e-4, 2e-3, 2e-3], "center_of_gravity": [0.1, 0, 0],
                         "volume": 0.0}}]}]}
    p = tmp_path / "pendulum.yaml"
    p.write_text(yaml.safe_dump(sys_))
    return (ScenarioBuilder(p, stop_time=stop, step_size=0.01, integration_step=0.001)
            .vehicle_controller(enabled=False)
            .arm("arm", "torque", reference={"tau1": {"type": "step", "value": 0.05, "start": 0.5}}))


@pytest.mark.integration
def test_open_loop_joint_torque_step(tmp_path):
    """Mode torque: q = tau (t - 0.5)^2 / (2 J) after the step (monolithic, RK4: exact for a
    constant acceleration), and the FMUs equal the monolithic run to 1e-9."""
    from uvmms_control import run_monolithic
    from uvmms_cosim.scenario_run import run_scenario_cosim
    sc = _pendulum_torque(tmp_path).build()
    mono = run_monolithic(sc)
    J = 2e-3 + 0.5 * 0.1 ** 2
    t = mono.t
    want = np.where(t > 0.5, 0.05 * (t - 0.5) ** 2 / (2 * J), 0.0)
    # the step acts from the first sample after 0.5 s (start < t): 0.51 s on the 10 ms grid
    want = np.where(t > 0.51, 0.05 * (t - 0.51) ** 2 / (2 * J), 0.0)
    assert np.max(np.abs(mono.x[:, 13] - want)) < 1e-9
    co = run_scenario_cosim(sc)
    n = min(len(t), len(co.column("time")))
    assert np.max(np.abs(co.column("arm.q_1")[:n] - mono.x[:n, 13])) < 1e-9


def test_a_torque_arm_reads_only_its_torques(tmp_path):
    b = _pendulum_torque(tmp_path)
    b.arm("arm", "torque", reference={"tau1": 0.1}, gains={"kp": [1], "ki": [0], "kd": [0]})
    probs = b.validate()
    assert probs and probs[0][0] == "arms.arm.gains" and "open loop" in probs[0][1]
    b.arm("arm", "torque", reference={"q1": 0.1})
    fields = [f for f, _ in b.validate()]
    assert "arms.arm.reference.q1" in fields

