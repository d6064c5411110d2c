"""The tether and the seabed contact in the monolithic reference: the same sampled units
as their FMUs (``uvmms_environment.attached``), driven from the whole-system state x(t_k).

At the control sample k (t_k): the tether first advances from t_{k-1} with the inputs it
had there (as its FMU's do_step does) and gives the force of its state, the seabed
evaluates its wrench from the vehicle's pose and twist at t_k; the sum, moved to O_0 in
vehicle axes, is held over the step
(``coarse.Inputs.w_ext``) like the FMUs' outputs. A tether attached to a link (a frame
``<arm>.link<l>`` or ``<arm>.end_effector``) takes that link's motion from the forward
kinematics at x(t_k), and its force F (world) at the attachment point P acts as the
generalized forces of a point force (J_P^T F): the wrench [(P - p) x F; F] at O_0 (vehicle
axes) and, at each joint i between the vehicle and the link, z_i . ((P - o_i) x F)
(revolute, axis z_i of frame O_i at o_i) or z_i . F (prismatic), in ``joint_torque``
(added to the joints' torques, held over the step like them).

The contact spheres on the arms' links
(system file ``manipulators[k].contacts``) give each link's contact wrench from the
links' poses and twists at t_k (``uvmms_environment.link_contact``, as the manipulator
units compute it), sampled at the start of every integration step (the light links need
the short step: ``step_checks``) and held over it in link axes (``coarse.Inputs.link_wrench``)."""
from __future__ import annotations

import numpy as np

from uvmms_environment.attached import SeabedRun, TetherRun
from uvmms_environment.link_contact import LinkContact
from uvmms_physics.dynamics import forward_kinematics
from uvmms_environment.scenario_keys import attachment_start, start_flow
from uvmms_physics.layout import SL_NU, SL_P, SL_Q, sl_q, sl_qd
from uvmms_physics.spatial import quat_to_rot, rot_to_quat


