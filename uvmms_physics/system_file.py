"""System description files (YAML) -> validated, typed specification.

The format is documented in ``docs/system-file.md``; ``systems/paper_uvmms.yaml`` is the
paper's system. Every problem found is reported with the file, the field path and what
was expected, all at once, as a :class:`SystemFileError`.
"""
from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

# readers of a body's hydrodynamics block and shape, of thrusters by position; unit mistakes
from . import hydro_block, plausibility, shapes, thruster_layout
from .link_contacts import read_arm_contacts
from .system_spec import (ArmSpec, BodySpec, Environment, FossenHydro, JointSpec,  # noqa: F401  (re-exported)
                          SystemFileError, SystemSpec, VehicleSpec)

FORMAT = "uvmms-system/1"


# numbers: plain YAML numbers, or small expressions such as "pi/2" (expressions.py)
from .expressions import eval_expr as _eval_expr  # noqa: E402


def _short(obj: Any, limit: int = 80) -> str:
    """``repr`` of a (possibly huge or deeply nested) value from the file, cut to ``limit``
    characters; bounded work whatever the value."""
    import reprlib

    r = reprlib.Repr()
    r.maxlevel, r.maxlist, r.maxdict, r.maxstring, r.maxother = 3, 6, 4, 60, 60
    text = r.repr(obj)
    return text if len(text) <= limit else text[:limit - 3] + "..."


# Largest magnitude accepted for any number (SI units): far beyond any physical parameter of
# a vehicle or arm, and small enough that products of a few (m g r, I w^2) stay finite.
MAX_MAGNITUDE = 1e12
# An inertia whose smallest principal moment is below this fraction of the largest is singular
# (eigvalsh of a rotated (0, s, s) returns anything within ~1e-16 s of zero, either sign); a
# thin rod of any physical material is far above it (1 mm radius, 1 m long: ~1e-5).
SINGULAR_RTOL = 1e-12


