"""The tether in the scenario's flow field (uvmms_environment.attached.TetherRun with a
FlowField): a uniform part is the uniform current, the static shape in a sheared current
is the continuous cable under the same depth-varying Morison load, and the Morison
inertia force in an accelerating flow is (rho A l0 + m_a) a_f."""
from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.optimize import fsolve

from uvmms_environment import tether as tt
from uvmms_environment.attached import TetherRun, start_shape, steady_flow
from uvmms_environment.flow_spec import make_flow
from uvmms_environment.scenario_keys import TetherSpec
from tests.test_tether import END, L, _model

U = np.array([-0.2, 0.05, 0.0])


def _spec(m):
    return TetherSpec(m, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0), "vehicle", (0.0, 0.0, 0.0))


def _drive(run, v_f, steps=200, h=0.01):
    """The attachment moving on a circle-ish path from END for steps * h s; the force history."""
    out = []
    for k in range(steps):
        t = k * h
        pA = END + np.array([0.3 * math.sin(0.5 * t), 0.2 * t, -0.1 * t])
        vA = np.array([0, 0, 0, 0.15 * math.cos(0.5 * t), 0.2, -0.1])
        out.append(run.wrench([1, 0, 0, 0]))
        run.advance(t, h, pA, [1, 0, 0, 0], vA, v_f)
    return np.array(out)


def test_a_uniform_flow_part_is_the_uniform_current():
    """A flow of one uniform part equal to the current: the same nodes and forces to 1e-12
    (the field's a_f is exactly 0 for a constant current, so the inertia term adds 0)."""
    m = _model(20, damping=2.0, Can=1.0, Cat=0.2)
    flow = make_flow({"water_depth": "deep", "parts": [{"type": "uniform", "current": {
        "type": "constant", "velocity": U.tolist()}}]})
    a, b = TetherRun(_spec(m), 0.0), TetherRun(_spec(m), 0.0, flow, 0.01)
    a.start(END, U)
    b.start(END, None)
    assert np.max(np.abs(a.data.x - b.data.x)) < 1e-12 * L
    wa, wb = _drive(a, U), _drive(b, None)
    assert np.max(np.abs(wa)) > 0.1  # the cable pulls
    assert np.max(np.abs(wa - wb)) <= 1e-12 * np.max(np.abs(wa))
    assert np.max(np.abs(a.data.x - b.data.x)) < 1e-12 * L


def sheared_cable(m: tt.TetherModel, speed, h, v):
    """The continuous elastic cable at rest through (0, 0) and (h, v) (v up) in a horizontal
    current speed(y) (m/s along x) that varies with the height y: dT/ds = -(q_w + (1 +
    T/EA) f_d(t, y)), dr/ds = (1 + T/EA) t, the Morison drag per stretched length in the
    flow at the point; shooting on the anchor's tension. sol(s)[:2] = (x, y)."""
    rho, d = m.fluid_density, m.diameter

    def rhs(_s, y):
        T = y[2:]
        tn = math.hypot(*T)
        t = T / tn
        st = 1 + tn / m.EA
        vf = np.array([speed(y[1]), 0.0])
        vt = vf @ t
        vn = vf - vt * t
        fd = 0.5 * rho * d * (m.Cdn * np.linalg.norm(vn) * vn + math.pi * m.Cdt * abs(vt) * vt * t)
        return [*(st * t), *(-(np.array([0.0, -m.wet_weight_per_length]) + st * fd))]

    def shoot(T0, dense=False):
        return solve_ivp(rhs, (0, m.length), [0, 0, *T0], method="DOP853", rtol=1e-12, atol=1e-12,
                         dense_output=dense)

    T0 = fsolve(lambda T0: shoot(T0).y[:2, -1] - (h, v), [20.0, 0.0], xtol=1e-12)
    return shoot(T0, dense=True).sol


