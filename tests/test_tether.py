"""The lumped-mass tether (uvmms_environment/tether.py) against analytic cases: the elastic
catenary (Irvine, "Cable Structures", 1981, eq. 2.29-2.30), the continuous cable in a
uniform current (the same equations with the Morison load, integrated by shooting), the
axial wave speed sqrt(EA/mu), energy conservation, slack."""
from __future__ import annotations

import math

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import fsolve

from uvmms_environment import tether as tt

L, EA, MU, A = 30.0, 2.0e4, 0.2, 1.0e-4
END = np.array([20.0, 0.0, -10.0])  # NED: 20 m along x, 10 m above the anchor


def _model(n, **kw):
    return tt.TetherModel(**{"length": L, "n_segments": n, "EA": EA, "mass_per_length": MU,
                             "volume_per_length": A, "diameter": 0.01, **kw})


def elastic_catenary(length, ea, w, h, v, s):
    """Irvine's elastic catenary through (0, 0) and (h, v) (v up), unstretched arc length s:
    (x(s), y(s)); H the horizontal tension, V_A the vertical one at s = 0."""
    def xy(H, VA, s):
        V = VA + w * s
        x = H * s / ea + H / w * (np.arcsinh(V / H) - np.arcsinh(VA / H))
        y = (VA * s + w * s * s / 2) / ea + H / w * (np.sqrt(1 + (V / H) ** 2) - np.sqrt(1 + (VA / H) ** 2))
        return x, y
    H, VA = fsolve(lambda z: np.subtract(xy(z[0], z[1], length), (h, v)), [w * length, -w * length / 2], xtol=1e-13)
    return xy(H, VA, s)


def current_cable(m: tt.TetherModel, U, h, v):
    """The continuous elastic cable at rest in a horizontal current U (m/s, along x) through
    (0, 0) and (h, v) (v up): dT/ds = -(q_w + (1 + T/EA) f_d(t)), dr/ds = (1 + T/EA) t,
    with the Morison drag f_d per stretched length; shooting on the anchor's tension.
    Returns the solution as a function of s: sol(s)[:2] = (x, y)."""
    rho, d = m.fluid_density, m.diameter
    vf = np.array([U, 0.0])

    def rhs(_s, y):
        T = y[2:]
        tn = math.hypot(*T)
        t = T / tn
        st = 1 + tn / m.EA
        vt = vf @ t
        vn = vf - vt * t
        fd = 0.5 * rho * d * (m.Cdn * np.linalg.norm(vn) * vn + math.pi * m.Cdt * abs(vt) * vt * t)
        return [*(st * t), *(-(np.array([0.0, -m.wet_weight_per_length]) + st * fd))]

    def shoot(T0, dense=False):
        return solve_ivp(rhs, (0, m.length), [0, 0, *T0], method="DOP853", rtol=1e-12, atol=1e-12,
                         dense_output=dense)

    T0 = fsolve(lambda T0: shoot(T0).y[:2, -1] - (h, v), [20.0, 0.0], xtol=1e-12)
    return shoot(T0, dense=True).sol  # (x, y) at s: sol(s)[:2]


def _err(x, ref_x, ref_y):
    return float(np.max(np.hypot(x[:, 0] - ref_x, -x[:, 2] - ref_y)))


def test_static_shape_is_the_elastic_catenary_and_converges():
    errs = []
    for n in (10, 25, 50):
        m = _model(n)
        x = tt.static_shape(m, [0, 0, 0], END)
        cx, cy = elastic_catenary(L, EA, m.wet_weight_per_length, END[0], -END[2], np.linspace(0, L, n + 1))
        errs.append(_err(x, cx, cy) / L)
        assert np.max(np.abs(x[:, 1])) < 1e-6  # stays in its vertical plane (to the solver tolerance)
    assert errs[2] < 1e-2  # the acceptance: 1 % of the length with 50 segments (measured 8.1e-5)
    assert errs[0] > errs[1] > errs[2]  # converges with N, at second order:
    assert errs[0] / errs[2] > 0.8 * 25