class FieldReader:
    """Collects problems while reading nested mappings; field paths like ``a.b[2].c``.
    Shared by the system-file and scenario-file readers."""

    def __init__(self, source: str):
        self.source = source
        self.problems: list[tuple[str, str]] = []

    def bad(self, path: str, msg: str) -> None:
        if any(p == path for p, _ in self.problems):
            return  # one problem per field: a missing key is not also "not a number"
        self.problems.append((path, msg))

    def mapping(self, obj: Any, path: str, required=(), optional=()) -> dict | None:
        required, optional = set(required), set(optional)
        if not isinstance(obj, dict):
            self.bad(path, f"expected a mapping with keys {sorted(required | optional)}, got {type(obj).__name__}")
            return None
        for key in obj:
            if key not in required and key not in optional:
                self.bad(f"{path}.{key}" if path else str(key),
                         f"unknown key; expected one of {sorted(required | optional)}")
        for key in sorted(required):
            if key not in obj:
                self.bad(f"{path}.{key}" if path else key, "missing required key")
        return obj

    def number(self, obj: Any, path: str, *, positive=False, nonneg=False, default=None) -> float:
        if obj is None and default is not None:
            return default
        val: float | None = None
        if isinstance(obj, bool):
            val = None
        elif isinstance(obj, (int, float)):
            try:
                val = float(obj)
            except OverflowError:  # an integer beyond the float range
                val = math.inf
        elif isinstance(obj, str):
            try:
                val = _eval_expr(obj)
            except (ValueError, SyntaxError, ZeroDivisionError, OverflowError, RecursionError, MemoryError):
                val = None
        if val is None:
            self.bad(path, f"expected a number (or an expression like 'pi/2'), got {_short(obj)}")
            return math.nan
        if not math.isfinite(val):
            self.bad(path, f"expected a finite number, got {val!r}")
        elif abs(val) > MAX_MAGNITUDE:
            self.bad(path, f"expected a number of magnitude at most {MAX_MAGNITUDE:g} (SI units), got {val!r}")
            val = math.nan
        elif positive and val <= 0:
            self.bad(path, f"expected a positive number, got {val!r}")
        elif nonneg and val < 0:
            self.bad(path, f"expected a non-negative number, got {val!r}")
        return val

    def vector(self, obj: Any, path: str, n: int, default=None, **number_kw) -> np.ndarray:
        if obj is None and default is not None:
            return np.array(default, dtype=float)
        if not isinstance(obj, (list, tuple)) or len(obj) != n:
            shape = f"a list of {len(obj)}" if isinstance(obj, (list, tuple)) else _short(obj)
            self.bad(path, f"expected a list of {n} numbers, got {shape}")
            return np.full(n, np.nan)
        return np.array([self.number(x, f"{path}[{i}]", **number_kw) for i, x in enumerate(obj)])

    def matrix3(self, obj: Any, path: str, *, kind: str, default=None) -> np.ndarray:
        """3x3 from a nested list, or a list of 3 (diagonal). ``kind`` is
        'inertia' (symmetric positive definite), 'psd' (symmetric positive semi-definite)
        or 'damping' (symmetric part positive semi-definite)."""
        if obj is None and default is not None:
            return np.array(default, dtype=float)
        if isinstance(obj, (list, tuple)) and len(obj) == 3 and all(not isinstance(x, (list, tuple)) for x in obj):
            M = np.diag(self.vector(obj, path, 3))
        elif isinstance(obj, (list, tuple)) and len(obj) == 3 and all(isinstance(x, (list, tuple)) and len(x) == 3 for x in obj):
            M = np.array([[self.number(x, f"{path}[{i}][{j}]") for j, x in enumerate(row)] for i, row in enumerate(obj)])
        else:
            self.bad(path, f"expected a 3x3 matrix (nested lists) or a list of 3 diagonal values, got {_short(obj)}")
            return np.full((3, 3), np.nan)
        if not np.all(np.isfinite(M)):
            return M
        if kind in ("inertia", "psd") and not np.allclose(M, M.T, rtol=0, atol=1e-12 * max(1.0, np.abs(M).max())):
            self.bad(path, "expected a symmetric matrix")
            return M
        eig = np.linalg.eigvalsh(0.5 * (M + M.T))
        tol = 1e-12 * max(1.0, np.abs(M).max())
        if kind == "inertia":
            if eig.min() <= SINGULAR_RTOL * eig.max():
                zero = (f" (the smallest is below {SINGULAR_RTOL:g} of the largest: a singular inertia)"
                        if eig.min() > 0 else "")
                self.bad(path, f"expected a positive-definite inertia, eigenvalues {eig.tolist()}{zero}")
            elif eig[0] + eig[1] < eig[2] * (1 - 1e-9):
                # triangle inequality of principal moments of a physical body
                self.bad(path, f"principal moments {eig.tolist()} violate the triangle inequality (not a physical body)")
        elif eig.min() < -tol:
            what = "positive semi-definite" if kind == "psd" else "dissipative (symmetric part positive semi-definite)"
            self.bad(path, f"expected a {what} matrix, eigenvalues {eig.tolist()}")
        return M


_BODY_REQUIRED = {"mass", "inertia", "center_of_gravity", "volume"}
_BODY_OPTIONAL = {"center_of_buoyancy", "added_inertia", "linear_damping", "angular_damping",
                  "hydrodynamics", "shape"}
_PAPER_HYDRO = ("added_inertia", "linear_damping", "angular_damping")  # the paper's model only
_ZERO3 = np.zeros((3, 3))
SHAPE_VOLUME_RTOL = 1e-3  # a stated volume must match the shape's to 0.1 % (rounding, not a different body)


