"""The intermediate approach's units (paper Section 5.2): the vehicle, and one arm each.

Each unit owns its state and integrates it over a communication step with the inputs
that another unit provides held or linear in time (see ``unit_kernels``). The FMUs in
``fmus/`` are thin adapters around these classes; the orchestrator couples the FMUs.

Interface quantities (all spatial vectors [angular; linear] / [moment; force]):
  vehicle -> arm k: vA (6) twist and aA (6) spatial acceleration of the attachment frame
                    A_k in A_k axes, QA (4) its attitude (world-from-A, w x y z), pA (3)
                    its origin in the world (m).
  arm k -> vehicle: M_a (6x6) articulated inertia and b (6) bias wrench at A_k, A_k
                    axes: the vehicle must exert w_A = M_a aA + b on the arm; the arm's
                    reaction on the vehicle is w = -w_A (also an output).

The same port interface exists at any frame C of an arm unit (``ports``): the unit sends
the motion of C down (vC, aC, QC, pC) and receives a child's (M_a, b) at C, which it folds
into its own articulated inertia and bias before the backward pass. A ``LinkUnit`` (the
refined approach, paper Figure 7) is an arm unit of one link with a port at its own frame,
from which the next link hangs.
"""
from __future__ import annotations

import dataclasses

import numpy as np

from . import spatial, unit_kernels
from .layout import SL_NU, SL_P, SL_Q, X_VEHICLE, address_table
from .model import Model, build_model, create_data
from .system_file import SystemSpec

COUPLINGS = {"articulated": unit_kernels.ARTICULATED, "wrench": unit_kernels.WRENCH}


class _Tabled:
    """A unit whose kernels take its arrays as one address table (``layout.address_table``):
    the attributes named in ``_TABLE``, in the order of its kernels' table."""

    _TABLE: tuple = ()

    def __setattr__(self, name, value):
        """Setting an array of the address table (the FMU adapter binds views of its
        buffer) keeps that array itself, which must then be a C-contiguous float64 array
        of the shape the unit made it with; a list or tuple is copied into a new array of
        that shape. Anything else raises ValueError naming the array (another shape; an
        array of another type or layout, which the kernels could only read as a copy,
        silently apart from the caller's array). The next kernel call rebuilds the table."""
        if name in type(self)._TABLE:
            old = self.__dict__.get(name)
            if isinstance(value, np.ndarray):
                if value.dtype != np.float64 or not value.flags.c_contiguous:
                    got = f"{'' if value.flags.c_contiguous else 'non-contiguous '}{value.dtype}"
                    raise ValueError(f"{type(self).__name__}.{name}: a view the kernels read in place must be "
                                     f"C-contiguous float64, got a {got} array")
            else:
                value = np.array(value, dtype=float)
            if old is not None and value.shape != old.shape:
                raise ValueError(f"{type(self).__name__}.{name}: expected shape {old.shape}, got {value.shape}")
            self.__dict__["_io"] = None
        object.__setattr__(self, name, value)

    def _table(self) -> np.ndarray:
        """The address table of this unit's arrays, rebuilt after one of them was set (and
        then checked against the shapes of the first table); the table holds references
        to the arrays it points at, so none can be freed while the kernels may read it."""
        t = self._io
        if t is None:
            arrays = tuple(getattr(self, f) for f in type(self)._TABLE)
            shapes = tuple(a.shape for a in arrays)
            first = self.__dict__.setdefault("_io_shapes", shapes)
            if shapes != first:
                bad = next(f for f, a, b in zip(type(self)._TABLE, shapes, first) if a != b)
                raise ValueError(f"{type(self).__name__}.{bad}: expected shape {first[type(self)._TABLE.index(bad)]}, "
                                 f"got {shapes[type(self)._TABLE.index(bad)]}")
            t = address_table(arrays)
            self._check_table(t)
            self.__dict__["_io_arrays"] = arrays
            self.__dict__["_io"] = t
        return t

    def _check_table(self, t) -> None:  # pragma: no cover - per unit
        """The kernels' own check of a table this unit built (ValueError if a row does not fit)."""


