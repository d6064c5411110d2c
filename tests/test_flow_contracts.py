"""The flow field's parts against independent transcriptions, on both sides of every bound
(uvmms_environment; docs/environment.md): depth profiles (table: between, at and outside its
rows, three rows and one; power law: above the still-water level, at the reference depth, at
and below the seabed, no floating-point warnings), the elevation record against the sum of
cosines, a sea's variance, directional spreading against its analytic CDF, the material
acceleration. Analytic cases only (well under a second)."""
from __future__ import annotations

import math
import warnings

import numpy as np
import pytest
from scipy.optimize import brentq

from uvmms_environment import waves as W
from uvmms_environment.flow import FlowField, FlowSample, FlowSampler
from uvmms_environment.flow_spec import make_flow
from uvmms_environment.profiles import PowerLawProfile, TableProfile

G = 9.81


# -- the table profile -------------------------------------------------------------------------
def _table_reference(D, V, d):
    """V(d) and dV/dd by hand: the segment [D_i, D_i+1) holding d (the last one closed), held
    (gradient 0) outside [D_0, D_n]."""
    v, g = np.zeros((len(d), 3)), np.zeros((len(d), 3))
    for n, x in enumerate(d):
        if x <= D[0]:
            v[n, :2] = V[0]
        elif x >= D[-1]:
            v[n, :2] = V[-1]
        if D[0] <= x <= D[-1]:
            i = min(max(j for j in range(len(D)) if D[j] <= x), len(D) - 2)
            s = (V[i + 1] - V[i]) / (D[i + 1] - D[i])
            g[n, :2] = s
            if D[0] < x < D[-1]:
                v[n, :2] = V[i] + s * (x - D[i])
    return v, g


def test_table_profile_between_at_and_outside_its_rows():
    D = np.array([1.0, 4.0, 10.0, 12.0])
    V = np.array([[0.5, -0.2], [0.3, 0.1], [0.0, 0.4], [-0.1, 0.0]])
    d = np.array([-3.0, 0.0, 1.0, 2.5, 4.0, 7.0, 10.0, 11.0, 12.0, 30.0])
    v, g = TableProfile(D, V).evaluate(d)
    vr, gr = _table_reference(D, V, d)
    assert np.allclose(v, vr, rtol=0, atol=1e-15) and np.allclose(g, gr, rtol=0, atol=1e-15)
    assert np.all(v[:, 2] == 0) and np.all(g[:, 2] == 0)  # horizontal
    assert np.all(g[[0, 1, -1]] == 0)  # held outside [D_0, D_n], on both sides


def test_a_one_row_table_is_a_uniform_velocity():
    v, g = TableProfile(np.array([5.0]), np.array([[0.2, -0.1]])).evaluate(np.array([0.0, 5.0, 20.0]))
    assert np.array_equal(v, np.tile([0.2, -0.1, 0.0], (3, 1))) and np.array_equal(g, np.zeros((3, 3)))


# -- the power-law profile -----------------------------------------------------------------------
def test_power_law_from_the_seabed_to_above_the_surface():
    """V(d) = V_ref ((h - d) / (h - d_ref))^alpha between the SWL and the seabed, V_ref at d_ref,
    dV/dd its derivative (-alpha V / (h - d)); the surface value and gradient 0 above the SWL;
    V = 0 and gradient 0 at and below the seabed; no floating-point warning anywhere."""
    h, dref, al = 30.0, 5.0, 1.0 / 7.0
    Vr = np.array([0.6, -0.3])
    prof = PowerLawProfile(Vr, h, reference_depth=dref)
    d = np.array([-2.0, 0.25, 0.5, dref, 12.0, h - 0.5, h, h + 4.0])
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        v, g = prof.evaluate(d)
    f = lambda x: ((h - x) / (h - dref)) ** al  # noqa: E731
    want_v = np.array([f(0.0), f(0.25), f(0.5), 1.0, f(12.0), f(h - 0.5), 0.0, 0.0])[:, None] * Vr
    want_g = np.array([0.0] + [-al * f(x) / (h - x) for x in (0.25, 0.5, dref, 12.0, h - 0.5)] + [0.0, 0.0])[:, None] * Vr
    assert np.allclose(v[:, :2], want_v, rtol=1e-14, atol=0) and np.all(v[:, 2] == 0)
    assert np.allclose(g[:, :2], want_g, rtol=1e-13, atol=0) and np.all(g[:, 2] == 0)
    assert np.array_equal(v[3, :2], Vr * 1.0)


