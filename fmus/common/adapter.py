"""The unit adapter of every uvmms FMU, free of any FMI binding.

What a unit kind writes (``fmus/vehicle/slave.py`` ...) is a subclass of ``UnitAdapter``:
its variable table (``table``), the hooks that build, step and evaluate it, and which
groups its cheaper evaluations serve. This module holds what every unit shares and knows
nothing of pythonfmu (``binding.py`` puts an adapter into an FMU):

* All Real variables live in one numpy buffer ``self.r``; values move in and out in bulk
  through cached index arrays (``set_reals`` / ``get_reals`` by value reference).
* Outputs are computed lazily, and *when* is one explicit state machine (``Freshness``,
  the level ``self.fresh``): what is current, raised by the evaluations a read needs,
  lowered by what a host does (an input set, a step, a state restore, a parameter change).
  Every output is current whenever it is read, in any order, alone or in bulk, in
  initialization mode and after doStep, as its declared dependencies say; a read computes
  no more than it needs, and nothing twice at one communication point.
* Outputs are valid in initialization mode as well (the FMI 2.0 InitialUnknowns): the
  first output read there builds the unit from the parameters set so far, and exit
  initialization mode rebuilds it only if a parameter changed since. A master that
  propagates initial values in initialization mode (libcosim) and one that does so after
  it (ours) therefore see the same values.
* ``do_step`` never lets an exception escape (that would be fmi2Fatal and destroy the
  instance): it logs the reason, naming the unit, the time and the variable, and
  returns False (fmi2Discard). Non-finite inputs are rejected the same way.
* The FMU state is the buffer, the Integers, the time and the subclass's own state
  (``extra_state``); its serialised form is ``fmu_state``'s (never pickle).
"""
from __future__ import annotations

import enum
import math
import traceback

import numpy as np

from .variables import Table


class UnitError(Exception):
    """A problem to report to the importer (bad parameter, diverging state...)."""


class Freshness(enum.IntEnum):
    """How much of a unit's outputs is current: each level includes the ones below.

    ===========  =====================================================================
    NONE         nothing evaluated since the last step, state restore, build or
                 parameter change (the buffer holds older values)
    STATE        the outputs ``compute_state_outputs`` writes (``STATE_GROUPS``: functions
                 of the state alone, declared to depend on no input)
    PARTIAL      every output except those of a change of ``PARTIAL_GROUPS`` inputs since
                 the last evaluation (``compute_outputs_partial`` brings them up)
    OUTPUTS      every output but the monitors (``MONITOR_GROUPS``)
    ALL          the monitors too
    ===========  =====================================================================

    Transitions (``UnitAdapter``): an input of a PARTIAL group lowers the level to at most
    PARTIAL, any other input to at most STATE (no input moves a state output); a step, a
    state restore, a build and a parameter change to NONE. A read raises it to what the
    variables read need (``_need``): STATE for state outputs alone, OUTPUTS for any other
    output, ALL for a monitor; a failed evaluation leaves it where it was."""

    NONE = 0
    STATE = 1
    PARTIAL = 2
    OUTPUTS = 3
    ALL = 4


_STATE, _PARTIAL, _OUTPUTS, _ALL = Freshness.STATE, Freshness.PARTIAL, Freshness.OUTPUTS, Freshness.ALL


class _Slot:
    """What a bulk access to one tuple of value references touches (cached per tuple)."""

    __slots__ = ("sel", "need", "lower_to", "touches_par")

    def __init__(self, sel, need, lower_to, touches_par):
        self.sel = sel  # slice (consecutive indices) or index array into the buffer
        self.need = need  # Freshness a read of these needs (NONE: no output among them)
        self.lower_to = lower_to  # Freshness a set of these leaves at most
        self.touches_par = touches_par