def test_static_shape_in_a_sheared_current_is_the_continuous_cable():
    """A 1/7 power-law current (0.6 m/s at the surface 5 m above the upper end, 0 at the
    seabed 10 m below the anchor: 0.526 m/s at the anchor, 0.581 m/s at the upper end)
    over the cable: the lumped cable's nodes (start_shape, the flow at the nodes to a fixed
    point) on the continuous cable in the same flow to 1 % of L with 50 segments (measured
    7.8e-5 L; 1.9e-3 L with 10), converging with N; and the shear matters: the uniform
    current of the anchor's speed gives a shape 4.2e-3 L off, 50 times that."""
    surface, depth, v0 = -15.0, 25.0, 0.6  # NED: surface at z = -15, the seabed at z = +10
    flow = make_flow({"surface": surface, "water_depth": depth,
                      "parts": [{"type": "power_law", "velocity": [v0, 0.0]}]})

    def speed(y):  # the same power law, independently: y up from the anchor, depth = -y - surface
        return v0 * (max(depth - (-y - surface), 0.0) / depth) ** (1 / 7)  # (fsolve may look below the bed)

    errs = []
    for n in (10, 50):
        m = _model(n)
        x = start_shape(m, [0, 0, 0], END, steady_flow(flow, 0.0))
        ref = sheared_cable(m, speed, END[0], -END[2])(np.linspace(0, L, n + 1))
        errs.append(float(np.max(np.hypot(x[:, 0] - ref[0], -x[:, 2] - ref[1]))) / L)
        assert np.max(np.abs(x[:, 1])) < 1e-6
    m = _model(50)
    xu = tt.static_shape(m, [0, 0, 0], END, [speed(0.0), 0.0, 0.0])
    ref = sheared_cable(m, speed, END[0], -END[2])(np.linspace(0, L, 51))
    eu = float(np.max(np.hypot(xu[:, 0] - ref[0], -xu[:, 2] - ref[1]))) / L
    print(errs, eu)
    assert errs[1] < 1e-2  # the acceptance: 1 % with 50 segments
    assert errs[0] > errs[1]
    assert eu > 3 * errs[1]  # the depth-varying load is what the reference checks


def test_morison_inertia_in_an_accelerating_flow():
    """A straight taut horizontal cable at rest in a flow accelerating at a_f (uniform, no
    velocity): each free node feels (rho A l0 I + m_a) a_f with m_a = rho pi d^2/4 l0 (C_an
    normal, C_at tangential), to 1e-12 relative; none without a_f."""
    m = _model(10, Can=1.0, Cat=0.3)
    d = tt.create_data(m, np.linspace([0, 0, 0], [L * 1.001, 0, 0], 11))
    af = np.array([0.02, -0.03, 0.05])  # tangential x, normal y, z
    tt.evaluate(m, d, np.zeros(3))
    f0 = d.f.copy()
    tt.evaluate(m, d, np.zeros(3), af)
    rho, l0 = m.fluid_density, m.l0
    ma = rho * math.pi * m.diameter ** 2 / 4 * l0
    want = rho * m.volume_per_length * l0 * af + ma * np.array([m.Cat, m.Can, m.Can]) * af
    assert np.allclose(d.f[1:-1] - f0[1:-1], want, rtol=1e-12, atol=0)
    assert np.allclose(d.f[[0, -1]] - f0[[0, -1]], want / 2, rtol=1e-12, atol=0)  # ends: half a segment
    # and the free nodes then accelerate with the fluid when neutrally buoyant, isotropic
    mn = _model(10, volume_per_length=_model(10).mass_per_length / 1000.0, Can=0.7, Cat=0.7, EA=1e3)
    dn = tt.create_data(mn, np.linspace([0, 0, 0], [0.999 * L, 0, 0], 11))  # slack: no tension
    tt.evaluate(mn, dn, np.zeros(3), af)
    assert np.allclose(dn.a[1:-1], af, rtol=1e-12, atol=1e-15)


