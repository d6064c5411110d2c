"""Physical plausibility of a parsed system: the unit mistakes a well-formed file can still
hold (litres for m^3, grams for kg, millimetres for m, degrees for rad, added mass out of
proportion to the volume, a top-heavy vehicle).

Errors are values no real body has (a factor ~30 or more from any real one): the loader
refuses them. Warnings are unusual but possible: printed by ``uvmms validate``, silenced
per field by the system file's ``accept_warnings`` list. Thresholds and reasons are in
docs/system-file.md ("Plausibility checks").
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .hydro_block import DOF
from .system_spec import BodySpec, SystemFileError, SystemSpec

RHO_WATER = 1000.0  # kg/m^3, the reference for densities and sizes (not the file's fluid_density)
DENSITY_ERROR = (30.0, 30000.0)  # kg/m^3: litres give ~1, grams ~1e6; osmium is 22590
DENSITY_WARNING = (250.0, 8000.0)  # kg/m^3: foam ... steel
LENGTH_ERROR, LENGTH_WARNING = 10.0, 4.0  # times the vehicle size L (mm for m gives ~1000 L)
ANGLE_LIMIT = 2.0 * math.pi  # rad; |angle| beyond one turn is never needed (90 deg reads as 90 rad)
ADDED_MASS_ERROR, ADDED_MASS_WARNING = 100.0, 5.0  # translational M_A / (rho V); sphere 0.5, ROV ~0.5-2
NET_FORCE_WARNING = 0.25  # |B - W| / W of a free vehicle
COB_BELOW_COG = 1e-3  # m: a CoB lower than the CoG by more than this is reported (unstable)
TRIM_WARNING = math.radians(15.0)  # static tilt at rest beyond which the trim is reported
PAYLOAD_MASS_ERROR = 30.0  # payload mass / the vehicle's: a tool or sample in one hand is a fraction of it
PAYLOAD_EFFORT_ERROR = 30.0  # the payload's weight in water at the arm's reach / the joint's effort limit


@dataclass(frozen=True)
class Finding:
    field: str
    message: str
    error: bool  # False: a warning


def bodies(spec: SystemSpec) -> list[tuple[str, BodySpec]]:
    """(field path, body) of the vehicle and every link, in the model's body order."""
    out = [("vehicle.body", spec.vehicle.body)]
    for k, arm in enumerate(spec.arms):
        out += [(f"manipulators[{k}].joints[{j}].link", jt.link) for j, jt in enumerate(arm.joints)]
    return out


def vehicle_size(spec: SystemSpec) -> float:
    """L (m): the side of a cube of water as heavy as the vehicle (0.226 m for the paper's)."""
    return (spec.vehicle.body.mass / RHO_WATER) ** (1.0 / 3.0)


def _density(path: str, b: BodySpec) -> list[Finding]:
    if b.volume <= 0:
        return []
    rho_b = b.mass / b.volume
    if rho_b < DENSITY_ERROR[0]:
        return [Finding(f"{path}.volume", f"density mass/volume = {rho_b:.3g} kg/m^3 is {RHO_WATER / rho_b:.0f} "
                                          f"times less than water's: volume in litres? {b.volume:g} L is "
                                          f"{b.volume * 1e-3:g} m^3", True)]
    if rho_b > DENSITY_ERROR[1]:
        return [Finding(f"{path}.mass", f"density mass/volume = {rho_b:.3g} kg/m^3 is {rho_b / RHO_WATER:.0f} times "
                                        f"water's, denser than any metal: mass in grams? {b.mass:g} g is "
                                        f"{b.mass * 1e-3:g} kg (or the volume is too small)", True)]
    if not DENSITY_WARNING[0] <= rho_b <= DENSITY_WARNING[1]:
        return [Finding(f"{path}.volume", f"density mass/volume = {rho_b:.5g} kg/m^3 is far from water's "
                                          f"(outside {DENSITY_WARNING[0]:g}..{DENSITY_WARNING[1]:g}): check mass (kg) "
                                          "and volume (m^3)", False)]
    return []


def _length(field: str, value, L: float) -> list[Finding]:
    v = np.atleast_1d(np.asarray(value, dtype=float))
    x = float(v[np.argmax(np.abs(v))])
    ratio = abs(x) / L
    if ratio <= LENGTH_WARNING:
        return []
    err = ratio > LENGTH_ERROR
    return [Finding(field, f"{abs(x):g} m is {ratio:.0f} times the vehicle's size L = {L:.3g} m "
                           f"(limit {LENGTH_ERROR if err else LENGTH_WARNING:g} L): millimetres? {x:g} mm is "
                           f"{x * 1e-3:g} m", err)]