def test_static_shape_in_a_uniform_current_is_the_continuous_cable():
    errs = []
    ref = current_cable(_model(10), 0.5, END[0], -END[2])  # (the continuous cable: N does not enter)
    for n in (10, 50):
        m = _model(n)
        x = tt.static_shape(m, [0, 0, 0], END, v_f=[0.5, 0.0, 0.0])
        cx, cy = ref(np.linspace(0, L, n + 1))[:2]
        errs.append(_err(x, cx, cy) / L)
    assert errs[1] < 1e-2 and errs[0] > 4 * errs[1]


def test_longitudinal_pulse_travels_at_the_axial_wave_speed():
    """A smooth 1 cm pull of the attachment end of a straight, slightly pretensioned cable
    (no gravity, no fluid): the displacement's half-height reaches node 75, then node 25,
    and the speed in unstretched arc length is sqrt(EA / mu) within 2 %."""
    m = tt.TetherModel(length=50.0, n_segments=100, EA=1.0e4, mass_per_length=1.0, diameter=0.01,
                       Cdn=0.0, Cdt=0.0, Can=0.0, Cat=0.0, gravity=0.0)
    n, eps0, h, Tp, amp = 101, 1e-3, 1e-3, 0.05, 0.01
    rest = np.zeros((n, 3))
    rest[:, 0] = np.linspace(0.0, m.length * (1 + eps0), n)
    d = tt.create_data(m, rest)
    u, ts = [], []
    for k in range(450):
        t = k * h
        vel = amp / Tp * (1 - math.cos(2 * math.pi * t / Tp)) if t < Tp else 0.0
        pos = amp / Tp * (t - Tp / (2 * math.pi) * math.sin(2 * math.pi * t / Tp)) if t < Tp else amp
        tt.advance(m, d, h, anchor=rest[0], anchor_velocity=[0, 0, 0], attachment=rest[-1] + [pos, 0, 0],
                   attachment_velocity=[vel, 0, 0], v_f=[0, 0, 0])
        ts.append((k + 1) * h)
        u.append(d.x[:, 0] - rest[:, 0])
    u, ts = np.array(u), np.array(ts)

    def arrival(i):
        j = int(np.argmax(u[:, i] > 0.5 * amp))
        assert j > 0
        return ts[j - 1] + (0.5 * amp - u[j - 1, i]) / (u[j, i] - u[j - 1, i]) * h

    c = 50 * m.l0 / (arrival(25) - arrival(75))
    print('pulse', c / m.wave_speed)
    assert abs(c / m.wave_speed - 1) < 0.02  # measured 0.994


def _swinging(**kw):
    """A 20 m cable of 20 segments between two fixed ends 15 m apart, at rest in its static
    shape, then given a sideways swing and an axial motion: the model's defaults (no axial
    damping, the default substep, added mass C_an = 1) but for ``kw``."""
    m = tt.TetherModel(length=20.0, n_segments=20, EA=2.0e3, mass_per_length=0.5, volume_per_length=2.0e-4,
                       diameter=0.02, **kw)
    x = tt.static_shape(m, [0, 0, 0], [15.0, 0, 0])
    d = tt.create_data(m, x)
    e_rest = tt.energy(m, d)
    s = np.linspace(0, 1, 21)
    d.v[:, 1] = 0.5 * np.sin(np.pi * s)  # a sideways swing and an axial motion
    d.v[:, 0] = 0.2 * np.sin(2 * np.pi * s)
    return m, d, e_rest


