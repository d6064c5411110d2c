"""The joints' estimate q_hat, qd_hat of an arm from its joint encoders, for an arm whose
controller reads the estimate (``arms.<arm>.feedback: estimated``).

Per joint a critically damped g-h (alpha-beta) filter (Brookner, "Tracking and Kalman
Filtering Made Easy", 1998, sec. 1.2.6; the steady state of a Kalman filter for a constant
velocity target): with the encoder's sample period T and the filter's bandwidth omega
(rad/s), theta = exp(-omega T) and

    g = 1 - theta^2,   h = (1 - theta)^2                       (both closed-loop poles at theta)
    every control tick (step dt):   q_hat += dt qd_hat         (the prediction, constant velocity)
    at a measurement y of the sample at t_s (latency d ticks):
        e = y - q_hat(t_s)                                     (q_hat then: kept for d ticks)
        q_hat(t_s) += g e,   qd_hat += (h / T) e,  and q_hat predicted again from t_s to now:
        q_hat += g e + (t - t_s) (h / T) e                     (exact for this linear model)

so that qd_hat is the encoder's differentiated, filtered reading: its noise is the
encoder's (white, std sigma, quantisation step r: variance sigma^2 + r^2 / 12) times the
filter's noise gain (``noise_gains``), its lag about 2 / omega. The filter starts at the
scenario's initial joints (q0, qd0), as the vehicle's filter starts near its initial state.
"""
from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass

import numpy as np

# rad/s: about 10 times the paper-class arm loops (13 rad/s; K_D / J up to 50 1/s): at 60 rad/s the
# BlueROV2 arm's q2, q3 loops oscillate on the estimate (measured); from 100 rad/s on they track as on the exact joints
DEFAULT_BANDWIDTH = 150.0


@dataclass(frozen=True)
class JointEstimatorSpec:
    """An arm read through its estimate: ``arm`` its name, ``sensor`` its encoders' name,
    ``joints`` its joints in the system's q, ``bandwidth`` omega (rad/s)."""

    arm: str
    sensor: str
    joints: slice
    bandwidth: float = DEFAULT_BANDWIDTH


def gains(bandwidth: float, period: float) -> tuple[float, float]:
    """(g, h) of the critically damped g-h filter of ``bandwidth`` (rad/s) at sample ``period`` (s)."""
    theta = math.exp(-bandwidth * period)
    return 1.0 - theta * theta, (1.0 - theta) ** 2


def noise_gains(bandwidth: float, period: float) -> tuple[float, float]:
    """(var(q_hat) / var(n), var(qd_hat) T^2 / var(n)): the steady-state variance of the
    estimate per unit variance of white measurement noise n, sampled once per period (the
    variance reduction ratios of the critically damped g-h filter, Brookner eq. 1.2-41:
    (1 - theta)(1 + 4 theta + 5 theta^2) / (1 + theta)^3 and 2 (1 - theta)^3 / (1 + theta)^3)."""
    th = math.exp(-bandwidth * period)
    return (1 - th) * (1 + 4 * th + 5 * th * th) / (1 + th) ** 3, 2 * (1 - th) ** 3 / (1 + th) ** 3


class JointEstimator:
    """The filter's workspace for one arm (``spec``; ``timing`` its encoders', q0 and qd0
    (L,) its initial joints, ``step_size`` the control step)."""

    def __init__(self, spec: JointEstimatorSpec, timing, q0, qd0, step_size: float):
        self.spec, self.timing, self.h = spec, timing, float(step_size)
        self.g, self.hg = gains(spec.bandwidth, timing.period)
        self.q0, self.qd0 = np.array(q0, float), np.array(qd0, float)
        self.reset()

    def reset(self):
        self.q, self.qd = self.q0.copy(), self.qd0.copy()
        self.history: deque = deque([self.q.copy()], maxlen=self.timing.delay + 1)
        self._started = False

    def step(self, fresh: bool, y: np.ndarray) -> None:
        """Tick k: predict from tick k-1 (not at the first tick), then fold in ``y`` (L,)
        when the encoders' measurement is ``fresh`` (out at this tick)."""
        if self._started:
            self.q = self.q + self.h * self.qd
            self.history.append(self.q.copy())
        self._started = True
        if fresh:
            e = np.asarray(y, float) - self.history[0]  # q_hat at the sample time (delay ticks ago)
            dv = (self.hg / self.timing.period) * e
            for i in range(len(self.history)):  # corrected at the sample time, predicted again to each later tick
                self.history[i] = self.history[i] + self.g * e + (i * self.h) * dv
            self.q = self.history[-1].copy()
            self.qd = self.qd + dv

    # -- state (FMU get/set state) -------------------------------------------------------------
    def get_state(self) -> dict:
        return {"q": self.q.copy(), "qd": self.qd.copy(), "history": [x.copy() for x in self.history],
                "started": self._started}

    def set_state(self, s: dict) -> None:
        self.q, self.qd = s["q"].copy(), s["qd"].copy()
        self.history = deque((x.copy() for x in s["history"]), maxlen=self.history.maxlen)
        self._started = bool(s["started"])