class VehicleUnit(_Tabled):
    """The 6-DOF vehicle with K attachment ports. State x = [p (3), Q (4), nu (6)].

    Fluid inputs: ``v_f``, ``a_f`` (3,), m/s and m/s^2, world axes, the fluid at the
    vehicle's CoB (``cob_position()``), linear over a step: v_f + a_f s."""

    _TABLE = tuple(f if f in ("XA", "x", "w_thr", "v_f", "a_f", "Ma", "Ma_rate", "b", "b_rate", "w", "w_rate",
                              "nu_dot") else "_" + f for f in unit_kernels.VEHICLE_IO)

    def __init__(self, spec: SystemSpec, x0=None, *, ports=None, coupling: str = "articulated",
                 n_substeps: int = 1):
        if coupling not in COUPLINGS:
            raise ValueError(f"Unknown coupling {coupling!r}. Must be one of {sorted(COUPLINGS)}.")
        if n_substeps < 1:
            raise ValueError(f"n_substeps must be >= 1, got {n_substeps}")
        vm = build_model(dataclasses.replace(spec, arms=()))
        if ports is None:
            ports = [(a.attachment_position, a.attachment_rpy) for a in spec.arms]
        self.K = K = len(ports)
        self.oTA = np.array([spatial.homogeneous(spatial.rot_from_rpy(*rpy), pos) for pos, rpy in ports]).reshape(K, 4, 4)
        self.XA = np.array([spatial.motion_transform(T) for T in self.oTA]).reshape(K, 6, 6)
        self._Q_att = np.array([spatial.rot_to_quat(T[:3, :3]) for T in self.oTA]).reshape(K, 4)
        self._r_att = self.oTA[:, :3, 3].copy()
        self.model = vm
        self.mode = COUPLINGS[coupling]
        self.n_substeps = int(n_substeps)
        self.x = np.zeros(X_VEHICLE)
        self.x[SL_Q.start] = 1.0
        if x0 is not None:
            self.x[:] = x0
        # inputs
        self.w_thr = np.zeros(6)
        self.v_f = vm.fluid_velocity.copy()
        self.a_f = vm.fluid_acceleration.copy()
        self.Ma = np.zeros((K, 6, 6))
        self.Ma_rate = np.zeros((K, 6, 6))
        self.b = np.zeros((K, 6))
        self.b_rate = np.zeros((K, 6))
        self.w = np.zeros((K, 6))  # reaction wrenches (wrench coupling only)
        self.w_rate = np.zeros((K, 6))
        # workspace / outputs
        self._R = np.eye(3)
        self._fext = np.zeros(6)
        self._M = np.zeros((6, 6))
        self.nu_dot = np.zeros(6)
        self._xdot = np.zeros(13)
        self._memo = np.zeros(unit_kernels.vehicle_memo_size(K))  # the first RK4 slope (unit_kernels)
        # the output arrays of outputs()
        self._rpy, self._vA, self._aA, self._QA, self._pA = (np.empty(3), np.empty((K, 6)), np.empty((K, 6)),
                                                             np.empty((K, 4)), np.empty((K, 3)))
        self._out = (self._rpy, self._vA, self._aA, self._QA, self._pA)

    def cob_position(self) -> np.ndarray:
        """(3,) m: the vehicle's CoB in the world (NED), p + R r_b: where its fluid inputs
        v_f, a_f are meant."""
        return self.x[SL_P] + self.R @ self.model.r_b[0]

    def step(self, H: float) -> None:
        """Advance over H; the fluid velocity is v_f + a_f s, s the time since the step's start."""
        try:
            finite = unit_kernels.vehicle_rk4_b(self.model.kernel, self._table(), self.mode, H, self.n_substeps)
        except np.linalg.LinAlgError:
            raise FloatingPointError("vehicle state or coupling inputs are not finite (diverged)") from None
        if not finite:
            raise FloatingPointError("vehicle state is not finite")

    def gather_inputs(self, r: np.ndarray, T: np.ndarray, lo: np.ndarray, gather: np.ndarray, rates: bool) -> None:
        """The inputs from a flat buffer ``r`` in one compiled call (an FMU adapter's):
        w_thr = T r[lo[0]:] (T (6, n) [F; M] rows, w_thr [n; f]), v_f = r[lo[1]:+3],
        a_f = r[lo[2]:+3], Ma, b, w (and with ``rates`` Ma_rate, b_rate, w_rate) gathered
        at the int64 indices ``gather`` (``unit_kernels.vehicle_inputs_b``'s layout; the
        caller checks that they index ``r``)."""
        unit_kernels.vehicle_inputs_b(r, T, lo, gather, self._table(), rates)

    def evaluate(self) -> None:
        """Compute nu_dot at the current state and current input values."""
        unit_kernels.vehicle_derivative_t(self.model.kernel, self.XA, self.mode, self.x, self.w_thr, self.v_f,
                                          self.a_f, self.Ma, self.b, self.w, self._R, self._fext, self._M,
                                          self.nu_dot, self._xdot)

    # outputs (call evaluate() first for nu_dot / aA)
    @property
    def R(self) -> np.ndarray:
        return spatial.quat_to_rot(self.x[SL_Q])

    def rpy(self) -> np.ndarray:
        return spatial.rpy_from_rot(self.R)

    def port_motion(self):
        """(vA (K,6), aA (K,6), QA (K,4), pA (K,3)) of every attachment frame."""
        x = self.x
        R = spatial.quat_to_rot(x[SL_Q])
        vA = self.XA @ x[SL_NU]
        aA = self.XA @ self.nu_dot
        w, v = x[3], x[4:7]  # QA = Q (x) Q_att (Hamilton product), vectorised over ports
        qa = self._Q_att
        QA = np.empty((self.K, 4))
        QA[:, 0] = w * qa[:, 0] - qa[:, 1:] @ v
        a1, a2, a3 = qa[:, 1], qa[:, 2], qa[:, 3]
        QA[:, 1] = w * a1 + qa[:, 0] * v[0] + v[1] * a3 - v[2] * a2
        QA[:, 2] = w * a2 + qa[:, 0] * v[1] + v[2] * a1 - v[0] * a3
        QA[:, 3] = w * a3 + qa[:, 0] * v[2] + v[0] * a2 - v[1] * a1
        pA = x[SL_P] + self._r_att @ R.T
        return vA, aA, QA, pA

    def evaluate_outputs(self, out: np.ndarray, pos: np.ndarray) -> bool:
        """``evaluate()`` and ``outputs()`` in one compiled call, also writing p, Q, nu,
        rpy, nu_dot, w_thr and every port's vA, aA, QA, pA into ``out`` at the offsets
        ``pos`` (``unit_kernels.vehicle_io``). False if nu_dot is not finite."""
        if out is not self._out_checked or pos is not self._pos_checked:
            self._check_outputs(out, pos)
        return unit_kernels.vehicle_evaluate_io_b(self.model.kernel, self._table(), self.mode, out, pos)

    def bind_outputs(self, out: np.ndarray, pos: np.ndarray) -> None:
        """Check ``out`` and ``pos`` once (as ``evaluate_outputs`` does) and keep them for
        ``evaluate_bound`` / ``state_bound`` (the FMU adapter's buffer and offsets)."""
        self._check_outputs(out, pos)
        self._bound = (out, pos)

    def evaluate_bound(self) -> bool:
        """``evaluate_outputs`` into the arrays of ``bind_outputs``."""
        out, pos = self._bound
        return unit_kernels.vehicle_evaluate_io_b(self.model.kernel, self._table(), self.mode, out, pos)

    def state_bound(self) -> None:
        """``state_outputs`` into the arrays of ``bind_outputs``."""
        out, pos = self._bound
        unit_kernels.vehicle_io(self.x, self.nu_dot, self.w_thr, self.XA, self._Q_att, self._r_att, self._R,
                                *self._out, out, pos)

    _out_checked = _pos_checked = None  # the arrays last checked (the adapter passes the same ones)

    def _check_outputs(self, out, pos) -> None:
        """``pos``: the 6 + 4 K offsets ``unit_kernels.vehicle_io`` writes at, each with
        its values inside ``out`` (ValueError otherwise, nothing written)."""
        pos = np.asarray(pos)
        width = [3, 4, 6, 3, 6, 6] + [6, 6, 4, 3] * self.K
        if not (isinstance(out, np.ndarray) and out.dtype == np.float64 and out.ndim == 1):
            raise ValueError("VehicleUnit outputs: expected a float64 vector")
        if pos.shape != (len(width),) or pos.dtype != np.int64:
            raise ValueError(f"VehicleUnit outputs: expected {len(width)} int64 output offsets (6 + 4 K)")
        if np.any(pos < 0) or np.any(pos + np.array(width) > out.shape[0]):
            raise ValueError(f"VehicleUnit outputs: an output offset does not fit the output array of {out.shape[0]}")
        self._out_checked, self._pos_checked = out, pos

    def _check_table(self, t) -> None:
        unit_kernels.check_vehicle_table(t)

    def state_outputs(self, out: np.ndarray, pos: np.ndarray) -> None:
        """``out`` as ``evaluate_outputs`` writes it, without the evaluation: the outputs
        of the state (p, Q, nu, rpy, vA, QA, pA) are current; nu_dot, aA and w_thr are
        those of the last evaluation."""
        if out is not self._out_checked or pos is not self._pos_checked:
            self._check_outputs(out, pos)
        unit_kernels.vehicle_io(self.x, self.nu_dot, self.w_thr, self.XA, self._Q_att, self._r_att, self._R,
                                *self._out, out, pos)

    def outputs(self):
        """(rpy (3), vA (K,6), aA (K,6), QA (K,4), pA (K,3)) as ``rpy()`` and
        ``port_motion()`` give them, from one compiled call into arrays this unit owns
        (overwritten by the next call; call evaluate() first for aA)."""
        o = self._out
        unit_kernels.vehicle_outputs(self.x, self.nu_dot, self.XA, self._Q_att, self._r_att, self._R, *o)
        return o

    def get_state(self) -> np.ndarray:
        return self.x.copy()

    def set_state(self, x) -> None:
        self.x[:] = x


