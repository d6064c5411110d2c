"""Base class of every uvmms FMU slave (pythonfmu 0.7.0).

* All Real variables live in one numpy buffer ``self.r``; get_real/set_real move values
  in bulk through cached index arrays (pythonfmu's default loops per variable).
* Outputs are computed lazily: setting an input marks them stale; reading an output
  after that recomputes them first. This is what gives the declared direct feedthrough.
  A unit may name input groups (``PARTIAL_GROUPS``) after whose change alone a cheaper
  ``compute_outputs_partial`` gives the same outputs as ``compute_outputs`` (a step, a
  state restore or any other input makes the next read a full evaluation): no
  evaluation is done twice at one communication point. Outputs declared to depend on
  no input (functions of the state: positions, velocities) are never evaluated again
  for an input change; after a step a unit with ``STATE_OUTPUTS`` writes just those
  (``compute_state_outputs``) when only they are read, as a sweep does before it sets
  the inputs that the other outputs need.
* Outputs are valid in initialization mode as well (the FMI 2.0 InitialUnknowns): the
  first output read there builds the unit from the parameters set so far, and exit
  initialization mode rebuilds it only if a parameter changed since. A master that
  propagates initial values in initialization mode (libcosim) and one that does so after
  it (ours) therefore see the same values.
* ``do_step`` never lets an exception escape (that would be fmi2Fatal and destroy the
  instance): it logs the reason, naming the unit, the time and the variable, and
  returns fmi2Discard. Non-finite inputs are rejected the same way.
* FMU state get/set copies the buffer and the subclass's own state; serialised state is
  plain arrays with a header and checks (fmu_state.py), never pickle: a buffer this FMU did
  not write is refused, the instance untouched. pythonfmu's binary turns any exception here
  into fmi2Fatal (and destroys the instance), so the refusal surfaces at fmi2SetFMUstate of
  that state: an error logged with the reason, the state left as it was.
"""
from __future__ import annotations

import math
import sys
import traceback

import numpy as np
from pythonfmu import Fmi2Causality, Fmi2Slave, Fmi2Variability, Integer, Real
from pythonfmu.enums import Fmi2Status

from . import fmu_state
from .params import with_start_values
from .variables import Table

_MODULE_DICT_REFS: list = []


def _balance_module_dict_ref(cls) -> None:
    """Compensate a reference-count bug of the pythonfmu 0.7.0 binary.

    On every instantiation its findClass() takes the slave module's namespace with
    PyModule_GetDict (a borrowed reference) and later Py_DECREFs it. Each instantiation
    thus takes one reference it never owned; once the count reaches zero the module's
    namespace is freed while still in use: a crash on a later instantiation, or heap
    corruption found at exit ("corrupted double-linked list"). One extra reference per
    instantiation, held for the life of the process, restores the balance (the generated
    module also holds one of its own, so the count never reaches zero in between)."""
    mod = sys.modules.get(cls.__module__)
    if mod is not None:
        _MODULE_DICT_REFS.append(mod.__dict__)


class RejectedState:
    """What _fmu_state_from_bytes returns for a buffer it refuses (pythonfmu's binary makes
    any exception there fmi2Fatal): fmi2SetFMUstate of this object logs the reason as an
    error and changes nothing."""

    def __init__(self, reason: str):
        self.rejected = reason


class UnitError(Exception):
    """A problem to report to the importer (bad parameter, diverging state...)."""


