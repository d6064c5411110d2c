"""The scenario file's ``flow`` section -> :class:`~uvmms_environment.flow.FlowField`, every
problem reported with its field (``docs/environment.md``, "Scenario keys").

    flow:
      surface: 0.0              # z of the still-water level (m, world NED), default 0
      water_depth: 40.0         # m, or 'deep'
      stretching: wheeler       # or 'none' (cut-off at the still-water level)
      convective: true          # add (v . grad) v to the fluid acceleration
      parts:                    # summed
        - {type: uniform, current: {type: constant, velocity: [0.1, 0, 0]}}
        - {type: profile, depths: [0, 10, 40], velocity: [[0.3, 0], [0.2, 0], [0, 0]]}
        - {type: power_law, velocity: [0.3, 0.1], reference_depth: 0, exponent: 1/7}
        - {type: regular_wave, height: 1.0, period: 8.0, direction: 0, phase: 0}
        - {type: irregular_sea, spectrum: jonswap, significant_height: 1.5, peak_period: 8,
           gamma: 3.3, direction: pi/4, spreading: 2, components: 150, seed: 7}
"""
from __future__ import annotations

import math
from typing import Any

import numpy as np

from uvmms_physics.current import SEED_MAX, CurrentSpecError, make_current
from uvmms_physics.system_file import FieldReader

from . import waves as W
from .flow import FlowField
from .profiles import PowerLawProfile, TableProfile

__all__ = ["FlowSpecError", "make_flow", "PART_TYPES"]

PART_TYPES = ("uniform", "profile", "power_law", "regular_wave", "irregular_sea")
_KEYS = {"uniform": (("type", "current"), ()),
         "profile": (("type", "depths", "velocity"), ()),
         "power_law": (("type", "velocity"), ("reference_depth", "exponent")),
         "regular_wave": (("type", "height", "period"), ("direction", "phase")),
         "irregular_sea": (("type", "spectrum", "significant_height", "peak_period", "seed"),
                           ("gamma", "direction", "spreading", "components", "frequency_range"))}
BREAKING_STEEPNESS = 1.0 / 7.0  # H/L of the steepest regular wave (Michell 1893)
BREAKING_DEPTH_RATIO = 0.78  # H/h of a depth-limited breaker (McCowan 1894)
URSELL_MAX = 26.0  # H L^2 / h^3 above which linear theory does not hold (cnoidal waves; DNV-RP-C205 3.2.2)
SEA_STEEPNESS_MAX = 1.0 / 15.0  # 2 pi Hs / (g Tp^2) of the steepest sea state (DNV-RP-C205 3.5.5)
ENERGY_MIN = 0.9  # the fraction of a spectrum's energy a frequency_range must keep
COMPONENTS_MAX = 5000


class FlowSpecError(ValueError):
    """A malformed ``flow`` section; ``problems`` lists ``(field, message)``."""

    def __init__(self, problems: list[tuple[str, str]]):
        self.problems = problems
        super().__init__("; ".join(f"{f}: {m}" for f, m in problems))


def _integer(rd: FieldReader, obj, path: str, lo: int, hi: int, what: str) -> int | None:
    if isinstance(obj, bool) or not isinstance(obj, int) or not lo <= obj <= hi:
        rd.bad(path, f"expected {what}: an integer in [{lo}, {hi}], got {obj!r}")
        return None
    return int(obj)


def _wave_limits(rd: FieldReader, path: str, H: float, T: float, h: float, g: float, what: str) -> None:
    """Refuse a wave linear theory cannot describe: breaking (H/L > 1/7, H/h > 0.78) or, in
    shallow water, too long for the depth (Ursell number H L^2 / h^3 > 26)."""
    L = 2.0 * math.pi / float(W.wavenumber(np.array([2.0 * math.pi / T]), h, g)[0])
    if H / L > BREAKING_STEEPNESS:
        rd.bad(path, f"{what} {H:g} m at period {T:g} s is a breaking wave: H/L = {H / L:.3g} > 1/7 "
                     f"(wavelength {L:.4g} m)")
    elif math.isfinite(h) and H > BREAKING_DEPTH_RATIO * h:
        rd.bad(path, f"{what} {H:g} m breaks in water {h:g} m deep: H/h = {H / h:.3g} > {BREAKING_DEPTH_RATIO}")
    elif math.isfinite(h) and H * L * L / h ** 3 > URSELL_MAX:
        rd.bad(path, f"{what} {H:g} m at period {T:g} s is out of range of linear (Airy) theory in water "
                     f"{h:g} m deep: Ursell number H L^2/h^3 = {H * L * L / h ** 3:.3g} > {URSELL_MAX:g} "
                     "(a shorter period or deeper water)")


