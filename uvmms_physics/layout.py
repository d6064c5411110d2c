"""What the compiled kernels see: the model's arrays and the workspace as named tuples.

``KModel`` (built once by ``model.build_model``) and ``KData`` (built by
``model.create_data``) are NamedTuples of arrays, as Pinocchio and MuJoCo pass model and
data: kernels read ``m.I[i]`` and write ``d.qdd[j]`` by name, so no argument order is
kept by hand anywhere. numba compiles NamedTuples as structs of array views (no copies).

Calls from Python pass them *packed*: ``Model.kernel`` (= ``Model.packed``) is
(float64 buffer, int64 buffer, table of offsets and shapes) holding every field of
``KModel``, ``Data.kernel`` is (float64 buffer, table) holding every
array of ``KData``; the kernels called from Python (the ``*_t`` ones) rebuild the named
tuples with ``unpack_model`` / ``unpack_data`` inside compiled code, as arrays over the
buffers' memory (``numba.carray``: no copy, and no reference count to take and drop at
every field access). numba types and unboxes every array of a tuple argument on every
call: measured on one 3-link arm of the paper (RK4 step of 2 substeps, 8 evaluations),
32 us with the 27 + 23 arrays as plain tuples, 18 us packed; the arrays without
reference counts also make each evaluation about a quarter cheaper (the same bits). The
arrays of ``Model`` and ``Data`` are numpy views of the same buffers, so Python and the
kernels see one memory.

In a kernel, read a field into a local before a loop (``Xup = d.Xup``), not inside it:
each ``d.Xup`` takes and drops a reference to the array, and inside the loops of the
articulated-body passes that cost +30 % on the paper system's forward dynamics.

Whole-system state x = [p (3), Q (4), nu (6), q (nq), qd (nq)]; the offsets are named below.
"""
from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ._jit import HAVE_NUMBA, njit

# ----------------------------------------------------------------------------- state layout
X_P = 0  # p (3): vehicle origin in the world, m
X_Q = 3  # Q (4): unit quaternion (w, x, y, z), vehicle to world
X_NU = 7  # nu (6): vehicle body twist [omega; v]
X_JOINTS = 13  # q (nq) then qd (nq)
X_VEHICLE = X_JOINTS  # size of the vehicle's (and a free body's) state [p, Q, nu]
SL_P = slice(X_P, X_Q)  # x[SL_P]: p
SL_Q = slice(X_Q, X_NU)  # x[SL_Q]: Q
SL_NU = slice(X_NU, X_JOINTS)  # x[SL_NU]: nu


def sl_q(nq: int, start: int = 0, stop: int | None = None) -> slice:
    """x[sl_q(nq)]: the joint positions q (the joints start..stop of them, if given)."""
    return slice(X_JOINTS + start, X_JOINTS + (nq if stop is None else stop))


def sl_qd(nq: int) -> slice:
    """x[sl_qd(nq)]: the joint rates qd."""
    return slice(X_JOINTS + nq, X_JOINTS + 2 * nq)

# hydrodynamics of a body
HYDRO_PAPER, HYDRO_FOSSEN = 0, 1

# columns of KModel.joint_hw (one array, not eight: every array field of KModel costs each
# kernel call a reference count, measured +8 % on the paper system's forward dynamics)
JH_LO = 0  # rad or m, lower stop q_lo (-inf: none)
JH_UP = 1  # rad or m, upper stop q_up (+inf: none)
JH_K = 2  # N m/rad or N/m, stop stiffness k
JH_C = 3  # N m s/rad or N s/m, stop damping c (in contact only)
JH_B = 4  # N m s/rad or N s/m, viscous friction b on the joint rate
JH_TC = 5  # N m or N, Coulomb friction tau_c
JH_VS = 6  # rad/s or m/s, Coulomb smoothing velocity v_s
JH_ARM = 7  # kg m^2 or kg, armature (reflected rotor inertia)


