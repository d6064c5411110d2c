"""Running a SystemStructure with our master: the one loop behind a scenario run and an
SSP run (recording, partial results on failure, wall time)."""
from __future__ import annotations

import fnmatch
import time as _time
from dataclasses import dataclass

import numpy as np

from .master import Execution, SimulationError, deferred_signals
from .recording import SignalRecorder
from .system import SystemStructure, component_variables


@dataclass
class CosimResult:
    columns: list[str]
    units: list[str]
    data: np.ndarray  # (N, 1 + n_signals), column 0 is time
    info: dict

    def column(self, name: str) -> np.ndarray:
        return self.data[:, self.columns.index(name)]


def match_signals(system: SystemStructure, patterns: list[str]) -> list[str]:
    """The "component.variable" names of ``system`` matching any of the glob patterns
    (``arm1.q_*``, ``*.tau_?``, ``counter.*``), in component order and then the order of
    each modelDescription, each once. A pattern that matches nothing raises ValueError
    naming it."""
    names = [f"{c.name}.{n}" for c in system.components for n in component_variables(c)]
    chosen: dict[str, None] = {}
    for pat in patterns:
        hits = [n for n in names if fnmatch.fnmatchcase(n, pat)]
        if not hits:
            comps = ", ".join(c.name for c in system.components)
            raise ValueError(f"record pattern {pat!r} matches no variable of system {system.name!r} "
                             f"(patterns are component.variable, components: {comps})")
        chosen.update(dict.fromkeys(hits))
    return list(chosen)


def record_every(interval: float, H: float) -> float:
    """The record interval, made a whole multiple of the step H (at least H)."""
    if interval < H or abs(round(interval / H) * H - interval) > 1e-9 * interval:
        return H * max(1, round(interval / H))
    return interval


def run_system(system: SystemStructure, *, step_size: float, stop_time: float, start_time: float = 0.0,
               signals: list[str], algorithm: str = "predictor-corrector", corrections: int = 1,
               record_interval: float | None = None, csv_path=None, progress=None,
               info: dict | None = None, notes=None, peaks: dict | None = None,
               rename: dict | None = None, observers=(), keep_rows: bool = True, events=(),
               parallel: str = "auto", options: dict | None = None) -> CosimResult:
    """Run ``system`` from start_time to stop_time at step_size, recording ``signals``
    ("component.variable", any type). ``peaks``: {signal: (lo, hi) bounds or None} whose
    peak |value| over every step is kept in ``info["control_peaks"]`` (PeakObserver).
    ``info`` times the start-up (loading, instantiating, initialising the units: where
    numba compiles or loads its cache) apart from the first step and the step loop
    (``startup_s``, ``first_step_s``, ``step_loop_s``, ``rtf_step_loop``). A failure raises
    SimulationError after the rows recorded so far were written (csv_path) and kept
    (``exc.partial``). ``notes``: called
    once with each thing the run adapted (held units, DefaultExperiment steps); they are
    in ``info["notes"]`` as well. ``rename``: signal -> column name of the record.
    ``observers``: more observers (``orchestrator.observer``), called after the recorder.
    ``keep_rows=False`` (with csv_path): the rows go only to the file, the result's data
    has none (memory does not grow with the run's length). ``events``: event sources
    (``orchestrator.events``) the master checks at every communication point. ``parallel``:
    "auto" (default), "on" or "off", units in worker processes (``orchestrator.parallel``;
    what was chosen is ``info["parallel"]``). ``options``: the algorithm's
    options (``Execution``), e.g. {"interpolation": "quadratic"}."""
    H = float(step_size)
    rec = SignalRecorder(signals, record_every(H if record_interval is None else record_interval, H), csv_path,
                         rename, keep=keep_rows)
    from .peaks import PeakObserver

    peak_obs = PeakObserver(peaks) if peaks else None
    observers = ([rec] + ([peak_obs] if peak_obs else []) + ([progress] if progress is not None else [])
                 + list(observers))
    info = {"algorithm": algorithm, "step_size": H, "corrections": corrections,
            **({"algorithm_options": dict(options)} if options else {}), **(info or {})}
    wall = _time.perf_counter()
    # SIGINT, SIGTERM: raised as the block ends, or at a step boundary
    with deferred_signals():  # reading the FMUs' modelDescriptions (a KeyboardInterrupt in lxml's import is lost)
        ex = Execution(system, step_size=H, start_time=start_time, algorithm=algorithm, corrections=corrections,
                       observers=observers, events=events, parallel=parallel, options=options)
    try:
        with ex:
            with deferred_signals():  # the FMUs' Python runs their instantiation and initialisation
                ex.initialize(stop_time)
            info["startup_s"] = _time.perf_counter() - wall
            info["parallel"] = ex.parallel_info
            info["levels"] = ex.max_level
            info["loops"] = list(ex.loops)
            info["notes"] = list(ex.notes)
            if ex.notes and notes is not None:
                for n in ex.notes:
                    notes(n)
            t_first = _time.perf_counter()
            if stop_time > start_time:
                ex.run_until(start_time + H)  # the first step apart: kernels first called here compile
            t_loop = _time.perf_counter()
            info["first_step_s"] = t_loop - t_first
            ex.run_until(stop_time)
            info["step_loop_s"] = _time.perf_counter() - t_loop
    except (SimulationError, KeyboardInterrupt) as exc:
        r = rec.recorder
        if peak_obs is not None:
            info["control_peaks"] = {(rename or {}).get(k, k): v for k, v in peak_obs.summary().items()}
        exc.partial = CosimResult(r.columns, r.units, r.array(), {**info, "failed": str(exc)}) if r else None
        raise
    info["wall_time_s"] = _time.perf_counter() - wall
    info["rtf"] = (stop_time - start_time) / info["wall_time_s"]
    loop_time = stop_time - start_time - H
    if info["step_loop_s"] > 0 and loop_time > 0:
        info["rtf_step_loop"] = loop_time / info["step_loop_s"]
    if peak_obs is not None:
        info["control_peaks"] = {(rename or {}).get(k, k): v for k, v in peak_obs.summary().items()}
    r = rec.recorder
    return CosimResult(r.columns, r.units, r.array(), info)


def run_ssp(path, *, algorithm: str | None = None, step_size: float | None = None, stop_time: float | None = None,
            corrections: int | None = None, signals: list[str] | None = None, record_interval: float | None = None,
            parameter_set: str | None = None, csv_path=None, progress=None, record: list[str] | None = None,
            notes=None) -> CosimResult:
    """Run an SSP package with our master. Settings not given come from the package (the
    DefaultExperiment, the OSP step annotation, the uvmms run annotation, else the FMUs'
    DefaultExperiment); ``record``: glob patterns of the variables to record (see
    match_signals), else ``signals``, else the package's recorded signals, else every
    connected output, else every output."""
    from .ssp import read_ssp

    system, exp = read_ssp(path, parameter_set=parameter_set)
    if record:
        signals = match_signals(system, record)
    H, t_end, signals, rec = exp.settings(path, system, step_size=step_size, stop_time=stop_time, signals=signals,
                                          record_interval=record_interval)
    return run_system(system, step_size=H, stop_time=t_end, start_time=exp.start_time, signals=signals,
                      algorithm=algorithm or exp.algorithm or "predictor-corrector",
                      corrections=corrections or exp.corrections or 1, record_interval=rec, csv_path=csv_path,
                      progress=progress, info={"ssp": str(path), "system": system.name}, notes=notes)