# -- waves ----------------------------------------------------------------------------------------
def _sea():
    return W.irregular_components("jonswap", 2.0, 8.0, spreading=4.0, direction=0.6, components=40, seed=3, h=50.0)


def test_elevation_series_is_the_sum_of_cosines_in_every_chunk():
    """eta(t) at (x, y) = sum a_i cos(k_i (x cos b_i + y sin b_i) - omega_i t + phase_i), for a
    short-crested sea, at a point off both axes, in chunks that do not divide the record; and
    the same as the kinematics' eta there."""
    sea = _sea()
    xy = np.array([12.0, -7.0])
    t = np.linspace(0.0, 60.0, 23)
    want = np.array([np.sum(sea.amplitude * np.cos(sea.k * (xy[0] * np.cos(sea.direction) + xy[1] * np.sin(sea.direction))
                                                   - sea.omega * tt + sea.phase)) for tt in t])
    for chunk in (5, 23, 4096):
        stale = np.full(len(t), np.nan)  # freed just before: np.empty's block then holds nan, not an old record
        del stale
        assert np.allclose(W.elevation_series(sea, xy, t, chunk=chunk), want, rtol=0, atol=1e-12)
    assert np.allclose(W.elevation_series(sea, xy, t), want, rtol=0, atol=1e-12)
    eta = [W.wave_kinematics(sea, np.array([[xy[0], xy[1], 3.0]]), tt, surface=0.0, h=50.0, stretching="none")[0][0]
           for tt in t[:5]]
    assert np.allclose(eta, want[:5], rtol=0, atol=1e-12)


def test_a_sea_variance_is_half_the_squared_amplitudes():
    assert W.regular_component(2.0, 7.0, 0.0, 0.0, math.inf, G).variance() == pytest.approx(0.5, rel=1e-15)  # H^2/8
    sea = _sea()
    assert sea.variance() == pytest.approx(0.5 * float(np.sum(sea.amplitude ** 2)), rel=1e-15)
    assert W.WaveComponents.concatenate([]).variance() == 0.0


def test_jonswap_default_peak_enhancement_is_3_3():
    w = np.linspace(0.3, 2.0, 30)
    assert np.array_equal(W.jonswap(w, 2.0, 8.0), W.jonswap(w, 2.0, 8.0, 3.3))


class _Quantiles:
    """A stand-in for the generator's random(): given uniforms, so the directions are the CDF's inverse."""

    def __init__(self, u):
        self.u = np.asarray(u, float)

    def random(self, size):
        assert size == self.u.size
        return self.u


@pytest.mark.parametrize("n", [0.0, 1.0, 2.0, 6.0])
def test_spreading_directions_invert_the_cos_n_cdf(n):
    """D(theta) ~ cos^n(theta - beta) on |theta - beta| < pi/2: the sample at uniform u is the
    theta with F(theta) = u, F the integral of D (by quadrature here), to 1e-5 rad."""
    from scipy.integrate import quad

    norm = quad(lambda x: math.cos(x) ** n, -math.pi / 2, math.pi / 2)[0]
    F = lambda th: quad(lambda x: math.cos(x) ** n, -math.pi / 2, th)[0] / norm  # noqa: E731
    u = np.array([0.03, 0.2, 0.5, 0.77, 0.97])
    want = np.array([brentq(lambda th: F(th) - q, -math.pi / 2, math.pi / 2, xtol=1e-12) for q in u])
    got = W.spreading_sample(_Quantiles(u), n, 0.4, u.size)
    assert np.max(np.abs(got - (0.4 + want))) < 1e-5


