"""The seabed's contact on an arm's links: one implementation for the manipulator unit
(``uvmms_physics.units.ArmUnit``, its FMU) and the monolithic reference
(``uvmms_control.environment_step``).

From the links' poses and twists of a kinematics pass (``model.Data``: Rw, pw, v) at the
communication point t_k, ``LinkContact.wrenches`` gives each contacting link's contact
wrench [n (N.m); f (N)] at its origin in its axes (``contact.body_wrench`` on the link's
spheres, ``uvmms_physics.link_contacts``) and writes it into ``Data.w_held``, which the
Newton-Euler passes add to the link's external wrench (``kernels.arm_forward_kinematics``)
over the step: held in link axes, as the vehicle's contact wrench is held in vehicle axes
(``contact`` module docstring, and ``step_checks`` for the stiffness a step allows)."""
from __future__ import annotations

import numpy as np

from . import contact
from .seabed import Seabed


class LinkContact:
    """The contact spheres of one arm's links against a seabed.

    ``bodies`` (n,) int: the model body of each sphere (the arm's first link is body
    ``lo``); ``points`` (n, 3) m centres in that body's frame, ``radii`` (n,) m."""

    def __init__(self, seabed: Seabed, model: contact.ContactModel, bodies, points, radii):
        self.seabed, self.model = seabed, model
        self.bodies = np.asarray(bodies, dtype=np.int64)
        self.points = np.asarray(points, float).reshape(-1, 3)
        self.radii = np.asarray(radii, float)
        self.groups = [(int(b), np.flatnonzero(self.bodies == b)) for b in np.unique(self.bodies)]
        self.fn = np.zeros(len(self.radii))  # N, normal force of each sphere at the last evaluation
        self.slip = np.zeros(len(self.radii))  # m/s, slip speed of each sphere in touch

    def wrenches(self, Rw, pw, v, w_held) -> np.ndarray:
        """Write each contacting body's contact wrench (6,) [n; f] at its origin, body axes,
        into w_held (nb, 6) from the bodies' world rotations Rw (nb, 3, 3), origins pw
        (nb, 3) m and twists v (nb, 6) [omega; v] in body axes; other rows are left as they
        are. Returns w_held; ``fn`` and ``slip`` hold the spheres' normal forces and slips."""
        for b, idx in self.groups:
            R = Rw[b]
            W, fn, slip = contact.body_wrench(self.model, self.seabed, pw[b], R, R @ v[b, 3:6], R @ v[b, 0:3],
                                              self.points[idx], self.radii[idx])
            w_held[b] = W
            self.fn[idx], self.slip[idx] = fn, slip
        return w_held