def _angle(field: str, value) -> list[Finding]:
    v = np.atleast_1d(np.asarray(value, dtype=float))
    x = float(v[np.argmax(np.abs(v))])
    if abs(x) <= ANGLE_LIMIT * (1 + 1e-12):
        return []
    return [Finding(field, f"{x:g} rad is more than one turn (2 pi): degrees? {x:g} deg is "
                           f"{math.radians(x):.6g} rad (or write e.g. pi/2)", True)]


def _added_mass(path: str, b: BodySpec, L: float) -> list[Finding]:
    h = b.hydrodynamics
    if h is None:
        return []
    field = f"{path}.hydrodynamics.added_mass"
    diag = np.diag(h.added_mass)
    if b.volume <= 0:
        if np.any(diag > 0):
            return [Finding(field, "added mass given but volume is 0: a body that displaces no fluid has none "
                                   "(and no buoyancy)", False)]
        return []
    m_f = RHO_WATER * b.volume
    out = []
    i = int(np.argmax(diag[:3]))
    ratio = diag[i] / m_f
    if ratio > ADDED_MASS_WARNING:
        err = ratio > ADDED_MASS_ERROR
        out.append(Finding(field, f"{DOF[i]} M_A = {diag[i]:g} kg is {ratio:.3g} times the displaced mass "
                                  f"rho V = {m_f:.4g} kg (a sphere has 0.5, an ROV frame about 0.5..2): "
                                  "grams, or a volume too small?", err))
    i = 3 + int(np.argmax(diag[3:]))
    k_a = math.sqrt(max(diag[i], 0.0) / m_f)  # radius of gyration of the added inertia (PSD: diag >= -tol)
    if k_a > LENGTH_WARNING * L:
        err = k_a > LENGTH_ERROR * L
        out.append(Finding(field, f"{DOF[i]} M_A = {diag[i]:g} kg m^2 is rho V k^2 with k = {k_a:.3g} m, "
                                  f"{k_a / L:.0f} times the vehicle's size L = {L:.3g} m: units (kg m^2)?", err))
    return out[:1]  # one finding per field


def findings(spec: SystemSpec, centres: tuple[np.ndarray, np.ndarray] | None = None) -> list[Finding]:
    """Every plausibility finding of ``spec``. ``centres`` = (r_G, r_B), the whole system's
    CoG and CoB at q = 0 in the vehicle frame (see hand_check), enables the stability check."""
    L = vehicle_size(spec)
    out: list[Finding] = []
    for path, b in bodies(spec):
        out += _density(path, b)
        out += _length(f"{path}.center_of_gravity", b.center_of_gravity, L)
        if not np.array_equal(b.center_of_buoyancy, b.center_of_gravity):  # not the default (reported once)
            out += _length(f"{path}.center_of_buoyancy", b.center_of_buoyancy, L)
        out += _added_mass(path, b, L)
        if b.hydrodynamics is not None:
            out += _length(f"{path}.hydrodynamics.reference_point", b.hydrodynamics.reference_point, L)
            out += _angle(f"{path}.hydrodynamics.reference_rpy", b.hydrodynamics.reference_rpy)
    for k, arm in enumerate(spec.arms):
        p = f"manipulators[{k}]"
        out += _length(f"{p}.attachment.position", arm.attachment_position, L)
        out += _angle(f"{p}.attachment.rpy", arm.attachment_rpy)
        out += _length(f"{p}.end_effector", arm.end_effector, L)
        for j, jt in enumerate(arm.joints):
            out += _length(f"{p}.joints[{j}].dh.a", jt.a, L) + _length(f"{p}.joints[{j}].dh.d", jt.d, L)
            out += _angle(f"{p}.joints[{j}].dh.alpha", jt.alpha) + _angle(f"{p}.joints[{j}].dh.theta", jt.theta)
            if jt.type == "revolute":  # a stop beyond one turn: degrees (a prismatic stop is a length)
                side, v = max((("lower", jt.lower), ("upper", jt.upper)),
                              key=lambda sv: abs(sv[1]) if math.isfinite(sv[1]) else -1.0)
                if math.isfinite(v):  # (one finding for the joint's stops: the one further out)
                    out += _angle(f"{p}.joints[{j}].limits.{side}", v)
    W = sum(b.mass for _, b in bodies(spec))
    B = sum(RHO_WATER * b.volume for _, b in bodies(spec))
    if not spec.vehicle.fixed and abs(B - W) > NET_FORCE_WARNING * W and not any(f.error for f in out):
        out.append(Finding("vehicle.body.volume", f"the system's buoyancy in water is {B / W:.0%} of its weight "
                                                  "(an ROV is trimmed near neutral): check the volumes (m^3)",
                           False))
    if centres is not None:
        r_G, r_B = centres
        below = float(r_B[2] - r_G[2])  # NED: z down
        BG = r_G - r_B
        tilt = math.acos(min(1.0, BG[2] / np.linalg.norm(BG))) if np.linalg.norm(BG) > 0 else 0.0
        if below > COB_BELOW_COG:
            out.append(Finding("vehicle.body.center_of_buoyancy",
                               f"the system's CoB is {below * 1e3:.3g} mm below its CoG at q = 0: the vehicle is "
                               "unstable in roll and pitch (it turns over)", False))
        elif tilt > TRIM_WARNING:
            horizontal = math.hypot(BG[0], BG[1])
            out.append(Finding("vehicle.body.center_of_buoyancy",
                               f"at rest (q = 0) the system tilts {math.degrees(tilt):.0f} deg: its CoG is "
                               f"{horizontal * 1e3:.3g} mm to the side of its CoB but only {BG[2] * 1e3:.3g} mm below "
                               "it (trim with buoyancy or ballast, or check the CoB)", False))
    return out