def _fossen_terms(rd: FieldReader, m: dict, path: str, rho: float):
    """(FossenHydro or None, ShapeHydro or None) of a body mapping: from its ``shape``, or
    its ``hydrodynamics`` block; None, None for the paper's model."""
    hydro = shape = None
    if "shape" in m:
        shape = shapes.read_shape(rd, m["shape"], f"{path}.shape", rho)
        if "hydrodynamics" in m:
            rd.bad(f"{path}.hydrodynamics", "a body with a shape gets Fossen's coefficients from it; "
                                            "give either shape or hydrodynamics, not both")
        if shape is not None:
            hydro = FossenHydro(added_mass=shape.added_mass, linear_damping=np.zeros((6, 6)),
                                quadratic_damping=shape.quadratic_damping, reference_point=shape.center,
                                reference_rpy=shape.rpy)
    elif "hydrodynamics" in m:
        kw = hydro_block.read_block(rd, m["hydrodynamics"], f"{path}.hydrodynamics")
        hydro = None if kw is None else FossenHydro(**kw)
    if "shape" in m or hydro is not None:
        for key in _PAPER_HYDRO:
            if key in m:
                rd.bad(f"{path}.{key}", "a coefficient of the paper's model on a body with Fossen's model "
                                        "(shape, or hydrodynamics with model: fossen); the two are never mixed: "
                                        "remove it, or put its Fossen equivalent under hydrodynamics")
    return hydro, shape


def _volume(rd: FieldReader, m: dict, path: str, shape) -> float:
    """The body's volume: given, or the shape's; if both, they must agree."""
    if "shape" in m and "volume" not in m:
        return shape.volume if shape is not None else math.nan  # the shape's problems are reported
    volume = rd.number(m.get("volume"), f"{path}.volume", nonneg=True)
    if shape is not None and math.isfinite(volume) and abs(volume - shape.volume) > SHAPE_VOLUME_RTOL * shape.volume:
        rd.bad(f"{path}.volume", f"{volume:g} m^3 disagrees with the shape's volume {shape.volume:.6g} m^3 "
                                 f"(tolerance {SHAPE_VOLUME_RTOL:.1%}); leave volume out to use the shape's, "
                                 "or check the units (m^3, m)")
    return volume


def _body(rd: FieldReader, obj: Any, path: str, rho: float) -> BodySpec | None:
    shaped = isinstance(obj, dict) and "shape" in obj
    m = rd.mapping(obj, path, _BODY_REQUIRED - ({"volume"} if shaped else set()), _BODY_OPTIONAL | {"volume"})
    if m is None:
        return None
    com = rd.vector(m.get("center_of_gravity"), f"{path}.center_of_gravity", 3)
    hydro, shape = _fossen_terms(rd, m, path, rho)

    def paper_term(key, kind):  # zero for a Fossen body (never mixed)
        return _ZERO3 if hydro is not None else rd.matrix3(m.get(key), f"{path}.{key}", kind=kind, default=_ZERO3)

    return BodySpec(
        mass=rd.number(m.get("mass"), f"{path}.mass", positive=True),
        inertia=rd.matrix3(m.get("inertia"), f"{path}.inertia", kind="inertia"),
        center_of_gravity=com,
        volume=_volume(rd, m, path, shape),
        center_of_buoyancy=rd.vector(m.get("center_of_buoyancy"), f"{path}.center_of_buoyancy", 3,
                                     default=shape.center if shape is not None else com),
        added_inertia=paper_term("added_inertia", "psd"),
        linear_damping=paper_term("linear_damping", "damping"),
        angular_damping=paper_term("angular_damping", "damping"),
        hydrodynamics=hydro,
    )


