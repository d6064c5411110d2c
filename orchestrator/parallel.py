"""Units stepped in parallel: FMUs in worker processes, values through shared memory.

A pythonfmu FMU runs its slave in Python and holds the interpreter lock for its whole
fmi2DoStep and fmi2Get/Set: threads in one process step them one after another (measured:
a thread pool was slower than sequential stepping). So, as Ecos's proxy-fmu and
libcosim's fmu-proxy do, a *group* of FMUs is moved into a worker process of its own
(this Python started as a plain child process, joined by a socket pair; it loads them
with fmpy through ``orchestrator.fmi2``, exactly as the master would). In the master each of them is a
``ProxyUnit``: the ``Unit`` protocol (``orchestrator.unit``), so the algorithms and the
exchange plan see nothing new.

The exchange. The exchange plan's values move through shared memory without the master
touching them (``ParallelPlan``: the connection vector is shared, each process moves its
own units' values). Calls the master makes on a unit directly go to its worker as
messages over a socket (plain pickles: multiprocessing's own pickler copies its reducer
table on every message); the worker runs them in order and answers only the messages
that ask for an answer:

* ``set`` copies the values into the transfer's slot of float64 in shared memory
  (Integer, Enumeration and Boolean values are exact there; Strings travel in the
  messages) and queues the call;
* ``do_step`` queues the step; ``start`` sends what is queued: the worker starts at once;
* ``get`` sends what is queued with a request for an answer and waits for it; the values
  are then in the slot;
* ``get_state`` / ``set_state`` / ``free_state``: the FMU state stays in the worker, under a
  number the master chose; the predictor-corrector rolls back through the proxy.

A slot is written again only after the worker has answered a message sent after the call
that read it. Each unit receives exactly the calls, with exactly the values, that it
would receive in the master, in the same order: the results are bit-identical to
sequential stepping (``tests/test_parallel.py`` compares the arrays exactly).

What may step at once. The algorithms step a list of units with ``Algorithm.advance``,
which starts the units served elsewhere first (their ``do_step`` is one message per
worker) and then steps the master's own. The exchange plan is a ``ParallelPlan``: the
connection vector lives in shared memory, each process moves the values of its own units,
and a sweep waits for the workers only where a connection crosses between processes. So
the units upstream in the sweep (a hub whose motion the others need) are read before the
units downstream step or are read, and those then run in every process at once.

Faults. A unit's failure in a worker comes back as the ``UnitFailure`` it raised (unit,
time, call, the unit's messages); a worker that dies (a crash in an FMU's native code)
ends the run with ``unit '<name>' failed in <call> at t = ... s: its worker process
(pid ...) ended (exit code ...)``, the unit being the one the worker was running; the
rows recorded so far are kept (``orchestrator.run``). The worker ignores SIGINT (the
master takes Ctrl-C at a step boundary and closes its workers) and ends when the master's
end of its socket closes.

Choosing (``choose``): ``parallel`` is ``"off"``, ``"on"`` or ``"auto"``; the grouping
(``partition``) and the rule of ``auto`` are stated in their docstrings and in
``docs/master.md``; the run's metadata says what was chosen and why
(``Execution.parallel_info``).
"""
from __future__ import annotations

import multiprocessing
import os
import pickle
import signal
import socket
import subprocess
import sys
from multiprocessing.connection import Connection
from pathlib import Path
from collections import deque
from dataclasses import dataclass, field

import numpy as np

from .plan import ExchangePlan
from .unit import Transfer, UnitFailure, new_values, type_of
from .unit import transfers as _transfers

MODES = ("auto", "on", "off")
_HEADER = 4  # float64 at the start of a worker's first block: [0] the unit index the worker is running
_BLOCK_MIN = 1 << 15  # float64 per shared-memory block, at least


# -- the choice ----------------------------------------------------------------------------

@dataclass
class Plan:
    """What ``choose`` decided: ``groups`` (lists of component names, one per worker
    process; empty: sequential), ``mode`` (as asked) and ``reason`` (one line for the
    run's metadata)."""

    mode: str
    groups: list[list[str]] = field(default_factory=list)
    reason: str = ""

    @property
    def on(self) -> bool:
        return bool(self.groups)

    def describe(self) -> str:
        if not self.on:
            return f"off ({self.reason})"
        return (f"on: {len(self.groups) + 1} processes, workers: "
                + "; ".join(", ".join(g) for g in self.groups) + f" ({self.reason})")