class UnitAdapter:
    """The binding-free part of an FMU: variable table, buffer, lazy evaluation, lifecycle.

    A binding calls ``_init_adapter(instance_name)`` once, then the FMI operations by value
    reference (``set_reals``/``get_reals``, ``set_one``/``set_int``, ``setup``,
    ``enter_init``/``exit_init``, ``step_to``, ``get_state``/``set_state``) and provides
    ``_log_error(msg)``."""

    DEFAULTS: dict = {}  # set by the generated module: the unit's description (system data)
    MONITOR_GROUPS: tuple = ()  # output groups computed only when read (compute_monitors)
    STATE_OUTPUTS = False  # True: compute_state_outputs writes the STATE_GROUPS outputs
    STATE_GROUPS: tuple = ()  # output groups compute_state_outputs writes (each declared depends_on=())
    PARTIAL_GROUPS: tuple = ()  # input groups whose change alone compute_outputs_partial serves

    @classmethod
    def table(cls, defaults: dict) -> Table:  # pragma: no cover - abstract
        raise NotImplementedError

    # -- construction ---------------------------------------------------------------------
    def _init_adapter(self, instance_name: str, table: Table | None = None) -> None:
        """``table``: the variable table (default ``table(DEFAULTS)``; a binding may give
        one with other start values)."""
        self.instance_name = instance_name
        self.tab = tab = self.table(self.DEFAULTS) if table is None else table
        reals = tab.reals()
        self.r = np.array([v.start for v in reals], dtype=float)
        self.ints: dict[str, int] = {v.name: int(v.start) for v in tab.vars if v.type != "Real"}
        self._real_names = [v.name for v in reals]
        caus = np.array([v.causality for v in reals], dtype=object)
        self._input_idx = np.flatnonzero(caus == "input").astype(np.intp)
        idx = self._input_idx  # the inputs as one view of the buffer where they are consecutive (do_step's check)
        self._input_block = (self.r[idx[0]:idx[-1] + 1] if idx.size and idx[-1] - idx[0] + 1 == idx.size
                             else None)
        self._output_mask = caus == "output"
        self._param_mask = caus == "parameter"
        self.view = {grp: self.r[sl] for grp, sl in tab.groups.items()}  # stable views into the buffer
        self._monitor_mask = self._group_mask(self.MONITOR_GROUPS)
        self._partial_mask = self._group_mask(self.PARTIAL_GROUPS)  # inputs whose change needs only a partial evaluation
        self._state_mask = self._group_mask(self.STATE_GROUPS if self.STATE_OUTPUTS else ())
        undeclared = self._state_mask & ~np.array([v.causality == "output" and v.depends_on == () for v in reals],
                                                  dtype=bool)
        if undeclared.any():  # a state output must depend on no input, or an input set would leave it stale
            raise UnitError(f"internal: STATE_GROUPS output {self._real_names[int(np.argmax(undeclared))]} "
                            "is not declared to depend on no input")
        self._vr_map = np.full(0, -1, dtype=np.intp)
        self._slots: dict = {}
        self.fresh = Freshness.NONE
        self._ready = False  # the unit is built (initialize succeeded)
        self._init_mode = False
        self._params_changed = False  # a parameter was set after the unit was built
        self._time = self._t_start = 0.0
        self._h0: float | None = None  # the first communication step size (the master's grid)
        self._error: str | None = None

    def _group_mask(self, groups) -> np.ndarray:
        m = np.zeros(self.r.size, dtype=bool)
        for grp in groups:
            m[self.tab.groups[grp]] = True
        return m

    def _map_value_references(self, vr_to_real: dict) -> None:
        """value reference -> buffer index of every Real (the binding numbers them)."""
        nvr = max(vr_to_real) + 1 if vr_to_real else 0
        self._vr_map = np.full(nvr, -1, dtype=np.intp)
        for vr, i in vr_to_real.items():
            self._vr_map[vr] = i
        self._slots.clear()

    # -- group views -------------------------------------------------------------------
    def g(self, group: str) -> np.ndarray:
        """Writable view of a variable group in the buffer."""
        return self.view[group]

    # -- the state machine -------------------------------------------------------------
    def _need(self, idx) -> Freshness:
        """The level a read of buffer indices ``idx`` needs."""
        out = self._output_mask[idx]
        if not out.any():
            return Freshness.NONE
        if self._monitor_mask[idx].any():
            return Freshness.ALL
        if self._state_mask[idx][out].all():
            return Freshness.STATE
        return Freshness.OUTPUTS

    def _lowered_by_set(self, idx) -> Freshness:
        """The level at most left by a set of buffer indices ``idx``."""
        if self._param_mask[idx].any():
            return Freshness.NONE
        if self._partial_mask[idx].all():
            return Freshness.PARTIAL
        return Freshness.STATE

    def _lower(self, level: Freshness) -> None:
        if level < self.fresh:
            self.fresh = level

    def _raise_to(self, need: Freshness) -> None:
        """Run the evaluations that bring the level up to ``need`` (each only if needed)."""
        f = self.fresh
        if need <= f:
            return
        # (each hook guarded as _guarded does, written out: this runs at every exchange)
        try:
            if need == _STATE and self.STATE_OUTPUTS:
                self.compute_state_outputs()
                self.fresh = _STATE
                return
            if f < _OUTPUTS:
                if f == _PARTIAL:
                    self.compute_outputs_partial()
                else:
                    self.compute_outputs()
                self.fresh = f = _OUTPUTS
            if need == _ALL and f < _ALL:
                self.compute_monitors()
                self.fresh = _ALL
        except Exception as exc:  # never raised through the C layer; the level stays where it got
            self._report(exc)

    # -- bulk access by value reference ------------------------------------------------
    def _slot(self, vrs) -> _Slot:
        key = tuple(vrs)
        s = self._slots.get(key)
        if s is None:
            idx = self._vr_map[np.asarray(key, dtype=np.intp)] if key else np.zeros(0, dtype=np.intp)
            if np.any(idx < 0):
                raise TypeError(f"{self.instance_name}: value reference is not a Real in {key}")
            contiguous = idx.size > 0 and np.array_equal(idx, np.arange(idx[0], idx[0] + idx.size))
            sel = slice(int(idx[0]), int(idx[0]) + idx.size) if contiguous else idx
            s = _Slot(sel, self._need(idx), self._lowered_by_set(idx), bool(self._param_mask[idx].any()))
            self._slots[key] = s
        return s

    # (set_reals, get_reals and step_to run for every unit at every exchange: the state
    # machine's checks are written out in them rather than called)
    def set_reals(self, vrs, values) -> None:
        s = self._slots.get(tuple(vrs)) or self._slot(vrs)
        self.r[s.sel] = values
        if s.lower_to < self.fresh:  # _lower
            self.fresh = s.lower_to
        if s.touches_par and self._ready:
            self._params_changed = True

    def get_reals(self, vrs) -> list:
        s = self._slots.get(tuple(vrs)) or self._slot(vrs)
        if s.need > self.fresh or self._init_mode:
            if self._init_mode and s.need and (not self._ready or self._params_changed) and self._error is None:
                self._build()
            if self._ready:
                self._raise_to(s.need)
        return self.r[s.sel].tolist()

    def set_one(self, i: int, x) -> None:
        """Buffer index ``i`` set on its own (start values, a binding's per-variable setter)."""
        self.r[i] = x
        self._lower(self._lowered_by_set(np.array([i], dtype=np.intp)))
        if self._param_mask[i] and self._ready:
            self._params_changed = True

    def set_int(self, name: str, x) -> None:
        """Integer variable ``name`` (all of them are parameters)."""
        self.ints[name] = int(x)
        self._lower(Freshness.NONE)
        if self._ready:
            self._params_changed = True

    def _guarded(self, compute) -> bool:
        """Run one of the compute hooks; an exception is reported, never raised through
        the C layer. Whether it succeeded."""
        try:
            compute()
            return True
        except Exception as exc:
            self._report(exc)
            return False

    # -- lifecycle -----------------------------------------------------------------------
    def setup(self, start_time: float) -> None:
        self._time = self._t_start = float(start_time)

    def enter_init(self) -> None:
        self._init_mode = True

    def exit_init(self) -> None:
        self._init_mode = False
        if (not self._ready or self._params_changed) and self._error is None:
            self._build()

    def _build(self) -> None:
        try:
            self._ready = False
            self.fresh = Freshness.NONE
            self.initialize()
            self._ready = True
            self._params_changed = False
        except Exception as exc:
            self._report(exc)

    def step_to(self, current_time: float, step_size: float) -> bool:
        """One communication step (fmi2DoStep): False (logged) on any failure."""
        if self._error is not None:
            self._log_error(f"{self.instance_name}: cannot step after an error: {self._error}")
            return False
        if not self._ready:
            self._report(UnitError("doStep called before initialization succeeded"))
            return False
        try:
            inputs = self._input_block if self._input_block is not None else self.r[self._input_idx]
            if not math.isfinite(np.add.reduce(inputs)):  # a NaN or inf input makes the sum one
                bad = self._input_idx[~np.isfinite(self.r[self._input_idx])]
                names = ", ".join(self._real_names[i] for i in bad[:6])
                if bad.size:  # (else finite inputs whose sum overflowed)
                    raise UnitError(f"input {names} is not finite (NaN or inf)")
            t, h = self._on_grid(float(current_time), float(step_size))
            self.fresh = Freshness.NONE  # (before the step: a failed step leaves no output current either)
            self.step(t, h)
            self._time = self._on_grid(t + h, h)[0]
            return True
        except Exception as exc:
            self._report(exc, t=float(current_time))
            return False

    def _on_grid(self, t: float, h: float) -> tuple[float, float]:
        """(t, h) put on the master's grid t_start + n h0 (h0: the first step size) where
        they are on it up to rounding. Masters keep time as an integer count (ours: steps;
        libcosim: nanoseconds) and hand over its image in doubles: libcosim's h is the
        difference of two converted time points, off by an ulp of t (3.5e-15 s at 20 s),
        and n h would carry that error times n (7e-12 s at 20 s: enough to put a
        reference window edge such as start < t on the other side than in the monolithic
        run). A step size that differs from h0 by more than 1e-9 h0 is taken as it is."""
        h0 = self._h0
        if h0 is None:
            h0 = self._h0 = h
        if h != h0 and abs(h - h0) <= 1e-9 * h0:
            h = h0
        n = round((t - self._t_start) / h0)
        tg = self._t_start + n * h0
        return (tg if abs(tg - t) <= 1e-9 * h0 else t), h

    def _report(self, exc, t=None) -> None:
        t = self._time if t is None else t
        if isinstance(exc, (UnitError, FloatingPointError, ValueError)):
            msg = f"{self.instance_name} at t = {t:.6g} s: {exc}"
        else:
            msg = f"{self.instance_name} at t = {t:.6g} s: {exc!r}\n{traceback.format_exc()}"
        self._error = msg
        self._log_error(msg)

    def _log_error(self, msg: str) -> None:  # pragma: no cover - provided by the binding
        raise NotImplementedError

    # -- the unit's state ------------------------------------------------------------------
    def get_state(self) -> dict:
        return {"r": self.r.copy(), "ints": list(self.ints.values()), "time": self._time,
                "extra": self.extra_state()}

    def set_state(self, state: dict) -> bool:
        """Restore a state of ``get_state`` (False, logged, if that fails)."""
        try:
            self.r[:] = state["r"]
            self.ints.update(zip(list(self.ints), state["ints"]))
            self._time = state["time"]
            self.fresh = Freshness.NONE
            self.restore_extra_state(state["extra"])
            return True
        except Exception as exc:
            self._report(exc)
            return False

    # -- subclass hooks ------------------------------------------------------------------
    def initialize(self) -> None:
        """Build the unit from the parameters (exit initialization mode)."""

    def step(self, t: float, dt: float) -> None:
        raise NotImplementedError

    def compute_outputs(self) -> None:
        raise NotImplementedError

    def compute_outputs_partial(self) -> None:
        """The outputs after a change of PARTIAL_GROUPS inputs only (default: all of them)."""
        self.compute_outputs()

    def compute_monitors(self) -> None:
        """Outputs of MONITOR_GROUPS (after compute_outputs)."""

    def compute_state_outputs(self) -> None:
        """(With STATE_OUTPUTS) the STATE_GROUPS outputs from the current state; any other
        output it writes stays stale (the next read of one evaluates in full)."""
        self.compute_outputs()

    def extra_state(self):
        return None

    def restore_extra_state(self, state) -> None:
        pass


class PlantAdapter(UnitAdapter):
    """Base of the vehicle and manipulator adapters: a unit of ``uvmms_physics.units``
    (``self.unit``, built by initialize) fed from the inputs by ``_load_inputs``, stepped,
    and evaluated when an output is read. A step writes no outputs: the evaluation that
    the next output read triggers would overwrite them before anyone could read them."""

    def _load_inputs(self, rates: bool) -> None:  # pragma: no cover - abstract
        raise NotImplementedError

    def step(self, t, dt):
        self._load_inputs(rates=True)
        self.unit.step(dt)

    def extra_state(self):
        return self.unit.get_state()

    def restore_extra_state(self, s):
        if s is not None:
            self.unit.set_state(s)