@pytest.mark.parametrize("k", [0, 7])
def test_the_nodes_feel_the_field_at_their_own_positions(k):
    """With a wave, each node's (v_f, a_f) is the field's at that node at t_k (the ends at the
    anchor and the attachment): what the run's advance applies."""
    m = _model(8)
    flow = make_flow({"water_depth": 30.0, "parts": [{"type": "regular_wave", "height": 0.5, "period": 5.0},
                                                   {"type": "power_law", "velocity": [0.2, 0.1]}]})
    from uvmms_environment.flow import FlowSampler

    run = TetherRun(_spec(m), 0.0, flow, 0.05)
    pts = np.linspace([0, 0, 12.0], [15.0, 1.0, 3.0], 9)
    run.data.x[:] = pts
    v, a = run.node_flow(k * 0.05, pts[0], pts[-1])
    vr, ar, _ = FlowSampler(flow, 0.0, 0.05).inputs(pts, k)
    assert np.array_equal(v, vr) and np.array_equal(a, ar)
    assert np.ptp(v[:, 0]) > 1e-3 and np.max(np.abs(a)) > 1e-3  # it varies along the cable


def _scenario_with_flow(tmp_path, flow, current=False):
    import copy

    import yaml

    from tests.conftest import ROOT
    from tests.test_environment_keys import _DOC

    d = copy.deepcopy(_DOC)
    d["system"] = str(ROOT / "systems" / "bluerov2_heavy.yaml")
    if not current:
        d.pop("current")
    d["flow"] = flow
    p = tmp_path / "flow_tether.yaml"
    p.write_text(yaml.safe_dump(d))
    return p


FLOW = {"water_depth": 10.25, "parts": [{"type": "power_law", "velocity": [-0.25, 0.05]},
                                        {"type": "regular_wave", "height": 0.2, "period": 4.0}]}


def test_a_scenario_with_a_flow_and_a_tether_is_read_and_its_start_shape_is_the_fields(tmp_path):
    from uvmms_control import load_scenario
    from uvmms_control.environment_step import EnvironmentStep

    sc = load_scenario(_scenario_with_flow(tmp_path, FLOW))
    assert sc.flow is not None and sc.tether is not None and sc.current is None
    env = EnvironmentStep(sc, sc.step_size)
    x = env.tether.data.x
    v = steady_flow(sc.flow, sc.start_time)(x)
    again = tt.static_shape(sc.tether.model, x[0], x[-1], v, x_guess=x)  # a fixed point of the nodes' flow
    assert np.max(np.abs(again - x)) < 1e-8 * sc.tether.model.length
    assert np.max(x[:, 0]) - np.min(x[:, 0]) > 10  # streamed toward the surface point by the current


@pytest.mark.parametrize("edit, field, what", [
    (lambda f: f["parts"][0].update(velocity=[0.1]), "flow.parts[0].velocity", "expected"),
    (lambda f: f.update(water_depth=-3.0), "flow.water_depth", "positive"),
    (lambda f: f["parts"][1].update(height=5.0), "flow.parts[1]", "break"),
])
def test_bad_flow_with_a_tether_is_one_line_naming_file_and_field(tmp_path, edit, field, what):
    import copy

    from uvmms_control import ScenarioFileError, load_scenario

    f = copy.deepcopy(FLOW)
    edit(f)
    p = _scenario_with_flow(tmp_path, f)
    with pytest.raises(ScenarioFileError) as e:
        load_scenario(p)
    msg = str(e.value)
    first = msg.splitlines()[0]
    assert str(p) in first and field in first and what in first.lower(), msg


def test_a_flow_beside_a_current_is_still_refused_with_a_tether(tmp_path):
    from uvmms_control import ScenarioFileError, load_scenario

    with pytest.raises(ScenarioFileError, match="either 'current' or 'flow'"):
        load_scenario(_scenario_with_flow(tmp_path, FLOW, current=True))
