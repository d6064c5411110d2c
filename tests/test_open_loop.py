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