class BulkSlave(Fmi2Slave):
    author = "uvmms"
    license = "MIT"
    version = "0.1.0"
    DEFAULTS: dict = {}  # set by the generated module: the unit's description (system data)
    MONITOR_GROUPS: tuple = ()  # output groups computed only when read (compute_monitors)
    STATE_OUTPUTS = False  # True: compute_state_outputs serves a read of state-only outputs after a step
    PARTIAL_GROUPS: tuple = ()  # input groups whose change alone compute_outputs_partial serves

    @classmethod
    def table(cls, defaults: dict) -> Table:  # pragma: no cover - abstract
        raise NotImplementedError

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        _balance_module_dict_ref(type(self))
        doc = self.__class__.__doc__
        self.description = " ".join(doc.strip().split("\n\n")[0].split()) if doc else None  # first paragraph
        # (an FMU's per-system copy carries its own start values in its resources)
        self.tab = tab = with_start_values(self.table(self.DEFAULTS), kwargs.get("resources"))
        reals = tab.reals()
        self.r = np.array([v.start for v in reals], dtype=float)
        self.ints: dict[str, int] = {}
        self._vr_to_real = {}
        self._real_names = [v.name for v in reals]
        self._input_idx = np.array([i for i, v in enumerate(reals) if v.causality == "input"], dtype=np.intp)
        idx = self._input_idx  # the inputs as one view of the buffer where they are consecutive (do_step's check)
        self._input_block = (self.r[idx[0]:idx[-1] + 1] if idx.size and idx[-1] - idx[0] + 1 == idx.size
                             else None)
        self._output_mask = np.array([v.causality == "output" for v in reals], dtype=bool)
        # outputs declared to depend on no input (depends_on=()): functions of the state alone
        self._state_out_mask = np.array([v.causality == "output" and v.depends_on == () for v in reals], dtype=bool)
        self._param_mask = np.array([v.causality == "parameter" for v in reals], dtype=bool)
        ri = 0
        for v in tab.vars:
            caus = {"parameter": Fmi2Causality.parameter, "input": Fmi2Causality.input,
                    "output": Fmi2Causality.output}[v.causality]
            var_kw = dict(causality=caus, description=f"{v.description} [{v.unit}]")
            if v.causality == "parameter":
                var_kw["variability"] = Fmi2Variability.fixed
            if v.type == "Real":
                i = ri
                sv = Real(v.name, getter=(lambda i=i: float(self.r[i])),
                          setter=(lambda x, i=i: self._set_one(i, x)), **var_kw)
                self.register_variable(sv, nested=False)
                self._vr_to_real[sv.value_reference] = i
                ri += 1
            else:
                self.ints[v.name] = int(v.start)
                sv = Integer(v.name, getter=(lambda n=v.name: self.ints[n]),
                             setter=(lambda x, n=v.name: self._set_int(n, x)), **var_kw)
                self.register_variable(sv, nested=False)
        nvr = max(self.vars) + 1 if self.vars else 0
        self._vr_map = np.full(nvr, -1, dtype=np.intp)
        for vr, i in self._vr_to_real.items():
            self._vr_map[vr] = i
        self.view = {grp: self.r[sl] for grp, sl in tab.groups.items()}  # stable views into the buffer
        mon = set()
        for grp in self.MONITOR_GROUPS:
            mon.update(range(tab.groups[grp].start, tab.groups[grp].stop))
        self._monitor_mask = np.zeros(len(reals), dtype=bool)
        self._monitor_mask[list(mon)] = True
        self._full_mask = np.ones(len(reals), dtype=bool)  # setting one of these: a full evaluation
        for grp in self.PARTIAL_GROUPS:
            self._full_mask[tab.groups[grp]] = False
        self._slots: dict = {}
        self._stale = True
        self._partial_stale = False  # only PARTIAL_GROUPS inputs changed since the last evaluation
        self._state_fresh = False  # the state-only outputs are up to date (compute_state_outputs)
        self._monitor_stale = True
        self._ready = False
        self._init_mode = False
        self._params_changed = False  # a parameter was set after the unit was built
        self._time = self._t_start = 0.0
        self._h0: float | None = None  # the first communication step size (the master's grid)
        self._error: str | None = None

    # -- group views -------------------------------------------------------------------
    def g(self, group: str) -> np.ndarray:
        """Writable view of a variable group in the buffer."""
        return self.view[group]

    # -- bulk access ---------------------------------------------------------------------
    def _slot(self, vrs):
        key = tuple(vrs)
        s = self._slots.get(key)
        if s is None:
            idx = self._vr_map[np.asarray(key, dtype=np.intp)]
            if np.any(idx < 0):
                raise TypeError(f"{self.instance_name}: value reference is not a Real in {key}")
            touches_out = bool(np.any(self._output_mask[idx]))
            touches_mon = bool(np.any(self._monitor_mask[idx]))
            touches_par = bool(np.any(self._param_mask[idx]))
            touches_full = bool(np.any(self._full_mask[idx]))
            state_only = touches_out and bool(np.all(self._state_out_mask[idx]))
            contiguous = idx.size > 0 and np.array_equal(idx, np.arange(idx[0], idx[0] + idx.size))
            s = (slice(int(idx[0]), int(idx[0]) + idx.size) if contiguous else idx, touches_out, touches_mon,
                 touches_par, touches_full, state_only)
            self._slots[key] = s
        return s

    def _set_one(self, i, x):
        self.r[i] = x
        self._stale = self._monitor_stale = True
        self._state_fresh = False
        if self._param_mask[i] and self._ready:
            self._params_changed = True

    def _set_int(self, name, x):
        self.ints[name] = int(x)
        self._stale = self._monitor_stale = True
        self._state_fresh = False
        if self._ready:
            self._params_changed = True

    def set_real(self, vrs, values):
        sl, _, _, touches_par, touches_full, _ = self._slot(vrs)
        self.r[sl] = values
        self._monitor_stale = True
        if touches_full:
            self._stale = True
        else:
            self._partial_stale = True
        if touches_par:
            self._state_fresh = False
            if self._ready:
                self._params_changed = True

    def get_real(self, vrs):
        sl, touches_out, touches_mon, _, _, state_only = self._slot(vrs)
        if touches_out and self._init_mode and (not self._ready or self._params_changed) and self._error is None:
            self._build()
        if touches_out and self._ready:
            # outputs of the state alone: no evaluation when only inputs changed since the last
            # one, and only compute_state_outputs after a step (the inputs are set after it)
            if self._stale:
                if not state_only or not self.STATE_OUTPUTS:
                    self._refresh()
                elif not self._state_fresh:
                    self._refresh_state()
            elif self._partial_stale and not state_only:
                self._refresh_partial()
            if touches_mon and self._monitor_stale:
                self._refresh_monitors()
        return self.r[sl].tolist()

    def _guarded(self, compute) -> bool:
        """Run one of the compute hooks; an exception is reported, never raised through
        the C layer. Whether it succeeded."""
        try:
            compute()
            return True
        except Exception as exc:
            self._report(exc)
            return False

    def _refresh(self):
        if self._guarded(self.compute_outputs):
            self._stale = self._partial_stale = False
            self._state_fresh = True

    def _refresh_state(self):
        if self._guarded(self.compute_state_outputs):
            self._state_fresh = True

    def _refresh_partial(self):
        if self._guarded(self.compute_outputs_partial):
            self._partial_stale = False

    def _refresh_monitors(self):
        if self._guarded(self.compute_monitors):
            self._monitor_stale = False

    # -- lifecycle -----------------------------------------------------------------------
    def setup_experiment(self, start_time, stop_time=None, tolerance=None):
        self._time = self._t_start = float(start_time)

    def enter_initialization_mode(self):
        self._init_mode = True

    def exit_initialization_mode(self):
        self._init_mode = False
        if (not self._ready or self._params_changed) and self._error is None:
            self._build()

    def _build(self):
        try:
            self._ready = False
            self.initialize()
            self._ready = True
            self._params_changed = False
            self._stale = self._monitor_stale = True
            self._state_fresh = False
        except Exception as exc:
            self._report(exc)

    def do_step(self, current_time, step_size):
        if self._error is not None:
            self.log(f"{self.instance_name}: cannot step after an error: {self._error}", Fmi2Status.error)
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
            self.step(t, h)
            self._time = self._on_grid(t + h, h)[0]
            self._stale = self._monitor_stale = True
            self._state_fresh = False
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

    def _report(self, exc, t=None):
        t = self._time if t is None else t
        if isinstance(exc, (UnitError, FloatingPointError, ValueError)):
            msg = f"{self.instance_name} at t = {t:.6g} s: {exc}"
        else:
            msg = f"{self.instance_name} at t = {t:.6g} s: {exc!r}\n{traceback.format_exc()}"
        self._error = msg
        self.log(msg, Fmi2Status.error)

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
        """(With STATE_OUTPUTS) the outputs that depend on no input (declared
        ``depends_on=()``), at least, from the current state; any other output it writes
        stays stale (the next read of one evaluates in full)."""
        self.compute_outputs()

    def extra_state(self):
        return None

    def restore_extra_state(self, state) -> None:
        pass

    # -- FMU state -------------------------------------------------------------------------
    # Called by the FMU binary, so none of these may raise: an exception there is fmi2Fatal
    # and pythonfmu then destroys the instance.
    @classmethod
    def _state_layout(cls) -> tuple[bytes, int, int]:
        """(fingerprint, number of Reals, number of Integers) of this FMU's state."""
        lay = cls.__dict__.get("_STATE_LAYOUT")
        if lay is None:
            tab = cls.table(cls.DEFAULTS)
            names = [v.name for v in tab.vars]
            lay = (fmu_state.fingerprint(cls.__module__, cls.__name__, names), len(tab.reals()),
                   len(names) - len(tab.reals()))
            cls._STATE_LAYOUT = lay
        return lay

    def _get_fmu_state(self):
        return {"fp": self._state_layout()[0], "r": self.r.copy(), "ints": list(self.ints.values()),
                "time": self._time, "extra": self.extra_state()}

    def _set_fmu_state(self, state):
        # pythonfmu 0.7.0's binary returns fmi2OK here whatever this returns, and an exception
        # (fmi2Fatal; or fmi2Error with the binary edited and the references it drops given
        # back) made the host process crash at exit in 1 to 2 runs of 8 (measured): so a
        # refusal is logged as an error and returned, and the host sees fmi2OK
        if isinstance(state, RejectedState):
            self.log(f"{self.instance_name}: fmi2SetFMUstate: {state.rejected}", Fmi2Status.error)
            return False
        if not isinstance(state, dict) or state.get("fp") != self._state_layout()[0]:
            self.log(f"{self.instance_name} at t = {self._time:.6g} s: fmi2SetFMUstate: the state was not taken "
                     "from this FMU (another FMU's?); nothing changed", Fmi2Status.error)
            return False
        try:
            self.r[:] = state["r"]
            self.ints.update(zip(list(self.ints), state["ints"]))
            self._time = state["time"]
            self.restore_extra_state(state["extra"])
            self._stale = self._monitor_stale = True
            self._state_fresh = False
            return True
        except Exception as exc:
            self._report(exc)
            return False

    @staticmethod
    def _fmu_state_to_bytes(state) -> bytes:
        return fmu_state.encode(state["fp"], state["time"], state["r"], state["ints"], state["extra"])

    @classmethod
    def _fmu_state_from_bytes(cls, data: bytes):
        try:
            fp, n_real, n_int = cls._state_layout()
            state = fmu_state.decode(data, fp, n_real, n_int)
            state["fp"] = fp
            return state
        except fmu_state.StateRejected as exc:
            why = f"fmi2DeSerializeFMUstate: {exc}"
        except Exception as exc:  # never raise through the C layer but as below
            why = f"fmi2DeSerializeFMUstate: {exc!r}"
        return RejectedState(why)  # returned, never raised (see _set_fmu_state)


class PlantSlave(BulkSlave):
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