def reach(spec: SystemSpec, k: int, j: int = 0) -> float:
    """An upper bound (m) of the distance from joint ``j`` of arm ``k`` to its end effector:
    the DH lengths |a|, |d| of the joints after it and the end effector's offset (a
    prismatic joint's own travel not counted: its stop, when it has one)."""
    joints = spec.arms[k].joints
    r = float(np.linalg.norm(spec.arms[k].end_effector))
    for jt in joints[j + 1:]:
        r += abs(jt.a) + abs(jt.d)
        if jt.type == "prismatic" and math.isfinite(jt.upper):
            r += max(abs(jt.lower) if math.isfinite(jt.lower) else 0.0, abs(jt.upper))
    return r


def payload_findings(spec: SystemSpec, k: int, body: BodySpec, path: str = "payload.body") -> list[Finding]:
    """Errors of a payload ``body`` held by arm ``k``: a density no real body has, a mass
    more than PAYLOAD_MASS_ERROR times the vehicle's, or a weight in water that would need
    more than PAYLOAD_EFFORT_ERROR times a joint's effort limit in the arm's worst pose
    (the static torque at joint j is at most |W - B| times its reach; a prismatic joint
    carries |W - B| itself). At most one finding (the payload's mass is its field)."""
    out = [f for f in _density(path, body) if f.error]
    if out:
        return out[:1]
    m_v = spec.vehicle.body.mass
    if body.mass > PAYLOAD_MASS_ERROR * m_v:
        return [Finding(f"{path}.mass", f"{body.mass:g} kg is {body.mass / m_v:.0f} times the vehicle's mass "
                                        f"({m_v:g} kg; limit {PAYLOAD_MASS_ERROR:g} times): grams? "
                                        f"{body.mass:g} g is {body.mass * 1e-3:g} kg", True)]
    w = abs(body.mass - spec.environment.fluid_density * body.volume) * spec.environment.gravity  # N, in water
    for j, jt in enumerate(spec.arms[k].joints):
        if not math.isfinite(jt.effort_limit) or w == 0.0:
            continue
        need = w if jt.type == "prismatic" else w * reach(spec, k, j)
        if need > PAYLOAD_EFFORT_ERROR * jt.effort_limit:
            unit = "N" if jt.type == "prismatic" else "N m"
            return [Finding(f"{path}.mass", f"{body.mass:g} kg weighs {w:.4g} N in water: joint {j + 1} of arm "
                                            f"{spec.arms[k].name!r} would need up to {need:.4g} {unit}, "
                                            f"{need / jt.effort_limit:.0f} times its effort limit "
                                            f"{jt.effort_limit:g} {unit} (limit {PAYLOAD_EFFORT_ERROR:g} times)",
                            True)]
    return []


def raise_errors(spec: SystemSpec) -> None:
    """Raise a SystemFileError listing the plausibility errors of ``spec`` (if any)."""
    errors = [(f.field, f.message) for f in findings(spec) if f.error]
    if errors:
        raise SystemFileError(spec.source, errors)


def warnings(spec: SystemSpec, centres=None) -> tuple[list[Finding], list[Finding]]:
    """(shown, accepted): the warnings, split by the file's ``accept_warnings`` list."""
    ws = [f for f in findings(spec, centres) if not f.error]
    acc = set(spec.accept_warnings)
    return [w for w in ws if w.field not in acc], [w for w in ws if w.field in acc]