# -- the flow sample ----------------------------------------------------------------------------
def test_material_acceleration_adds_the_convective_term_by_default():
    flow = make_flow({"water_depth": 20.0, "parts": [
        {"type": "regular_wave", "height": 1.0, "period": 5.0, "direction": 0.4},
        {"type": "profile", "depths": [0.0, 20.0], "velocity": [[0.5, 0.1], [0.0, 0.0]]}]})
    pts = np.array([[1.0, 2.0, 3.0], [-4.0, 0.5, 8.0]])
    s = flow.kinematics(pts, 1.3)
    want = s.dv_dt + np.array([s.J[i] @ s.v[i] for i in range(2)])
    assert np.allclose(s.material_acceleration(), want, rtol=1e-14, atol=1e-15)
    assert np.allclose(s.material_acceleration(True), want, rtol=1e-14, atol=1e-15)
    assert np.abs(want - s.dv_dt).max() > 1e-3  # the convective term is not negligible here
    local = s.material_acceleration(convective=False)
    assert np.array_equal(local, s.dv_dt)
    local += 1.0
    assert not np.array_equal(local, s.dv_dt)  # a copy, not the sample's own array
    _, a_f, _ = FlowSampler(flow, 0.0, 0.1).inputs(pts, 13)
    assert np.allclose(a_f, want, rtol=1e-14, atol=1e-15)


def test_a_flow_built_in_code_has_no_file_form():
    with pytest.raises(ValueError, match=r"^a FlowField built in code has no file form; build it with "
                                         r"flow_spec\.make_flow$"):
        FlowField().to_dict()
    spec = {"water_depth": 20.0, "parts": [{"type": "power_law", "velocity": [0.7, 0.0]}]}
    assert make_flow(spec).to_dict()["parts"][0]["velocity"] == [0.7, 0.0]
    assert isinstance(FlowSample(np.zeros(1), np.zeros((1, 3)), np.zeros((1, 3)), np.zeros((1, 3, 3))), FlowSample)


# -- spectra and the irregular sea ---------------------------------------------------------------
def test_pierson_moskowitz_is_zero_at_and_below_zero_frequency_without_warnings():
    w = np.array([-1.0, 0.0, 1e-80, 0.5, 1.0, 3.0])
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        s = W.pierson_moskowitz(w, 2.0, 8.0)
    wp = 2 * math.pi / 8.0
    want = [0.0, 0.0, 0.0] + [5 / 16 * 4.0 * wp ** 4 * x ** -5 * math.exp(-1.25 * (x / wp) ** -4) for x in w[3:]]
    assert np.allclose(s, want, rtol=1e-14, atol=0)


@pytest.mark.parametrize("kind, gamma", [("pierson_moskowitz", 1.0), ("jonswap", 2.0)])
def test_spectrum_variance_is_the_integral_over_any_range(kind, gamma):
    """Against scipy's adaptive quadrature of the spectrum itself: inside the peak's range, ending
    in the tail (between 10 and 11 omega_p and beyond), starting in the tail, the whole axis
    (Hs^2 / 16), and an empty range."""
    from scipy.integrate import quad

    hs, tp = 2.0, 8.0
    wp = 2 * math.pi / tp
    S = (lambda x: float(W.jonswap(np.array([x]), hs, tp, gamma)[0])) if kind == "jonswap" else \
        (lambda x: float(W.pierson_moskowitz(np.array([x]), hs, tp)[0]))
    for lo, hi in ((0.5 * wp, 5 * wp), (0.5 * wp, 10.0), (0.5 * wp, 10.5 * wp), (0.3 * wp, 20 * wp), (12 * wp, 30 * wp)):
        ref = quad(S, lo, hi, epsabs=1e-15, epsrel=1e-12, limit=400, points=[wp] if lo < wp < hi else None)[0]
        # 1e-8: the library's fixed Gauss-Legendre pieces integrate JONSWAP's peak, where sigma
        # jumps (a kink in the second derivative), to about 2e-9 of the adaptive reference
        assert W.spectrum_variance(kind, hs, tp, gamma, lo, hi) == pytest.approx(ref, rel=1e-8), (lo, hi)
    assert W.spectrum_variance(kind, hs, tp, gamma, 0.0, math.inf) == pytest.approx(hs * hs / 16, rel=1e-10)
    assert W.spectrum_variance(kind, hs, tp, gamma, 3.0, 3.0) == 0.0


