"""The flow field library (uvmms_environment): the dispersion relation, Airy kinematics against an
independent transcription, the spectra's variance over a 3-hour seeded sea, profiles, sums and
the convective term, Wheeler stretching."""
import math

import numpy as np
import pytest

from uvmms_environment import waves as W
from uvmms_environment.flow import FlowSampler
from uvmms_environment.flow_spec import make_flow

G = 9.81


# ------------------------------------------------------------------ an independent transcription
def airy_textbook(H, T, beta, phi, h, x, y, z, t, surface=0.0, g=G):
    """Dean & Dalrymple (1991) eqs. 4.14-4.17 in the cosh / sinh form, z up = surface - z_NED.
    Works on complex numbers (complex-step derivatives). Returns eta, (u_N, u_E, u_D), local accel."""
    w = 2 * np.pi / T
    # dispersion by bisection on omega^2 = g k tanh kh (another method than the library's Newton)
    lo, hi = 1e-12, 10 * w * w / g + 10 * w / np.sqrt(g * h)
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if g * mid * np.tanh(mid * h) > w * w:
            hi = mid
        else:
            lo = mid
    k = 0.5 * (lo + hi)
    a = H / 2
    th = k * (x * np.cos(beta) + y * np.sin(beta)) - w * t + phi
    zu = surface - z
    ch, sh = np.cosh(k * (zu + h)) / np.sinh(k * h), np.sinh(k * (zu + h)) / np.sinh(k * h)
    u, wv = a * w * ch * np.cos(th), a * w * sh * np.sin(th)
    ut, wt = a * w * w * ch * np.sin(th), -a * w * w * sh * np.cos(th)
    return (a * np.cos(th), np.array([u * np.cos(beta), u * np.sin(beta), -wv]),
            np.array([ut * np.cos(beta), ut * np.sin(beta), -wt]))


def rel(a, b):
    return np.max(np.abs(a - b)) / max(np.max(np.abs(b)), 1e-300)


def test_dispersion_relation_to_1e_12():
    w = np.geomspace(0.05, 20.0, 400)
    for h in (0.5, 5.0, 40.0, 1000.0):
        k = W.wavenumber(w, h, G)
        assert np.max(np.abs(w * w - G * k * np.tanh(k * h)) / (w * w)) < 1e-12
    assert np.array_equal(W.wavenumber(w, math.inf, G), w * w / G)
    # shallow and deep limits: k h -> omega / sqrt(g h) and omega^2 / g
    assert abs(W.wavenumber(np.array([0.001]), 10.0, G)[0] / (0.001 / math.sqrt(G * 10)) - 1) < 1e-6  # (kh)^2/6
    assert abs(W.wavenumber(np.array([5.0]), 100.0, G)[0] / (25 / G) - 1) < 1e-12


def test_regular_airy_kinematics_equal_transcription_at_100_random_points():
    """100 random points and times under the still-water level, stretching 'none': elevation,
    velocity and local acceleration equal the textbook form to 1e-12 relative (to the largest
    magnitude of each quantity over the sample)."""
    rng = np.random.default_rng(5)
    for h in (8.0, 40.0):
        H, T, beta, phi = 0.8, 6.5, 0.7, 0.3
        flow = make_flow({"water_depth": h, "stretching": "none",
                          "parts": [{"type": "regular_wave", "height": H, "period": T, "direction": beta, "phase": phi}]})
        pts = np.column_stack([rng.uniform(-50, 50, 100), rng.uniform(-50, 50, 100), rng.uniform(0.0, h, 100)])
        ts = rng.uniform(0, 100, 100)
        got = [flow.kinematics(p[None, :], t) for p, t in zip(pts, ts)]
        ref = [airy_textbook(H, T, beta, phi, h, *p, t) for p, t in zip(pts, ts)]
        assert rel(np.array([s.eta[0] for s in got]), np.array([r[0] for r in ref])) < 1e-12
        assert rel(np.array([s.v[0] for s in got]), np.array([r[1] for r in ref])) < 1e-12
        assert rel(np.array([s.dv_dt[0] for s in got]), np.array([r[2] for r in ref])) < 1e-12


