"""The monolithic reference's environment step (uvmms_control/environment_step.py) inside
the sampled controller: the tether's state is part of the controller's state (a rollback
repeats the samples exactly), the wrench at O_0 is the port's force moved from the
attachment point, and a scenario without the keys has no environment step."""
import dataclasses

import numpy as np

from tests.conftest import ROOT
from uvmms_control import load_scenario
from uvmms_control.sampled_controller import SampledController


def _x(sc, k):
    x = sc.x0().copy()
    x[0] += 1e-3 * k  # the vehicle drifts north at 0.1 m/s, turning slowly in yaw
    x[7 + 2] = 0.01
    x[7 + 3] = 0.1
    return x


def test_rollback_repeats_the_tether_and_the_wrench_is_the_ports_force():
    sc = load_scenario(ROOT / "scenarios" / "bluerov2_tether_seabed.yaml")
    c = SampledController(sc)
    h = sc.step_size
    for k in range(5):
        c(k * h, _x(sc, k))
    s = c.get_state()
    first = [c(k * h, _x(sc, k)).w_ext.copy() for k in range(5, 10)]
    c.set_state(s)
    again = [c(k * h, _x(sc, k)).w_ext.copy() for k in range(5, 10)]
    assert np.array_equal(np.array(first), np.array(again))
    rec = c.log[-1]["environment"]
    F = rec["tether"]["F"]  # world, at the attachment r_A; the vehicle level (R = I): w_ext = [r_A x F; F] + seabed's
    r = np.asarray(sc.tether.attachment)
    w_t = np.concatenate([np.cross(r, F), F])
    assert np.allclose(first[-1] - rec["seabed"]["w"], w_t, rtol=0, atol=1e-12)
    assert np.all(rec["seabed"]["f_n"] == 0.0)  # 10 m deep: 12 cm above the bottom


def test_a_scenario_without_the_keys_has_no_environment_step():
    sc = load_scenario(ROOT / "scenarios" / "bluerov2_tether_seabed.yaml")
    bare = dataclasses.replace(sc, tether=None, seabed=None)
    c = SampledController(bare)
    assert c.environment is None and c(0.0, bare.x0()).w_ext is None
