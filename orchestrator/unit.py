"""What the master needs of a unit: the ``Unit`` protocol, and the plain data it describes
itself with (``Variable``, ``Capabilities``).

A unit is anything that implements this protocol: an FMI 2.0 FMU loaded with fmpy
(``orchestrator.fmi2``), an in-process Python object (``orchestrator.inprocess``), a
proxy to another process. The master (``orchestrator.master``) and its algorithms
(``orchestrator.algorithms``) see units only through it: they never look at a
modelDescription or an FMI call. Everything version specific lives in one module per
version (``fmi2.py``, ``fmi3.py`` beside it, chosen by ``fmu.open_fmu``).

Values move in *transfers*: a fixed list of variables of one type, made once by
``unit.transfer(names)`` and then moved as a whole by ``unit.get(t)`` (the unit fills
``t.values``) and ``unit.set(t)`` (the unit takes ``t.values``). The master makes its
transfers once, when it plans the exchange, so a unit may precompute whatever a bulk
move needs (FMI value references, ctypes pointers, indices into its own arrays).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Mapping, Protocol, Sequence, runtime_checkable

import numpy as np

CAUSALITIES = ("input", "output", "parameter", "calculatedParameter", "local", "independent")


@dataclass
class Variable:
    """One variable of a unit, as plain data: the attributes the master reads (the same
    names as fmpy's ModelVariable, so an FMU's variables serve as they are)."""

    name: str
    type: str = "Real"  # Real, Integer, Enumeration, Boolean or String (orchestrator.values.TYPES)
    causality: str = "local"  # one of CAUSALITIES
    unit: str | None = None  # SI unit, e.g. "m/s" (None: unspecified, matches any)
    start: object = None  # start value (an in-process unit's value before anything is set)
    description: str = ""


@dataclass(frozen=True)
class Capabilities:
    """What a unit can do, as the master asks (FMI 2.0's capability flags, by meaning).

    can_get_set_state: get_state/set_state/free_state work (the predictor-corrector rolls
        the unit back); without, the unit is *held* (stepped once per step).
    can_interpolate_inputs: ``derivative_transfer`` sets first derivatives of Real inputs,
        which the unit extrapolates over the step.
    can_handle_variable_step: the unit accepts a communication step that changes.
    default_step: the step the unit was made for (s), or None."""

    can_get_set_state: bool = False
    can_interpolate_inputs: bool = False
    can_handle_variable_step: bool = True
    default_step: float | None = None


@dataclass
class Transfer:
    """A fixed list of variables of one type moved in one call. ``values``: float64
    (Real), int32 (Integer, Enumeration; Boolean as 0/1) or objects (String). A unit may
    subclass it to keep what its bulk move needs."""

    names: list[str]
    type: str = "Real"
    values: np.ndarray = field(init=False)

    def __post_init__(self):
        self.names = list(self.names)
        self.n = len(self.names)
        self.values = new_values(self.type, self.n)


def new_values(vtype: str, n: int) -> np.ndarray:
    """The value array of a transfer of ``n`` variables of type ``vtype``."""
    if vtype == "Real":
        return np.zeros(n)
    if vtype == "String":
        return np.full(n, "", dtype=object)
    return np.zeros(n, dtype=np.int32)  # Integer, Enumeration, Boolean (0/1)


class UnitFailure(RuntimeError):
    """A unit's call failed; carries the unit name, the time, the call and the unit's
    last messages (the master turns it into a SimulationError naming the unit and time)."""

    SHOWN_LINES = 3  # of the unit's messages, shown in the text

    def __init__(self, unit: str, time: float, call: str, messages, reason: str | None = None):
        self.unit, self.time, self.call, self.messages = unit, time, call, list(messages)
        shown = self.messages[-self.SHOWN_LINES:]
        if reason and not shown:
            shown = [reason]
        detail = "; ".join(shown) if shown else "no message from the unit"
        super().__init__(f"unit {unit!r} failed in {call} at t = {time:.6g} s: {detail}")


@runtime_checkable
class Unit(Protocol):
    """The interface between the master and one unit.

    Description (plain data, read when the master plans the exchange):
      name           the instance name (the component's name in the system)
      variables      name -> Variable (type, causality, unit)
      dependencies   output name -> the input names it depends on directly (an empty
                     list: none; None: every input, FMI 2.0's default when undeclared)
      capabilities   Capabilities
    Values: ``transfer(names)`` (one type), ``get(transfer)``, ``set(transfer)``;
    ``derivative_transfer(names)`` for the first derivatives of Real inputs when
    ``capabilities.can_interpolate_inputs``.
    Lifecycle: set_start_values(dict) -> setup(t0, stop) -> enter_init -> (exchange) ->
    exit_init -> do_step(t, h) ... -> close. ``time`` is the unit's time (the
    algorithms set it after each step; failures report it).
    State: get_state() -> an opaque object; set_state(s); free_state(s).
    A failing call raises UnitFailure."""

    name: str
    time: float
    variables: Mapping[str, Variable]
    dependencies: Mapping[str, Sequence[str] | None]
    capabilities: Capabilities

    def transfer(self, names: Sequence[str]) -> Transfer: ...
    def get(self, t: Transfer) -> np.ndarray: ...
    def set(self, t: Transfer) -> None: ...
    def set_start_values(self, values: dict) -> None: ...
    def setup(self, start_time: float, stop_time: float | None) -> None: ...
    def enter_init(self) -> None: ...
    def exit_init(self) -> None: ...
    def do_step(self, t: float, h: float) -> None: ...
    def get_state(self): ...
    def set_state(self, state) -> None: ...
    def free_state(self, state) -> None: ...
    def close(self) -> None: ...


def type_of(unit, name: str) -> str:
    """The type of ``unit``'s variable ``name``; KeyError naming the unit if it has none."""
    try:
        return unit.variables[name].type
    except KeyError:
        raise KeyError(f"unit {unit.name!r} has no variable {name!r}") from None


def transfers(unit, names: Sequence[str]) -> list:
    """``unit``'s transfers of ``names`` of mixed types: one per type, in the order the
    types first occur in ``names``."""
    by_type: dict[str, list[str]] = {}
    for n in names:
        by_type.setdefault(type_of(unit, n), []).append(n)
    return [unit.transfer(ns) for ns in by_type.values()]


def get_all(pairs) -> list:
    """The values of every (unit, transfer) in ``pairs``, in order (what an observer reads
    at once). A unit that can be asked ahead (``request`` and ``collect``: a proxy of
    ``orchestrator.parallel``) is asked before any is read, so that one message per worker
    process serves all of its units."""
    ahead = [(u, t) for u, t in pairs if hasattr(u, "request")]
    if not ahead:
        return [u.get(t) for u, t in pairs]
    for u, t in ahead:
        u.request(t)
    return [u.collect(t) if hasattr(u, "request") else u.get(t) for u, t in pairs]