class KModel(NamedTuple):
    """Kernel view of a model (body 0 the vehicle, bodies 1.. the links; joint j moves body j+1)."""

    arm_lo: np.ndarray  # (K,) int, first body of each arm
    arm_hi: np.ndarray  # (K,) int, one past the last body
    jtype: np.ndarray  # (nb,) int, 0 revolute / 1 prismatic (-1 for the vehicle)
    Etree: np.ndarray  # (nb,3,3) rotation (child-from-parent) of the joint's fixed part
    rtree: np.ndarray  # (nb,3) m, origin of the joint's fixed part in parent-frame coords
    XA: np.ndarray  # (K,6,6) motion transform vehicle frame -> attachment frame A_k
    oTA: np.ndarray  # (K,4,4) pose of A_k in the vehicle frame
    r_ee: np.ndarray  # (K,3) m, end effector in the last link frame
    I: np.ndarray  # (nb,6,6) inertia the accelerations see: wet (paper) or I_RB + M_A (Fossen)
    I_vp: np.ndarray  # (nb,6,6) inertia of the velocity product v x* (I_vp v): I (paper) or I_RB (Fossen)
    mass: np.ndarray  # (nb,) kg, dry mass m (gravity acts on it)
    m_f: np.ndarray  # (nb,) kg, displaced fluid mass rho V (buoyancy; paper: also added mass)
    r_g: np.ndarray  # (nb,3) m, CoG in the body frame
    r_b: np.ndarray  # (nb,3) m, CoB in the body frame
    d_lin: np.ndarray  # (nb,3,3) kg/s, paper: linear damping at the CoG (eq. 36b)
    D_ang: np.ndarray  # (nb,3,3) kg m^2/s, paper: angular damping (eq. 36a)
    hydro: np.ndarray  # (nb,) int, HYDRO_PAPER or HYDRO_FOSSEN
    M_A: np.ndarray  # (nb,6,6) Fossen added mass at the body origin, spatial order, body axes
    D_l: np.ndarray  # (nb,6,6) Fossen linear damping at the body origin, spatial order, body axes
    X_R: np.ndarray  # (nb,6,6) motion transform body -> Fossen reference frame R
    d_q: np.ndarray  # (nb,6) Fossen quadratic damping at R, spatial order [angular; linear]
    joint_hw: np.ndarray  # (nq,8) joint hardware of joint j (body j + 1), columns JH_* below
    gravity: float  # m/s^2
    fixed_base: bool
    any_fossen: bool  # some body has Fossen hydrodynamics
    joint_passive: bool  # some joint has a stop or friction (else tau_p is never computed)
    any_armature: bool  # some joint has armature


class KData(NamedTuple):
    """Kernel workspace (see ``model.Data`` for the meaning of each array)."""

    Xup: np.ndarray
    Rw: np.ndarray
    pw: np.ndarray
    v: np.ndarray
    c: np.ndarray
    fext: np.ndarray
    IA: np.ndarray
    pA: np.ndarray
    U: np.ndarray
    Dinv: np.ndarray
    u: np.ndarray
    a: np.ndarray
    f: np.ndarray
    Ma: np.ndarray
    b: np.ndarray
    wA: np.ndarray
    vA: np.ndarray
    aA: np.ndarray
    qdd: np.ndarray
    tau: np.ndarray
    tau_p: np.ndarray
    a0: np.ndarray
    w0: np.ndarray
    w_held: np.ndarray
    n_held: np.ndarray


# ----------------------------------------------------------------------------- packed model and workspace
# The kind of every KModel field, in field order: f1/f2/f3 a float64 array of that rank, i1
# an int64 vector, f a float, b a flag (``unpack_model`` rebuilds them in this order;
# ``pack_model`` refuses a model whose fields do not match it).
KMODEL_KINDS = ("i1", "i1", "i1", "f3", "f2", "f3", "f3", "f2", "f3", "f3", "f1", "f1", "f2", "f2", "f3", "f3",
                "i1", "f3", "f3", "f3", "f2", "f2", "f", "b", "b", "b", "b")


def _kind_of(v) -> str:
    if isinstance(v, (bool, np.bool_)):
        return "b"
    if isinstance(v, (float, np.floating)):
        return "f"
    a = np.asarray(v)
    return {np.dtype(np.int64): "i", np.dtype(np.float64): "f"}.get(a.dtype, "?") + str(a.ndim)


