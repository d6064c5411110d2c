"""Every frame's geometry of a recorded run, from its signals and its system file.

The poses come from the physics package's forward kinematics
(``uvmms_physics.forward_kinematics``, eqs. 15, 18, 22-24), evaluated at each recorded row
with the recorded vehicle pose (``vehicle.p_1..3``, ``vehicle.roll/pitch/yaw``) and joint
positions (``<arm>.q_<j>``); nothing here re-derives a link pose. A payload's position
is drawn where it is free (``payload.p_1..3`` where ``payload.carried`` is 0; carried, it
is at the end effector). All points are in the NED world frame, m.
"""
from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from uvmms_control import signal_names as sn

BOX_MARGIN = 0.03  # m, the drawn hull reaches this far beyond the thrusters and the attachment points


class AnimationError(ValueError):
    """A run folder that cannot be animated (the message names the file and the field)."""


@dataclass(frozen=True)
class Run:
    """A recorded run: its folder, signals (columns, units, data) and metadata."""

    folder: Path
    columns: list
    units: list
    data: np.ndarray
    meta: dict
    system: Path
    notes: tuple = ()  # what was left out of the file (a torn last row)

    @property
    def name(self) -> str:
        """The scenario's name (its file's ``name:``), else the file's stem, else the folder's."""
        path = Path(str(self.meta.get("scenario", self.folder.name)))
        try:
            import yaml
            with open(path, encoding="utf-8") as fh:
                head = fh.read(1 << 16)
            for line in head.splitlines():  # the top-level name: key, without reading a whole (large) file
                if line.startswith("name:"):
                    name = yaml.safe_load(line).get("name")
                    if isinstance(name, str) and name:
                        return name
        except (OSError, ValueError, AttributeError, yaml.YAMLError):
            pass
        return path.stem


@dataclass(frozen=True)
class Outline:
    """The vehicle as drawn, in vehicle axes (m): a box and its thrusters."""

    box: np.ndarray  # (8,3) corners; bit 2, 1, 0 of the index: x, y, z at the high side
    thrusters: np.ndarray  # (m,3) each thruster's line of action, its point nearest O_0
    directions: np.ndarray  # (m,3) unit direction of positive thrust


BOX_EDGES = tuple((i, j) for i in range(8) for j in range(i + 1, 8) if bin(i ^ j).count("1") == 1)
# the six faces (x low/high, y low/high, z low/high), corners in order round each
BOX_FACES = ((0, 2, 3, 1), (4, 6, 7, 5), (0, 4, 5, 1), (2, 6, 7, 3), (0, 4, 6, 2), (1, 5, 7, 3))


@dataclass(frozen=True)
class Frames:
    """The geometry of every animated frame (n frames, K arms, m thrusters), world frame, m."""

    t: np.ndarray  # (n,) s
    vehicle_p: np.ndarray  # (n,3) O_0
    vehicle_R: np.ndarray  # (n,3,3) world-from-vehicle
    box: np.ndarray  # (n,8,3) hull corners (Outline.box order)
    thrusters: np.ndarray  # (n,m,3)
    thrust_dir: np.ndarray  # (n,m,3) unit, world axes
    thrust: np.ndarray | None  # (n,m) N, recorded thruster forces (vehicle.u_<j>), or None
    arms: tuple  # K arrays (n, L_k + 2, 3): attachment point A_k, link frame origins O_1..O_L, end effector
    p_ee: np.ndarray  # (n,K,3) end effectors
    p_ee_ref: np.ndarray  # (n,K,3) end effector at the recorded joint references (NaN: none recorded)
    p_ref: np.ndarray  # (n,3) vehicle position reference (NaN: none recorded)
    arm_names: tuple
    payload: np.ndarray | None = None  # (n,3) a free payload's position (NaN while carried), None: no payload

    def __len__(self) -> int:
        return len(self.t)

    def take(self, idx) -> "Frames":
        """The frames at the indices ``idx``."""
        sub = lambda a: None if a is None else a[idx]  # noqa: E731
        return Frames(t=self.t[idx], vehicle_p=self.vehicle_p[idx], vehicle_R=self.vehicle_R[idx],
                      box=self.box[idx], thrusters=self.thrusters[idx], thrust_dir=self.thrust_dir[idx],
                      thrust=sub(self.thrust), arms=tuple(a[idx] for a in self.arms), p_ee=self.p_ee[idx],
                      p_ee_ref=self.p_ee_ref[idx], p_ref=self.p_ref[idx], arm_names=self.arm_names,
                      payload=sub(self.payload))