def _joint_hardware(rd: FieldReader, jm: dict, jp: str) -> dict:
    """The optional ``limits``, ``friction`` and ``armature`` of a joint as JointSpec keywords
    (absent: the paper's ideal joint)."""
    out: dict = {}
    if jm.get("limits") is not None:
        lm = rd.mapping(jm["limits"], f"{jp}.limits", {"stiffness"}, {"lower", "upper", "damping"})
        if lm is not None:
            lo = rd.number(lm.get("lower"), f"{jp}.limits.lower", default=-math.inf)
            up = rd.number(lm.get("upper"), f"{jp}.limits.upper", default=math.inf)
            if "lower" not in lm and "upper" not in lm:
                rd.bad(f"{jp}.limits", "expected lower, upper or both (rad or m): a stop needs a position")
            elif lo >= up:
                rd.bad(f"{jp}.limits", f"expected lower < upper, got lower {lo!r}, upper {up!r}")
            out.update(lower=lo, upper=up,
                       stop_stiffness=rd.number(lm.get("stiffness"), f"{jp}.limits.stiffness", positive=True),
                       stop_damping=rd.number(lm.get("damping"), f"{jp}.limits.damping", nonneg=True, default=0.0))
    if jm.get("friction") is not None:
        fm = rd.mapping(jm["friction"], f"{jp}.friction", set(), {"viscous", "coulomb", "smoothing_velocity"})
        if fm is not None:
            tc = rd.number(fm.get("coulomb"), f"{jp}.friction.coulomb", nonneg=True, default=0.0)
            if tc > 0 and "smoothing_velocity" not in fm:
                rd.bad(f"{jp}.friction.smoothing_velocity", "missing: Coulomb friction needs its smoothing "
                                                           "velocity v_s > 0 (tau_c tanh(qd / v_s)), rad/s or m/s")
            out.update(viscous=rd.number(fm.get("viscous"), f"{jp}.friction.viscous", nonneg=True, default=0.0),
                       coulomb=tc,
                       smoothing_velocity=rd.number(fm.get("smoothing_velocity"), f"{jp}.friction.smoothing_velocity",
                                                    positive=True, default=0.0))
    if jm.get("armature") is not None:
        out["armature"] = rd.number(jm["armature"], f"{jp}.armature", nonneg=True)
    return out


def joint_hardware_to_dict(j: JointSpec) -> dict:
    """The non-default ``limits``, ``friction`` and ``armature`` keys of a joint (file format)."""
    out: dict = {}
    if j.has_limits:
        lim = out["limits"] = {"stiffness": j.stop_stiffness, "damping": j.stop_damping}
        lim.update({key: val for key, val in (("lower", j.lower), ("upper", j.upper)) if math.isfinite(val)})
    if j.has_friction:
        fr = out["friction"] = {"viscous": j.viscous, "coulomb": j.coulomb}
        if j.smoothing_velocity > 0:
            fr["smoothing_velocity"] = j.smoothing_velocity
    if j.armature != 0.0:
        out["armature"] = j.armature
    return out