def pack_model(km: KModel) -> tuple[tuple[np.ndarray, np.ndarray, np.ndarray], KModel]:
    """((floats, ints, table), views): the fields of ``km`` copied into one float64 and one
    int64 buffer (flags as 0/1), the table (n_fields, 4) of each one's offset (into the
    buffer of its type) and shape, and ``km`` again with numpy views of the buffers."""
    kinds = tuple(_kind_of(v) for v in km)
    if kinds != KMODEL_KINDS:
        raise TypeError(f"KModel fields of kinds {kinds}, expected {KMODEL_KINDS}")
    table = np.ones((len(km), 4), dtype=np.int64)
    fb = np.zeros(max(1, sum(int(np.size(v)) for v, k in zip(km, kinds) if k[0] == "f")))
    ib = np.zeros(max(1, sum(int(np.size(v)) for v, k in zip(km, kinds) if k[0] in "ib")), dtype=np.int64)
    of = oi = 0
    fields = []
    for j, (v, k) in enumerate(zip(km, kinds)):
        a = np.asarray(v)
        buf, o = (fb, of) if k[0] == "f" else (ib, oi)
        table[j, 0] = o
        table[j, 1:1 + a.ndim] = a.shape
        buf[o:o + a.size] = a.ravel()
        if k in ("f", "b"):
            fields.append(v)
        else:
            fields.append(buf[o:o + a.size].reshape(a.shape))
        if k[0] == "f":
            of += a.size
        else:
            oi += a.size
    return (fb, ib, table), KModel(*fields)


def pack_data(kd: KData) -> tuple[tuple[np.ndarray, np.ndarray], KData]:
    """((buffer, table), views): every array of ``kd`` copied into one float64 buffer, the
    table (n_fields, 4) of each one's offset and shape (unused dimensions 1), and ``kd``
    again as numpy views of the buffer (the arrays ``Data`` holds)."""
    arrays = [np.ascontiguousarray(a, dtype=float) for a in kd]
    table = np.ones((len(arrays), 4), dtype=np.int64)
    buf = np.zeros(max(1, sum(a.size for a in arrays)))
    o = 0
    views = []
    for j, a in enumerate(arrays):
        if a.ndim > 3:
            raise ValueError(f"KData.{KData._fields[j]}: {a.ndim} dimensions, at most 3 are packed")
        table[j, 0] = o
        table[j, 1:1 + a.ndim] = a.shape
        v = buf[o:o + a.size].reshape(a.shape)
        v[...] = a
        views.append(v)
        o += a.size
    return (buf, table), KData(*views)


if HAVE_NUMBA:  # pragma: no branch
    from numba import carray, types
    from numba.extending import intrinsic

    @intrinsic
    def _address(typingctx, addr):
        """The integer ``addr`` as a void pointer (for ``carray``)."""
        def codegen(context, builder, sig, args):
            return builder.inttoptr(args[0], context.get_value_type(types.voidptr))
        return types.voidptr(addr), codegen

    @njit(inline="always")
    def _field1(p, table, j):
        return carray(_address(p + 8 * table[j, 0]), table[j, 1], dtype=np.float64)

    @njit(inline="always")
    def _field2(p, table, j):
        return carray(_address(p + 8 * table[j, 0]), (table[j, 1], table[j, 2]), dtype=np.float64)

    @njit(inline="always")
    def _field3(p, table, j):
        return carray(_address(p + 8 * table[j, 0]), (table[j, 1], table[j, 2], table[j, 3]), dtype=np.float64)

    @njit(inline="always")
    def _ifield1(p, table, j):
        return carray(_address(p + 8 * table[j, 0]), table[j, 1], dtype=np.int64)

    @njit(inline="always")
    def _base(buf):
        return buf.ctypes.data
else:  # plain Python: numpy views of the buffer
    def _field1(buf, table, j):
        return buf[table[j, 0]:table[j, 0] + table[j, 1]]

    def _field2(buf, table, j):
        return buf[table[j, 0]:table[j, 0] + table[j, 1] * table[j, 2]].reshape(table[j, 1], table[j, 2])

    def _field3(buf, table, j):
        n = table[j, 1] * table[j, 2] * table[j, 3]
        return buf[table[j, 0]:table[j, 0] + n].reshape(table[j, 1], table[j, 2], table[j, 3])

    _ifield1 = _field1

    def _base(buf):
        return buf