def test_energy_is_conserved_without_damping_and_drag():
    """The model's defaults (no axial damping, the default substep l0 / (2 sqrt(EA / mu)),
    here 7.9 ms) with no drag and a constant mass matrix (the added mass isotropic,
    C_at = C_an = 1: with the default C_at = 0 the Morison model M(x) a = F itself does not
    conserve energy, docs/environment.md): over 20 s the mechanical energy of the motion
    (above the resting cable's) stays within 1e-6 of its start. The discrete-gradient
    midpoint scheme keeps it to Newton's tolerance (measured 9.6e-14; through slack segments
    6.5e-13 J)."""
    m, d, e_rest = _swinging(Cdn=0.0, Cdt=0.0, Cat=1.0)
    assert m.damping == 0.0 and m.substep == 0.0 and m.Can == 1.0  # the defaults
    e0 = tt.energy(m, d)
    es = []
    for _ in range(200):
        tt.advance(m, d, 0.1, anchor=[0, 0, 0], anchor_velocity=[0, 0, 0], attachment=[15.0, 0, 0],
                   attachment_velocity=[0, 0, 0], v_f=[0, 0, 0])
        es.append(tt.energy(m, d))
    drift = np.max(np.abs(np.array(es) - e0)) / (e0 - e_rest)
    assert drift < 1e-6
    assert np.max(d.T) > 0 and np.min(d.T) >= 0
    slack = tt.create_data(m, tt.static_shape(m, [0, 0, 0], [15.0, 0, 0]))  # and through slack segments:
    slack.v[:, 0] = 1.5 * np.sin(2 * np.pi * np.linspace(0, 1, 21))  # a hard axial shake
    e0, e_rest = tt.energy(m, slack), e_rest
    seen = 0
    for _ in range(20):
        tt.advance(m, slack, 0.1, anchor=[0, 0, 0], anchor_velocity=[0, 0, 0], attachment=[15.0, 0, 0],
                   attachment_velocity=[0, 0, 0], v_f=[0, 0, 0])
        seen += int(np.sum(np.linalg.norm(np.diff(slack.x, axis=0), axis=1) < m.l0))
        assert abs(tt.energy(m, slack) - e0) / (e0 - e_rest) < 1e-6
    assert seen > 0


def test_damping_and_drag_remove_energy():
    m, d, _ = _swinging(damping=5.0, Cdn=1.2, Cdt=0.01)
    e = [tt.energy(m, d)]
    for _ in range(50):
        tt.advance(m, d, 0.02, anchor=[0, 0, 0], anchor_velocity=[0, 0, 0], attachment=[15.0, 0, 0],
                   attachment_velocity=[0, 0, 0], v_f=[0, 0, 0])
        e.append(tt.energy(m, d))
    assert np.all(np.diff(e) < 0)


def test_slack_cable_gives_zero_tension_and_never_pushes():
    """The attachment runs at 2 m/s toward the anchor of a taut, damped cable: every segment
    shorter than l0 carries exactly 0, no tension is ever negative (the damping term would
    make it so in the fast contraction), and the force on the attachment never points away
    from the cable."""
    m = tt.TetherModel(length=10.0, n_segments=10, EA=1.0e4, damping=50.0, mass_per_length=0.1, diameter=0.01,
                       gravity=0.0, Cdn=0.0, Cdt=0.0)
    rest = np.zeros((11, 3))
    rest[:, 0] = np.linspace(0, 10.05, 11)
    d = tt.create_data(m, rest)
    slack_seen = 0
    for k in range(100):
        end = rest[-1] - [0.02 * k, 0, 0]
        tt.advance(m, d, 0.01, anchor=[0, 0, 0], anchor_velocity=[0, 0, 0], attachment=end,
                   attachment_velocity=[-2.0, 0, 0], v_f=[0, 0, 0])
        ll = np.linalg.norm(np.diff(d.x, axis=0), axis=1)
        assert np.all(d.T[ll <= m.l0] == 0.0)
        slack_seen += int(np.sum(ll <= m.l0))
        assert np.min(d.T) >= 0.0
        assert tt.end_force(d) @ (d.x[-1] - d.x[-2]) <= 0.0
    assert slack_seen > 100
    z = tt.create_data(m, np.column_stack([np.linspace(0, 5, 11), np.zeros(11), np.zeros(11)]))
    tt.evaluate(m, z, [0, 0, 0])  # 5 m apart, 10 m long: all slack, no force at the ends
    assert np.all(z.T == 0.0) and np.all(z.f[[0, -1]] == 0.0)
