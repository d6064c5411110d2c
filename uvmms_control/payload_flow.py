"""The flow field at a payload in the monolithic reference (a scenario with ``flow`` and
``payload``), as the fluid unit serves the payload FMU in co-simulation: the same field
(``uvmms_environment.flow.FlowSampler``) evaluated once per control step at the payload's
own centre of buoyancy (CoB), held over the step as v_f + a_f s.

Free (or held by a fixture): the free body's fluid inputs are the field at its CoB.
Carried: the payload is merged into its carrier's last link (``payload.merged_last_link``),
one body of the kernels with one v_f, a_f. There the merged row is evaluated at the last
link's own CoB (``flow_points``), as the link unit's inputs are, and the payload's part gets
the field at its own CoB through the difference of its fluid wrench,
    dW_C = f_ext,p(v_f,p, a_f,p) - f_ext,p(v_f,l, a_f,l)   (at the port C, C axes),
the payload unit's own ``body_bias`` at the two flows (the same kernel as its FMU), moved to
the last link's origin (W_L = X_LC^T dW_C) and applied as an end-effector wrench over the
control step (held from its start, as the flow is): the merged body then feels the link's
part at the link's flow and the payload's part at the payload's (exact where the merged body
is the sum of its parts in a uniform flow: docs/approaches.md, "Payloads")."""
from __future__ import annotations

import dataclasses

import numpy as np

from uvmms_physics import spatial
from uvmms_physics.flow import body_points
from uvmms_physics.impulse import port_pose
from uvmms_physics.model import create_data
from uvmms_physics.payload import PayloadUnit


class PayloadFlow:
    """The scenario's flow at the payload: ``sc`` a scenario with ``flow`` and ``payload``,
    ``h`` s the control (communication) step the field is sampled on."""

    def __init__(self, sc, h: float):
        from uvmms_environment.flow import FlowSampler

        self.sc, self.h = sc, float(h)
        self.sampler = FlowSampler(sc.flow, sc.start_time, h)
        p = sc.payload
        self.arm, self.port = p.arm, p.port(sc.model)[1:]
        self.unit = PayloadUnit(sc.model.spec, p.body)  # carried: its fluid wrench at the port's motion
        self.r_b = self.unit.model.r_b[0].copy()  # the payload's CoB in its frame
        X = spatial.motion_transform(spatial.homogeneous(spatial.rot_from_rpy(*self.port[1]),
                                                         np.asarray(self.port[0], float)))
        self.XT = X.T  # wrench at C (C axes) -> at the last link's origin (link axes)
        self.last = int(sc.model.arm_hi[self.arm]) - 1  # the carrying link's body row
        self.r_b_link = sc.model.r_b[self.last].copy()  # its own CoB (not the merged body's)
        self.r_ee = sc.model.r_ee[self.arm].copy()

    def at(self, t: float, points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(v_f, a_f) (n,3) at the n points (m, world) over the control step starting at t."""
        v, a, _ = self.sampler.inputs(np.ascontiguousarray(points, float), self.sampler.index(t))
        return v, a

    def free_step(self, fb: PayloadUnit, t: float) -> None:
        """Set the free body's fluid inputs to the field at its CoB over the step from t."""
        v, a = self.at(t, fb.cob_position()[None, :])
        fb.v_f[:], fb.a_f[:] = v[0], a[0]

    def flow_points(self, model, data, x) -> np.ndarray:
        """``coarse.simulate``'s flow points of the merged model: every body's CoB, the merged
        last link's row at the link's own CoB."""
        pts = body_points(model, data, x)
        i = self.last
        pts[i] = data.pw[i] + data.Rw[i] @ self.r_b_link
        return pts

    def correction(self, model, data, t: float, x) -> np.ndarray:
        """(K,6) end-effector wrenches (``Inputs.f_ee``) that give the payload's part of the
        merged link the field at the payload's CoB instead of the link's, at state x."""
        pC, RC, vC = port_pose(model, x, self.arm, self.port, data)  # (fills data's kinematics)
        i = self.last
        p_link = data.pw[i] + data.Rw[i] @ self.r_b_link
        p_pl = pC + RC @ self.r_b
        v, a = self.at(t, np.array([p_pl, p_link]))
        u = self.unit
        u.vA[:], u.QA[:], u.pA[:] = vC, spatial.rot_to_quat(RC), pC
        b = []
        for j in (0, 1):
            u.v_f[:], u.a_f[:] = v[j], a[j]
            u.evaluate()
            b.append(u.b.copy())
        W = self.XT @ -(b[0] - b[1])  # b = v x* (I v) - f_ext: the difference of f_ext, at the link's origin
        f_ee = np.zeros((model.n_arms, 6))  # the last link gets -f_ee at r_ee and -n_ee (kernels, eq. 30)
        f_ee[self.arm, 3:] = -W[3:]
        f_ee[self.arm, :3] = np.cross(self.r_ee, W[3:]) - W[:3]
        return f_ee

    def carried_controller(self, model, ctrl):
        """``ctrl`` with the payload part's flow correction added to its inputs' f_ee."""
        data = create_data(model)

        def controller(t, x):
            inp = ctrl(t, x)
            f = self.correction(model, data, t, x)
            return dataclasses.replace(inp, f_ee=f if inp.f_ee is None else np.asarray(inp.f_ee) + f)
        return controller

    def record(self, res, states) -> dict:
        """The fluid unit's outputs on the record rows (``monolithic_flow_columns``' flow log):
        the field at every body's CoB of the model without the payload (x rows of ``res``)
        and at the payload's CoB (``states`` [p, Q, nu] rows), over the step from each t."""
        m = self.sc.model
        data = create_data(m)
        eta, vs, as_ = [], [], []
        for t, x, s in zip(res.t, res.x, states):
            pts = body_points(m, data, x)
            p_pl = s[0:3] + spatial.quat_to_rot(s[3:7] / np.linalg.norm(s[3:7])) @ self.r_b
            v, a, e = self.sampler.inputs(np.vstack([pts, p_pl]), self.sampler.index(float(t)))
            eta.append(e), vs.append(v), as_.append(a)
        return {"t": np.asarray(res.t, float).copy(), "eta": np.array(eta), "v_f": np.array(vs),
                "a_f": np.array(as_)}