# The rule of "auto" (bench/bench_parallel.py on this 2-core machine). A worker pays only
# when it gets a processor of its own and the work it takes off the master outweighs the
# messages of the exchange (about 4 answered messages per sweep, each a wake-up of the
# other process: 20-50 us on an idle machine, about 1 ms on a loaded one) and its start-up
# (a new Python loading its FMUs: 2-8 s). So "auto" steps in parallel only when
#   * the 1-min load average is below processors - 0.5 (it counts this process: about 1
#     while a run goes; so a processor is idle for the worker),
#   * every worker carries at least AUTO_MIN_VARIABLES variables (the per-step work of
#     its units' slaves grows with their variables; see docs/master.md for the systems),
#   * and the run has at least AUTO_MIN_STEPS macro steps (the start-up is paid once).
AUTO_MIN_VARIABLES = 1200
AUTO_MIN_STEPS = 2000
# On an idle 2-core machine (load 0.7, bench/bench_parallel.py --seconds 1 --pairs 2, 2026-12-24)
# parallel stepping was still slower in every case, including the two the rule above admits
# (step loop: 0.76x and 0.62x on the two largest systems of that bench; whole run with the start-up 0.41x,
# 0.27x). So "auto" does not step in parallel until a measurement shows a gain: set this to
# True where bench/bench_parallel.py does.
AUTO_PARALLEL_MEASURED_FASTER = False


def _eligible(c) -> bool:
    """A component that can run in a worker: an FMI 2.0 FMU file (in-process units and
    FMI 3.0 FMUs stay in the master)."""
    if c.unit is not None or not c.fmu:
        return False
    from .fmu_files import model_description

    return model_description(c.fmu).fmiVersion == "2.0"


def _weight(c) -> int:
    """The cost proxy of a component: its number of variables (what its slave's per-call
    Python and its kernels grow with)."""
    from .fmu_files import model_description

    return len(model_description(c.fmu).modelVariables)


def partition(system, n_workers: int) -> tuple[list[list[str]], int]:
    """Groups of components for ``n_workers`` worker processes, and the weight they carry.

    The rule (generic: it knows nothing of what the units model): the units joined to the
    most others (the *hubs*: a carrier body, a reference generator) are taken out of the
    connection graph, the most connected first, until no connected part carries more than
    1 / (n_workers + 1) of the weight; the parts (a plant unit and its controller; a chain of
    units and their controller) are then dealt, the heaviest first, to whichever of the master and
    the workers carries the least weight so far. The hubs, the units joined by a String
    connection (a String does not cross processes), a part of one unit joined to a
    hub and lighter than the mean unit (moved, it would add a crossing of the sweep for
    little work) and every unit that cannot run in a worker stay in the master."""
    from .system import component_variables

    comps = list(system.components)
    ok = {c.name: _eligible(c) for c in comps}
    by_name = {c.name: c for c in comps}
    for con in system.connections:  # String values do not cross processes: both ends stay
        if component_variables(by_name[con.src])[con.src_var].type == "String":
            ok[con.src] = ok[con.dst] = False
    w = {c.name: (_weight(c) if ok[c.name] else 1) for c in comps}
    nbr: dict[str, set] = {c.name: set() for c in comps}
    for con in system.connections:
        if con.src != con.dst:
            nbr[con.src].add(con.dst)
            nbr[con.dst].add(con.src)
    total = sum(w.values())
    hubs: list[str] = []
    while True:
        parts = _parts(nbr, hubs)
        if max((sum(w[n] for n in p) for p in parts), default=0) <= total / (n_workers + 1) or len(hubs) >= len(comps):
            break
        hubs.append(max((n for n in nbr if n not in hubs), key=lambda n: len(nbr[n] - set(hubs))))
    loads = [sum(w[n] for n in hubs)] + [0] * n_workers  # [master, workers...]
    groups: list[list[str]] = [[] for _ in range(n_workers)]
    order = {c.name: i for i, c in enumerate(comps)}
    for p in sorted(parts, key=lambda p: (-sum(w[n] for n in p), min(order[n] for n in p))):
        pw = sum(w[n] for n in p)
        light = len(p) == 1 and nbr[p[0]] & set(hubs) and pw < total / len(comps)
        if not all(ok[n] for n in p) or light:
            loads[0] += pw
            continue
        g = min(range(n_workers + 1), key=lambda i: loads[i])
        loads[g] += pw
        if g:
            groups[g - 1] += p
    groups = [sorted(g, key=order.get) for g in groups if g]
    return groups, sum(loads[1:])


def _parts(nbr: dict, removed: list) -> list[list[str]]:
    """The connected parts of the graph ``nbr`` without the nodes ``removed``."""
    seen, parts = set(removed), []
    for n in nbr:
        if n in seen:
            continue
        part, todo = [], [n]
        seen.add(n)
        while todo:
            m = todo.pop()
            part.append(m)
            for k in nbr[m]:
                if k not in seen:
                    seen.add(k)
                    todo.append(k)
        parts.append(part)
    return parts