class ArmUnit(_Tabled):
    """One manipulator on its moving base (Algorithm 4). State x = [q (L), qd (L)].

    Fluid inputs per link: ``v_f``, ``a_f`` (L,3), m/s and m/s^2, world axes, row l - 1 the
    fluid at link l's CoB (``cob_positions()`` gives those points); linear over a step,
    v_f + a_f s, like the vehicle's (3,) ``v_f``, ``a_f`` at its CoB."""

    _TABLE = tuple("_" + f if f in ("memo", "xdot") else f for f in unit_kernels.ARM_IO)

    def __init__(self, spec: SystemSpec, arm: int | str = 0, x0=None, *, n_substeps: int = 1, ports=()):
        """ports: [(l, position (3) m, rpy (3) rad)]: a port frame C fixed on link l
        (1-based), its origin and axes in link l's frame."""
        if isinstance(arm, str):
            names = [a.name for a in spec.arms]
            if arm not in names:
                raise ValueError(f"Unknown arm {arm!r}. Must be one of {names}.")
            arm = names.index(arm)
        if n_substeps < 1:
            raise ValueError(f"n_substeps must be >= 1, got {n_substeps}")
        self.spec_arm = spec.arms[arm]
        m = build_model(dataclasses.replace(spec, arms=(spec.arms[arm],)))
        self.model: Model = m
        self.L = L = m.nq
        self.lo, self.hi = 1, 1 + L
        self.n_substeps = int(n_substeps)
        self.data = create_data(m)
        self.x = np.zeros(2 * L) if x0 is None else np.array(x0, dtype=float)
        # inputs
        self.vA = np.zeros(6)
        self.aA = np.zeros(6)
        self.QA = np.array([1.0, 0, 0, 0])
        self.pA = np.zeros(3)
        self.vA_rate = np.zeros(6)
        self.aA_rate = np.zeros(6)
        self.QA_rate = np.zeros(4)
        self.tau = np.zeros(L)
        self.f_ee = np.zeros(6)
        # per link l (row l - 1): the fluid's velocity and acceleration at its CoB, world axes
        self.v_f = np.tile(m.fluid_velocity, (L, 1))
        self.a_f = np.tile(m.fluid_acceleration, (L, 1))
        # outputs (views of the workspace the kernels write)
        self.qdd = self.data.qdd
        self.Ma = self.data.Ma[0]
        self.b = self.data.b[0]
        self._xdot = np.zeros(2 * L)
        # ports: children's (M_a, b) at C are inputs, linear in time over a step like vA
        self.P = P = len(ports)
        for l, _, _ in ports:
            if not 1 <= l <= L:
                raise ValueError(f"port on link {l}: expected a link 1..{L}")
        self.port_body = np.array([self.lo + l - 1 for l, _, _ in ports], dtype=np.int64)
        self.oTC = np.array([spatial.homogeneous(spatial.rot_from_rpy(*rpy), pos) for _, pos, rpy in ports]
                            ).reshape(P, 4, 4)
        self.XC = np.array([spatial.motion_transform(T) for T in self.oTC]).reshape(P, 6, 6)
        # attitudes as quaternion products, continuous in QA and q (a rotation matrix
        # turned into a quaternion may flip sign between two points, and the master
        # interpolates QC linearly): Q_i = Q_parent (x) quat(Etree_i^T) (x) (cos q/2, 0, 0, sin q/2)
        self._Q_tree = np.array([spatial.rot_to_quat(m.Etree[i].T) for i in range(self.lo, self.hi)])
        self._Q_port = np.array([spatial.rot_to_quat(T[:3, :3]) for T in self.oTC]).reshape(P, 4)
        self._r_port = np.ascontiguousarray(self.oTC[:, :3, 3])
        self.Ma_c, self.Ma_c_rate = np.zeros((P, 6, 6)), np.zeros((P, 6, 6))
        self.b_c, self.b_c_rate = np.zeros((P, 6)), np.zeros((P, 6))
        self._memo = np.zeros(unit_kernels.arm_memo_size(L, P))  # the first RK4 slope (unit_kernels)
        self.contact = None  # the seabed's contact on the links (set_contact), or None
        self._contact_key = None

    def set_contact(self, contact) -> None:
        """The seabed's contact on this arm's links: an object with ``wrenches(Rw, pw, v,
        w_held)`` (``uvmms_environment.link_contact.LinkContact``, its bodies those of this
        unit's model: link l is body l), or None. Its wrench on the links is sampled by
        ``update_contact`` and held over a step (``model.Data.w_held``)."""
        self.contact = contact
        self._contact_key = None
        self.data.w_held[:] = 0.0
        self.data.n_held[0] = 0.0 if contact is None else 1.0
        self._memo[0] = 0.0

    def update_contact(self) -> None:
        """The held contact wrench on the links from their poses and twists at the current
        state and base inputs (x, vA, QA, pA), recomputed only when one of them changed: call
        it before an evaluation or a step (the FMU adapter does). A new wrench drops the
        slope memo (its key does not hold the wrench, which is a function of that key)."""
        c = self.contact
        if c is None:
            return
        key = np.concatenate([self.x, self.vA, self.QA, self.pA])
        if self._contact_key is not None and np.array_equal(key, self._contact_key):
            return
        self.evaluate()  # the links' kinematics (Rw, pw, v) at these inputs
        d = self.data
        old = d.w_held.copy()
        c.wrenches(d.Rw, d.pw, d.v, d.w_held)
        if not np.array_equal(old, d.w_held):
            self._memo[0] = 0.0
        self._contact_key = key

    def step(self, H: float) -> None:
        """Advance over H; the fluid velocity is v_f + a_f s, s the time since the step's start."""
        if self.contact is not None:
            self._step_in_contact(H)
            return
        if not unit_kernels.arm_rk4_b(self.model.kernel, self.data.kernel, self._table(), self.port_body, H,
                                      self.n_substeps):
            raise FloatingPointError(f"{self.spec_arm.name} state is not finite")

    def _step_in_contact(self, H: float) -> None:
        """``step`` with the links' contact: one RK4 step per substep h = H / n_substeps, the
        contact wrench sampled at each one's start (``update_contact``) and held over it,
        the inputs there as over the whole step (linear in time, the ports' too; the fluid
        v_f + a_f s) and A's origin moved with A's velocity at the step's start,
        pA + s R_A v_A (the unit has no input of pA's rate). The inputs are restored after."""
        n = self.n_substeps
        h = H / n
        lin = [(a, a.copy(), r) for a, r in ((self.vA, self.vA_rate), (self.aA, self.aA_rate),
                                              (self.QA, self.QA_rate), (self.v_f, self.a_f),
                                              (self.Ma_c, self.Ma_c_rate), (self.b_c, self.b_c_rate))]
        pA0 = self.pA.copy()
        Q = lin[2][1]
        vA_world = spatial.quat_to_rot(Q / np.linalg.norm(Q)) @ lin[0][1][3:6]
        try:
            for j in range(n):
                if j:
                    s = j * h
                    for a, a0, r in lin:
                        a[...] = a0 + r * s
                    self.pA[:] = pA0 + s * vA_world
                self.update_contact()
                if not unit_kernels.arm_rk4_b(self.model.kernel, self.data.kernel, self._table(), self.port_body, h,
                                              1):
                    raise FloatingPointError(f"{self.spec_arm.name} state is not finite")
        finally:
            for a, a0, _ in lin:
                a[...] = a0
            self.pA[:] = pA0
        self._contact_key = None  # (the restored inputs: the next evaluation samples the contact again)

    def evaluate(self) -> None:
        """Compute qdd, M_a, b, joint wrenches and poses at the current state and inputs."""
        unit_kernels.arm_derivative_t(self.model.kernel, self.data.kernel, self.x, self.vA, self.aA, self.QA,
                                      self.pA, self.tau, self.f_ee, self.v_f, self.a_f, self.port_body, self.XC,
                                      self.Ma_c, self.b_c, self._xdot)

    def evaluate_forward(self) -> None:
        """After evaluate() at this state, with only aA changed since: qdd and the joint
        wrenches at the new aA (M_a and b do not depend on aA), equal to evaluate()'s."""
        unit_kernels.arm_forward_t(self.model.kernel, self.data.kernel, self.aA)

    def evaluate_outputs(self, out: np.ndarray, iu: np.ndarray, ju: np.ndarray) -> int:
        """``evaluate()`` and the plant outputs in one compiled call: out = [q, qd, qdd,
        M_a[iu, ju] (its upper triangle), b, w = reaction()] (``unit_kernels.arm_io``).
        Returns ``unit_kernels.ARM_OK``, ``ARM_BAD_QA`` (|QA|^2 <= 0.25: nothing evaluated)
        or ``ARM_NOT_FINITE`` (qdd)."""
        if out is not self._out_checked or iu is not self._iu_checked or ju is not self._ju_checked:
            self._check_outputs(out, iu, ju)
        return unit_kernels.arm_evaluate_io_b(self.model.kernel, self.data.kernel, self._table(), self.port_body, iu,
                                              ju, out)

    def bind_outputs(self, out: np.ndarray, iu: np.ndarray, ju: np.ndarray) -> None:
        """Check ``out``, ``iu``, ``ju`` once (as ``evaluate_outputs`` does) and keep them for
        ``evaluate_bound`` / ``forward_bound`` (the FMU adapter's outputs: a view of its buffer)."""
        self._check_outputs(out, iu, ju)
        self._bound = (out, iu, ju)

    def evaluate_bound(self) -> int:
        """``evaluate_outputs`` into the arrays of ``bind_outputs``."""
        out, iu, ju = self._bound
        return unit_kernels.arm_evaluate_io_b(self.model.kernel, self.data.kernel, self._table(), self.port_body, iu,
                                              ju, out)

    def forward_bound(self) -> bool:
        """``forward_outputs`` into the arrays of ``bind_outputs``."""
        out, iu, ju = self._bound
        return unit_kernels.arm_forward_io_t(self.model.kernel, self.data.kernel, self.x, self.aA, iu, ju, out,
                                             self._memo)

    def forward_outputs(self, out: np.ndarray, iu: np.ndarray, ju: np.ndarray) -> bool:
        """``evaluate_forward()`` and ``out`` as ``evaluate_outputs`` writes it; False if qdd is not finite."""
        if out is not self._out_checked or iu is not self._iu_checked or ju is not self._ju_checked:
            self._check_outputs(out, iu, ju)
        return unit_kernels.arm_forward_io_t(self.model.kernel, self.data.kernel, self.x, self.aA, iu, ju, out,
                                             self._memo)

    _out_checked = _iu_checked = _ju_checked = None  # the arrays last checked (the adapter passes the same ones)

    def _check_table(self, t) -> None:
        unit_kernels.check_arm_table_py(self.model.kernel, t, self.port_body)

    def _check_outputs(self, out, iu, ju) -> None:
        """``out`` must hold what ``unit_kernels.arm_io`` writes: 3 L + 33 float64 values;
        iu, ju 21 indices into a 6x6 matrix (ValueError otherwise, nothing written)."""
        n = 3 * self.L + 33
        if not (isinstance(out, np.ndarray) and out.dtype == np.float64 and out.shape == (n,)):
            raise ValueError(f"ArmUnit outputs: expected a float64 array of {n} (q, qd, qdd, M_a, b, w), "
                             f"got {getattr(out, 'dtype', type(out).__name__)} {np.shape(out)}")
        for name, a in (("iu", iu), ("ju", ju)):
            a = np.asarray(a)
            if a.shape != (21,) or a.dtype != np.int64 or a.min() < 0 or a.max() > 5:
                raise ValueError(f"ArmUnit outputs: {name} must be 21 int64 indices into a 6x6 matrix")
        self._out_checked, self._iu_checked, self._ju_checked = out, iu, ju

    # outputs (after evaluate())
    @property
    def q(self) -> np.ndarray:
        return self.x[:self.L]

    @property
    def qd(self) -> np.ndarray:
        return self.x[self.L:]

    def base_wrench(self) -> np.ndarray:
        """w_A = M_a aA + b: the wrench the vehicle exerts on the arm at A (A axes)."""
        return self.Ma @ self.aA + self.b

    def reaction(self) -> np.ndarray:
        """The arm's reaction wrench on the vehicle at A_k, A_k axes (eq. 32's -f_1, -n_1)."""
        return -self.base_wrench()

    def joint_wrenches(self) -> np.ndarray:
        """(L,6) wrench [n_l; f_l] on each link through its joint, link axes (eq. 30)."""
        return self.data.f[self.lo:self.hi].copy()

    def port_motion(self):
        """(vC (P,6), aC (P,6), QC (P,4), pC (P,3)) of every port frame: twist and spatial
        acceleration in C axes, attitude (world-from-C, w x y z), origin in the world."""
        d, P = self.data, self.P
        out = np.empty((P, 6)), np.empty((P, 6)), np.empty((P, 4)), np.empty((P, 3))
        unit_kernels.port_motion_t(self.XC, self._r_port, self.port_body, self.lo, self._Q_tree, self._Q_port,
                                   self.model.jtype, self.QA, self.x, d.v, d.a, d.Rw, d.pw, *out)
        return out

    def cob_positions(self) -> np.ndarray:
        """(L,3) m: each link's CoB in the world (NED) at the last evaluation: the points
        at which its fluid inputs v_f, a_f are meant (``flow.body_points``)."""
        d, m = self.data, self.model
        lo, hi = self.lo, self.hi
        return d.pw[lo:hi] + np.einsum("lij,lj->li", d.Rw[lo:hi], m.r_b[lo:hi])

    def end_effector(self):
        """(p_ee (3) world, R_ee (3,3) world-from-last-link) at the current state."""
        d, m = self.data, self.model
        return d.pw[self.hi - 1] + d.Rw[self.hi - 1] @ m.r_ee[0], d.Rw[self.hi - 1].copy()

    def get_state(self) -> np.ndarray:
        return self.x.copy()

    def set_state(self, x) -> None:
        self.x[:] = x


