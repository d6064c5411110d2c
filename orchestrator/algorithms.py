"""The master's algorithms behind one interface (as libcosim's algorithm classes), and
the registry: the one list of the algorithms there are.

An algorithm is a class with ``name`` (what ``Execution(algorithm=...)`` and the command
line call it), ``uses_state`` (it saves and restores the coupled units' state),
``initialize()`` (called once, after the initial sweep made every input consistent) and
``step(t, H)`` (advance every unit from t to t+H and leave the connection vector
``plan.cv`` holding the outputs the next step starts from). It is made with the
Execution and sees, as ``self.plan``, ``self.units`` and ``self.options``:

* the public exchange plan (``orchestrator.plan.ExchangePlan``): ``sweep()``,
  ``coupled_sweep()``, ``set_inputs()``, ``get_outputs()``, ``set_rates(r)``, the
  connection vector ``cv`` and the unit indices ``coupled`` and ``others``;
* the units (``orchestrator.unit.Unit``): ``do_step``, ``get_state``/``set_state``/``free_state``;
* the run's options (``corrections``, and whatever a caller passes to the Execution).

``register`` (a class decorator) adds an algorithm to ``ALGORITHM_CLASSES``; from then on
it is run by name, from any package. What each one here does is in
``orchestrator.master``'s docstring.
"""
from __future__ import annotations

import numpy as np

ALGORITHM_CLASSES: dict[str, type] = {}  # name -> class, in the order registered (the default last)
INTERPOLATIONS = ("linear", "quadratic")  # the predictor-corrector's option ``interpolation``


def register(cls):
    """Class decorator: make ``cls`` available under ``cls.name`` (replacing one of that name)."""
    if not isinstance(getattr(cls, "name", None), str) or not cls.name:
        raise TypeError(f"{cls.__name__}: an algorithm needs a name (a non-empty string class attribute)")
    ALGORITHM_CLASSES[cls.name] = cls
    return cls


def unregister(name: str) -> None:
    """Remove the algorithm ``name`` from the registry (KeyError naming it if there is none)."""
    try:
        del ALGORITHM_CLASSES[name]
    except KeyError:
        raise KeyError(f"no algorithm {name!r} is registered") from None


def names() -> tuple[str, ...]:
    """The names of the registered algorithms, in the order registered."""
    return tuple(ALGORITHM_CLASSES)


class Algorithm:
    name = ""
    uses_state = False  # saves and restores the coupled units' state

    def __init__(self, ex):
        self.ex = ex
        self.plan = ex.plan
        self.units = ex.units
        self.options = {"corrections": ex.corrections, **getattr(ex, "options", {})}

    def initialize(self) -> None:
        pass

    def restart(self) -> None:
        """After an event at a communication point (``orchestrator.events``): forget
        whatever was remembered from before it."""

    def step(self, t: float, H: float) -> None:  # pragma: no cover - abstract
        raise NotImplementedError

    @staticmethod
    def advance(units, t: float, H: float) -> None:
        """Step each of ``units`` from t to t+H and set its time to t+H. Units served by a
        worker process (``remote``: ``orchestrator.parallel``) are started first: they step
        while the master steps its own."""
        remote = [u for u in units if getattr(u, "remote", False)]
        for u in remote:
            u.do_step(t, H)  # queued
            u.time = t + H
        for u in remote:
            u.start()  # the queued steps sent, one message per worker
        for u in units:
            if not getattr(u, "remote", False):
                u.do_step(t, H)
                u.time = t + H


@register
class Jacobi(Algorithm):
    """One exchange per step: inputs from the outputs of the previous step (first order)."""

    name = "jacobi"

    def step(self, t, H):
        self.plan.set_inputs()
        self.advance(self.units, t, H)
        self.plan.get_outputs()


@register
class GaussSeidel(Algorithm):
    """All units stepped with the inputs of the sweep at t held; the sweep at t+H."""

    name = "gauss-seidel"

    def step(self, t, H):
        self.advance(self.units, t, H)
        self.plan.sweep()


