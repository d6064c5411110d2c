"""The sensor models: what each measures (from ``kinematics``) and its error chain
(``errors.AxisErrors``). Models are frozen (parameters validated once by ``config``);
the per-run state (the biases, the random stream, the latency queue) lives in
``sampling.SampledSensor``.

Every model has ``outputs`` (names of its measured values, with ``units``), ``n_normals``
(standard normals drawn per sample), ``truth(motion) -> (N, m)`` (the ideal values) and
``measure(x, w, state, period, noise_on) -> (y (N, n_out), state)``. ``Motion`` carries
the vehicle's (and the arms') true motion, N samples.
"""
from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field

import numpy as np

from . import kinematics as kin
from .errors import AxisErrors


@dataclass(frozen=True)
class Motion:
    """True motion at N sample times: p (N,3) m world NED, R (N,3,3) vehicle to world,
    nu and nu_dot (N,6) [omega; v] vehicle axes at O_0 and their derivative, q (N,nq)
    joint positions (rad or m), w_arm (N,K,6) each arm's reaction wrench on the vehicle
    [n (N m); f (N)] at O_0 in vehicle axes."""

    p: np.ndarray
    R: np.ndarray
    nu: np.ndarray
    nu_dot: np.ndarray
    q: np.ndarray | None = None
    w_arm: np.ndarray | None = None
    qd: np.ndarray | None = None  # (N,nq) joint velocities (sensors on links)
    qdd: np.ndarray | None = None  # (N,nq) joint accelerations with the coming step's inputs (IMUs on links)
    links: dict | None = None  # kinematics.link_motion's arrays of every body (sensors on links), else None
    f_joint: np.ndarray | None = None  # (N,nb,6) wrench [n; f] on each body through its joint, body axes (eq. 30)

    def take(self, idx) -> "Motion":
        """The samples ``idx`` (an index array or slice over N) of every array given."""
        def cut(a):
            if a is None:
                return None
            if isinstance(a, dict):
                return {k: cut(v) for k, v in a.items()}
            return a[idx]
        return Motion(**{f.name: cut(getattr(self, f.name)) for f in dataclasses.fields(self)})

    def at(self, body: int) -> "Motion":
        """The motion of body ``body`` (0: the vehicle, this one) as a vehicle's: its origin's
        p, world-from-body R, twist [omega; v] in body axes and nu_dot with
        v_dot + omega x v its classical acceleration (what ``kinematics`` takes)."""
        if body == 0:
            return self
        if self.links is None:
            raise ValueError(f"a sensor on body {body} needs the links' motion (Motion.links)")
        L = self.links
        return Motion(p=L["p"][:, body], R=L["R"][:, body], nu=L["twist"][:, body],
                      nu_dot=None if L["nu_dot"] is None else L["nu_dot"][:, body])


@dataclass(frozen=True)
class Mount:
    """Where a sensor sits: ``frame`` (the system file's frame it is given in), ``body`` the
    body it is fixed on (0: the vehicle; l > 0: a link), ``r`` (3,) m its origin from that
    body's origin O_l in its axes, ``R_vs`` (3,3) its axes to that body's axes."""

    frame: str = "vehicle"
    r: np.ndarray = field(default_factory=lambda: np.zeros(3))
    R_vs: np.ndarray = field(default_factory=lambda: np.eye(3))
    body: int = 0  # the body it is fixed on (0: the vehicle; r and R_vs then in that body's frame O_l, axes)


@dataclass(frozen=True)
class Environment:
    gravity: float = 9.81  # m/s^2
    fluid_density: float = 1025.0  # kg/m^3
    seabed_depth: float | None = None  # m, flat seabed at z = seabed_depth (NED); None: none known


def _bias0(err: AxisErrors, d: int, rng=None) -> np.ndarray:
    """The bias at the first sample (d,): the turn-on ``bias``, and for a Gauss-Markov bias a
    draw of its stationary spread (std ``bias_instability``) from ``rng`` (the sensor's
    stream; None: noise off): the process is stationary from the start, as a powered sensor's
    bias is, and as the estimator's initial bias covariance assumes."""
    b = np.full(d, float(err.bias))
    if rng is not None and err.bias_model == "gauss_markov":
        b = b + err.bias_instability * rng.standard_normal(d)
    return b