def link_spec(spec: SystemSpec, arm: int, link: int) -> SystemSpec:
    """The system of one link (0-based ``link`` of ``arm``) with its joint, hanging from
    the previous link's frame (link 0: from A); only the last link keeps the end effector."""
    a = spec.arms[arm]
    last = link == len(a.joints) - 1
    one = dataclasses.replace(a, name=f"{a.name}_link{link + 1}", joints=(a.joints[link],),
                              end_effector=a.end_effector if last else np.zeros(3))
    return dataclasses.replace(spec, arms=(one,))


class LinkUnit(ArmUnit):
    """One link of an arm with its joint, its hydrodynamics and its ports (the refined
    approach): motion of its parent frame in (the vehicle's A_k or the previous link's
    frame), its (M_a, b) out; every link but the last has a port at its own frame from
    which the next link hangs (X = identity: the next joint's transform is relative to it).
    The joint wrench ``joint_wrenches()[0]`` is the reaction exchanged with the parent."""

    def __init__(self, spec: SystemSpec, arm: int | str = 0, link: int = 0, x0=None, *, n_substeps: int = 1,
                 ports=None):
        if isinstance(arm, str):
            arm = [a.name for a in spec.arms].index(arm)
        L = len(spec.arms[arm].joints)
        if not 0 <= link < L:
            raise ValueError(f"link {link}: expected 0..{L - 1}")
        if ports is None:
            ports = [] if link == L - 1 else [(1, np.zeros(3), np.zeros(3))]
        super().__init__(link_spec(spec, arm, link), 0, x0, n_substeps=n_substeps, ports=ports)