def parse_system(data: Any, source: str = "<system>") -> SystemSpec:
    """Validate a system description already loaded from YAML (a mapping)."""
    rd = FieldReader(source)
    top = rd.mapping(data, "", {"format", "vehicle"},
                     {"name", "description", "environment", "manipulators", "definitions", "accept_warnings"})
    if top is None:
        raise SystemFileError(source, rd.problems)
    if "format" in top and top["format"] != FORMAT:
        rd.bad("format", f"expected {FORMAT!r}, got {top['format']!r}")

    env_obj = top.get("environment")
    env_obj = {} if env_obj is None else env_obj
    env_m = rd.mapping(env_obj, "environment", set(), {"gravity", "fluid_density", "fluid_velocity", "fluid_acceleration"}) or {}
    env = Environment(
        gravity=rd.number(env_m.get("gravity"), "environment.gravity", nonneg=True, default=9.81),
        fluid_density=rd.number(env_m.get("fluid_density"), "environment.fluid_density", nonneg=True, default=1000.0),
        fluid_velocity=rd.vector(env_m.get("fluid_velocity"), "environment.fluid_velocity", 3, default=[0, 0, 0]),
        fluid_acceleration=rd.vector(env_m.get("fluid_acceleration"), "environment.fluid_acceleration", 3, default=[0, 0, 0]),
    )

    vehicle = None
    veh = rd.mapping(top.get("vehicle"), "vehicle", {"body"}, {"fixed", "thrusters", "geometry"})
    if veh is not None:
        body = _body(rd, veh.get("body"), "vehicle.body", env.fluid_density)
        fixed = veh.get("fixed", False)
        if not isinstance(fixed, bool):
            rd.bad("vehicle.fixed", f"expected true or false, got {fixed!r}")
            fixed = False
        T = np.zeros((6, 0))
        tmin = tmax = np.zeros(0)
        thr = veh.get("thrusters")
        if isinstance(thr, list):  # per thruster: position and direction (thruster_layout.py)
            T, tmin, tmax = thruster_layout.read_thruster_list(rd, thr, "vehicle.thrusters")
        elif thr is not None:
            tm = rd.mapping(thr, "vehicle.thrusters", {"configuration"}, {"min_force", "max_force"})
            if tm is not None:
                rows = tm.get("configuration")
                if (not isinstance(rows, list) or len(rows) != 6 or not all(isinstance(r, list) for r in rows)
                        or len({len(r) for r in rows}) != 1 or len(rows[0]) == 0):
                    got = (f"{len(rows)} rows of lengths {[len(r) if isinstance(r, list) else r for r in rows]}"
                           if isinstance(rows, list) else repr(rows))
                    rd.bad("vehicle.thrusters.configuration",
                           "expected 6 rows (Fx, Fy, Fz, Mx, My, Mz) of equal length, one column per thruster, "
                           f"got {got}")
                else:
                    T = np.array([[rd.number(x, f"vehicle.thrusters.configuration[{i}][{j}]") for j, x in enumerate(r)]
                                  for i, r in enumerate(rows)])
                    n = T.shape[1]
                    def lim(key, sign):
                        v = tm.get(key)
                        if v is None:
                            return np.full(n, sign * math.inf)
                        if isinstance(v, list):
                            return rd.vector(v, f"vehicle.thrusters.{key}", n)
                        return np.full(n, rd.number(v, f"vehicle.thrusters.{key}"))
                    tmin, tmax = lim("min_force", -1.0), lim("max_force", 1.0)
                    if np.any(tmin > tmax):
                        which = [int(i) + 1 for i in np.flatnonzero(tmin > tmax)]
                        rd.bad("vehicle.thrusters", f"min_force must not exceed max_force (thrusters {which}, counted from 1)")
        if body is not None:
            geometry = None
            if veh.get("geometry") is not None:  # the hull's box, for viewers only
                gm = rd.mapping(veh["geometry"], "vehicle.geometry", {"size"}, {"center"})
                if gm is not None and "size" in gm:
                    geometry = (rd.vector(gm["size"], "vehicle.geometry.size", 3, positive=True),
                                rd.vector(gm.get("center"), "vehicle.geometry.center", 3, default=[0, 0, 0]))
            vehicle = VehicleSpec(body=body, fixed=fixed, thruster_matrix=T, thruster_min=tmin, thruster_max=tmax,
                                  geometry=geometry)

    arms: list[ArmSpec] = []
    mans = top.get("manipulators")
    mans = [] if mans is None else mans
    if not isinstance(mans, list):
        rd.bad("manipulators", f"expected a list of manipulators, got {type(mans).__name__}")
        mans = []
    names = set()
    for k, arm_obj in enumerate(mans):
        p = f"manipulators[{k}]"
        if isinstance(arm_obj, dict) and "urdf" in arm_obj:  # an arm read from URDF (docs/urdf.md)
            from .urdf.system_key import expand_urdf_arm
            arm_obj = expand_urdf_arm(rd, arm_obj, p, source, env.fluid_density)
            if arm_obj is None:
                continue
        am = rd.mapping(arm_obj, p, {"joints", "end_effector"}, {"name", "attachment", "contacts"})
        if am is None:
            continue
        name = am.get("name", f"arm{k + 1}")
        if not isinstance(name, str) or not name.isidentifier():
            rd.bad(f"{p}.name", f"expected an identifier-like name, got {name!r}")
        elif name.lower() in names:
            rd.bad(f"{p}.name", f"duplicate manipulator name {name!r} (names are compared ignoring case: "
                                "they name files)")
        else:
            clash = _unit_name_clash(name, [a.name for a in arms])
            if clash:
                rd.bad(f"{p}.name", clash)
        names.add(str(name).lower())
        att = am.get("attachment")
        att = rd.mapping({} if att is None else att, f"{p}.attachment", set(), {"position", "rpy"}) or {}
        pos = rd.vector(att.get("position"), f"{p}.attachment.position", 3, default=[0, 0, 0])
        rpy = rd.vector(att.get("rpy"), f"{p}.attachment.rpy", 3, default=[0, 0, 0])
        jobjs = am.get("joints")
        joints: list[JointSpec] = []
        if not isinstance(jobjs, list) or len(jobjs) == 0:
            rd.bad(f"{p}.joints", "expected a non-empty list of joints (an arm needs at least one link)")
            jobjs = []
        for j, jo in enumerate(jobjs):
            jp = f"{p}.joints[{j}]"
            jm = rd.mapping(jo, jp, {"type", "link"}, {"dh", "effort_limit", "limits", "friction", "armature"})
            if jm is None:
                continue
            jt = jm.get("type")
            if jt not in ("revolute", "prismatic"):
                rd.bad(f"{jp}.type", f"unknown joint type {jt!r}; expected 'revolute' or 'prismatic'")
            dh = jm.get("dh")
            dh = rd.mapping({} if dh is None else dh, f"{jp}.dh", set(), {"alpha", "a", "theta", "d"}) or {}
            link = _body(rd, jm.get("link"), f"{jp}.link", env.fluid_density)
            eff = rd.number(jm.get("effort_limit"), f"{jp}.effort_limit", positive=True, default=math.inf)
            hw = _joint_hardware(rd, jm, jp)
            if link is not None:
                joints.append(JointSpec(
                    type=jt, link=link, effort_limit=eff, **hw,
                    alpha=rd.number(dh.get("alpha", 0.0), f"{jp}.dh.alpha"),
                    a=rd.number(dh.get("a", 0.0), f"{jp}.dh.a"),
                    theta=rd.number(dh.get("theta", 0.0), f"{jp}.dh.theta"),
                    d=rd.number(dh.get("d", 0.0), f"{jp}.dh.d"),
                ))
        ee = rd.vector(am.get("end_effector"), f"{p}.end_effector", 3)
        contacts = None  # contact spheres on the links (link_contacts.py)
        if am.get("contacts") is not None and len(joints) == len(jobjs):
            contacts = read_arm_contacts(rd, am["contacts"], f"{p}.contacts", [
                jo["link"].get("shape") if isinstance(jo["link"], dict) and isinstance(jo["link"].get("shape"), dict)
                and not any(f.startswith(f"{p}.joints[{j}].link.shape") for f, _ in rd.problems) else None
                for j, jo in enumerate(jobjs)])
        arms.append(ArmSpec(name=str(name), attachment_position=pos, attachment_rpy=rpy,
                            joints=tuple(joints), end_effector=ee, contacts=contacts))

    accepted = top.get("accept_warnings", [])
    if not isinstance(accepted, list) or not all(isinstance(x, str) for x in accepted):
        rd.bad("accept_warnings", f"expected a list of field names (e.g. vehicle.body.volume), got {_short(accepted)}")
        accepted = []
    name = top.get("name", Path(source).stem)
    if rd.problems or vehicle is None:
        raise SystemFileError(source, rd.problems or [("vehicle", "missing")])
    return SystemSpec(name=str(name), source=source, environment=env, vehicle=vehicle, arms=tuple(arms),
                      accept_warnings=tuple(accepted))