def _depths_in_water(rd: FieldReader, path: str, d: np.ndarray, h: float) -> None:
    for i, di in enumerate(d):
        if di < 0:
            rd.bad(f"{path}[{i}]",
                   f"depth {di:g} m is above the surface (depths are below the still-water level, >= 0)")
        elif di > h:
            rd.bad(f"{path}[{i}]", f"depth {di:g} m is below the seabed (water_depth {h:g} m)")


def _horizontal(rd: FieldReader, obj, path: str) -> np.ndarray:
    """[vn, ve] or [vn, ve, 0] (m/s): a profile's velocity is horizontal."""
    if isinstance(obj, (list, tuple)) and len(obj) == 3:
        v = rd.vector(obj, path, 3)
        if v[2] != 0 and math.isfinite(v[2]):
            rd.bad(f"{path}[2]", f"a depth profile is horizontal: its vertical velocity must be 0 (a vertical "
                                 f"velocity varying with depth does not conserve mass), got {v[2]:g}")
        return v[:2]
    if not (isinstance(obj, (list, tuple)) and len(obj) == 2):
        rd.bad(path, f"expected a horizontal velocity [v_north, v_east] (m/s), got {obj!r}")
        return np.full(2, np.nan)
    return rd.vector(obj, path, 2)


def make_flow(obj: Any, path: str = "flow", *, gravity: float = 9.81) -> FlowField:
    """A flow field from its scenario-file form; raises :class:`FlowSpecError` listing every
    problem, fields named under ``path``. gravity: g (m/s^2) of the system file."""
    rd = FieldReader("<flow>")
    if rd.mapping(obj, path, ("water_depth", "parts"), ("surface", "stretching", "convective")) is None:
        raise FlowSpecError(rd.problems)
    surface = rd.number(obj.get("surface", 0.0), f"{path}.surface")
    wd = obj.get("water_depth")
    h = math.inf
    if wd != "deep":
        n0 = len(rd.problems)
        h = rd.number(wd, f"{path}.water_depth", positive=True)
        if len(rd.problems) > n0:
            rd.problems[-1] = (f"{path}.water_depth", f"expected a positive number (m) or 'deep', got {wd!r}")
            h = math.nan
    stretching = obj.get("stretching", "wheeler")
    if stretching not in W.STRETCHING:
        rd.bad(f"{path}.stretching", f"expected one of {list(W.STRETCHING)}, got {stretching!r}")
    convective = obj.get("convective", True)
    if not isinstance(convective, bool):
        rd.bad(f"{path}.convective", f"expected true or false, got {convective!r}")
    parts = obj.get("parts")
    if not isinstance(parts, list) or not parts:
        if "parts" in obj:
            rd.bad(f"{path}.parts", f"expected a list of one or more parts (types {list(PART_TYPES)}), got {parts!r}")
        raise FlowSpecError(rd.problems)
    if not (h > 0):  # nothing below can be checked against a depth that is not one
        raise FlowSpecError(rd.problems)
    g = float(gravity)
    wave_parts, profiles, currents = [], [], []
    for i, part in enumerate(parts):
        pp = f"{path}.parts[{i}]"
        kind = part.get("type") if isinstance(part, dict) else None
        if kind not in PART_TYPES:
            got = kind if isinstance(part, dict) else part
            rd.bad(f"{pp}.type" if isinstance(part, dict) else pp,
                   f"expected a mapping with 'type' one of {list(PART_TYPES)}, got {got!r}")
            continue
        req, opt = _KEYS[kind]
        rd.mapping(part, pp, req, opt)
        n0 = len(rd.problems)
        if kind == "uniform":
            try:
                currents.append(make_current(part.get("current"), f"{pp}.current"))
            except CurrentSpecError as exc:
                for f, msg in exc.problems:
                    rd.bad(f, msg)
        elif kind == "profile":
            dep, vel = part.get("depths"), part.get("velocity")
            if not isinstance(dep, list) or not dep:
                rd.bad(f"{pp}.depths",
                       f"expected a list of one or more depths (m, below the still-water level), got {dep!r}")
            elif not isinstance(vel, list) or len(vel) != len(dep):
                rd.bad(f"{pp}.velocity", f"expected a list of {len(dep)} velocities [v_north, v_east] (one per depth), "
                                         f"got {len(vel) if isinstance(vel, list) else vel!r}")
            else:
                d = np.array([rd.number(x, f"{pp}.depths[{j}]") for j, x in enumerate(dep)])
                v = np.array([_horizontal(rd, x, f"{pp}.velocity[{j}]") for j, x in enumerate(vel)])
                if len(rd.problems) == n0:
                    _depths_in_water(rd, f"{pp}.depths", d, h)
                    if np.any(np.diff(d) <= 0):
                        j = int(np.argmax(np.diff(d) <= 0)) + 1
                        rd.bad(f"{pp}.depths[{j}]",
                               f"depths must increase strictly, got {d[j]:g} m after {d[j - 1]:g} m")
                    profiles.append(TableProfile(d, v.reshape(-1, 2)))
        elif kind == "power_law":
            if not math.isfinite(h):
                rd.bad(f"{pp}.type",
                       "the power law is measured from the seabed: it needs a finite water_depth, got 'deep'")
                continue
            v = _horizontal(rd, part.get("velocity"), f"{pp}.velocity")
            dr = rd.number(part.get("reference_depth", 0.0), f"{pp}.reference_depth")
            ex = rd.number(part.get("exponent", 1.0 / 7.0), f"{pp}.exponent", positive=True)
            if math.isfinite(dr) and not 0.0 <= dr < h:
                rd.bad(f"{pp}.reference_depth", f"expected a depth in the water, in [0, {h:g}) m "
                                                f"(0: the surface; {h:g}: the seabed, where the law is 0), got {dr:g}")
            if len(rd.problems) == n0:
                profiles.append(PowerLawProfile(v, h, dr, ex))
        elif kind == "regular_wave":
            H = rd.number(part.get("height"), f"{pp}.height", positive=True)
            T = rd.number(part.get("period"), f"{pp}.period", positive=True)
            b = rd.number(part.get("direction", 0.0), f"{pp}.direction")
            ph = rd.number(part.get("phase", 0.0), f"{pp}.phase")
            if len(rd.problems) == n0:
                _wave_limits(rd, f"{pp}.height", H, T, h, g, "wave height")
            if len(rd.problems) == n0:
                wave_parts.append(W.regular_component(H, T, b, ph, h, g))
        else:
            comp = _irregular(rd, part, pp, h, g)
            if comp is not None and len(rd.problems) == n0:
                wave_parts.append(comp)
    if rd.problems:
        raise FlowSpecError(rd.problems)
    spec = {"surface": surface, "water_depth": "deep" if math.isinf(h) else h, "stretching": stretching,
            "convective": convective, "parts": [_part_dict(p) for p in parts]}
    return FlowField(surface=surface, water_depth=h, gravity=g, waves=W.WaveComponents.concatenate(wave_parts),
                     stretching=stretching, profiles=tuple(profiles), currents=tuple(currents),
                     convective=convective, spec=spec)