class EnvironmentStep:
    """``__call__(k, t, x, v_f) -> (w (6,) at O_0 vehicle axes, record dict)``; state for
    rollback: ``n``, ``get_state``, ``set_state``, ``reset``."""

    def __init__(self, scenario, step_size: float):
        self.scenario = sc = scenario
        self.h = float(step_size)
        self.tether = None
        if sc.tether is not None:  # in the scenario's flow field (its nodes'), else in the uniform current
            flow = getattr(sc, "flow", None)
            self.tether = TetherRun(sc.tether, sc.start_time, flow, self.h if flow is not None else None)
        self.seabed = SeabedRun(sc.seabed) if sc.seabed is not None else None
        self.links = link_contacts(sc)  # arm name -> LinkContact on the whole model's bodies
        self.joint_torque = None  # (nq,) the tether's generalized forces on the joints (a link attachment)
        self._kin = None  # the forward kinematics' workspace (a tether on a link, the links' contact)
        if (sc.tether is not None and sc.tether.body != 0) or self.links:
            from uvmms_physics.model import create_data
            self._kin = create_data(sc.model)
        if sc.tether is not None and sc.tether.body != 0:
            self.joint_torque = np.zeros(sc.model.nq)
        self._x0 = None
        if self.tether is not None:  # the static shape at the start, solved once
            self.tether.start(attachment_start(sc), start_flow(sc))
            self._x0 = self.tether.get_state()
        self.n = 1 + 16 + (0 if self.tether is None else 6 * (sc.tether.model.n_segments + 1))
        self.reset()

    def reset(self) -> None:
        self._k = -1
        self._prev = np.zeros(16)  # pA (3), QA (4), vA (6), v_f (3) of the tether at sample _k
        if self.tether is not None:
            self.tether.set_state(self._x0)

    def get_state(self) -> np.ndarray:
        parts = [np.array([float(self._k)]), self._prev]
        if self.tether is not None:
            parts.append(self.tether.get_state())
        return np.concatenate(parts)

    def set_state(self, s) -> None:
        s = np.asarray(s, float)
        self._k = int(round(s[0]))
        self._prev = s[1:17].copy()
        if self.tether is not None:
            self.tether.set_state(s[17:])

    def __call__(self, k: int, t: float, x: np.ndarray, v_f) -> tuple[np.ndarray, dict]:
        p, Q, nu = x[SL_P], x[SL_Q], x[SL_NU]
        R = quat_to_rot(Q / np.linalg.norm(Q))
        w = np.zeros(6)
        rec = {}
        if self.tether is not None:
            if self._k >= 0 and k == self._k + 1:  # the FMU's do_step over [t_{k-1}, t_k]
                pv = self._prev
                self.tether.advance(t - self.h, self.h, pv[0:3], pv[3:7], pv[7:13], pv[13:16])
            te = self.scenario.tether
            r = np.asarray(te.r_body, float)
            if te.body == 0:
                om, v = nu[0:3], nu[3:6]
                pA, vA, QA = p + R @ r, np.concatenate([om, v + np.cross(om, r)]), Q
                Wa = self.tether.wrench(Q)
                w += np.concatenate([Wa[0:3] + np.cross(r, Wa[3:6]), Wa[3:6]])  # the port's wrench at O_0
            else:
                pA, QA, vA = self._on_link(x, te.body, r)
                F = self.tether.force_world
                w += np.concatenate([R.T @ np.cross(pA - p, F), R.T @ F])  # J_P^T F: the vehicle's part
            self._prev = np.concatenate([pA, QA, vA, np.asarray(v_f, float)])
            rec["tether"] = {**self.tether.record(), "x_node": self.tether.data.x.copy()}
        if self.seabed is not None:
            ws = self.seabed.wrench(p, Q, nu)
            w += ws
            rec["seabed"] = {"w": ws, "f_n": self.seabed.fn.copy(), "slip": self.seabed.slip.copy()}
        if self.links:  # the links' contact at t_k (coarse.Inputs.link_wrench samples it at every integration step)
            self.link_wrench(x)
            rec["links"] = {name: {"f_n": lc.fn.copy(), "slip": lc.slip.copy()} for name, lc in self.links.items()}
        self._k = k
        return w, rec

    def _on_link(self, x, body: int, r) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The attachment point r on link ``body`` at state x: (P (3,) world, the link's
        attitude (4,), the point's twist [omega; v] (6,) in link axes), and the joints'
        generalized forces of the tether's force at P into ``joint_torque``."""
        from uvmms_physics.dynamics import forward_kinematics
        from uvmms_physics.model import PRISMATIC

        m, d = self.scenario.model, self._kin
        forward_kinematics(m, d, x[SL_P], x[SL_Q], x[SL_NU], x[sl_q(m.nq)], x[sl_qd(m.nq)])
        Rb, om, v = d.Rw[body], d.v[body, 0:3], d.v[body, 3:6]
        P = d.pw[body] + Rb @ r
        self.tether.wrench(rot_to_quat(Rb))
        F = self.tether.force_world
        self.joint_torque[:] = 0.0
        i = body
        while i > 0:  # the joints from the link down to the vehicle
            z = d.Rw[i][:, 2]
            self.joint_torque[i - 1] = z @ F if m.jtype[i] == PRISMATIC else z @ np.cross(P - d.pw[i], F)
            i = int(m.parent[i])
        return P, rot_to_quat(Rb), np.concatenate([om, v + np.cross(om, r)])

    def link_wrench(self, x) -> np.ndarray:
        """(nb, 6) each link's contact wrench [n; f] at its origin, link axes, from the links'
        poses and twists at the whole-system state x (nx,) (``coarse.Inputs.link_wrench``)."""
        m = self.scenario.model
        Q = x[SL_Q]
        forward_kinematics(m, self._kin, x[SL_P], Q / np.linalg.norm(Q), x[SL_NU], x[sl_q(m.nq)], x[sl_qd(m.nq)])
        w = np.zeros((m.nb, 6))
        for lc in self.links.values():
            lc.wrenches(self._kin.Rw, self._kin.pw, self._kin.v, w)
        return w


def link_contacts(sc) -> dict:
    """arm name -> ``LinkContact`` of the arms with contact spheres on their links (with a
    seabed), its bodies the whole model's (arm k's link l: body arm_lo[k] + l - 1)."""
    if sc.seabed is None:
        return {}
    m = sc.model
    out = {}
    for k, a in enumerate(m.spec.arms):
        c = a.contacts
        if c is not None and len(c):
            out[a.name] = LinkContact(sc.seabed.seabed, sc.seabed.contact, int(m.arm_lo[k]) + c.link - 1, c.points,
                                      c.radii)
    return out


def environment_info(log: list[dict]) -> dict:
    """The monolithic result's ``info["environment"]``: the tether's and seabed's records
    at the rows' control samples, as arrays (rows first)."""
    out = {}
    env = log[0].get("environment", {}) if log else {}
    if "tether" in env:
        out["tether"] = {key: np.array([r["environment"]["tether"][key] for r in log])
                         for key in ("T_anchor", "T_vehicle", "F", "x_node")}
    if "seabed" in env:
        out["seabed"] = {key: np.array([r["environment"]["seabed"][key] for r in log]) for key in ("w", "f_n", "slip")}
    if "links" in env:
        out["links"] = {name: {key: np.array([r["environment"]["links"][name][key] for r in log])
                               for key in ("f_n", "slip")} for name in env["links"]}
    return out