from .yaml_file import read_yaml_file  # noqa: E402  (bounded reading, shared with scenario files)


# Units of a run besides the arms (the vehicle FMU, and the controller units a scenario adds);
# an arm's joint controller is "<arm>_controller".
RESERVED_UNIT_NAMES = ("vehicle", "references", "vehicle_controller")


def _unit_name_clash(name: str, earlier: list[str]) -> str | None:
    """Why an arm name would give two units of a run the same name (or file name), if it does."""
    low = name.lower()
    if low in RESERVED_UNIT_NAMES:
        return f"{name!r} is the name of another unit of a run; choose a name other than {list(RESERVED_UNIT_NAMES)}"
    for other in earlier:
        if low == f"{other}_controller".lower() or f"{low}_controller" == other.lower():
            return (f"{name!r} and arm {other!r} collide: the joint controller of an arm is named "
                    "'<arm>_controller'")
    return None


def load_system_file(path: str | Path) -> SystemSpec:
    """Read and validate a system YAML file, refusing implausible values (unit mistakes,
    see :mod:`~uvmms_physics.plausibility`). Raises :class:`SystemFileError`."""
    from .plausibility_written import root_causes, written_findings

    data = read_yaml_file(path, SystemFileError)
    written = written_findings(data)  # unit mistakes in the fields as written, whether or not the file parses
    try:
        spec = parse_system(data, str(path))
    except SystemFileError as exc:  # every problem of the file in one pass
        seen = {f for f, _ in exc.problems}
        extra = [(f.field, f.message) for f in written if f.field not in seen]
        if extra:
            raise SystemFileError(str(path), list(exc.problems) + extra) from None
        raise
    errors = root_causes(written, [f for f in plausibility.findings(spec) if f.error])
    if errors:
        raise SystemFileError(spec.source, [(f.field, f.message) for f in errors])
    return spec