def _irregular(rd: FieldReader, part: dict, pp: str, h: float, g: float):
    n0 = len(rd.problems)
    kind = part.get("spectrum")
    if kind not in W.SPECTRA:
        rd.bad(f"{pp}.spectrum", f"expected one of {list(W.SPECTRA)}, got {kind!r}")
    hs = rd.number(part.get("significant_height"), f"{pp}.significant_height", nonneg=True)
    if hs == 0:
        rd.bad(f"{pp}.significant_height", "a spectrum with no energy (significant_height 0): leave the part out")
    tp = rd.number(part.get("peak_period"), f"{pp}.peak_period", positive=True)
    gamma = 3.3
    if "gamma" in part:
        if kind == "pierson_moskowitz":
            rd.bad(f"{pp}.gamma", "the Pierson-Moskowitz spectrum has no peak enhancement (gamma is JONSWAP's)")
        else:
            gamma = rd.number(part["gamma"], f"{pp}.gamma")
            if math.isfinite(gamma) and not 1.0 <= gamma <= 7.0:
                rd.bad(f"{pp}.gamma",
                       f"expected a peak enhancement factor in [1, 7] (DNV-RP-C205 3.5.5), got {gamma:g}")
    b = rd.number(part.get("direction", 0.0), f"{pp}.direction")
    spreading = None
    if part.get("spreading") is not None:
        spreading = rd.number(part["spreading"], f"{pp}.spreading", nonneg=True)
    ncomp = _integer(rd, part.get("components", 200), f"{pp}.components", 1, COMPONENTS_MAX,
                     "the number of wave components")
    seed = _integer(rd, part.get("seed"), f"{pp}.seed", 0, SEED_MAX, "a seed (an FMI Integer, 32 bits)")
    rng = None
    if "frequency_range" in part:
        r = rd.vector(part["frequency_range"], f"{pp}.frequency_range", 2, positive=True)
        if np.all(np.isfinite(r)) and not r[0] < r[1]:
            rd.bad(f"{pp}.frequency_range", f"expected [omega_min, omega_max] (rad/s) with omega_min < omega_max, "
                                            f"got {r.tolist()}")
        rng = (float(r[0]), float(r[1]))
    if len(rd.problems) > n0:
        return None
    steep = 2.0 * math.pi * hs / (g * tp * tp)
    if steep > SEA_STEEPNESS_MAX:
        rd.bad(f"{pp}.significant_height", f"a sea of Hs {hs:g} m at Tp {tp:g} s is steeper than a sea state can be: "
                                           f"2 pi Hs/(g Tp^2) = {steep:.3g} > 1/15 (DNV-RP-C205 3.5.5)")
        return None
    n1 = len(rd.problems)
    _wave_limits(rd, f"{pp}.significant_height", hs, tp, h, g, "significant height")
    if len(rd.problems) > n1:
        return None
    if rng is not None:
        kept = W.spectrum_variance(kind, hs, tp, gamma, *rng) / (hs * hs / 16.0)
        if kept < ENERGY_MIN:
            rd.bad(f"{pp}.frequency_range", f"{list(rng)} rad/s holds {100 * kept:.3g} % of the spectrum's energy "
                                            f"(peak at {2 * math.pi / tp:.4g} rad/s); at least "
                                            f"{100 * ENERGY_MIN:g} % is needed for the sea to have its Hs")
            return None
    return W.irregular_components(kind, hs, tp, gamma=gamma, direction=b, spreading=spreading, components=ncomp,
                                  frequency_range=rng, seed=seed, h=h, g=g)