@njit
def unpack_model(mp) -> KModel:
    """The ``KModel`` over the packed model ``mp`` = (floats, ints, table) (``Model.packed``),
    fields in the order of KMODEL_KINDS (tests/test_layout.py checks it against ``pack_model``)."""
    fb, ib, t = mp
    pf, pi = _base(fb), _base(ib)
    return KModel(_ifield1(pi, t, 0), _ifield1(pi, t, 1), _ifield1(pi, t, 2), _field3(pf, t, 3), _field2(pf, t, 4),
                  _field3(pf, t, 5), _field3(pf, t, 6), _field2(pf, t, 7), _field3(pf, t, 8), _field3(pf, t, 9),
                  _field1(pf, t, 10), _field1(pf, t, 11), _field2(pf, t, 12), _field2(pf, t, 13), _field3(pf, t, 14),
                  _field3(pf, t, 15), _ifield1(pi, t, 16), _field3(pf, t, 17), _field3(pf, t, 18), _field3(pf, t, 19),
                  _field2(pf, t, 20), _field2(pf, t, 21), fb[t[22, 0]], ib[t[23, 0]] != 0, ib[t[24, 0]] != 0,
                  ib[t[25, 0]] != 0, ib[t[26, 0]] != 0)


@njit
def unpack_data(dp) -> KData:
    """The ``KData`` over the packed workspace ``dp`` = (buffer, table) (``Data.kernel``).
    The fields' ranks are KData's, in its order: ``pack_data``'s table gives the rest
    (tests/test_layout.py checks the two against each other)."""
    buf, t = dp
    p = _base(buf)
    return KData(_field3(p, t, 0), _field3(p, t, 1), _field2(p, t, 2), _field2(p, t, 3), _field2(p, t, 4),
                 _field2(p, t, 5), _field3(p, t, 6), _field2(p, t, 7), _field2(p, t, 8), _field1(p, t, 9),
                 _field1(p, t, 10), _field2(p, t, 11), _field2(p, t, 12), _field3(p, t, 13), _field2(p, t, 14),
                 _field2(p, t, 15), _field2(p, t, 16), _field2(p, t, 17), _field1(p, t, 18), _field1(p, t, 19),
                 _field1(p, t, 20), _field1(p, t, 21), _field1(p, t, 22), _field2(p, t, 23), _field1(p, t, 24))


# ----------------------------------------------------------------------------- address tables
# A unit's own arrays (state, inputs that may be views of an FMU's buffer, port inputs,
# memo) reach its kernels as one int64 table of (data address, shape) rows, one per
# array, and become arrays over that memory inside compiled code (``table_field*``): one
# argument instead of some twenty, each of which numba's dispatcher would type and unbox
# (measured: an arm unit's evaluation 4.9 -> 3.0 us). The table is only valid while the
# arrays it points at are alive and not rebound: the unit keeps them and rebuilds it when
# one is set (``units.ArmUnit``).


def address_table(arrays) -> np.ndarray:
    """(n, 4) int64: each C-contiguous float64 array's data address and shape (unused dims 1)."""
    t = np.ones((len(arrays), 4), dtype=np.int64)
    for j, a in enumerate(arrays):
        if not (isinstance(a, np.ndarray) and a.dtype == np.float64 and a.flags.c_contiguous and a.ndim <= 3):
            raise ValueError(f"address_table: array {j} is not a C-contiguous float64 array of at most 3 dimensions")
        t[j, 0] = a.ctypes.data
        t[j, 1:1 + a.ndim] = a.shape
    return t


if HAVE_NUMBA:  # pragma: no branch
    @njit(inline="always")
    def table_field1(t, j):
        return carray(_address(t[j, 0]), t[j, 1], dtype=np.float64)

    @njit(inline="always")
    def table_field2(t, j):
        return carray(_address(t[j, 0]), (t[j, 1], t[j, 2]), dtype=np.float64)

    @njit(inline="always")
    def table_field3(t, j):
        return carray(_address(t[j, 0]), (t[j, 1], t[j, 2], t[j, 3]), dtype=np.float64)
else:  # plain Python: numpy arrays over the same memory
    import ctypes

    def _over(t, j, shape):
        n = int(np.prod(shape))
        return np.ctypeslib.as_array((ctypes.c_double * n).from_address(int(t[j, 0]))).reshape(shape)

    def table_field1(t, j):
        return _over(t, j, (int(t[j, 1]),))

    def table_field2(t, j):
        return _over(t, j, (int(t[j, 1]), int(t[j, 2])))

    def table_field3(t, j):
        return _over(t, j, (int(t[j, 1]), int(t[j, 2]), int(t[j, 3])))