# --------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Imu:
    """Gyro triad (angular rate, rad/s) and accelerometer triad (specific force, m/s^2),
    sensor axes. Per sample: 6 normals for the gyro (white, bias), then 6 for the accelerometer."""

    mount: Mount
    env: Environment
    gyro: AxisErrors
    accel: AxisErrors
    kind: str = "imu"
    outputs: tuple = ("gyro_x", "gyro_y", "gyro_z", "accel_x", "accel_y", "accel_z")
    units: tuple = ("rad/s",) * 3 + ("m/s2",) * 3
    n_normals: int = 12

    def initial_state(self, rng=None):
        return {"b_gyro": _bias0(self.gyro, 3, rng), "b_accel": _bias0(self.accel, 3, rng)}

    def truth(self, m: Motion) -> np.ndarray:
        m = m.at(self.mount.body)
        w = kin.to_sensor(self.mount.R_vs, m.nu[:, :3])
        f = kin.to_sensor(self.mount.R_vs, kin.specific_force(m.R, m.nu, m.nu_dot, self.mount.r, self.env.gravity))
        return np.hstack([w, f])

    def measure(self, x, w, state, period, noise_on=True):
        g, state["b_gyro"] = self.gyro.apply(x[:, :3], w[:, :6], state["b_gyro"], period, noise_on)
        a, state["b_accel"] = self.accel.apply(x[:, 3:], w[:, 6:], state["b_accel"], period, noise_on)
        return np.hstack([g, a]), state


@dataclass(frozen=True)
class Depth:
    """Pressure sensor: absolute pressure (Pa) P = P_atm + rho g z (z the sensor's depth,
    NED) with its errors, and the depth it implies, (P - P_atm) / (rho g) (m)."""

    mount: Mount
    env: Environment
    pressure: AxisErrors  # Pa
    atmospheric_pressure: float = 101325.0
    kind: str = "depth"
    outputs: tuple = ("pressure", "depth")
    units: tuple = ("N/m2", "m")
    n_normals: int = 2

    def initial_state(self, rng=None):
        return {"b": _bias0(self.pressure, 1, rng)}

    def truth(self, m: Motion) -> np.ndarray:
        m = m.at(self.mount.body)
        z = kin.point_position(m.p, m.R, self.mount.r)[:, 2:3]
        return self.atmospheric_pressure + self.env.fluid_density * self.env.gravity * z

    def measure(self, x, w, state, period, noise_on=True):
        P, state["b"] = self.pressure.apply(x, w, state["b"], period, noise_on)
        return np.hstack([P, (P - self.atmospheric_pressure) / (self.env.fluid_density * self.env.gravity)]), state


def _wrap(a):
    return (a + np.pi) % (2 * np.pi) - np.pi


@dataclass(frozen=True)
class Compass:
    """Heading (rad, (-pi, pi]): the yaw (ZYX) of the sensor's axes in the world, with
    its errors (a constant ``bias``, e.g. an uncorrected declination; noise; resolution)."""

    mount: Mount
    env: Environment
    heading: AxisErrors  # rad
    kind: str = "compass"
    outputs: tuple = ("heading",)
    units: tuple = ("rad",)
    n_normals: int = 2

    def initial_state(self, rng=None):
        return {"b": _bias0(self.heading, 1, rng)}

    def truth(self, m: Motion) -> np.ndarray:
        m = m.at(self.mount.body)
        Rs = m.R @ self.mount.R_vs
        return np.arctan2(Rs[:, 1, 0], Rs[:, 0, 0])[:, None]

    def measure(self, x, w, state, period, noise_on=True):
        y, state["b"] = self.heading.apply(x, w, state["b"], period, noise_on)
        return _wrap(y), state