@pytest.mark.parametrize("kind", ["jonswap", "pierson_moskowitz"])
def test_irregular_sea_one_component_per_bin_with_the_spectrum_amplitude(kind):
    """N components over [0.5, 5] omega_p (or the given range): one frequency at a random place in
    each of N equal bins, amplitude sqrt(2 S(omega_i) d omega), phases uniform in [0, 2 pi), the
    dispersion relation's k, long-crested along ``direction``; the defaults are the signature's."""
    hs, tp, N = 2.0, 8.0, 60
    wp = 2 * math.pi / tp
    sea = W.irregular_components(kind, hs, tp, gamma=2.0, direction=0.4, components=N, seed=5, h=30.0, g=9.7)
    lo, dw = 0.5 * wp, 4.5 * wp / N
    pos = (sea.omega - lo) / dw - np.arange(N)
    assert np.all((pos >= 0) & (pos < 1)) and np.std(pos) > 0.1  # in its own bin, independently placed
    S = W.jonswap(sea.omega, hs, tp, 2.0) if kind == "jonswap" else W.pierson_moskowitz(sea.omega, hs, tp)
    assert np.allclose(sea.amplitude, np.sqrt(2 * S * dw), rtol=1e-14, atol=0)
    assert np.all((sea.phase >= 0) & (sea.phase < 2 * math.pi)) and np.ptp(sea.phase) > 5.0
    assert np.array_equal(sea.direction, np.full(N, 0.4)) and np.array_equal(sea.k, W.wavenumber(sea.omega, 30.0, 9.7))
    cut = W.irregular_components(kind, hs, tp, components=N, frequency_range=(0.4, 0.9), seed=5)
    assert np.all((cut.omega >= 0.4) & (cut.omega < 0.9))
    default = W.irregular_components(kind, hs, tp)
    explicit = W.irregular_components(kind, hs, tp, gamma=3.3, direction=0.0, spreading=None, components=200,
                                      frequency_range=None, seed=0, h=math.inf, g=9.81)
    assert all(np.array_equal(getattr(default, n), getattr(explicit, n))
               for n in ("amplitude", "omega", "k", "direction", "phase"))
    assert np.array_equal(default.k, default.omega ** 2 / 9.81)  # deep water


def test_flow_sampling_grid_starts_at_t0():
    """The sample index of t is (t - t0) / h on the grid from t0; a time off it is refused by name."""
    from uvmms_environment.flow import BodyFlowSampler

    flow = make_flow({"water_depth": 20.0, "parts": [{"type": "power_law", "velocity": [0.7, 0.0]}]})
    fs = FlowSampler(flow, 2.0, 0.1)
    t = 2.0
    for k in range(1, 31):
        t += 0.1  # accumulated rounding, as a host's clock adds steps
        assert fs.index(t) == k
    with pytest.raises(ValueError, match=r"^flow sampled at t = 2\.35, not on its grid t0 \+ k\*0\.1$"):
        fs.index(2.35)
    with pytest.raises(ValueError, match=r"not on its grid"):
        fs.index(2.3 + 1e-6)
    b = BodyFlowSampler(flow, 2.0, 0.1)
    v, _ = b(2.3, np.array([[0.0, 0.0, 10.0]]))
    assert np.allclose(v[0, 0], 0.7 * 0.5 ** (1 / 7), rtol=1e-15)


# -- waves held above the surface and below the seabed ---------------------------------------------
def _regular(h, stretching):
    return make_flow({"water_depth": h, "surface": 1.0, "stretching": stretching,
                      "parts": [{"type": "regular_wave", "height": 1.2, "period": 6.0, "direction": 0.3}]})


@pytest.mark.parametrize("h, stretching", [(12.0, "none"), (12.0, "wheeler"), ("deep", "wheeler")])
def test_above_the_surface_the_field_is_held_at_the_surface(h, stretching):
    """A point in the air (0.5 m above the wave's crest, and 3 m above): velocity, local
    acceleration and horizontal gradient are the linear field's at the still-water level
    (stretching's zeta' = 0), with no vertical gradient."""
    flow, ref = _regular(h, stretching), _regular(h, "none")
    t = 1.1
    for x in (0.0, 2.5, 7.0):
        eta = flow.kinematics(np.array([[x, 1.0, 1.0]]), t).eta[0]
        for above in (0.5, 3.0):
            s = flow.kinematics(np.array([[x, 1.0, 1.0 - max(eta, 0.0) - above]]), t)
            r = ref.kinematics(np.array([[x, 1.0, 1.0]]), t)  # the still-water level, not stretched
            assert np.allclose(s.v, r.v, rtol=0, atol=1e-14) and np.allclose(s.dv_dt, r.dv_dt, rtol=0, atol=1e-14)
            assert np.allclose(s.J[:, :, :2], r.J[:, :, :2], rtol=0, atol=1e-14) and np.all(s.J[:, :, 2] == 0)