def _part_dict(p: dict) -> dict:
    """The part as written, its numbers as numbers (expressions evaluated)."""
    rd = FieldReader("<flow>")
    out = {}
    for k, v in p.items():
        if k == "current":
            out[k] = make_current(v, "current").to_dict()
        elif isinstance(v, str) and k not in ("type", "spectrum"):
            out[k] = rd.number(v, k)
        elif isinstance(v, list):
            out[k] = [[rd.number(x, k) for x in r] if isinstance(r, list) else
                      (rd.number(r, k) if isinstance(r, str) else r) for r in v]
        else:
            out[k] = v
    return out


def read_flow(rd: FieldReader, top: dict, gravity: float, start_position=None) -> FlowField | None:
    """The scenario file's ``flow`` (None when absent), its problems added to ``rd``: the one
    call the scenario reader makes. A scenario states its current either as ``current`` or as a
    ``uniform`` part of ``flow``, not both. start_position (3,) m: the vehicle's initial position
    (world NED), which must lie in the water (between the still-water level and the seabed)."""
    if top.get("flow") is None:
        return None
    if top.get("current") is not None:
        rd.bad("flow", "a scenario has either 'current' or 'flow': move the current into flow.parts as "
                       "{type: uniform, current: {...}}")
        return None
    try:
        flow = make_flow(top["flow"], "flow", gravity=gravity)
    except FlowSpecError as exc:
        for f, msg in exc.problems:
            rd.bad(f, msg)
        return None
    if start_position is not None and np.all(np.isfinite(start_position)):
        d = float(start_position[2]) - flow.surface
        if d < 0:
            rd.bad("initial_state.vehicle.position", f"the vehicle starts {-d:g} m above the still-water level "
                                                     f"(flow.surface z = {flow.surface:g} m, NED: z down)")
        elif d > flow.water_depth:
            rd.bad("initial_state.vehicle.position", f"the vehicle starts {d:g} m deep, below the seabed "
                                                     f"(flow.water_depth {flow.water_depth:g} m)")
    return flow


def flow_breakpoints(flow: FlowField | None) -> list[tuple[str, float]]:
    """The times of the uniform parts' tables (on the step grid, like a table ``current``'s)."""
    if flow is None:
        return []
    parts = [p for p in flow.spec["parts"] if p["type"] == "uniform"]
    return [(f"flow.parts[{flow.spec['parts'].index(p)}].current.times[{i}]", b)
            for p, c in zip(parts, flow.currents) for i, b in enumerate(c.breakpoints())]