def choose(system, mode: str = "off", *, n_steps: int | None = None, workers: int | None = None) -> Plan:
    """The parallel plan of ``system`` for ``mode`` ("off", "on", "auto"): "on" moves the
    groups of ``partition`` into ``workers`` processes (default: the processors less one,
    at least one); "auto" does so when the rule above holds (an idle processor,
    AUTO_MIN_VARIABLES, AUTO_MIN_STEPS) on a machine of two or more processors, in a
    process that may start child processes (a Dask worker is a daemonic process: it may
    not). ``n_steps``: the run's macro steps (None: not known, not counted)."""
    if mode not in MODES:
        raise ValueError(f"Unknown parallel mode {mode!r}. Must be one of {', '.join(map(repr, MODES))}.")
    if mode == "off":
        return Plan(mode, reason="sequential stepping, as asked")
    cpus = os.cpu_count() or 1
    n = workers or max(1, cpus - 1)
    daemon = multiprocessing.current_process().daemon
    if daemon:
        if mode == "on":
            raise ValueError("parallel stepping needs worker processes, and this process is daemonic "
                             "(a Dask or multiprocessing worker) so it may not start any: use parallel 'off'")
        return Plan(mode, reason="auto: sequential, this daemonic process may not start worker processes")
    groups, moved = partition(system, n)
    if not groups:
        if mode == "on":
            raise ValueError(f"system {system.name!r}: no unit can run in a worker process "
                             "(only FMI 2.0 FMU files can; in-process units and FMI 3.0 FMUs stay in the master)")
        return Plan(mode, reason="auto: sequential, no unit can run in a worker process")
    if mode == "on":
        return Plan(mode, groups, reason=f"as asked; {moved} variables moved to {len(groups)} worker(s)")
    per_worker = moved / len(groups)
    if cpus < 2:
        return Plan(mode, reason="auto: sequential, one processor")
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else 0.0
    if load >= cpus - 0.5:  # (the load average counts this process, about 1 while it runs)
        return Plan(mode, reason=f"auto: sequential, load average {load:.1f} >= {cpus - 0.5:g} "
                                 f"(no idle processor for a worker on this {cpus}-processor machine)")
    if per_worker < AUTO_MIN_VARIABLES:
        return Plan(mode, reason=f"auto: sequential, {per_worker:.0f} variables per worker < {AUTO_MIN_VARIABLES}")
    if n_steps is not None and n_steps < AUTO_MIN_STEPS:
        return Plan(mode, reason=f"auto: sequential, {n_steps} steps < {AUTO_MIN_STEPS}")
    if not AUTO_PARALLEL_MEASURED_FASTER:
        return Plan(mode, reason="auto: sequential, parallel stepping measured slower on an idle 2-core machine "
                                 "(bench/bench_parallel.py; --parallel on forces it)")
    return Plan(mode, groups, reason=f"auto: {per_worker:.0f} variables per worker >= {AUTO_MIN_VARIABLES}"
                + (f", {n_steps} steps >= {AUTO_MIN_STEPS}" if n_steps is not None else ""))


def open_units(components, plan: Plan | None, open_local) -> list:
    """The units of ``components`` (in their order): the members of ``plan.groups`` as
    proxies in one worker process per group (started first, so that they load their FMUs
    while the master loads its own), every other one made by ``open_local(c)``."""
    proxies: dict[str, ProxyUnit] = {}
    workers: list[Worker] = []
    made: list = []
    try:
        if plan is not None and plan.on:
            by_name = {c.name: c for c in components}
            for g in plan.groups:
                workers.append(Worker([by_name[n] for n in g]))
                proxies.update({u.name: u for u in workers[-1].units})
        for c in components:
            made.append(proxies[c.name] if c.name in proxies else open_local(c))
    except BaseException:
        for u in made:
            if not isinstance(u, ProxyUnit):
                u.close()
        for w in workers:
            w.close()
        raise
    return made


# -- the master's side -------------------------------------------------------------------

class ProxyTransfer(Transfer):
    """A transfer of a proxy: ``values`` in the master, ``slot`` (float64, shared memory)
    where the worker reads and writes them, ``tid`` its number in the worker."""

    def __init__(self, names, vtype: str, tid: int, slot):
        self.names, self.type, self.n = list(names), vtype, len(names)
        self.values = new_values(vtype, self.n)
        self.tid, self.slot = tid, slot
        self.busy_until = 0  # the worker reads the slot in this message (0: free)
        self.ready = 0  # a requested get: its values are in the slot once this message is answered


class ProxyState:
    """An FMU state kept in the worker, by number."""

    __slots__ = ("sid",)

    def __init__(self, sid: int):
        self.sid = sid


