"""Forward dynamics, inverse dynamics and the mass matrix against Pinocchio (oracle).

The fluid's velocity and acceleration are uniform in half the states and differ from
body to body in the other half (the per-body flow of ``uvmms_physics.flow``); the oracle
adds the Froude-Krylov force rho V a_f at each CoB as its own transcription.

Tolerances relative (infinity norm of the difference over that of the reference): both
sides are exact algorithms in double precision, so they agree to rounding. Measured, worst
over the 500 states (paper system and random systems of 0-4 arms): forward dynamics
6.9e-15, inverse(forward(u)) = u 7.0e-14, mass matrix 1.7e-16. Bounds about 10x those
(Pinocchio is another library, its Eigen build may vectorise and round differently):
"""
import numpy as np
import pytest

import oracle
import uvmms_physics as up
from random_systems import random_state, random_system

REL_FORWARD, REL_ROUND_TRIP, REL_MASS = 1e-13, 1e-12, 2e-15


def _rel(a, b):
    return np.max(np.abs(a - b)) / max(np.max(np.abs(b)), 1e-300)


def _check_states(spec, model, rng, n_states):
    data = up.create_data(model)
    for n in range(n_states):
        s = random_state(rng, model)
        # uniform, or (every other state) a flow of its own at every body (row i: body i)
        shape = (model.nb, 3) if n % 2 else (3,)
        v_f = rng.normal(size=shape) * 0.3
        a_f = rng.normal(size=shape) * 0.3
        a0, qdd = up.forward_dynamics(model, data, s["p"], s["Q"], s["nu"], s["q"], s["qd"], s["tau"],
                                      s["w_thr"], s["f_ee"], v_f, a_f)
        a0_ref, qdd_ref = oracle.forward_dynamics(spec, s["p"], s["Q"], s["nu"], s["q"], s["qd"], s["tau"],
                                                  s["w_thr"], s["f_ee"], v_f, a_f)
        ours, ref = np.concatenate([a0, qdd]), np.concatenate([a0_ref, qdd_ref])
        assert _rel(ours, ref) < REL_FORWARD, (ours, ref)
        # round trip: inverse(forward(u)) = u
        res = up.inverse_dynamics(model, data, s["p"], s["Q"], s["nu"], s["q"], s["qd"], a0, qdd, s["f_ee"],
                                  v_f, a_f)
        u = np.concatenate([s["w_thr"], s["tau"]])
        assert _rel(np.concatenate([res.w0, res.tau]), u) < REL_ROUND_TRIP


def test_paper_system_matches_pinocchio(paper_model):
    rng = np.random.default_rng(1)
    _check_states(paper_model.spec, paper_model, rng, 100)


@pytest.mark.parametrize("n_arms", [0, 1, 2, 4])
def test_random_systems_match_pinocchio(n_arms):
    rng = np.random.default_rng(100 + n_arms)
    for _ in range(10):  # 10 random systems x 10 states = 100 states per K
        spec = up.parse_system(random_system(rng, n_arms, max_links=6), f"random_K{n_arms}")
        model = up.build_model(spec)
        _check_states(spec, model, rng, 10)


def test_random_systems_cover_mixed_joint_types():
    rng = np.random.default_rng(104)
    kinds = set()
    for _ in range(10):
        spec = up.parse_system(random_system(rng, 4, max_links=6))
        kinds |= {j.type for a in spec.arms for j in a.joints}
        assert max(len(a.joints) for a in spec.arms) <= 6
    assert kinds == {"revolute", "prismatic"}


@pytest.mark.parametrize("n_arms", [1, 4])
def test_mass_matrix_matches_pinocchio(n_arms):
    rng = np.random.default_rng(7 + n_arms)
    spec = up.parse_system(random_system(rng, n_arms))
    model = up.build_model(spec)
    data = up.create_data(model)
    for _ in range(5):
        s = random_state(rng, model)
        M = up.mass_matrix(model, data, s["Q"], s["q"])
        M_ref = oracle.mass_matrix(spec, s["Q"], s["q"])
        assert _rel(M, M_ref) < REL_MASS
        assert np.allclose(M, M.T, rtol=0, atol=1e-12 * np.abs(M).max())  # measured 4e-17 of max |M|: rounding
        assert np.linalg.eigvalsh(M).min() > 0
