"""A constant external wrench on the vehicle (a scenario's ``disturbance``): a force and a
moment, constant in the world frame or in the vehicle frame, applied at O_0. One
implementation for the disturbance FMU (``fmus/environment/disturbance.py``) and the
monolithic reference (``uvmms_control.sampled_controller``)."""
from __future__ import annotations

import dataclasses
import math

import numpy as np

from .spatial import quat_to_rot

FRAMES = ("world", "body")


class DisturbanceSpecError(ValueError):
    def __init__(self, problems: list[tuple[str, str]]):
        self.problems = problems
        super().__init__("; ".join(f"{f}: {m}" for f, m in problems))


@dataclasses.dataclass(frozen=True)
class DisturbanceSpec:
    """force (3,) N and moment (3,) N.m at O_0, constant in ``frame`` ("world": NED axes, so
    it turns with the vehicle as seen from the vehicle; "body": the vehicle's axes)."""

    force: tuple[float, float, float]
    moment: tuple[float, float, float]
    frame: str = "world"
    # open loop: (6,) per component (fx fy fz mx my mz) None (the constant above) or a
    # reference with value(t) and to_dict() (uvmms_control.references), held over each step
    profile: tuple | None = None

    def wrench_at(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        """(force (3,), moment (3,)) at time t: the constants, or the profile's values."""
        c = np.array([*self.force, *self.moment], dtype=float)
        if self.profile is not None:
            for i, r in enumerate(self.profile):
                if r is not None:
                    c[i] = r.value(t)
        return c[:3], c[3:]

    def to_dict(self) -> dict:
        out = {"force": list(self.force), "moment": list(self.moment), "frame": self.frame}
        if self.profile is not None:
            out["profile"] = [None if r is None else r.to_dict() for r in self.profile]
        return out


def parse_disturbance(raw, where: str = "disturbance", component=None) -> DisturbanceSpec:
    """A scenario's ``disturbance: {force: [fx, fy, fz], moment: [mx, my, mz], frame: world|body}``
    (force and moment default to zero, frame to world); DisturbanceSpecError listing every
    bad field. ``component(obj, field)``, when given, reads a component that is not a number
    (a reference shape: the open-loop input) and returns an object with ``value(t)``, or
    raises DisturbanceSpecError."""
    if not isinstance(raw, dict):
        raise DisturbanceSpecError([(where, f"expected a mapping with force, moment, frame; got {raw!r}")])
    probs = [(f"{where}.{k}", "unknown key; expected force, moment, frame") for k in raw
             if k not in ("force", "moment", "frame")]
    vec = {}
    profile: list = [None] * 6
    for j, (key, unit) in enumerate((("force", "N"), ("moment", "N.m"))):
        v = raw.get(key, [0.0, 0.0, 0.0])
        if component is not None and isinstance(v, list) and len(v) == 3 and any(isinstance(x, dict) for x in v):
            consts = []
            for i, x in enumerate(v):
                if isinstance(x, dict):
                    try:
                        profile[3 * j + i] = component(x, f"{where}.{key}[{i}]")
                    except DisturbanceSpecError as exc:
                        probs += exc.problems
                    consts.append(0.0)
                else:
                    try:
                        consts.append(float(x))
                    except (TypeError, ValueError):
                        consts.append(math.nan)
                    if not math.isfinite(consts[-1]) or isinstance(x, bool):
                        probs.append((f"{where}.{key}[{i}]", f"expected a finite number ({unit}) or a reference "
                                                             f"mapping (type: step, ramp, sine, ...), got {x!r}"))
            vec[key] = tuple(consts)
            continue
        try:
            a = np.asarray(v, dtype=float)
        except (TypeError, ValueError):
            a = None
        if a is None or a.shape != (3,) or not np.all(np.isfinite(a)):
            probs.append((f"{where}.{key}", f"expected 3 finite numbers ({unit}), got {v!r}"))
        else:
            vec[key] = tuple(float(x) for x in a)
    frame = raw.get("frame", "world")
    if frame not in FRAMES:
        probs.append((f"{where}.frame", f"expected one of {', '.join(FRAMES)}, got {frame!r}"))
    if probs:
        raise DisturbanceSpecError(probs)
    return DisturbanceSpec(vec["force"], vec["moment"], frame,
                           tuple(profile) if any(r is not None for r in profile) else None)


def body_wrench(force, moment, world: bool, Q, out=None) -> np.ndarray:
    """The disturbance as a wrench [n (N.m); f (N)] at O_0 in vehicle axes, (6,): with
    ``world`` the vectors are rotated into the vehicle axes, R(Q)^T (Q: vehicle attitude,
    unit quaternion w, x, y, z, body to world)."""
    out = np.empty(6) if out is None else out
    if world:
        Rt = quat_to_rot(np.asarray(Q, float)).T
        out[0:3] = Rt @ np.asarray(moment, float)
        out[3:6] = Rt @ np.asarray(force, float)
    else:
        out[0:3] = moment
        out[3:6] = force
    return out