def test_gradient_and_material_acceleration_by_complex_step():
    """J = grad v and a_f = dv/dt + (v . grad) v of a wave plus a sheared current, against
    complex-step derivatives of the transcription (exact to rounding)."""
    rng = np.random.default_rng(11)
    h, H, T, beta, phi = 30.0, 1.2, 7.0, -0.4, 1.1
    prof = {"type": "profile", "depths": [0.0, 30.0], "velocity": [[0.4, -0.1], [0.0, 0.0]]}
    flow = make_flow({"water_depth": h, "stretching": "none",
                      "parts": [{"type": "regular_wave", "height": H, "period": T, "direction": beta, "phase": phi}, prof]})
    shear = np.array([0.4, -0.1, 0.0]) / 30.0

    def v_of(x, y, z, t):  # transcription velocity plus the linear profile
        return airy_textbook(H, T, beta, phi, h, x, y, z, t)[1] + np.array([0.4, -0.1, 0.0]) - shear * z

    eps = 1e-30
    s = FlowSampler(flow, 0.0, 0.01)
    for _ in range(20):
        p = np.array([rng.uniform(-20, 20), rng.uniform(-20, 20), rng.uniform(1.0, 25.0)])
        k = int(rng.integers(0, 5000))
        t = 0.01 * k
        smp = flow.kinematics(p[None, :], t)
        J = np.column_stack([np.imag(v_of(*(p + 1j * eps * e), t)) / eps for e in np.eye(3)])
        assert rel(smp.J[0], J) < 1e-12
        v = np.real(v_of(*p, t))
        a_ref = np.imag(v_of(*(p + 1j * eps * v), t + 1j * eps)) / eps  # d/ds v(x + v s, t + s): the material rate
        v_f, a_f, _ = s.inputs(p[None, :], k)
        assert rel(v_f[0], v) < 1e-12
        assert rel(a_f[0], a_ref) < 1e-12
    # the wave alone is irrotational: its gradient is symmetric
    w_only = make_flow({"water_depth": h, "stretching": "none", "parts": [flow.spec["parts"][0]]})
    Jw = w_only.kinematics(np.array([[1.0, 2.0, 3.0]]), 4.0).J[0]
    assert np.max(np.abs(Jw - Jw.T)) < 1e-15 * np.max(np.abs(Jw)) * 10


def test_wheeler_stretching_against_transcription():
    """Wheeler: the linear field at zeta' = h (zeta - eta) / (h + eta); the chain rule of the
    library against complex-step derivatives of that composition, for points in the crest."""
    rng = np.random.default_rng(3)
    h, H, T, beta = 12.0, 1.5, 6.0, 0.2
    flow = make_flow({"water_depth": h, "parts": [{"type": "regular_wave", "height": H, "period": T, "direction": beta}]})

    def v_of(x, y, z, t):
        eta = airy_textbook(H, T, beta, 0.0, h, x, y, 0.0, t)[0]
        zeta = -z
        zs = h * (zeta - eta) / (h + eta)
        return airy_textbook(H, T, beta, 0.0, h, x, y, -zs, t)

    eps = 1e-30
    n = 0
    while n < 30:
        p = np.array([rng.uniform(-20, 20), rng.uniform(-20, 20), rng.uniform(-0.7, 3.0)])
        t = rng.uniform(0, 50)
        eta = np.real(v_of(*p, t)[0])
        if -p[2] >= eta:  # out of the water: the library holds the surface there
            continue
        n += 1
        smp = flow.kinematics(p[None, :], t)
        assert rel(smp.v[0], np.real(v_of(*p, t)[1])) < 1e-12
        dvdt = np.imag(v_of(*p, t + 1j * eps)[1]) / eps
        assert rel(smp.dv_dt[0], dvdt) < 1e-12
        J = np.column_stack([np.imag(v_of(*(p + 1j * eps * e), t)[1]) / eps for e in np.eye(3)])
        assert rel(smp.J[0], J) < 1e-12
    # at the instantaneous surface the velocity is the linear one at the still-water level
    x, t = 3.0, 1.7
    eta = flow.kinematics(np.array([[x, 0, 0.0]]), t).eta[0]
    at_surface = flow.kinematics(np.array([[x, 0, -eta]]), t).v[0]
    assert rel(at_surface, airy_textbook(H, T, beta, 0.0, h, x, 0.0, 0.0, t)[1]) < 1e-12