def read_run(folder, system=None) -> Run:
    """The run folder's signals.csv and metadata.json; the system file is the one the
    metadata names (``system``), or ``system`` when given."""
    from ..compare import ResultsFileError, read_results

    folder = Path(folder)
    if not folder.is_dir():
        raise AnimationError(f"{folder}: not a run folder (expected a folder with signals.csv and metadata.json)")
    meta_path, csv_path = folder / "metadata.json", folder / "signals.csv"
    meta = {}
    if meta_path.is_file():
        try:
            meta = json.loads(meta_path.read_text())
        except (OSError, ValueError) as exc:
            raise AnimationError(f"{meta_path}: not readable JSON ({exc})") from None
        if not isinstance(meta, dict):
            raise AnimationError(f"{meta_path}: expected a JSON object (the run's metadata), got a JSON "
                                 f"{type(meta).__name__.replace('dict', 'object')}")
    elif system is None:
        raise AnimationError(f"{meta_path}: missing; it names the system file (or give --system)")
    if system is None:
        if not isinstance(meta.get("system"), str) or not meta["system"]:
            raise AnimationError(f"{meta_path}: field 'system': "
                                 + ("missing" if not meta.get("system") else f"{meta['system']!r} is not a path")
                                 + "; expected the path of the run's system file (or give --system)")
        system = meta["system"]
    system = Path(system)
    if not system.is_file():
        raise AnimationError(f"{meta_path}: field 'system': {system} does not exist (give --system)")
    if not csv_path.is_file():
        raise AnimationError(f"{csv_path}: missing")
    try:
        res = read_results(csv_path)  # a torn last row (a run killed while writing) is left out, with a note
    except ResultsFileError as exc:
        raise AnimationError(str(exc)) from None
    if len(res.data) == 0:
        raise AnimationError(f"{csv_path}: no rows after the names and units")
    return Run(folder=folder, columns=res.columns, units=res.units, data=res.data, meta=meta, system=system,
               notes=tuple(res.notes))


def vehicle_outline(model) -> Outline:
    """The hull box and the thrusters of the model's vehicle, vehicle axes.

    The system file gives each thruster as a column [f; m] of T (eq. 38): its direction d
    and the moment r x d of a unit force. The point of that line of action nearest O_0 is
    r = d x m / |d|^2 (the position along d is not in T). The box is the system file's
    ``vehicle.geometry`` (size and centre), or else spans those points and every arm's
    attachment point, BOX_MARGIN beyond."""
    T = model.thruster_matrix
    d, m = T[:3].T, T[3:].T
    n2 = np.einsum("ij,ij->i", d, d)
    ok = n2 > 0
    r = np.zeros_like(d)
    r[ok] = np.cross(d[ok], m[ok]) / n2[ok, None]
    u = np.zeros_like(d)
    u[ok] = d[ok] / np.sqrt(n2[ok])[:, None]
    geometry = model.spec.vehicle.geometry
    if geometry is not None:  # the system file's vehicle.geometry: the hull as it is
        size, center = geometry
        lo, hi = center - 0.5 * size, center + 0.5 * size
    else:  # fallback: a box around the thrusters and the attachment points
        pts = np.vstack([r, model.oTA[:, :3, 3], np.zeros((1, 3))])
        lo, hi = pts.min(0) - BOX_MARGIN, pts.max(0) + BOX_MARGIN
    box = np.array([[hi[a] if i & (4 >> a) else lo[a] for a in range(3)] for i in range(8)])
    return Outline(box=box, thrusters=r, directions=u)


def _column(run: Run, name: str, unit: str | None = None) -> np.ndarray:
    try:
        j = run.columns.index(name)
    except ValueError:
        raise AnimationError(f"{run.folder / 'signals.csv'}: no column {name!r}; expected the vehicle pose "
                             "(vehicle.p_1..3, vehicle.roll/pitch/yaw) and every joint (<arm>.q_<j>) of "
                             f"{run.system.name}") from None
    if unit is not None and run.units[j] != unit:
        raise AnimationError(f"{run.folder / 'signals.csv'}: column {name!r}: unit {run.units[j]!r}; expected {unit!r}")
    return run.data[:, j]


def _optional(run: Run, names) -> np.ndarray | None:
    if all(n in run.columns for n in names):
        return run.data[:, [run.columns.index(n) for n in names]]
    return None


def frame_rows(n_rows: int, max_frames: int | None) -> np.ndarray:
    """Indices of at most ``max_frames`` rows, evenly spread, first and last included."""
    if max_frames is None or n_rows <= max_frames:
        return np.arange(n_rows)
    return np.unique(np.round(np.linspace(0, n_rows - 1, max_frames)).astype(int))