@dataclass(frozen=True)
class Dvl:
    """Doppler velocity log: four beams in a Janus X (beam i at ``beam_angle`` from the
    sensor's +z, azimuth 45 + 90 i deg), each measuring the velocity over ground of the
    sensor along its beam, d_i . v_s, with its own noise; the combined solution v = B^+ y
    (m/s, sensor axes), the altitude over a flat seabed and ``valid`` (1 when every beam's
    slant range is within [min_altitude, max_altitude] / cos, else 0: a dropout, the
    velocity then reads 0). Without a known seabed every sample is valid."""

    mount: Mount
    env: Environment
    beam: AxisErrors  # m/s, per beam
    beam_angle: float = math.radians(22.5)
    min_altitude: float = 0.05
    max_altitude: float = 50.0
    kind: str = "dvl"
    outputs: tuple = ("v_x", "v_y", "v_z", "altitude", "valid", "beam_1", "beam_2", "beam_3", "beam_4")
    units: tuple = ("m/s",) * 3 + ("m", "1") + ("m/s",) * 4
    n_normals: int = 8

    @property
    def beams(self) -> np.ndarray:
        """(4, 3) unit beam directions, sensor axes."""
        a = self.beam_angle
        az = np.radians(45.0 + 90.0 * np.arange(4))
        return np.column_stack([np.sin(a) * np.cos(az), np.sin(a) * np.sin(az), np.full(4, np.cos(a))])

    def initial_state(self, rng=None):
        return {"b": _bias0(self.beam, 4, rng)}

    def truth(self, m: Motion) -> np.ndarray:
        """(N, 8): beam velocities (4) and, per beam, its slant range to the seabed (m; inf
        without a seabed, negative or inf when the beam does not reach it)."""
        m = m.at(self.mount.body)
        v_s = kin.to_sensor(self.mount.R_vs, kin.point_velocity(m.nu, self.mount.r))
        vb = kin.rows_times(v_s, self.beams.T)
        if self.env.seabed_depth is None:
            rng = np.full_like(vb, np.inf)
        else:
            z = kin.point_position(m.p, m.R, self.mount.r)[:, 2]
            down = np.einsum("nij,bj->nbi", m.R @ self.mount.R_vs, self.beams)[:, :, 2]  # world z of each beam
            with np.errstate(divide="ignore"):
                rng = np.where(down > 1e-9, (self.env.seabed_depth - z)[:, None] / np.maximum(down, 1e-9), -np.inf)
        return np.hstack([vb, rng])

    def measure(self, x, w, state, period, noise_on=True):
        yb, state["b"] = self.beam.apply(x[:, :4], w, state["b"], period, noise_on)
        rng = x[:, 4:]  # slant ranges (inf: no seabed known)
        cos_a = math.cos(self.beam_angle)
        if self.env.seabed_depth is None:
            valid, alt = np.ones(len(x), bool), np.zeros(len(x))
        else:
            lo, hi = rng.min(axis=1) * cos_a, rng.max(axis=1) * cos_a  # (a beam that misses the seabed: -inf)
            valid = (lo >= self.min_altitude) & (hi <= self.max_altitude)
            alt = np.where(valid, lo, 0.0)
        # v = B^+ y per sample (summed row by row: the same bits whether N is 1 or a whole record)
        v = kin.rows_times(yb, np.linalg.pinv(self.beams).T)
        v[~valid] = 0.0
        yb = np.where(valid[:, None], yb, 0.0)
        return np.hstack([v, alt[:, None], valid[:, None].astype(float), yb]), state


@dataclass(frozen=True)
class Usbl:
    """USBL (or GNSS at the surface): the world position (m, NED) of the transponder (the
    sensor's point) with white noise of std hypot(noise, range_noise * slant range) per
    axis (slant range from ``transceiver``, m world), no fix (valid 0, position 0) beyond
    ``max_range``."""

    mount: Mount
    env: Environment
    noise: float = 0.0  # m, floor
    range_noise: float = 0.0  # 1, fraction of the slant range
    transceiver: np.ndarray = field(default_factory=lambda: np.zeros(3))
    max_range: float = math.inf
    kind: str = "usbl"
    outputs: tuple = ("x", "y", "z", "valid")
    units: tuple = ("m", "m", "m", "1")
    n_normals: int = 3

    def initial_state(self, rng=None):
        return {}

    def truth(self, m: Motion) -> np.ndarray:
        m = m.at(self.mount.body)
        return kin.point_position(m.p, m.R, self.mount.r)

    def std(self, x: np.ndarray) -> np.ndarray:
        """(N,) m the position noise's std per axis at the true positions x (N, 3)."""
        return np.hypot(self.noise, self.range_noise * np.linalg.norm(x - self.transceiver, axis=1))

    def measure(self, x, w, state, period, noise_on=True):
        y = x + (self.std(x)[:, None] * w if noise_on else 0.0)
        valid = np.linalg.norm(x - self.transceiver, axis=1) <= self.max_range
        y[~valid] = 0.0
        return np.hstack([y, valid[:, None].astype(float)]), state