def test_deep_water_is_the_limit_of_finite_depth():
    part = {"type": "regular_wave", "height": 1.0, "period": 5.0}
    p = np.array([[1.0, 2.0, 3.0], [10.0, -4.0, 0.2]])
    deep = make_flow({"water_depth": "deep", "stretching": "none", "parts": [part]})
    fin = make_flow({"water_depth": 2000.0, "stretching": "none", "parts": [part]})
    a, b = deep.kinematics(p, 2.5), fin.kinematics(p, 2.5)
    assert rel(a.v, b.v) < 1e-12 and rel(a.dv_dt, b.dv_dt) < 1e-12 and rel(a.J, b.J) < 1e-12
    # Wheeler's zeta' differs by (zeta - eta) eta / h between the two: k |zeta - eta| eta / h ~ 1e-4 here
    deep = make_flow({"water_depth": "deep", "parts": [part]})
    fin = make_flow({"water_depth": 2000.0, "parts": [part]})
    a, b = deep.kinematics(p, 2.5), fin.kinematics(p, 2.5)
    assert 1e-6 < rel(a.v, b.v) < 3e-4


@pytest.mark.parametrize("spectrum,extra", [("jonswap", {"gamma": 3.3}), ("pierson_moskowitz", {})])
def test_spectrum_variance_over_three_hours_is_hs2_over_16(spectrum, extra):
    """The elevation of a seeded sea at one point over 3 h (0.5 s samples, above the Nyquist rate of the highest component, 5 omega_p; generated vectorised):
    its variance is Hs^2/16 within 2 %."""
    hs, tp = 2.0, 9.0
    flow = make_flow({"water_depth": 60.0, "parts": [{"type": "irregular_sea", "spectrum": spectrum,
                                                      "significant_height": hs, "peak_period": tp, "seed": 42,
                                                      "spreading": 4, **extra}]})
    eta = W.elevation_series(flow.waves, np.array([3.0, -7.0]), np.arange(0.0, 3 * 3600.0, 0.5))
    var = float(np.var(eta))
    assert abs(var / (hs * hs / 16) - 1) < 0.02, var / (hs * hs / 16)
    # and the continuous spectrum integrates to Hs^2/16 (the JONSWAP normalisation)
    assert abs(W.spectrum_variance(spectrum, hs, tp, 3.3, 1e-3, 200.0) / (hs * hs / 16) - 1) < 1e-8


def test_same_seed_same_sea_other_seed_other_sea():
    part = {"type": "irregular_sea", "spectrum": "jonswap", "significant_height": 1.0, "peak_period": 7.0,
            "seed": 9, "spreading": 2, "direction": "pi/3"}
    a = make_flow({"water_depth": 30, "parts": [part]}).waves
    b = make_flow({"water_depth": 30, "parts": [dict(part)]}).waves
    c = make_flow({"water_depth": 30, "parts": [dict(part, seed=10)]}).waves
    for name in ("amplitude", "omega", "k", "direction", "phase"):
        assert np.array_equal(getattr(a, name), getattr(b, name))
    assert not np.array_equal(a.phase, c.phase)
    # the directions lie within +-pi/2 of the mean, spread about it
    d = a.direction - math.pi / 3
    assert np.all(np.abs(d) < math.pi / 2) and abs(np.mean(d)) < 0.15 and np.std(d) > 0.2