def test_below_the_seabed_the_field_is_held_at_the_seabed():
    flow = _regular(12.0, "none")
    for x, t in ((0.0, 0.3), (3.0, 2.2)):
        s = flow.kinematics(np.array([[x, 0.0, 1.0 + 12.0 + 2.0]]), t)
        r = flow.kinematics(np.array([[x, 0.0, 1.0 + 12.0]]), t)
        assert np.allclose(s.v, r.v, rtol=0, atol=1e-14) and abs(r.v[0, 2]) < 1e-15  # no flow through the seabed
        assert np.allclose(s.J[:, :, :2], r.J[:, :, :2], rtol=0, atol=1e-14) and np.all(s.J[:, :, 2] == 0)


def test_deep_water_wheeler_is_the_linear_field_at_the_stretched_depth():
    """Deep water: v(x, y, z, t) = v_lin(x, y, z', t) with zeta' = zeta - eta(x, y, t); the
    library's chain rule (local acceleration and gradient) against central differences of that
    composition (1e-7: the differences' truncation and rounding with a 1e-5 step)."""
    flow, lin = _regular("deep", "wheeler"), _regular("deep", "none")

    def v(p, t):
        eta = lin.kinematics(p[None, :], t).eta[0]
        return lin.kinematics(np.array([[p[0], p[1], p[2] + eta]]), t).v[0]  # zeta' = zeta - eta: z' = z + eta

    d = 1e-5
    for p, t in ((np.array([1.0, 2.0, 2.5]), 0.7), (np.array([-3.0, 0.5, 4.0]), 2.9)):
        s = flow.kinematics(p[None, :], t)
        assert np.allclose(s.v[0], v(p, t), rtol=0, atol=1e-14)
        assert np.allclose(s.dv_dt[0], (v(p, t + d) - v(p, t - d)) / (2 * d), rtol=0, atol=1e-7)
        J = np.column_stack([(v(p + d * e, t) - v(p - d * e, t)) / (2 * d) for e in np.eye(3)])
        assert np.allclose(s.J[0], J, rtol=0, atol=1e-7)


# -- the samplers' contracts -------------------------------------------------------------------------
def test_samplers_refuse_a_bad_step_and_a_negative_index():
    flow = make_flow({"water_depth": 20.0, "parts": [{"type": "power_law", "velocity": [0.7, 0.0]}]})
    for h in (0.0, -0.1, math.inf, math.nan):
        with pytest.raises(ValueError, match=rf"^flow sampling step must be a positive number, got {h!r}$"):
            FlowSampler(flow, 0.0, h)
    with pytest.raises(ValueError, match=r"^flow sample index must be >= 0, got -1$"):
        FlowSampler(flow, 0.0, 0.1).inputs(np.zeros((1, 3)), -1)


def test_body_flow_sampler_hands_over_what_it_sampled_once():
    """take(times) returns the times, elevations, velocities and accelerations the bodies were
    given at those grid times, and forgets them (and all before): asking again is an error."""
    from uvmms_environment.flow import BodyFlowSampler

    flow = make_flow({"water_depth": 20.0, "parts": [
        {"type": "regular_wave", "height": 1.0, "period": 5.0},
        {"type": "profile", "depths": [0.0, 20.0], "velocity": [[0.5, 0.1], [0.0, 0.0]]}]})
    b = BodyFlowSampler(flow, 0.0, 0.1)
    pts = np.array([[0.0, 0.0, 3.0], [1.0, 0.0, 6.0]])
    given = {k: b(0.1 * k, pts) for k in range(4)}
    direct = {k: FlowSampler(flow, 0.0, 0.1).inputs(pts, k) for k in range(4)}
    out = b.take(np.array([0.1, 0.2]))
    assert set(out) == {"t", "eta", "v_f", "a_f"} and np.array_equal(out["t"], [0.1, 0.2])
    with pytest.raises(KeyError):
        b.take(np.array([0.2]))  # the last one taken is forgotten too
    for i, k in enumerate((1, 2)):
        assert np.array_equal(out["v_f"][i], given[k][0]) and np.array_equal(out["a_f"][i], given[k][1])
        assert np.array_equal(out["eta"][i], direct[k][2])
    assert np.array_equal(b.take(np.array([0.3]))["v_f"][0], given[3][0])
    for t in (0.2, 0.0):
        with pytest.raises(KeyError):
            b.take(np.array([t]))
