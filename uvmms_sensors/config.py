"""A scenario file's ``sensors`` (and ``estimator``) sections read and validated: every
problem as (field, message), reported by the scenario reader as ``file: field: message``.

    sensors:
      <name>:
        type: imu | depth | compass | dvl | usbl | gnss | encoders | force_torque
        frame: vehicle | <arm>.base | <arm>.link<l> | <arm>.end_effector   # a frame of the system file
        position: [x, y, z]                # m, in that frame (default 0)
        rpy: [roll, pitch, yaw]            # rad, sensor axes in that frame (default 0)
        rate: 10 | control                 # Hz; 1 / (rate step_size) must be an integer >= 1
        latency: 0.0                       # s, a multiple of step_size
        seed: 1                            # integer >= 0
        ... the type's parameters (docs/sensors.md)

``sensors: default`` is the default suite (``defaults.DEFAULT_SENSORS``).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from uvmms_physics import spatial

from . import models as sm
from .defaults import DEFAULT_SENSORS
from .errors import BIAS_KINDS, AxisErrors
from .sampling import SampledSensor, Timing

TYPES = ("imu", "depth", "compass", "dvl", "usbl", "gnss", "encoders", "force_torque")  # (the unit carries every one)
_COMMON = ("type", "frame", "position", "rpy", "rate", "latency", "seed")
_AXIS_KEYS = ("noise_density", "bias", "bias_model", "bias_random_walk", "bias_instability", "correlation_time",
              "scale_factor", "range", "resolution")
_SIMPLE_KEYS = ("noise", "bias", "bias_model", "bias_random_walk", "bias_instability", "correlation_time",
                "scale_factor", "range", "resolution")
_TYPE_KEYS = {
    "imu": ("gyro", "accel"),
    "depth": _SIMPLE_KEYS + ("atmospheric_pressure",),
    "compass": _SIMPLE_KEYS,
    "dvl": _SIMPLE_KEYS + ("beam_angle", "min_altitude", "max_altitude", "seabed_depth"),
    "usbl": ("noise", "range_noise", "transceiver", "max_range"),
    "gnss": ("noise", "noise_vertical", "max_depth"),
    "encoders": ("arm",) + _SIMPLE_KEYS,
    "force_torque": ("force", "torque"),
}


@dataclass(frozen=True)
class SensorSpec:
    """One sensor of a scenario: its name, model (``models``) and timing."""

    name: str
    model: object
    timing: Timing

    def build(self, noise_on: bool = True) -> SampledSensor:
        return SampledSensor(self.name, self.model, self.timing, noise_on)


def frames(model) -> dict[str, tuple[int, np.ndarray, np.ndarray]]:
    """The system's frames a sensor may sit in: name -> (body it is fixed on, origin (3,) m
    from that body's origin in its axes, axes (3,3) to that body's axes): "vehicle" (O_0),
    each arm's mounting frame A_k ("<arm>.base", on the vehicle), each link's frame O_l
    ("<arm>.link<l>", l = 1..L: the frame of joint l, modified DH; the link names of
    ``uvmms export-urdf`` and of the TF tree) and the end effector ("<arm>.end_effector":
    r_ee in the last link, its axes)."""
    out = {"vehicle": (0, np.zeros(3), np.eye(3))}
    for k, a in enumerate(model.spec.arms):
        out[f"{a.name}.base"] = (0, np.asarray(a.attachment_position, float), spatial.rot_from_rpy(*a.attachment_rpy))
        lo, hi = int(model.arm_lo[k]), int(model.arm_hi[k])
        for b in range(lo, hi):
            out[f"{a.name}.link{b - lo + 1}"] = (b, np.zeros(3), np.eye(3))
        out[f"{a.name}.end_effector"] = (hi - 1, np.asarray(model.r_ee[k], float).copy(), np.eye(3))
    return out


def _int(rd, obj, path, default):
    if obj is None:
        return default
    if isinstance(obj, bool) or not isinstance(obj, int) or obj < 0:
        rd.bad(path, f"expected an integer >= 0, got {obj!r}")
        return default
    return obj


def _timing(rd, s, path, h) -> Timing:
    rate = s.get("rate", "control")
    if rate == "control":
        rate = 1.0 / h
    else:
        rate = rd.number(rate, f"{path}.rate", positive=True)
    every, delay = 1, 0
    if math.isfinite(rate) and rate > 0:
        n = 1.0 / (rate * h)
        if rate * h > 1 + 1e-9:
            rd.bad(f"{path}.rate", f"{rate:g} Hz is above the control rate {1 / h:g} Hz (step_size {h:g} s): a sensor "
                                   "is sampled on the control grid; give at most the control rate (or 'control')")
        elif abs(n - round(n)) > 1e-9 * n:
            rd.bad(f"{path}.rate", f"{rate:g} Hz: its period {1 / rate:g} s must be a whole number of control steps "
                                   f"({h:g} s)")
        every = max(1, int(round(n)))
    lat = rd.number(s.get("latency"), f"{path}.latency", nonneg=True, default=0.0)
    if math.isfinite(lat) and lat > 0:
        m = lat / h
        if abs(m - round(m)) > 1e-9 * max(1.0, m):
            rd.bad(f"{path}.latency", f"{lat:g} s must be a whole number of control steps ({h:g} s)")
        delay = int(round(m))
    seed = _int(rd, s.get("seed"), f"{path}.seed", 0)
    return Timing(rate=1.0 / (every * h), latency=delay * h, seed=seed, every=every, delay=delay)


def _axis(rd, obj, path, *, simple: bool = False, period: float = 1.0) -> AxisErrors:
    """An error chain; ``simple``: ``noise`` is the std per sample (datasheets of depth
    cells, compasses, DVLs, encoders give an RMS), turned into a density noise sqrt(period)."""
    keys = _SIMPLE_KEYS if simple else _AXIS_KEYS
    e = rd.mapping({} if obj is None else obj, path, (), keys) or {}
    vals = {}
    for k in keys:
        if k in ("bias_model",) or k not in e:
            continue
        f = f"{path}.{k}"
        if k in ("noise", "noise_density", "bias_random_walk", "bias_instability", "resolution"):
            vals[k] = rd.number(e[k], f, nonneg=True)
        elif k in ("correlation_time", "range"):
            vals[k] = rd.number(e[k], f, positive=True)
        elif k == "scale_factor":
            vals[k] = rd.number(e[k], f)
            if vals[k] <= -1:
                rd.bad(f, f"expected a fraction > -1 (500 ppm = 5e-4), got {vals[k]!r}")
        else:
            vals[k] = rd.number(e[k], f)
    bm = e.get("bias_model", "none")
    if bm not in BIAS_KINDS:
        rd.bad(f"{path}.bias_model", f"unknown value {bm!r}; expected one of {list(BIAS_KINDS)}")
        bm = "none"
    if bm == "gauss_markov" and "correlation_time" not in e:
        rd.bad(f"{path}.correlation_time", "a Gauss-Markov bias needs correlation_time (s)")
    if bm == "gauss_markov" and "bias_instability" not in e:
        rd.bad(f"{path}.bias_instability", "a Gauss-Markov bias needs bias_instability (its std)")
    if bm == "random_walk" and "bias_random_walk" not in e:
        rd.bad(f"{path}.bias_random_walk", "a random-walk bias needs bias_random_walk (units/s/sqrt(Hz))")
    if simple and "noise" in vals:
        vals["noise_density"] = vals.pop("noise") * math.sqrt(period)
    vals = {k: (0.0 if not math.isfinite(v) and k != "range" else v) for k, v in vals.items()}
    return AxisErrors(bias_model=bm, **vals)


def _mount(rd, s, path, fr) -> sm.Mount:
    frame = s.get("frame", "vehicle")
    if frame not in fr:
        rd.bad(f"{path}.frame", f"unknown frame {frame!r}; the system file's frames are {sorted(fr)}")
        frame = "vehicle"
    body, r0, R0 = fr[frame]
    pos = rd.vector(s.get("position"), f"{path}.position", 3, default=[0.0, 0.0, 0.0])
    rpy = rd.vector(s.get("rpy"), f"{path}.rpy", 3, default=[0.0, 0.0, 0.0])
    pos, rpy = np.nan_to_num(pos), np.nan_to_num(rpy)
    return sm.Mount(frame=frame, r=r0 + R0 @ pos, R_vs=R0 @ spatial.rot_from_rpy(*rpy), body=body)


def read_sensors(rd, obj, model, step_size: float, path: str = "sensors") -> tuple[SensorSpec, ...]:
    """The sensors of a scenario (``obj``: its ``sensors`` value), problems to ``rd``."""
    if obj is None:
        return ()
    if obj == "default":
        obj = DEFAULT_SENSORS
    if not isinstance(obj, dict):
        rd.bad(path, f"expected 'default' or a mapping of sensor names to sensors, got {type(obj).__name__}")
        return ()
    fr = frames(model)
    env_spec = model.spec.environment
    out = []
    for name, s in obj.items():
        p = f"{path}.{name}"
        if not isinstance(name, str) or not name.isidentifier():
            rd.bad(p, "a sensor's name must be an identifier (letters, digits, _)")
            continue
        if not isinstance(s, dict):
            rd.bad(p, f"expected a mapping with type, rate, ..., got {type(s).__name__}")
            continue
        typ = s.get("type")
        if typ not in TYPES:
            rd.bad(f"{p}.type", f"unknown sensor type {typ!r}; expected one of {list(TYPES)}")
            continue
        s = rd.mapping(s, p, ("type",), _COMMON + _TYPE_KEYS[typ]) or {}
        timing = _timing(rd, s, p, step_size)
        mount = _mount(rd, s, p, fr)
        seabed = None
        if typ == "dvl" and s.get("seabed_depth") is not None:
            seabed = rd.number(s["seabed_depth"], f"{p}.seabed_depth")
        env = sm.Environment(gravity=env_spec.gravity, fluid_density=env_spec.fluid_density, seabed_depth=seabed)
        simple = {k: v for k, v in s.items() if k in _SIMPLE_KEYS}
        T = timing.period
        if typ == "imu":
            m = sm.Imu(mount, env, _axis(rd, s.get("gyro"), f"{p}.gyro"), _axis(rd, s.get("accel"), f"{p}.accel"))
        elif typ == "depth":
            m = sm.Depth(mount, env, _axis(rd, simple, p, simple=True, period=T),
                         rd.number(s.get("atmospheric_pressure"), f"{p}.atmospheric_pressure", nonneg=True,
                                   default=101325.0))
        elif typ == "compass":
            m = sm.Compass(mount, env, _axis(rd, simple, p, simple=True, period=T))
        elif typ == "dvl":
            ang = rd.number(s.get("beam_angle"), f"{p}.beam_angle", positive=True, default=math.radians(22.5))
            if not ang < math.pi / 2:
                rd.bad(f"{p}.beam_angle", f"expected an angle in (0, pi/2) rad from the sensor's z axis, got {ang!r}")
            lo = rd.number(s.get("min_altitude"), f"{p}.min_altitude", nonneg=True, default=0.0)
            hi = rd.number(s.get("max_altitude"), f"{p}.max_altitude", positive=True, default=1e6)
            if lo >= hi:
                rd.bad(f"{p}.max_altitude", f"expected max_altitude > min_altitude ({lo:g} m), got {hi!r}")
            m = sm.Dvl(mount, env, _axis(rd, simple, p, simple=True, period=T), beam_angle=ang, min_altitude=lo,
                       max_altitude=hi)
        elif typ == "usbl":
            m = sm.Usbl(mount, env, noise=rd.number(s.get("noise"), f"{p}.noise", nonneg=True, default=0.0),
                        range_noise=rd.number(s.get("range_noise"), f"{p}.range_noise", nonneg=True, default=0.0),
                        transceiver=np.nan_to_num(rd.vector(s.get("transceiver"), f"{p}.transceiver", 3,
                                                            default=[0.0, 0.0, 0.0])),
                        max_range=rd.number(s.get("max_range"), f"{p}.max_range", positive=True, default=1e6))
        elif typ == "gnss":
            m = sm.Gnss(mount, env, noise=rd.number(s.get("noise"), f"{p}.noise", nonneg=True, default=0.0),
                        noise_vertical=rd.number(s.get("noise_vertical"), f"{p}.noise_vertical", nonneg=True,
                                                 default=0.0),
                        max_depth=rd.number(s.get("max_depth"), f"{p}.max_depth", default=0.0))
        elif typ == "encoders":
            arm = s.get("arm")
            names = [a.name for a in model.spec.arms]
            if arm not in names:
                rd.bad(f"{p}.arm", f"unknown arm {arm!r}; the system's arms are {names}")
                continue
            sl = model.arm_slice(names.index(arm))
            L = sl.stop - sl.start
            m = sm.Encoders(arm, sl, _axis(rd, simple, p, simple=True, period=T),
                            outputs=tuple(f"q_{j}" for j in range(1, L + 1)), units=("rad",) * L)
        else:  # force_torque: at an arm's mounting frame, or at a joint (its link's frame)
            fname = mount.frame
            ok = sorted(f for f in fr if f != "vehicle" and not f.endswith(".end_effector"))
            if fname not in ok:
                rd.bad(f"{p}.frame", f"a force/torque sensor sits at an arm's mounting frame or at a joint (its link's "
                                     f"frame); expected one of {ok}, got {fname!r}")
                continue
            k = [a.name for a in model.spec.arms].index(fname.rsplit(".", 1)[0])
            m = sm.ForceTorque(mount, k, _axis(rd, s.get("force"), f"{p}.force"),
                               _axis(rd, s.get("torque"), f"{p}.torque"))
        out.append(SensorSpec(name, m, timing))
    return tuple(out)


def sensor_problems(obj, model, step_size: float, source: str = "<scenario>") -> list[tuple[str, str]]:
    """Every problem of a ``sensors`` value (for callers without a reader)."""
    from uvmms_physics.system_file import FieldReader

    rd = FieldReader(source)
    read_sensors(rd, obj, model, step_size)
    return rd.problems


_EST_KEYS = ("imu", "aiding", "tuning", "initial_std", "seed")
_STD_KEYS = ("position", "velocity", "attitude", "accel_bias", "gyro_bias")
AIDING_TYPES = ("dvl", "depth", "compass", "usbl", "gnss")


@dataclass(frozen=True)
class NavigationSpec:
    """A scenario's sensors, its estimator (or None) and whether the vehicle controller
    reads the estimate."""

    sensors: tuple[SensorSpec, ...] = ()
    estimator: object = None  # navigation.EstimatorSpec
    data: dict | None = None  # the sections as written ({"sensors": ..., "estimator": ...}; "default" expanded)
    model: object = None  # the system's model (the links' kinematics of sensors on links)
    joints: tuple = ()  # joint_estimator.JointEstimatorSpec of every arm whose controller reads its estimate

    def build(self, x0, step_size: float, noise_on: bool = True):
        from .navigation import Navigation

        return Navigation(self.sensors, self.estimator, x0, step_size, noise_on, model=self.model, joints=self.joints)


def _arm_feedback(rd, top: dict, model, sensors) -> tuple:
    """The ``arms.<arm>.feedback`` keys: 'true' (default; the exact joints) or 'estimated'
    (q_hat, qd_hat of the arm's encoders, ``joint_estimator``), or a mapping
    {source: estimated, bandwidth: <rad/s>, sensor: <the arm's encoders; default the first>}."""
    from .joint_estimator import DEFAULT_BANDWIDTH, JointEstimatorSpec

    arms = top.get("arms") if isinstance(top.get("arms"), dict) else {}
    names = list(model.arm_names)
    out = []
    for key, am in arms.items():
        if not isinstance(am, dict) or "feedback" not in am:
            continue
        path = f"arms.{key}.feedback"
        k = names.index(key) if key in names else (key - 1 if isinstance(key, int) and not isinstance(key, bool)
                                                  and 1 <= key <= len(names) else None)
        if k is None:  # (the scenario reader names an unknown arm)
            continue
        fb = am["feedback"]
        bw, sensor = DEFAULT_BANDWIDTH, None
        if isinstance(fb, dict):
            m = rd.mapping(fb, path, ("source",), ("source", "bandwidth", "sensor")) or {}
            bw = rd.number(m.get("bandwidth"), f"{path}.bandwidth", positive=True, default=DEFAULT_BANDWIDTH)
            sensor = m.get("sensor")
            fb = m.get("source", "true")
            path = f"{path}.source"
        if fb not in ("true", "estimated", True):
            rd.bad(path, f"unknown value {fb!r}; expected 'true' (the exact joints) or 'estimated' (q_hat, qd_hat "
                         "from the arm's joint encoders)")
            continue
        if fb != "estimated":
            continue
        enc = [s for s in sensors if s.model.kind == "encoders" and s.model.arm == names[k]]
        if not enc:
            rd.bad(path, f"'estimated' needs joint encoders on arm {names[k]!r} (a sensor of type encoders with "
                         f"arm: {names[k]})")
            continue
        if sensor is not None:  # which of the arm's encoders (default: the first)
            if sensor not in [s.name for s in enc]:
                rd.bad(f"arms.{key}.feedback.sensor", f"unknown value {sensor!r}; the encoders on arm {names[k]!r} "
                                                      f"are {[s.name for s in enc]}")
                continue
            enc = [s for s in enc if s.name == sensor]
        out.append(JointEstimatorSpec(arm=names[k], sensor=enc[0].name, joints=model.arm_slice(k),
                                      bandwidth=bw if math.isfinite(bw) else DEFAULT_BANDWIDTH))
    return tuple(out)


def read_navigation(rd, top: dict, model, step_size: float) -> NavigationSpec | None:
    """The ``sensors`` and ``estimator`` sections and ``vehicle_controller.feedback`` of a
    scenario mapping ``top``; None when it has none of them."""
    from .navigation import EstimatorSpec

    vc = top.get("vehicle_controller") if isinstance(top.get("vehicle_controller"), dict) else {}
    fb = vc.get("feedback", "true")
    if fb not in ("true", "estimated", True):
        rd.bad("vehicle_controller.feedback", f"unknown value {fb!r}; expected 'true' (the exact state) or "
                                              "'estimated' (the estimator's output)")
    feedback = fb == "estimated"
    arms = top.get("arms") if isinstance(top.get("arms"), dict) else {}
    arm_fb = any(isinstance(a, dict) and "feedback" in a for a in arms.values())
    if top.get("sensors") is None and top.get("estimator") is None and not feedback and not arm_fb:
        return None
    if feedback and top.get("sensors") is None:
        rd.bad("vehicle_controller.feedback", "'estimated' needs sensors (a 'sensors' section, or 'sensors: default')")
    h = step_size if (isinstance(step_size, float) and math.isfinite(step_size) and step_size > 0) else 0.01
    sensors = read_sensors(rd, top.get("sensors"), model, h)
    joints = _arm_feedback(rd, top, model, sensors)
    est_obj = top.get("estimator")
    data = {"sensors": DEFAULT_SENSORS if top.get("sensors") == "default" else top.get("sensors"),
            "estimator": est_obj,
            "arms_feedback": {j.arm: {"source": "estimated", "bandwidth": j.bandwidth, "sensor": j.sensor}
                              for j in joints}}
    if est_obj is None and not feedback:
        return NavigationSpec(sensors, None, data, model, joints)
    e = rd.mapping({} if est_obj is None else est_obj, "estimator", (), _EST_KEYS) or {}
    by_type = {}
    for s in sorted(sensors, key=lambda s: getattr(getattr(s.model, "mount", None), "body", 0) != 0):
        by_type.setdefault(s.model.kind, s.name)  # (the defaults: the first of each type, on the vehicle first)
    on_links = {s.name for s in sensors if getattr(getattr(s.model, "mount", None), "body", 0) != 0}
    names = {s.name: s for s in sensors}
    imu = e.get("imu", by_type.get("imu"))
    if imu not in names or names[imu].model.kind != "imu":
        rd.bad("estimator.imu", f"expected the name of an IMU among the sensors, got {imu!r} "
                                f"(IMUs: {[n for n, s in names.items() if s.model.kind == 'imu']})")
        return NavigationSpec(sensors, None, data, model, joints)
    if names[imu].model.mount.body != 0:
        rd.bad("estimator.imu", f"the filter's IMU {imu!r} sits on {names[imu].model.mount.frame!r}, a moving link; "
                                "the filter's IMU must be fixed on the vehicle (frame vehicle or <arm>.base)")
    aiding = e.get("aiding", [by_type[t] for t in AIDING_TYPES if t in by_type and by_type[t] not in on_links])
    if not isinstance(aiding, list) or not all(isinstance(a, str) for a in aiding):
        rd.bad("estimator.aiding", f"expected a list of sensor names, got {aiding!r}")
        aiding = []
    for i, a in enumerate(aiding):
        if a not in names:
            rd.bad(f"estimator.aiding[{i}]", f"unknown sensor {a!r}; the sensors are {sorted(names)}")
        elif names[a].model.kind not in AIDING_TYPES:
            rd.bad(f"estimator.aiding[{i}]", f"sensor {a!r} is a {names[a].model.kind}; the filter is aided by "
                                             f"{list(AIDING_TYPES)}")
        elif names[a].model.mount.body != 0:
            rd.bad(f"estimator.aiding[{i}]", f"sensor {a!r} sits on {names[a].model.mount.frame!r}, a moving link; "
                                             "an aiding sensor must be fixed on the vehicle (frame vehicle or <arm>.base)")
    aiding = [a for a in aiding if a in names and names[a].model.kind in AIDING_TYPES]
    tuning = rd.number(e.get("tuning"), "estimator.tuning", positive=True, default=1.0)
    std = None
    if e.get("initial_std") is not None:
        sm_ = rd.mapping(e["initial_std"], "estimator.initial_std", (), _STD_KEYS) or {}
        imu_m = names[imu].model
        dflt = {"position": 0.1, "velocity": 0.02, "attitude": math.radians(1.0),
                "accel_bias": max(imu_m.accel.bias_instability, 1e-4),
                "gyro_bias": max(imu_m.gyro.bias_instability, 1e-5)}
        std = np.concatenate([np.full(3, rd.number(sm_.get(k), f"estimator.initial_std.{k}", positive=True,
                                                   default=dflt[k])) for k in _STD_KEYS])
    seed = _int(rd, e.get("seed"), "estimator.seed", 0)
    return NavigationSpec(sensors, EstimatorSpec(imu=imu, aiding=tuple(aiding), tuning=tuning, initial_std=std,
                                                 feedback=feedback, seed=seed), data, model, joints)