@dataclass(frozen=True)
class _Recorded:
    """The signals the frames are drawn from, one row per recorded time."""

    t: np.ndarray  # (n,) s
    p: np.ndarray  # (n,3) m, vehicle position
    rpy: np.ndarray  # (n,3) rad, roll, pitch, yaw
    q: np.ndarray  # (n,nq) joint positions
    q_ref: np.ndarray  # (n,nq) joint references where recorded, else the joint positions
    has_ref: np.ndarray  # (K,) bool, the arm's joint references are recorded
    p_ref: np.ndarray  # (n,3) m, vehicle position reference (NaN: not recorded)
    thrust: np.ndarray | None  # (n,m) N
    payload: np.ndarray | None  # (n,3) m, free payload position (NaN while carried), None: not recorded


def _free_payload(run: Run) -> np.ndarray | None:
    """``payload.p_1..3`` where ``payload.carried`` is 0 (NaN where it is carried: it is at
    the end effector then), None without a recorded payload."""
    P = _optional(run, [f"payload.p_{i}" for i in (1, 2, 3)])
    carried = _optional(run, ["payload.carried"])
    if P is None or carried is None:
        return None
    return np.where(carried > 0.5, np.nan, P)


def _recorded(run: Run, model) -> _Recorded:
    n = len(run.data)
    p = np.stack([_column(run, f"vehicle.p_{i}", "m") for i in (1, 2, 3)], 1)
    rpy = np.stack([_column(run, f"vehicle.{a}", "rad") for a in ("roll", "pitch", "yaw")], 1)
    q = np.stack([_column(run, f"{arm.name}.q_{j}", "rad" if joint.type == "revolute" else "m")
                  for arm in model.spec.arms for j, joint in enumerate(arm.joints, 1)], 1)
    q_ref, has_ref = q.copy(), np.zeros(model.n_arms, bool)
    for k, arm in enumerate(model.spec.arms):
        r = _optional(run, [sn.column(sn.REFERENCES, sn.joint_reference(arm.name, j))
                            for j in range(1, len(arm.joints) + 1)])
        if r is not None:
            q_ref[:, model.arm_slice(k)], has_ref[k] = r, True
    p_ref = _optional(run, [sn.column(sn.REFERENCES, sn.vehicle_reference(a)) for a in "xyz"])
    thrust = _optional(run, [f"vehicle.u_{j}" for j in range(1, model.thruster_matrix.shape[1] + 1)])
    return _Recorded(t=run.data[:, 0], p=p, rpy=rpy, q=q, q_ref=q_ref, has_ref=has_ref,
                     p_ref=np.full((n, 3), np.nan) if p_ref is None else p_ref,
                     thrust=thrust if thrust is not None and thrust.shape[1] else None, payload=_free_payload(run))


def run_frames(run: Run, model=None) -> Frames:
    """The geometry of every recorded row of the run (``Frames.take`` picks some)."""
    import uvmms_physics as up
    from uvmms_physics import spatial

    if model is None:
        try:
            model = up.load_model(run.system)
        except up.SystemFileError as exc:
            raise AnimationError(str(exc)) from None
    rec = _recorded(run, model)
    n, p, has_ref = len(rec.t), rec.p, rec.has_ref
    data = up.create_data(model)
    K, nq = model.n_arms, model.nq
    z6, zq = np.zeros(6), np.zeros(nq)
    R0, p_ee, p_ee_ref = np.zeros((n, 3, 3)), np.zeros((n, K, 3)), np.full((n, K, 3), np.nan)
    arms = [np.zeros((n, int(model.arm_hi[k] - model.arm_lo[k]) + 2, 3)) for k in range(K)]
    for i in range(n):
        Q = spatial.quat_from_rpy(*rec.rpy[i])
        kin = up.forward_kinematics(model, data, p[i], Q, z6, rec.q[i], zq)
        R0[i] = kin.R[0]
        for k in range(K):
            lo, hi = int(model.arm_lo[k]), int(model.arm_hi[k])
            arms[k][i, 0] = kin.p[0] + kin.R[0] @ model.oTA[k, :3, 3]
            arms[k][i, 1:-1] = kin.p[lo:hi]
            arms[k][i, -1] = kin.p_ee[k]
        p_ee[i] = kin.p_ee
        if has_ref.any():
            p_ee_ref[i, has_ref] = up.forward_kinematics(model, data, p[i], Q, z6, rec.q_ref[i], zq).p_ee[has_ref]
    out = vehicle_outline(model)
    world = lambda pts: p[:, None, :] + np.einsum("nij,mj->nmi", R0, pts)  # noqa: E731
    return Frames(t=rec.t, vehicle_p=p, vehicle_R=R0, box=world(out.box), thrusters=world(out.thrusters),
                  thrust_dir=np.einsum("nij,mj->nmi", R0, out.directions), thrust=rec.thrust, arms=tuple(arms),
                  p_ee=p_ee, p_ee_ref=p_ee_ref, p_ref=rec.p_ref, arm_names=tuple(model.arm_names),
                  payload=rec.payload)