@dataclass(frozen=True)
class Gnss:
    """GNSS at the surface: the world position (m, NED) of its antenna (the sensor's point)
    with white noise of std ``noise`` per horizontal axis and ``noise_vertical`` down; a
    fix (valid 1) only while the antenna is at most ``max_depth`` below the surface
    (z <= max_depth; default 0: at or above it), else valid 0 and position 0."""

    mount: Mount
    env: Environment
    noise: float = 0.0  # m
    noise_vertical: float = 0.0  # m
    max_depth: float = 0.0  # m
    kind: str = "gnss"
    outputs: tuple = ("x", "y", "z", "valid")
    units: tuple = ("m", "m", "m", "1")
    n_normals: int = 3

    def initial_state(self, rng=None):
        return {}

    def truth(self, m: Motion) -> np.ndarray:
        m = m.at(self.mount.body)
        return kin.point_position(m.p, m.R, self.mount.r)

    def std(self) -> np.ndarray:
        """(3,) m the noise's std per axis (north, east, down)."""
        return np.array([self.noise, self.noise, self.noise_vertical])

    def measure(self, x, w, state, period, noise_on=True):
        y = x + (self.std() * w if noise_on else 0.0)
        valid = x[:, 2] <= self.max_depth
        y[~valid] = 0.0
        return np.hstack([y, valid[:, None].astype(float)]), state


@dataclass(frozen=True)
class Encoders:
    """Joint encoders of one arm: q (rad or m) with white noise and quantisation to the
    ``resolution`` (2 pi / counts per revolution)."""

    arm: str
    joints: slice  # the arm's joints in the system's q
    q: AxisErrors
    outputs: tuple = ()
    units: tuple = ()
    kind: str = "encoders"

    @property
    def n_normals(self):
        return 2 * (self.joints.stop - self.joints.start)

    def initial_state(self, rng=None):
        return {"b": _bias0(self.q, self.joints.stop - self.joints.start, rng)}

    def truth(self, m: Motion) -> np.ndarray:
        return m.q[:, self.joints]

    def measure(self, x, w, state, period, noise_on=True):
        y, state["b"] = self.q.apply(x, w, state["b"], period, noise_on)
        return y, state


@dataclass(frozen=True)
class ForceTorque:
    """Wrist force/torque sensor: at an arm's mounting frame (``mount.body`` 0) the wrench
    the arm exerts on the vehicle there; at a link's frame O_l (``<arm>.link<l>``, body l)
    the wrench transmitted at joint l, what the links l..L (and their load) exert on link
    l-1: minus the Newton-Euler backward pass's f_l (eq. 30). [f (N); n (N m)] about the
    sensor's point, in its axes, with noise and bias per component (force and torque apart)."""

    mount: Mount
    arm_index: int
    force: AxisErrors
    torque: AxisErrors
    kind: str = "force_torque"
    outputs: tuple = ("f_x", "f_y", "f_z", "n_x", "n_y", "n_z")
    units: tuple = ("N",) * 3 + ("N.m",) * 3
    n_normals: int = 12

    def initial_state(self, rng=None):
        return {"b_f": _bias0(self.force, 3, rng), "b_n": _bias0(self.torque, 3, rng)}

    def truth(self, m: Motion) -> np.ndarray:
        if self.mount.body != 0:  # at joint l: what links l..L exert on link l-1 (minus eq. 30's f_l), O_l, link axes
            w = -m.f_joint[:, self.mount.body]
        else:
            w = m.w_arm[:, self.arm_index]  # [n; f] at O_0, vehicle axes
        n0, f0 = w[:, :3], w[:, 3:]
        n_r = n0 - kin.cross(np.broadcast_to(self.mount.r, f0.shape), f0)  # the moment about the sensor's origin
        return np.hstack([kin.to_sensor(self.mount.R_vs, f0), kin.to_sensor(self.mount.R_vs, n_r)])

    def measure(self, x, w, state, period, noise_on=True):
        f, state["b_f"] = self.force.apply(x[:, :3], w[:, :6], state["b_f"], period, noise_on)
        n, state["b_n"] = self.torque.apply(x[:, 3:], w[:, 6:], state["b_n"], period, noise_on)
        return np.hstack([f, n]), state