class Worker:
    """One worker process serving the FMUs of ``components`` (see the module docstring)."""

    def __init__(self, components):
        from multiprocessing import shared_memory

        self._shm_mod = shared_memory
        self.blocks: list = []
        self.xblocks: list = []  # the exchange's (ParallelPlan), owned by this worker
        self._new_block(_HEADER + 32 * sum(_weight(c) for c in components))
        self.header = self._arrays[0][:_HEADER]
        self.header[0] = -1
        self.used = _HEADER
        self.conn, self.proc = _start(self.blocks[0].name)
        self.queue: list = []
        self.sent = 0  # messages sent
        self.done = 0  # messages answered (the worker runs them in order: every earlier one is done too)
        self.asked: deque[int] = deque()  # the messages that wait for an answer
        self.dead: UnitFailure | None = None
        self.strings: dict[int, list] = {}  # String values of answered gets, by transfer
        self.ntrans = self.nstates = 0
        self.units = [ProxyUnit(self, i, c) for i, c in enumerate(components)]
        for u in self.units:
            self.queue.append(("open", u.index, u.name, u.path))
        self.flush(False)
        self.open_units = len(self.units)

    # shared memory
    def _new_block(self, n: int) -> None:
        blk = self._shm_mod.SharedMemory(create=True, size=8 * max(n, _BLOCK_MIN))
        self.blocks.append(blk)
        self._arrays = getattr(self, "_arrays", []) + [np.ndarray(blk.size // 8, dtype=np.float64, buffer=blk.buf)]
        self.used = 0
        if len(self.blocks) > 1:
            self.queue.append(("block", blk.name))

    def slot(self, n: int):
        """(block number, offset) and the view of ``n`` float64 in shared memory."""
        arr = self._arrays[-1]
        if self.used + n > arr.size:
            self._new_block(n)
            arr = self._arrays[-1]
        at = self.used
        self.used += n
        return (len(self.blocks) - 1, at), arr[at:at + n]

    def exchange_block(self, n: int):
        """A shared-memory block of ``n`` float64 for the exchange (``ParallelPlan``): (name, array)."""
        blk = self._shm_mod.SharedMemory(create=True, size=8 * max(n, 1))
        self.xblocks.append(blk)
        return blk.name, np.ndarray(n, dtype=np.float64, buffer=blk.buf)

    def run(self, kind: str, k: int) -> int:
        """Send segment ``k`` of the exchange ``kind`` (``ParallelPlan``); the message's number."""
        self.queue.append(("run", kind, k))
        return self.flush(True)

    # messages
    def flush(self, answer: bool) -> int:
        """Send what is queued (``answer``: the worker answers it); the message's number."""
        if not self.queue and not answer:
            return self.sent
        if self.dead is not None:
            raise self.dead
        batch, self.queue = self.queue, []
        try:
            self.conn.send_bytes(pickle.dumps((batch, answer), -1))
        except (BrokenPipeError, ConnectionResetError, OSError):
            self._died("send")
        self.sent += 1
        if answer:
            self.asked.append(self.sent)
        return self.sent

    def wait(self, n: int) -> None:
        """Until message ``n`` is answered (a failure in the worker is raised here)."""
        while self.done < n:
            if self.dead is not None:
                raise self.dead
            if not self.asked or self.asked[-1] < n:
                self.flush(True)
            try:
                answer = pickle.loads(self.conn.recv_bytes())
            except (EOFError, ConnectionResetError, OSError):
                self._died("recv")
            self.done = self.asked.popleft()
            if answer is not None:
                if answer[0] != "strings":
                    self._raise(answer)
                self.strings.update(answer[1])

    def sync(self) -> None:
        """Until everything sent and queued is done."""
        self.wait(self.flush(True))

    def _raise(self, failure) -> None:
        kind, *rest = failure
        if kind == "unit":
            unit, time, call, messages, detail = rest
            self.dead = UnitFailure(unit, time, call, messages, reason=detail)
            raise self.dead
        cls = {"KeyError": KeyError, "ValueError": ValueError, "TypeError": TypeError}.get(rest[0], RuntimeError)
        raise cls(rest[1])

    def _died(self, call: str):
        try:
            code = self.proc.wait(timeout=2.0)
        except subprocess.TimeoutExpired:
            code = None
        i = int(self.header[0]) if self.header[0] >= 0 else 0
        u = self.units[min(i, len(self.units) - 1)]
        how = f"exit code {code}" if code is None or code >= 0 else f"signal {signal.Signals(-code).name}"
        self.dead = UnitFailure(u.name, u.time, u.last_call, [],
                                reason=f"its worker process (pid {self.proc.pid}) ended ({how})")
        raise self.dead

    def cpu_time(self) -> float:
        """The worker process's CPU time (s), asked (one message each way)."""
        self.queue.append(("cpu",))
        self.sync()
        return self.strings.pop("cpu")

    def unit_closed(self) -> None:
        self.open_units -= 1
        if self.open_units == 0:
            self.close()

    def close(self) -> None:
        """Close the units, end the process (it returns from its loop), free the blocks."""
        if self.dead is None and self.proc.poll() is None:
            try:
                self.queue.append(("exit",))
                self.sync()
            except Exception:
                pass
        try:
            self.conn.close()
        except OSError:
            pass
        try:
            self.proc.wait(timeout=10.0)
        except subprocess.TimeoutExpired:  # our own child, by its handle
            self.proc.terminate()
            self.proc.wait(timeout=5.0)
        for blk in self.blocks + self.xblocks:  # unlinked; mapped until the arrays on it are gone (cv may still be read)
            try:
                blk.unlink()
            except FileNotFoundError:
                pass


class ProxyUnit:
    """A ``Unit`` whose FMU runs in a ``Worker``: the description is read here from the
    modelDescription; every call goes to the worker (see the module docstring)."""

    remote = True  # Algorithm.advance starts these first

    def __init__(self, worker: Worker, index: int, component):
        from .fmi2 import describe
        from .fmu_files import model_description

        self.worker, self.index, self.name, self.path = worker, index, component.name, str(component.fmu)
        self.md = model_description(self.path)
        self.variables, self.dependencies, self.capabilities = describe(self.md)
        self.time = 0.0
        self.last_call = "instantiate"
        self.messages: list[str] = []
        self._closed = False

    @property
    def can_get_set_state(self) -> bool:
        return self.capabilities.can_get_set_state

    def _q(self, op: tuple, call: str) -> None:
        self.last_call = call
        self.worker.queue.append(op)

    def _now(self, op: tuple, call: str) -> None:
        self._q(op, call)
        self.worker.sync()

    # transfers
    def type_of(self, name: str) -> str:
        return type_of(self, name)

    def transfer(self, names, *, derivative: bool = False) -> ProxyTransfer:
        names = list(names)
        types = {type_of(self, n) for n in names}
        if len(types) > 1:
            raise ValueError(f"unit {self.name!r}: one transfer cannot mix types {sorted(types)} ({names})")
        vtype = types.pop() if types else "Real"
        if derivative and (vtype != "Real" or any(self.variables[n].causality != "input" for n in names)):
            raise ValueError(f"unit {self.name!r}: input derivatives are for Real inputs ({names})")
        w = self.worker
        where, view = w.slot(0 if vtype == "String" else len(names))
        t = ProxyTransfer(names, vtype, w.ntrans, view)
        w.ntrans += 1
        self._q(("transfer", self.index, t.tid, names, derivative, where), "transfer")
        return t

    def derivative_transfer(self, names) -> ProxyTransfer:
        return self.transfer(names, derivative=True)

    def transfers(self, names):
        return _transfers(self, names)

    def request(self, t: ProxyTransfer) -> None:
        """Queue a get of ``t`` (``collect`` waits for it; the caller flushes the worker)."""
        self.last_call = "get"
        self.worker.queue.append(("get", self.index, t.tid))
        t.ready = self.worker.sent + 1

    def collect(self, t: ProxyTransfer) -> np.ndarray:
        w = self.worker
        if w.done < t.ready:
            w.wait(t.ready)
        if t.type == "String":
            t.values[:] = w.strings.pop(t.tid)
        else:
            t.values[:] = t.slot
        return t.values

    def get(self, t: ProxyTransfer) -> np.ndarray:
        self.request(t)
        self.worker.flush(True)
        return self.collect(t)

    def set(self, t: ProxyTransfer) -> None:
        w = self.worker
        if t.busy_until > w.done:
            w.wait(t.busy_until)
        self.last_call = "set"
        if t.type == "String":
            w.queue.append(("set", self.index, t.tid, list(t.values)))
        else:
            t.slot[:] = t.values
            w.queue.append(("set", self.index, t.tid, None))
        t.busy_until = w.sent + 1

    # lifecycle
    def set_start_values(self, values: dict) -> None:
        self._now(("start", self.index, dict(values)), "set start values")

    def setup(self, start_time: float, stop_time: float | None) -> None:
        self.time = start_time
        self._q(("setup", self.index, start_time, stop_time), "setupExperiment")

    def reset(self) -> None:
        self._now(("reset", self.index), "fmi2Reset")

    def enter_init(self) -> None:
        self._q(("enter", self.index), "enterInitializationMode")

    def exit_init(self) -> None:
        self._now(("exit_init", self.index), "exitInitializationMode")

    def do_step(self, t: float, h: float) -> None:
        """Queued: ``start`` sends it (``Algorithm.advance`` starts every worker's steps
        before the master steps its own units)."""
        self.time = t
        self._q(("step", self.index, t, h), "doStep")

    def start(self) -> None:
        """Send what is queued for this unit's worker (no answer awaited)."""
        self.worker.flush(False)

    def get_state(self):
        w = self.worker
        s = ProxyState(w.nstates)
        w.nstates += 1
        self._q(("get_state", self.index, s.sid), "getFMUstate")
        return s

    def set_state(self, state: ProxyState) -> None:
        self._q(("set_state", self.index, state.sid), "setFMUstate")

    def free_state(self, state: ProxyState) -> None:
        self._q(("free_state", self.index, state.sid), "freeFMUstate")

    def close(self) -> None:
        if self._closed:
            return
        self._closed = True
        w = self.worker
        if w.dead is None and w.proc.poll() is None:
            w.queue.append(("close", self.index))
        w.unit_closed()


class ParallelPlan(ExchangePlan):
    """The exchange plan (``orchestrator.plan``) run by the master and its workers together.

    The connection vector ``cv`` (and the slopes of ``set_rates``) live in shared memory:
    each side reads the outputs of its own units into it and sets its own units' inputs
    from it, so a worker moves the values between its units itself. A sweep is cut into
    *segments* at the stages where a connection crosses between the master and a worker (or
    two workers): between the gets and the sets of such a stage the master waits until
    every worker has done its part (one message and one answer per worker and segment), and
    each kind of exchange ends with every worker's answer, so the master reads a consistent
    ``cv`` after it. Each side keeps the order of the sequential plan for its own units."""

    KINDS = ("sweep", "coupled", "outputs", "inputs")

    def __init__(self, units, connections):
        super().__init__(units, connections)
        self.workers = list({id(u.worker): u.worker for u in self.units if isinstance(u, ProxyUnit)}.values())
        strings = [str(self.connections[int(c)]) for p in self.all_gets if p.store is self.cs for c in p.conns
                   if isinstance(p.unit, ProxyUnit) or self._crosses(int(c))]
        if strings:
            raise ValueError(f"parallel stepping moves no String connection between processes ({strings[0]})")
        n = len(self.connections)
        owner = self.workers[0]
        name, arr = owner.exchange_block(2 * n)
        cv, self.rs = arr[:n], arr[n:2 * n]
        old, self.cv = self.cv, cv
        for p in self.all_gets + self.all_sets + [q for g, st in self.coupled_stages for q in g + st]:
            if p.store is old:
                p.store = cv
        self._segs = {"sweep": self._segments(self.stages), "coupled": self._segments(self.coupled_stages),
                      "outputs": self._segments([(self.all_gets, [])]), "inputs": self._segments([([], self.all_sets)])}
        self._local_rates = [p for p in self.rate_ports if not isinstance(p.unit, ProxyUnit)]
        self._tails()
        for w in self.workers:
            plans = {k: [seg["remote"].get(id(w), []) for seg in segs] for k, segs in self._segs.items()}
            rates = [_port_op("r", p) for p in self.rate_ports if isinstance(p.unit, ProxyUnit) and p.unit.worker is w]
            w.queue.append(("exchange", name, n, plans, rates))
            w.has_rates, w.rates_at = bool(rates), 0

    def _group(self, unit_name: str):
        u = self.units[self.index[unit_name]]
        return id(u.worker) if isinstance(u, ProxyUnit) else None

    def _crosses(self, c: int) -> bool:
        con = self.connections[c]
        return self._group(con.src) != self._group(con.dst)

    def _segments(self, stages) -> list[dict]:
        """The stages cut where a connection crosses between processes: per segment the
        master's ports ("local": (get?, port)), each worker's port operations ("remote")
        and the workers that take part ("workers")."""
        segs, cur = [], self._segment()
        for gets, sets in stages:
            for p in gets:
                self._add(cur, "g", p)
            if any(self._crosses(int(c)) for p in sets for c in p.conns):
                segs.append(cur)
                cur = self._segment()
            for p in sets:
                self._add(cur, "s", p)
        segs.append(cur)
        return [sg for sg in segs if sg["local"] or sg["remote"]]

    @staticmethod
    def _segment() -> dict:
        return {"local": [], "remote": {}, "workers": {}}

    @staticmethod
    def _add(seg: dict, op: str, p) -> None:
        if isinstance(p.unit, ProxyUnit):
            w = p.unit.worker
            seg["remote"].setdefault(id(w), []).append(_port_op(op, p))
            seg["workers"][id(w)] = w
        else:
            seg["local"].append((op == "g", p))

    def _tails(self) -> None:
        """With one worker, the last segment of an exchange that only sets inputs is sent
        without waiting for its answer (nothing is read from it). The worker still reads
        ``cv`` there, so a later segment whose master-side gets write what it reads waits
        for it first (``_conflict``)."""
        self._tail = None  # (worker, message, kind) of a tail not known to be done
        self._conflict: dict = {}
        if len(self.workers) != 1:
            return
        reads, writes = {}, {}
        for kind, segs in self._segs.items():
            writes[kind] = [{int(c) for is_get, p in sg["local"] if is_get for c in p.conns} for sg in segs]
            last = segs[-1] if segs else None
            if last and not any(is_get for is_get, _ in last["local"]) and \
                    not any(op[0] == "g" for ops in last["remote"].values() for op in ops):
                last["tail"] = True
                reads[kind] = {int(c) for p in self._tail_ports(last) for c in np.arange(len(self.cv))[p]}
        for tk, r in reads.items():
            for kind, ws in writes.items():
                for k, w in enumerate(ws):
                    self._conflict[(tk, kind, k)] = bool(r & w)

    @staticmethod
    def _tail_ports(seg):
        """The connection indices (slices or arrays) the worker's sets of ``seg`` read."""
        return [op[3] for ops in seg["remote"].values() for op in ops]

    def _run(self, kind: str) -> None:
        segs = self._segs[kind]
        for k, seg in enumerate(segs):
            if self._tail is not None:
                w, n, tk = self._tail
                if w.done >= n:
                    self._tail = None
                elif self._conflict.get((tk, kind, k), True):
                    w.wait(n)
                    self._tail = None
            if seg.get("tail"):
                for w in seg["workers"].values():
                    w.queue.append(("run", kind, k))
                    self._tail = (w, w.flush(False), kind)
                asked = ()
            else:
                asked = [(w, w.run(kind, k)) for w in seg["workers"].values()]
            for is_get, p in seg["local"]:
                if is_get:
                    p.get()
                else:
                    p.set()
            for w, n in asked:
                w.wait(n)

    def sweep(self) -> None:
        self._run("sweep")

    def coupled_sweep(self) -> None:
        self._run("coupled")

    def get_outputs(self) -> None:
        self._run("outputs")

    def set_inputs(self) -> None:
        self._run("inputs")

    def set_rates(self, rates: np.ndarray) -> None:
        for w in self.workers:
            if w.has_rates and w.done < w.rates_at:
                w.wait(w.rates_at)  # (the worker read the slopes of the last call before they are written again)
        self.rs[:] = rates
        for w in self.workers:
            if w.has_rates:
                w.queue.append(("rates",))
                w.rates_at = w.sent + 1
        for p in self._local_rates:
            np.take(rates, p.conns, out=p.transfer.values)
            p.unit.set(p.transfer)


def _port_op(op: str, p) -> tuple:
    """A port of a proxy as the worker runs it: (op, unit index, transfer number, the
    connections (slice or indices), the transfer's elements (get) or None)."""
    return (op, p.unit.index, p.transfer.tid, p.at if op != "r" else p.conns, p.src if op == "g" else None)


def _start(first_block: str):
    """A worker process (this Python running ``main``) and the master's end of
    its socket pair. A plain child process, not multiprocessing's 'spawn', which imports the
    caller's main module again in the child (a script without a ``__main__`` guard would
    run itself there)."""
    here, child = socket.socketpair()
    root = str(Path(__file__).resolve().parents[1])
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([root] + [p for p in sys.path if p])
    try:
        proc = subprocess.Popen([sys.executable, "-c", "from orchestrator.parallel import main; main()",
                                 str(child.fileno()), first_block],
                                pass_fds=(child.fileno(),), env=env, stdin=subprocess.DEVNULL)
    finally:
        child.close()
    return Connection(here.detach()), proc


def _attach(name: str):
    """The shared-memory block ``name`` of the master, attached without handing it to this
    process's resource tracker (which would unlink it when the worker ends: CPython issue
    82300, fixed by ``track=False`` from Python 3.13)."""
    from multiprocessing import resource_tracker, shared_memory

    if sys.version_info >= (3, 13):
        return shared_memory.SharedMemory(name=name, track=False)
    blk = shared_memory.SharedMemory(name=name)
    resource_tracker.unregister(blk._name, "shared_memory")
    return blk


# -- the worker's side -------------------------------------------------------------------

def _serve(conn, first_block: str) -> None:
    """The worker process: runs the messages of ``conn`` on its units until "exit" or the
    master's end closes. Returns normally (the process then ends as any Python program)."""
    import gc

    from .fmu import open_fmu

    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C is the master's (at a step boundary)
    blocks = [_attach(first_block)]
    arrays = [np.ndarray(blocks[0].size // 8, dtype=np.float64, buffer=blocks[0].buf)]
    header = arrays[0][:_HEADER]
    units: dict[int, object] = {}
    trans: dict[int, tuple] = {}  # tid -> (unit, transfer, slot view or None)
    states: dict[int, tuple] = {}  # sid -> (unit, state)
    ex: dict = {}  # the exchange (ParallelPlan): "cv", "rs", "plans", "rates"
    failure = None
    running = True
    try:
        while running:
            try:
                batch, answer = pickle.loads(conn.recv_bytes())
            except (EOFError, OSError):
                break
            strings = {}
            for op in batch:
                if failure is not None and op[0] not in ("close", "exit"):
                    continue
                try:
                    running = _run_op(op, units, trans, states, blocks, arrays, header, strings, open_fmu, ex)
                except UnitFailure as exc:
                    failure = ("unit", exc.unit, exc.time, exc.call, exc.messages, str(exc).split(" s: ", 1)[-1])
                except Exception as exc:  # a bad argument (start value, name): raised again in the master
                    u = units.get(op[1]) if len(op) > 1 and isinstance(op[1], int) else None
                    if op[0] in ("start", "transfer") or u is None:
                        failure_now = ("error", type(exc).__name__, str(exc))
                        if answer:
                            conn.send_bytes(pickle.dumps(failure_now, -1))
                            answer = False
                        continue
                    failure = ("unit", u.name, u.time, op[0], list(getattr(u, "messages", [])),
                               f"{type(exc).__name__}: {exc}")
                if not running:
                    break
            if answer:
                reply = failure if failure is not None else (None if not strings else ("strings", strings))
                conn.send_bytes(pickle.dumps(reply, -1))
    finally:
        for u in units.values():
            try:
                u.close()
            except Exception:
                pass
        units.clear()
        gc.collect()  # the freed slaves, while their libraries are loaded (as Execution.close)
        header = None
        arrays.clear()
        for b in blocks:
            b.close()
        conn.close()


def _run_op(op, units, trans, states, blocks, arrays, header, strings, open_fmu, ex) -> bool:
    """Run one call in the worker; False to end the loop."""
    kind = op[0]
    if kind == "run":
        cv = ex["cv"]
        for is_get, i, u, t, at, src in ex["plans"][op[1]][op[2]]:
            header[0] = i
            if is_get:
                cv[at] = u.get(t)[src]
            else:
                t.values[:] = cv[at]
                u.set(t)
        return True
    if kind == "step":
        u = units[op[1]]
        header[0] = op[1]
        u.do_step(op[2], op[3])
        return True
    if kind == "set":
        u, t, slot = trans[op[2]]
        if slot is None:
            t.values[:] = op[3]
        else:
            t.values[:] = slot
        header[0] = op[1]
        u.set(t)
        return True
    if kind == "get":
        u, t, slot = trans[op[2]]
        header[0] = op[1]
        v = u.get(t)
        if slot is None:
            strings[op[2]] = list(v)
        else:
            slot[:] = v
        return True
    header[0] = op[1] if len(op) > 1 and isinstance(op[1], int) else -1
    if kind == "open":
        units[op[1]] = open_fmu(op[2], op[3])
    elif kind == "transfer":
        _, i, tid, names, derivative, (b, at) = op
        u = units[i]
        t = u.derivative_transfer(names) if derivative else u.transfer(names)
        trans[tid] = (u, t, None if t.type == "String" else arrays[b][at:at + t.n])
    elif kind == "rates":
        rs = ex["rs"]
        for _, i, u, t, conns, _ in ex["rates"]:
            header[0] = i
            np.take(rs, conns, out=t.values)
            u.set(t)
    elif kind == "exchange":
        _, name, n, plans, rates = op
        blocks.append(_attach(name))
        arr = np.ndarray(2 * n, dtype=np.float64, buffer=blocks[-1].buf)
        ex["cv"], ex["rs"] = arr[:n], arr[n:2 * n]

        def resolve(pop):
            o, i, tid, at, src = pop
            return (o == "g", i, trans[tid][0], trans[tid][1], at, src)

        ex["plans"] = {k: [[resolve(pop) for pop in seg] for seg in segs] for k, segs in plans.items()}
        ex["rates"] = [resolve(pop) for pop in rates]
    elif kind == "block":
        blocks.append(_attach(op[1]))
        arrays.append(np.ndarray(blocks[-1].size // 8, dtype=np.float64, buffer=blocks[-1].buf))
    elif kind == "start":
        units[op[1]].set_start_values(op[2])
    elif kind == "setup":
        units[op[1]].setup(op[2], op[3])
    elif kind == "reset":
        units[op[1]].reset()
    elif kind == "enter":
        units[op[1]].enter_init()
    elif kind == "exit_init":
        units[op[1]].exit_init()
    elif kind == "get_state":
        states[op[2]] = (units[op[1]], units[op[1]].get_state())
    elif kind == "set_state":
        units[op[1]].set_state(states[op[2]][1])
    elif kind == "free_state":
        u, s = states.pop(op[2])
        u.free_state(s)
    elif kind == "close":
        u = units.pop(op[1], None)
        if u is not None:
            u.close()
    elif kind == "cpu":
        import time

        strings["cpu"] = time.process_time()
    elif kind == "exit":
        return False
    else:
        raise ValueError(f"unknown call {kind!r}")
    return True


def main() -> None:
    """A worker process's entry (``_start``): argv is the socket's fd and the first block's name."""
    _serve(Connection(int(sys.argv[1])), sys.argv[2])