def test_profiles_table_and_power_law():
    flow = make_flow({"water_depth": 20.0, "surface": 1.0, "parts": [
        {"type": "profile", "depths": [2.0, 10.0], "velocity": [[0.5, 0.0], [0.1, 0.2]]}]})
    z = 1.0 + np.array([0.0, 2.0, 6.0, 10.0, 15.0])  # depths 0, 2, 6, 10, 15
    s = flow.kinematics(np.column_stack([np.zeros(5), np.zeros(5), z]), 0.0)
    assert np.allclose(s.v[:, 0], [0.5, 0.5, 0.3, 0.1, 0.1], rtol=0, atol=1e-15)
    assert np.allclose(s.v[:, 1], [0.0, 0.0, 0.1, 0.2, 0.2], rtol=0, atol=1e-15)
    assert np.allclose(s.J[2, :2, 2], [-0.05, 0.025], rtol=0, atol=1e-15)  # dV/dz inside
    assert np.all(s.J[[0, 4], :, :] == 0)  # held outside
    pl = make_flow({"water_depth": 20.0, "parts": [{"type": "power_law", "velocity": [0.7, 0.0]}]})
    d = np.array([-1.0, 0.0, 10.0, 19.0, 20.0])
    s = pl.kinematics(np.column_stack([np.zeros(5), np.zeros(5), d]), 0.0)
    assert np.allclose(s.v[:, 0], 0.7 * np.array([1.0, 1.0, 0.5 ** (1 / 7), 0.05 ** (1 / 7), 0.0]), rtol=1e-15, atol=0)
    fd = (pl.kinematics(np.array([[0, 0, 10 + 1e-6]]), 0).v - pl.kinematics(np.array([[0, 0, 10 - 1e-6]]), 0).v) / 2e-6
    assert abs(s.J[2, 0, 2] / fd[0, 0] - 1) < 1e-8
    # a profile alone has no convective term (horizontal, varying with z only)
    v_f, a_f, _ = FlowSampler(pl, 0.0, 0.1).inputs(np.array([[0, 0, 10.0]]), 0)
    assert np.all(a_f == 0)


def test_a_uniform_part_gives_what_the_current_unit_gives():
    """A flow made of one uniform current: v_f, a_f equal to the CurrentSampler's, bit for bit."""
    from uvmms_physics.current import CurrentSampler, make_current
    cur = {"type": "gauss_markov", "mean": [0.1, 0, 0], "std": 0.03, "mu": 0.05, "seed": 7}
    flow = make_flow({"water_depth": "deep", "parts": [{"type": "uniform", "current": cur}]})
    fs, cs = FlowSampler(flow, 0.0, 0.01), CurrentSampler(make_current(cur), 0.0, 0.01)
    pts = np.array([[0, 0, 5.0], [1, 2, 6.0]])
    for k in range(50):
        v, a, _ = fs.inputs(pts, k)
        vc, ac = cs.inputs(k)
        assert np.array_equal(v, np.vstack([vc, vc])) and np.array_equal(a, np.vstack([ac, ac]))


def test_sum_and_convective_switch():
    parts = [{"type": "regular_wave", "height": 1.0, "period": 6.0},
             {"type": "power_law", "velocity": [0.5, 0.2]},
             {"type": "uniform", "current": {"type": "constant", "velocity": [0.0, 0.1, 0.0]}}]
    on = make_flow({"water_depth": 25.0, "parts": parts})
    off = make_flow({"water_depth": 25.0, "parts": parts, "convective": False})
    p = np.array([[2.0, 1.0, 4.0]])
    v1, a1, e1 = FlowSampler(on, 0.0, 0.01).inputs(p, 30)
    v0, a0, e0 = FlowSampler(off, 0.0, 0.01).inputs(p, 30)
    s = on.kinematics(p, 0.3)
    assert np.array_equal(v1, v0) and np.array_equal(e1, e0)
    assert np.array_equal(a0, s.dv_dt)
    assert rel(a1 - a0, s.J[0] @ v1[0]) < 1e-14 and np.max(np.abs(a1 - a0)) > 1e-4