@register
class PredictorCorrector(Algorithm):
    """Predictor (coupling inputs extrapolated from the last two points), ``corrections``
    correctors (inputs linear between t and t+H, from the coupled units' values at t+H
    of the previous pass) on the coupled units; the sampled-data units stepped once; a
    full sweep at t+H. With ``corrections`` 0 (predictor only) no FMU state is saved:
    nothing is rolled back.

    Option ``interpolation``: "linear" (the default) gives each corrector the slope of
    the chord from t to t+H: second order (the input's curvature is missed, local error
    O(H^3)). "quadratic" gives it the slope of the line through the value at t whose
    integral over the step equals that of the parabola through the values at t-H, t and
    t+H, r = (5 u(t+H) - 4 u(t) - u(t-H)) / (6 H): the input error e(s) = O(H^2) then has
    zero mean over the step, so its effect on every unit's state is O(H^4) per step
    (third order; the units keep their linear inputs). The value at t-H is shifted by the
    jump at t that a sampled controller's new output makes (the right limit at t minus
    the end value of the last corrector at t), so the parabola is fitted to one smooth
    piece. The first step, and the first after an event, are linear."""

    name = "predictor-corrector"
    uses_state = True

    def initialize(self):
        plan = self.plan
        self.coupled = [self.units[i] for i in plan.coupled]
        self.others = [self.units[i] for i in plan.others]
        self.corrections = int(self.options["corrections"])
        self.cv_prev = None
        self.cv_t = np.empty_like(plan.cv)
        self.rates = np.zeros_like(plan.cv)
        interp = self.options.get("interpolation", "linear")
        if interp not in INTERPOLATIONS:
            raise ValueError(f"predictor-corrector: unknown interpolation {interp!r}. Must be one of "
                             f"{', '.join(repr(i) for i in INTERPOLATIONS)}.")
        self.quadratic = interp == "quadratic"
        self.cv_end = np.empty_like(plan.cv)  # the last corrector's input values at t+H (left limits)
        self.cv_back = np.empty_like(plan.cv)

    def restart(self):
        self.cv_prev = None  # no extrapolation across an event: the predictor starts again

    def step(self, t, H):
        plan, coupled, corrections = self.plan, self.coupled, self.corrections
        cv_t, rates = self.cv_t, self.rates
        cv_t[:] = plan.cv
        states = [u.get_state() for u in coupled] if corrections else []  # predictor only: no roll-back
        quadratic = self.quadratic and self.cv_prev is not None
        if quadratic:  # the value at t-H on the piece from t on: shifted by the jump at t
            np.subtract(cv_t, self.cv_end, out=self.cv_back)
            self.cv_back += self.cv_prev
        if self.cv_prev is None:  # predictor: extrapolated from the last two points
            rates[:] = 0.0
            self.cv_prev = np.empty_like(cv_t)
        else:
            np.subtract(cv_t, self.cv_prev, out=rates)
            rates /= H
        plan.set_rates(rates)
        self.advance(coupled, t, H)
        for _ in range(corrections):
            plan.coupled_sweep()  # values at t+H (left limits: held inputs unchanged)
            if quadratic:  # the line with the parabola's integral over the step (docstring)
                np.multiply(plan.cv, 5.0, out=rates)
                rates -= 4.0 * cv_t
                rates -= self.cv_back
                rates /= 6.0 * H
            else:
                np.subtract(plan.cv, cv_t, out=rates)  # corrector: linear between t and t+H
                rates /= H
            if self.quadratic:
                self.cv_end[:] = plan.cv
            for u, s in zip(coupled, states):
                u.set_state(s)
                u.time = t
            plan.set_rates(rates)
            self.advance(coupled, t, H)
        # No coupled sweep after the last advance: its values at t+H would feed no further
        # corrector, and the full sweep below sets every input and reads every output
        # again (outputs are evaluated from the state and the inputs set before the read).
        for u, s in zip(coupled, states):
            u.free_state(s)
        self.advance(self.others, t, H)  # sampled-data units: stepped once, with their inputs at t
        plan.sweep()  # consistent at t+H; controllers sample the new state
        self.cv_prev[:] = cv_t