def spec_to_dict(spec: SystemSpec) -> dict:
    """The validated specification back in the system-file format (plain numbers, SI):
    ``parse_system(spec_to_dict(s))`` rebuilds the same system. Used to embed a system in
    FMUs and SSP packages."""
    def body(b: BodySpec) -> dict:
        out = {"mass": b.mass, "inertia": b.inertia.tolist(), "center_of_gravity": b.center_of_gravity.tolist(),
               "volume": b.volume, "center_of_buoyancy": b.center_of_buoyancy.tolist()}
        if b.hydrodynamics is not None:  # resolved (a shape already turned into coefficients)
            out["hydrodynamics"] = hydro_block.block_to_dict(b.hydrodynamics)
        else:
            out.update(added_inertia=b.added_inertia.tolist(), linear_damping=b.linear_damping.tolist(),
                       angular_damping=b.angular_damping.tolist())
        return out

    env = spec.environment
    veh = spec.vehicle
    out = {
        "format": FORMAT, "name": spec.name,
        "environment": {"gravity": env.gravity, "fluid_density": env.fluid_density,
                        "fluid_velocity": env.fluid_velocity.tolist(),
                        "fluid_acceleration": env.fluid_acceleration.tolist()},
        "vehicle": {"fixed": veh.fixed, "body": body(veh.body)},
        "manipulators": [],
    }
    if spec.accept_warnings:
        out["accept_warnings"] = list(spec.accept_warnings)
    if veh.geometry is not None:
        out["vehicle"]["geometry"] = {"size": veh.geometry[0].tolist(), "center": veh.geometry[1].tolist()}
    if veh.thruster_matrix.shape[1]:
        thr = out["vehicle"]["thrusters"] = {"configuration": veh.thruster_matrix.tolist()}
        if np.all(np.isfinite(veh.thruster_min)):
            thr["min_force"] = veh.thruster_min.tolist()
        if np.all(np.isfinite(veh.thruster_max)):
            thr["max_force"] = veh.thruster_max.tolist()
    for arm in spec.arms:
        joints = []
        for j in arm.joints:
            jd = {"type": j.type, "dh": {"alpha": j.alpha, "a": j.a, "theta": j.theta, "d": j.d}, "link": body(j.link)}
            if math.isfinite(j.effort_limit):
                jd["effort_limit"] = j.effort_limit
            jd.update(joint_hardware_to_dict(j))
            joints.append(jd)
        out["manipulators"].append({"name": arm.name, "attachment": {"position": arm.attachment_position.tolist(),
                                                                     "rpy": arm.attachment_rpy.tolist()},
                                    "joints": joints, "end_effector": arm.end_effector.tolist()})
        if arm.contacts is not None:
            out["manipulators"][-1]["contacts"] = arm.contacts.to_list()
    return out
