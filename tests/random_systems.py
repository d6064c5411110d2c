"""Random but physical UVMMS descriptions (dicts in the system-file format) for tests."""
from __future__ import annotations

import numpy as np


def _rot(rng):
    A = rng.normal(size=(3, 3))
    Qm, R = np.linalg.qr(A)
    return Qm * np.sign(np.diag(R))


def _inertia(rng, scale):
    a, b, c = rng.uniform(0.2, 1.0, 3) * scale
    R = _rot(rng)
    I = R @ np.diag([b + c, a + c, a + b]) @ R.T  # principal moments obey the triangle inequality
    return (0.5 * (I + I.T)).tolist()


def _psd(rng, scale):
    A = rng.normal(size=(3, 3)) * scale
    return (A @ A.T).tolist()


def random_body(rng, mass_scale, size):
    m = float(rng.uniform(0.5, 1.5) * mass_scale)
    return {
        "mass": m,
        "inertia": _inertia(rng, m * size**2),
        "center_of_gravity": (rng.normal(size=3) * size).tolist(),
        "volume": float(m / 1000.0 * rng.uniform(0.7, 1.3)),
        "center_of_buoyancy": (rng.normal(size=3) * size).tolist(),
        "added_inertia": _psd(rng, np.sqrt(m) * size * 0.5),
        "linear_damping": _psd(rng, np.sqrt(m)),
        "angular_damping": _psd(rng, np.sqrt(m) * size),
    }


def random_system(rng, n_arms, max_links=6, *, prismatic=True, fluid=True):
    arms = []
    for k in range(n_arms):
        n_links = int(rng.integers(1, max_links + 1))
        joints = []
        for _ in range(n_links):
            jt = "prismatic" if prismatic and rng.random() < 0.35 else "revolute"
            joints.append({
                "type": jt,
                "dh": {"alpha": float(rng.choice([0.0, np.pi / 2, -np.pi / 2, rng.uniform(-3, 3)])),
                       "a": float(rng.uniform(-0.2, 0.2)), "theta": float(rng.uniform(-3, 3)),
                       "d": float(rng.uniform(-0.1, 0.1))},
                "link": random_body(rng, 0.3, 0.08),
            })
        arms.append({
            "name": f"arm{k + 1}",
            "attachment": {"position": (rng.normal(size=3) * 0.2).tolist(),
                           "rpy": rng.uniform(-np.pi, np.pi, 3).tolist()},
            "joints": joints,
            "end_effector": (rng.normal(size=3) * 0.1).tolist(),
        })
    return {
        "format": "uvmms-system/1",
        "name": f"random_K{n_arms}",
        "environment": {
            "gravity": 9.81,
            "fluid_density": 1000.0,
            "fluid_velocity": (rng.normal(size=3) * 0.3 if fluid else np.zeros(3)).tolist(),
            "fluid_acceleration": (rng.normal(size=3) * 0.3 if fluid else np.zeros(3)).tolist(),
        },
        "vehicle": {"body": random_body(rng, 11.0, 0.15)},
        "manipulators": arms,
    }


def random_state(rng, model):
    Q = rng.normal(size=4)
    Q /= np.linalg.norm(Q)
    nq = model.nq
    q = np.where(model.jtype[1:] == 0, rng.uniform(-np.pi, np.pi, nq), rng.uniform(-0.2, 0.2, nq))
    return dict(p=rng.normal(size=3), Q=Q, nu=rng.normal(size=6) * 0.5, q=q, qd=rng.normal(size=nq) * 0.8,
                tau=rng.normal(size=nq) * 0.2, w_thr=rng.normal(size=6) * 5.0,
                f_ee=rng.normal(size=(model.n_arms, 6)) * 0.3)
