"""uvmms: the command-line tool.

    uvmms run SCENARIO.yaml [--approach intermediate|refined|coarse] [--algorithm ...] [--step H]
                            [--stop T] [--out DIR] [--quiet] [--no-plots] [--animate]
    uvmms run-paper [--out DIR]          the paper's three scenarios through the FMUs (6.6 animated)
    uvmms build-fmus SYSTEM.yaml OUT_DIR [--substeps N]
    uvmms validate FILE                  a system or scenario file (.yaml), or an SSP (.ssp/.ssd)
    uvmms signals SCENARIO.yaml          what a run records (name, unit, description)
    uvmms compare A B [--tol GROUP=V] [--rtol GROUP=V] [--strict]   error per signal and group
    uvmms plot RUN... --signal PATTERN... [--format png|svg] [--out FILE]   (no --signal: the run's figures)
    uvmms export RUN --format mcap|rosbag2 [--out PATH]   a run for Foxglove, PlotJuggler, ros2 bag
    uvmms export-ssp SCENARIO.yaml OUT.ssp [--step H] [--approach ...] [--unit NAME=FMU ...] [--no-osp]
    uvmms run-ssp FILE.ssp [--engine uvmms|libcosim] [--config ssp|osp] [--algorithm ...]
                           [--step H] [--stop T] [--parameter-set NAME] [--record PATTERN ...]
                           [--out DIR]
    uvmms fmu-docs SCENARIO.yaml OUT_DIR  variable tables of every FMU (from modelDescription)
    uvmms animate RUN [--out DIR] [--gif | --mp4] [--html] [--frames N] [--frame T] [--system FILE]
    uvmms study STUDY.yaml [--out DIR] [--scheduler tcp://HOST:PORT] [--workers N]
                                         a parameter sweep or Monte Carlo on Dask (docs/studies.md)

``--unit NAME=FMU`` (run, export-ssp): a user's FMU in place of one of our controller units
(references, vehicle_controller, <arm>_controller); its connectors are checked first.
"""
from __future__ import annotations

import argparse
import dataclasses
import signal
import sys
import threading
import time
from pathlib import Path

import numpy as np

import uvmms_cosim  # noqa: F401  (registers the application's unpack hook with the orchestrator)
from orchestrator import ALGORITHMS
from uvmms_physics.approach import APPROACHES, COSIM_APPROACHES, Approach

from .live import Live, add_arguments as add_live_arguments

ROOT = Path(__file__).resolve().parents[1]
PAPER = ("paper_6_4", "paper_6_5", "paper_6_6")


class Progress:
    """Observer: simulated time, wall time and real-time factor on one terminal line
    (shown once a run has taken more than a second)."""

    def __init__(self, stop_time: float, stream=sys.stderr, min_wall: float = 1.0):
        self.stop = stop_time
        self.stream = stream
        self.min_wall = min_wall
        self.shown = False

    def start(self, ex):
        self.t_start = ex.time
        self.wall0 = time.perf_counter()
        self.last = 0.0

    def observe(self, ex):
        now = time.perf_counter()
        wall = now - self.wall0
        if wall < self.min_wall or now - self.last < 0.25:
            return
        self.last = now
        sim = ex.time - self.t_start
        frac = sim / max(self.stop - self.t_start, 1e-12)
        bar = "#" * int(30 * frac)
        self.stream.write(f"\r  [{bar:<30s}] t = {ex.time:7.2f} / {self.stop:g} s   wall {wall:6.1f} s"
                          f"   RTF {sim / wall:5.2f} ")
        self.stream.flush()
        self.shown = True

    def close(self):
        if self.shown:
            self.stream.write("\n")
            self.stream.flush()


def _err(msg: str) -> int:
    print(f"uvmms: {msg}", file=sys.stderr)
    return 2


def _command(fn):
    """A command of the CLI: SIGTERM ends it like Ctrl-C (a run keeps its results and says
    it was interrupted); an interrupt outside a run, or results that cannot be written
    where asked, end it with one line."""
    import functools

    @functools.wraps(fn)
    def command(a) -> int:
        from .results import ResultsError

        previous = None
        if threading.current_thread() is threading.main_thread():
            previous = signal.signal(signal.SIGTERM, _terminate_as_interrupt)
        try:
            return fn(a)
        except ResultsError as exc:
            return _err(str(exc))
        except KeyboardInterrupt as exc:  # outside a run (building FMUs, reading files)
            print(f"uvmms: interrupted ({getattr(exc, 'signal_name', 'SIGINT')})", file=sys.stderr)
            return 130
        finally:
            if previous is not None:
                signal.signal(signal.SIGTERM, previous)
    return command


def _terminate_as_interrupt(signum, frame):
    from orchestrator.master import Interrupted

    raise Interrupted("SIGTERM")


def _ssp_message(exc, given) -> str:
    """An SspError as one line per problem, each naming the package as the user gave it
    (not the folder it was unpacked into)."""
    import re

    unpacked = re.compile(r"\S*/ssp/[0-9a-f]{24}/")
    return "\n".join(f"{given}: {unpacked.sub('', p)}" for p in getattr(exc, "problems", None) or [str(exc)])


def _problems(exc, where) -> str:
    """An error with ``problems`` (a replacement unit that does not fit) as one line per
    problem, each naming ``where`` (the scenario file)."""
    probs = getattr(exc, "problems", None)
    return "\n".join(f"{where}: {p}" for p in probs) if probs else f"{where}: {exc}"


def _load_scenario(path):
    from uvmms_control import ScenarioFileError, load_scenario
    from uvmms_physics import SystemFileError

    try:
        return load_scenario(path), None
    except (ScenarioFileError, SystemFileError) as exc:
        return None, str(exc)


@_command
def cmd_run(a) -> int:
    sc, err = _load_scenario(a.scenario)
    if err:
        return _err(err)
    over = {}
    if a.stop is not None:
        if a.stop <= sc.start_time:
            return _err(f"--stop {a.stop}: must be after the scenario's start_time {sc.start_time}")
        over["stop_time"] = a.stop
    if a.step is not None:
        if a.step <= 0:
            return _err(f"--step {a.step}: must be positive")
        over["step_size"] = a.step
    sc = dataclasses.replace(sc, **over)
    probs = sc.timing_problems(sc.step_size, min(sc.integration_step, sc.step_size),
                               max(sc.step_size, sc.record.interval))
    if probs:
        return _err(f"{a.scenario}: " + "; ".join(f"{f}: {m}" for f, m in probs))
    try:
        units = _unit_args(a.unit)
        sc = _with_fmi(sc, a)
        live = Live.from_args(a)  # --realtime, --external (uvmms/live.py)
    except ValueError as exc:
        return _err(str(exc))
    return run_one(sc, a.scenario, approach=a.approach or sc.approach, algorithm=a.algorithm, out=Path(a.out),
                   quiet=a.quiet, corrections=a.corrections, units=units, plots=not a.no_plots, animation=a.animate,
                   live=live, parallel=a.parallel)


def _unit_args(items) -> dict:
    out = {}
    for it in items or []:
        name, sep, path = it.partition("=")
        if not sep or not name or not path:
            raise ValueError(f"--unit {it!r}: expected NAME=PATH.fmu")
        out[name] = Path(path)
    return out


def run_one(sc, scenario_path, *, approach=Approach.INTERMEDIATE, algorithm="predictor-corrector", out=Path("results"),
            quiet=False, corrections=1, units=None, plots=True, animation=False, live=None,
            parallel="auto") -> int:
    from orchestrator.master import SimulationError
    from uvmms_cosim.scenario_run import run_scenario_cosim

    from .results import RunFolder, check_out, run_folder, sha256, versions

    check_out(out)
    meta = {"scenario": str(Path(scenario_path).resolve()), "scenario_sha256": sha256(scenario_path),
            "system": str(sc.system_path), "system_sha256": sha256(sc.system_path), "approach": approach,
            "start_time": sc.start_time, "stop_time": sc.stop_time, "step_size": sc.step_size,
            "integration_step": min(sc.integration_step, sc.step_size), "record_interval": sc.record.interval,
            "versions": versions(), "command": " ".join(sys.argv)}
    ss = None
    approach = Approach.parse(approach)
    cosim = approach.cosim
    live = live or Live()
    if live.active and not cosim:
        return _err(f"{scenario_path}: --realtime and --external run through the FMUs, not --approach {approach}")
    if cosim:
        from uvmms_cosim.scenario_run import scenario_system
        from orchestrator.system import ConnectorMismatch

        meta.update(algorithm=algorithm, corrections=corrections)
        if units or sc.unit_fmus:
            meta["replaced_units"] = {k: str(v) for k, v in {**sc.unit_fmus, **(units or {})}.items()}
        try:  # build the units and check a user's replacements before a run folder is made
            ss = scenario_system(sc, units=units, approach=approach)
            live.prepare(ss.system)  # external units bound before a folder is made (an address in use: refused)
        except (ConnectorMismatch, ValueError) as exc:
            return _err(_problems(exc, scenario_path))
        except KeyboardInterrupt:
            return _interrupted_before_start(sc.name)
    elif getattr(sc, "payload", None) is not None:  # a payload the merged reference cannot represent
        from uvmms_control.payload_reference import monolithic_problem

        if monolithic_problem(sc):
            return _err(monolithic_problem(sc))
    folder = run_folder(out, sc.name, approach)
    run = RunFolder(folder, meta)
    csv_path = folder / "signals.csv"
    status, code = "completed", 0
    t0 = time.perf_counter()
    try:
        if not quiet:
            print(f"{sc.name}: {approach} approach" + (f", {algorithm}" if cosim else "")
                  + f", step {sc.step_size * 1e3:g} ms, {sc.start_time:g}..{sc.stop_time:g} s -> {folder}",
                  flush=True)
        if cosim:
            prog = None if quiet or not sys.stderr.isatty() else Progress(sc.stop_time)
            try:
                res = run_scenario_cosim(sc, algorithm=algorithm, corrections=corrections, csv_path=csv_path,
                                         progress=prog, system=ss, keep_rows=False,  # (read back from the file)
                                         observers=live.observers(), parallel=parallel)
                meta["rtf"] = res.info["rtf"]
                meta["startup_s"], meta["step_loop_s"] = res.info.get("startup_s"), res.info.get("step_loop_s")
                meta["levels"] = res.info.get("levels")
                meta["fmus"] = res.info.get("units")
                _run_info(meta, res.info)
            except SimulationError as exc:
                status, code = f"failed: {exc}", 1
                _run_info(meta, getattr(getattr(exc, "partial", None), "info", None) or {})
        else:
            status, code = _coarse_run(sc, csv_path, meta)
    except KeyboardInterrupt as exc:
        status, code = "interrupted", 130
        meta["signal"] = getattr(exc, "signal_name", "SIGINT")
    except OSError as exc:  # the results cannot be written (a full disk, a folder taken away)
        status, code = f"failed: cannot write {csv_path.name}: {exc.strerror or exc}", 1
    wall = time.perf_counter() - t0
    live.record(meta)
    res = None  # (the co-simulation's rows in memory) the rows are read back from the file, a chunk at a time
    if status != "completed":
        _keep_whole_rows(csv_path)  # a torn last row is cut off: the rows are exactly what the file holds
    scan = _scan_rows(sc, csv_path, keep_columns=plots)
    t_last = scan["t_last"] if scan else sc.start_time
    meta.update(status=status, wall_time_s=wall, last_time=t_last,
                rtf=meta.get("rtf", (t_last - sc.start_time) / wall if wall > 0 else None))
    from .checks import algorithm_warnings, saturation_warnings

    if scan:
        meta["warnings"] = (scan["reach"].warnings() + saturation_warnings(meta.get("control_peaks", {}))
                            + algorithm_warnings(sc, approach, meta.get("algorithm")) + live.warnings())
    code = run.save_metadata(code)
    for w in meta.get("warnings", []):
        print(f"{sc.name}: warning: {w}", file=sys.stderr)
    if not quiet:
        for line in live.lines():
            print(f"{sc.name}: {line}")
    if status != "completed":
        print(f"{sc.name}: {status}; results up to t = {t_last:g} s kept in {folder}", file=sys.stderr)
    summary_text = ""
    if scan and scan["rows"] > 1:
        try:
            summary_text, ok = _plots_and_summary(sc, scan, csv_path, folder, meta, plots=plots, live=live)
        finally:
            if scan["store"] is not None:
                scan["store"].close()
        code = run.save_metadata(code if ok else max(code, 1))
    if summary_text and not quiet:
        print(summary_text)
    if animation and scan and scan["rows"] > 1:
        meta["animation"], ok = _animate_folder(folder, quiet)
        code = run.save_metadata(code if ok else max(code, 1))
    if not quiet:
        print(f"results: {folder}")
    return code


def _animate_folder(folder, quiet):
    """The run's 3-D animation into its folder (as ``uvmms animate``): (file names, written);
    a failure is one line."""
    from .animation import AnimationError, animate

    try:
        names = [p.name for p in animate(folder)]
    except (AnimationError, ImportError, OSError) as exc:
        print(f"uvmms: {folder}: no animation: {getattr(exc, 'strerror', None) or exc}", file=sys.stderr)
        return [], False
    if not quiet:
        print("animation: " + ", ".join(names))
    return names, True


def _run_info(meta: dict, info: dict) -> None:
    """The run's peaks over every control sample and its timing (start-up apart from the
    step loop) into the metadata."""
    if "control_peaks" in info:
        meta["control_peaks"] = info["control_peaks"]
    if info.get("events"):  # a payload's pick-up and release (uvmms_cosim.payload_wiring)
        meta["events"] = info["events"]
        for n in info.get("notes", []):
            if n.startswith("payload:"):
                print(f"warning: {n}", file=sys.stderr)
    if "parallel" in info:  # orchestrator.parallel's choice: on (which units in which worker) or off, and why
        meta["parallel"] = info["parallel"]
    timing = {k: info[k] for k in ("startup_s", "first_step_s", "step_loop_s", "rtf_step_loop") if k in info}
    if timing:
        meta["timing"] = timing


def _coarse_run(sc, csv_path, meta):
    """The monolithic (coarse) run, its rows written to csv_path as they come (a run that
    diverged or was interrupted keeps them; memory does not grow with the run's length):
    (status, exit code). The kernels' compilation (or numba cache load) is timed apart, by
    one integration step first. With a payload the merged reference runs whole, and its
    rows are written at the end."""
    from orchestrator.peaks import merge_peaks
    from uvmms_cosim.scenario_run import monolithic_control_peaks, monolithic_record
    from uvmms_control import run_monolithic
    from uvmms_physics import coarse

    from .results import CsvRows, write_csv

    status, code, part = "completed", 0, None
    out = CsvRows(csv_path)
    peaks: dict = {}

    def on_rows(chunk):  # each chunk's rows into the file, its control samples into the peaks
        nonlocal peaks
        peaks = merge_peaks(peaks, monolithic_control_peaks(sc, chunk))
        out.write(*monolithic_record(sc, chunk))

    try:
        t0 = time.perf_counter()
        dt = min(sc.integration_step, sc.step_size)
        coarse.simulate(sc.model, sc.x0(), sc.start_time + dt, dt, t0=sc.start_time)
        t1 = time.perf_counter()
        if getattr(sc, "payload", None) is not None:  # merged into the last link while carried
            from uvmms_control.payload_reference import payload_record, run_monolithic_payload

            res, *pl = run_monolithic_payload(sc, with_impulse=True, with_events=True)
            peaks = monolithic_control_peaks(sc, res)
            columns, units, data = monolithic_record(sc, res)
            names, pu, cols = payload_record(sc, res, *pl)  # the payload's columns, as the co-simulation names them
            meta["events"] = pl[-1]
            from uvmms_physics.payload import missed_pickup_message

            for e in pl[-1]:  # said once, as the co-simulation's note
                if e["event"] == "missed pick-up":
                    print("warning: " + missed_pickup_message(sc.payload, e["time"], e["distance"], e["angle"]),
                          file=sys.stderr)
            write_csv(csv_path, list(columns) + names, list(units) + pu, np.hstack([data, cols]))
        else:
            run_monolithic(sc, on_rows=on_rows, chunk_rows=100)  # (1 s of 6.6's 10 ms rows)
        t2 = time.perf_counter()
        span = sc.stop_time - sc.start_time
        meta["timing"] = {"startup_s": t1 - t0, "step_loop_s": t2 - t1,
                          "rtf_step_loop": span / (t2 - t1) if t2 > t1 else None}
    except FloatingPointError as exc:
        status, code = f"failed: {exc}", 1
        part = getattr(exc, "partial", None) or getattr(exc.__cause__, "partial", None)
    except KeyboardInterrupt as exc:  # re-raised once the rows so far are written
        part = getattr(exc, "partial", None)
        raise
    finally:
        meta["control_peaks"] = peaks
        out.close()
        if part is not None and len(part.t) and not out.rows:  # (the payload reference's rows so far)
            part.info.setdefault("references", {})
            write_csv(csv_path, *monolithic_record(sc, part))
    return status, code


def _keep_whole_rows(csv_path) -> None:
    from .results import keep_whole_rows

    try:
        keep_whole_rows(csv_path)
    except OSError:  # no file (the run ended before its first row) or not writable: read as it is
        pass


def _scan_rows(sc, csv_path, *, keep_columns: bool = False):
    """One pass over the rows of a run's CSV, a chunk at a time: {"columns", "units",
    "rows", "t_last", "summary" (a SummaryStream), "reach" (checks.TaskReach), "store" (with
    keep_columns: a ColumnStore of the rows for the plots, or None if it could not be
    written)}, or None without rows (no file, a header only, or rows that are not numbers:
    said in one line)."""
    from .checks import TaskReach
    from .column_store import ColumnStore
    from .results import csv_chunks
    from .summary_stream import SummaryStream

    store = None
    try:
        columns, units, chunks = csv_chunks(csv_path)
        st, reach = SummaryStream(columns, units, sc), TaskReach(sc, columns)
        if keep_columns:
            try:
                store = ColumnStore(len(columns))
            except OSError:
                store = None
        n, t_last = 0, None
        for rows in chunks:
            st.add(rows)
            reach.add(rows)
            if store is not None:
                try:
                    store.add(rows)
                except OSError:  # (no room for it: the plots read the whole file instead)
                    store.close()
                    store = None
            n, t_last = n + len(rows), float(rows[-1, 0])
    except FileNotFoundError:
        return None
    except (OSError, ValueError) as exc:
        print(f"uvmms: {csv_path}: no summary: {getattr(exc, 'strerror', None) or exc}", file=sys.stderr)
        return None
    if not n:
        return None
    return {"columns": columns, "units": units, "rows": n, "t_last": t_last, "summary": st, "reach": reach,
            "store": store}


def _load_rows(csv_path):
    """All rows of a run's CSV as one float array (for the plots and the payload summary)."""
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # (an empty file is caught by the caller: no rows, no plots)
        return np.loadtxt(csv_path, delimiter=",", skiprows=2, ndmin=2)


def _plots_and_summary(sc, scan, csv_path, folder, meta, *, plots=True, live=None):
    """Plots (PNG), summary.txt and meta["summary"] of a run (``scan``: _scan_rows' pass over
    its rows): (summary text, all written)."""
    columns, units = scan["columns"], scan["units"]
    try:
        from .summary import format_summary

        if plots:
            try:
                from .plots import make_plots
            except ImportError as exc:  # plots need matplotlib; the summary does not
                meta["plots_left_out"] = f"no plots: {exc} (pip install '.[plots]')"
                print(f"{sc.name}: {meta['plots_left_out']}", file=sys.stderr)
            else:
                from .column_store import StoredRecord

                rows = StoredRecord(columns, units, scan["store"]) if scan["store"] is not None \
                    else _load_rows(csv_path)
                meta["plots"] = [p.name for p in make_plots(columns, units, rows, sc, folder)]
                del rows
        summ = scan["summary"].result(control_peaks=meta.get("control_peaks"), warnings=meta.get("warnings"))
        timing = meta.get("timing") or {}
        text = format_summary(summ, extra={"RTF": meta.get("rtf"), "wall time (s)": meta["wall_time_s"],
                                           "start-up, compile (s)": timing.get("startup_s"),
                                           "RTF of the step loop": timing.get("rtf_step_loop"),
                                           "status": meta["status"],
                                           **(live.summary_extra() if live else {})})
        if getattr(sc, "payload", None) is not None:  # its state; the vehicle's reaction to the release
            from .release_summary import payload_summary

            entries, lines = payload_summary(columns, _load_rows(csv_path), sc.payload, meta.get("events"))
            summ.update(entries)
            text += "\n" + "\n".join(lines)
        if getattr(sc, "flow", None) is not None:  # elevation and peak flow speed per body
            from .flow_summary import flow_summary

            entries, lines = flow_summary(columns, units, _load_rows(csv_path), sc)
            summ.update(entries)
            text += "\n" + "\n".join(lines) if lines else ""
        if getattr(sc, "tether", None) is not None or getattr(sc, "seabed", None) is not None:
            from .environment_summary import environment_summary  # peak tension, contact forces

            entries, lines = environment_summary(columns, _load_rows(csv_path), sc)
            summ.update(entries)
            text += "\n" + "\n".join(lines)
        meta["summary"] = summ
        (folder / "summary.txt").write_text(text + "\n")
        return text, True
    except OSError as exc:  # a full disk: no torn plot is left behind
        for png in folder.glob("*.png"):
            png.unlink(missing_ok=True)
        meta.pop("plots", None)
        meta["results_incomplete"] = f"plots or summary not written: {exc.strerror or exc}"
        print(f"{sc.name}: {meta['results_incomplete']}", file=sys.stderr)
        return "", False


def _interrupted_before_start(name: str) -> int:
    print(f"{name}: interrupted before the run started; no results folder was made", file=sys.stderr)
    return 130


@_command
def cmd_export(a) -> int:
    from .export import ExportError, export_run

    try:
        print(export_run(a.run, a.format, a.out))
    except ExportError as exc:
        return _err(str(exc))
    return 0


@_command
def cmd_run_paper(a) -> int:
    code = 0
    for name in PAPER:
        path = ROOT / "scenarios" / f"{name}.yaml"
        sc, err = _load_scenario(path)
        if err:
            return _err(err)
        code = max(code, run_one(sc, path, out=Path(a.out), quiet=a.quiet, animation=name == "paper_6_6"))
        if code == 130:  # interrupted: not the next scenario either
            return code
    print(f"\nall results under {Path(a.out).resolve()}")
    return code


@_command
def cmd_build(a) -> int:
    from fmus.build import build_system_fmus
    from uvmms_physics import SystemFileError

    out = Path(a.out_dir)
    if out.exists() and not out.is_dir():
        return _err(f"OUT_DIR {out}: exists and is not a folder")
    try:
        for name, path in build_system_fmus(a.system, out, n_substeps=a.substeps, fmi=a.fmi).items():
            print(f"{name}: {path}")
    except SystemFileError as exc:
        return _err(str(exc))
    except OSError as exc:
        return _err(f"OUT_DIR {out}: cannot write the FMUs there: {exc.strerror or exc}")
    return 0


@_command
def cmd_validate(a) -> int:
    path = Path(a.file)
    if path.is_dir() and not (path / "SystemStructure.ssd").is_file():
        return _err(f"{path}: is a folder; expected a system or scenario file (.yaml), an SSP package (.ssp) "
                    "or a folder holding SystemStructure.ssd")
    if path.suffix.lower() in (".ssp", ".ssd") or path.is_dir():
        from orchestrator.ssp import SspError, read_ssp

        try:
            system, exp = read_ssp(path, parameter_set=a.parameter_set)
        except SspError as exc:
            print(_ssp_message(exc, path), file=sys.stderr)
            return 1
        print(f"{path}: valid SSP system {system.name!r}: {len(system.components)} FMUs, "
              f"{len(system.connections)} connections"
              + (f", step {exp.step_size:g} s" if exp.step_size else "")
              + (f", {exp.start_time:g}..{exp.stop_time:g} s" if exp.stop_time is not None else ""))
        return 0
    from uvmms_physics.system_file import SystemFileError as FileError, read_yaml_file

    if not path.exists():
        return _err(f"{path}: no such file")
    try:  # bounded: a bad file gets one line
        head = read_yaml_file(path, FileError)
    except FileError as exc:
        print(str(exc), file=sys.stderr)
        return 1
    fmt = head.get("format") if isinstance(head, dict) else None
    if fmt == "uvmms-scenario/1":
        sc, err = _load_scenario(path)
        if err:
            print(err, file=sys.stderr)
            return 1
        from uvmms_control.gain_check import check_scenario
        from uvmms_control.limit_checks import check_limits
        from uvmms_control.gain_check import Finding
        from uvmms_environment.step_checks import step_findings  # the contact's stiffness at the step

        # the sampled loops' stability, and what the scenario asks of the hardware (docs/scenario-file.md)
        findings = check_limits(sc) + check_scenario(sc) + [Finding(*f) for f in step_findings(sc)]
        for f in findings:
            tag = "" if f.severity == "error" else "warning: "
            print(f"{path}: {tag}{f.field}: {f.message}", file=sys.stderr)
        if any(f.severity == "error" for f in findings):
            return 1
        print(f"{path}: valid scenario {sc.name!r} ({sc.stop_time - sc.start_time:g} s, step {sc.step_size:g} s, "
              f"system {sc.system_path.name})")
        return 0
    from uvmms_physics import SystemFileError, load_system_file
    from uvmms_physics.hand_check import format_hand_check, hand_check
    from uvmms_physics.plausibility import warnings

    try:
        spec = load_system_file(path)
    except SystemFileError as exc:
        print(str(exc), file=sys.stderr)
        return 1
    print(f"{path}: valid system {spec.name!r}: vehicle + {len(spec.arms)} arms "
          f"({', '.join(f'{x.name}: {len(x.joints)} joints' for x in spec.arms)})")
    hc = hand_check(spec)
    print(format_hand_check(hc))
    shown, accepted = warnings(spec, (hc.r_G, hc.r_B))
    for w in shown:
        print(f"{path}: warning: {w.field}: {w.message}", file=sys.stderr)
    if accepted:
        print(f"accepted warnings (accept_warnings): {', '.join(sorted({w.field for w in accepted}))}")
    unused = sorted(set(spec.accept_warnings) - {w.field for w in accepted})
    if unused:
        print(f"{path}: note: accept_warnings names fields with no warning: {', '.join(unused)}", file=sys.stderr)
    return 0


def _scenario_units(sc, path):
    """(the scenario's ScenarioSystem, None), or (None, exit code) with the message printed."""
    from uvmms_cosim.scenario_run import scenario_system
    from orchestrator.system import ConnectorMismatch

    try:
        return scenario_system(sc), None
    except (ConnectorMismatch, ValueError) as exc:
        return None, _err(_problems(exc, path))
    except KeyboardInterrupt:
        return None, _interrupted_before_start(sc.name)


@_command
def cmd_signals(a) -> int:
    sc, err = _load_scenario(a.scenario)
    if err:
        return _err(err)
    from fmpy import read_model_description

    ss, err = _scenario_units(sc, a.scenario)
    if err:
        return err
    mds = {}
    print(f"{'signal':32s} {'unit':8s} description")
    for s in ss.signals:
        comp, _, var = s.partition(".")
        if comp not in mds:
            mds[comp] = {v.name: v for v in read_model_description(str(ss.units[comp])).modelVariables}
        v = mds[comp][var]
        print(f"{s:32s} {v.unit or '':8s} {v.description or ''}")
    print(f"every {sc.record.interval:g} s from {sc.start_time:g} to {sc.stop_time:g} s")
    return 0


@_command
def cmd_compare(a) -> int:
    from .compare import (ResultsFileError, check_tolerances, compare_results, parse_tolerances, read_results,
                          run_csv)

    try:
        tol, rtol = parse_tolerances(a.tol, "--tol"), parse_tolerances(a.rtol, "--rtol")
        ra, rb = read_results(run_csv(a.a)), read_results(run_csv(a.b))
        if a.t_from is not None or a.t_to is not None:  # a window: both runs cut to it
            import dataclasses

            from .signal_plot import window_rows
            ra, rb = (dataclasses.replace(r, data=window_rows(r.data, a.t_from, a.t_to, run_csv(x)))
                      for r, x in ((ra, a.a), (rb, a.b)))
        cmp = compare_results(ra, rb)
        checks = check_tolerances(cmp, tol, rtol)
    except (ResultsFileError, ValueError) as exc:
        return _err(str(exc))
    if cmp.spans_differ and a.strict:
        return _err(f"--strict: the files span different times ({cmp.notes[0].split(': ', 1)[-1]}); "
                    "compare runs of the same span, or leave out --strict to compare the overlap")
    for note in cmp.notes:  # what narrowed the comparison, before the numbers
        print(note)
    if cmp.spans_differ:
        print(f"warning: the runs span different times; only t = {cmp.span[0]:g}..{cmp.span[1]:g} s is compared",
              file=sys.stderr)
    print(f"compared t = {cmp.span[0]:g}..{cmp.span[1]:g} s ({cmp.n_rows} rows)"
          + ("" if cmp.spans_differ else ", the window --from/--to" if a.t_from is not None or a.t_to is not None
             else ", the whole of both files"))
    print(f"\n{'group':24s} {'max |a-b|':>12s} {'max rel':>10s}  worst signal (at t s)")
    for g, e in cmp.groups.items():
        print(f"{g:24s} {e.abs:12.4g} {e.rel:10.3g}  {e.signal} ({e.time:g})")
    print(f"\n{'signal (largest relative error first)':40s} {'max |a-b|':>12s} {'unit':8s} {'rel':>10s} at t (s)")
    for e in sorted(cmp.signals, key=lambda e: (-e.rel, -e.abs))[: a.top]:  # relative: comparable across units
        print(f"{e.signal:40s} {e.abs:12.4g} {e.unit:8s} {e.rel:10.3g} {e.time:g}")
    failed = [c for c in checks if not c[4]]
    if checks:
        print()
    for g, kind, err, bound, ok in checks:
        what = "max |a-b|" if kind == "abs" else "max rel"
        print(f"{'ok  ' if ok else 'FAIL'} {g}: {what} {err:.4g} {'<=' if ok else '>'} {bound:g}")
    if failed:
        print(f"uvmms compare: {len(failed)} of {len(checks)} tolerances exceeded", file=sys.stderr)
        return 1
    return 0


def _replot(folder: Path, out: Path | None) -> list:
    """The paper-style figures of a run folder (its signals.csv and the scenario its
    metadata.json names), into ``out`` or the folder itself."""
    import json

    from .compare import read_results
    from .plots import make_plots

    meta_path = folder / "metadata.json"
    try:
        scenario = json.loads(meta_path.read_text())["scenario"]
    except (OSError, ValueError, KeyError, TypeError):
        raise ValueError(f"{folder}: not a scenario run folder (no metadata.json naming its scenario); "
                         "give --signal PATTERN to plot signals of any results file") from None
    sc, err = _load_scenario(scenario)
    if err:
        raise ValueError(f"{meta_path}: its scenario cannot be loaded: {err}")
    res = read_results(folder / "signals.csv")
    return make_plots(res.columns, res.units, res.data, sc, out or folder)


@_command
def cmd_plot(a) -> int:
    from .compare import ResultsFileError
    from .signal_plot import plot_signals

    try:
        if not a.signal:  # the run's own figures again, from its record and its scenario
            for run in a.runs:
                for p in _replot(Path(run), Path(a.out) if a.out else None):
                    print(p)
            return 0
        path = plot_signals(a.runs, a.signal, a.out or f"plot.{a.format or 'png'}", fmt=a.format,
                            t_from=a.t_from, t_to=a.t_to, folder_names=a.folder_names)
    except (ResultsFileError, ValueError) as exc:
        return _err(str(exc))
    except ImportError as exc:
        return _err(f"plot needs matplotlib (pip install '.[plots]'): {exc}")
    except OSError as exc:
        return _err(f"--out {a.out}: cannot write the plot: {exc.strerror or exc}")
    print(path)
    return 0


@_command
def cmd_export_ssp(a) -> int:
    sc, err = _load_scenario(a.scenario)
    if err:
        return _err(err)
    from uvmms_cosim.scenario_run import export_scenario_ssp
    from orchestrator.system import ConnectorMismatch

    try:
        units = _unit_args(a.unit)
        sc = _with_fmi(sc, a)
        if a.step is not None:
            sc = dataclasses.replace(sc, step_size=a.step)
        path = export_scenario_ssp(sc, a.out, algorithm=a.algorithm, units=units, osp_config=not a.no_osp,
                                   approach=a.approach)
    except (ConnectorMismatch, ValueError) as exc:
        return _err(_problems(exc, a.scenario))
    except KeyboardInterrupt:
        return _interrupted_before_start(sc.name)
    except OSError as exc:
        return _err(f"{a.out}: cannot write the SSP package: {exc.strerror or exc}")
    print(f"{sc.name}: SSP package {path} ({path.stat().st_size / 1e6:.1f} MB; step {sc.step_size:g} s, "
          f"{sc.start_time:g}..{sc.stop_time:g} s)")
    return 0


@_command
def cmd_run_ssp(a) -> int:
    from orchestrator.master import SimulationError
    from orchestrator.ssp import SspError, read_ssp

    from .results import RunFolder, check_out, run_folder, sha256, versions

    check_out(Path(a.out))
    try:
        system, exp = read_ssp(a.ssp, parameter_set=a.parameter_set)
        from orchestrator.run import match_signals

        signals = match_signals(system, a.record) if a.record else None
    except (SspError, ValueError) as exc:
        return _err(_ssp_message(exc, a.ssp))
    if a.engine == "libcosim" and (a.step is not None or a.algorithm is not None):
        return _err("--step and --algorithm apply to --engine uvmms; libcosim runs the package's "
                    "fixed-step algorithm at its osp:FixedStepAlgorithm step")
    folder = run_folder(Path(a.out), system.name, f"ssp-{a.engine}")
    csv_path = folder / "signals.csv"
    pkg = Path(a.ssp)
    meta = {"ssp": str(pkg.resolve()), "ssp_sha256": sha256(pkg if pkg.is_file() else pkg / "SystemStructure.ssd"),
            "engine": a.engine,
            "versions": versions(), "command": " ".join(sys.argv)}
    run = RunFolder(folder, meta)
    t0 = time.perf_counter()
    status, code, res = "completed", 0, None
    try:
        if not a.quiet:
            print(f"{system.name}: {a.ssp} in {a.engine} -> {folder}", flush=True)
        if a.engine == "libcosim":
            from orchestrator.libcosim_engine import run_ssp_libcosim

            res = run_ssp_libcosim(a.ssp, config=a.config, stop_time=a.stop, csv_path=csv_path,
                                   parameter_set=a.parameter_set, signals=signals)
        else:
            from orchestrator.run import run_ssp

            prog = None if a.quiet or not sys.stderr.isatty() else Progress(a.stop or exp.stop_time or 0.0)
            res = run_ssp(a.ssp, algorithm=a.algorithm, step_size=a.step, stop_time=a.stop, csv_path=csv_path,
                          parameter_set=a.parameter_set, progress=prog, signals=signals,
                          notes=None if a.quiet else lambda n: print(f"{system.name}: note: {n}", file=sys.stderr))
    except SimulationError as exc:
        status, code = f"failed: {exc}", 1
        res = getattr(exc, "partial", None)
    except (SspError, ValueError) as exc:
        status, code = f"failed: {exc}", 2
        print(f"uvmms: {exc}", file=sys.stderr)
    except KeyboardInterrupt as exc:
        status, code = "interrupted", 130
        meta["signal"] = getattr(exc, "signal_name", "SIGINT")
        res = getattr(exc, "partial", None)
    except OSError as exc:
        status, code = f"failed: cannot write {csv_path.name}: {exc.strerror or exc}", 1
    wall = time.perf_counter() - t0
    data = res.data if res is not None else None
    if status != "completed":
        data = run.rows_kept(csv_path)[2]  # exactly what the file holds
    t_last = float(data[-1, 0]) if data is not None and len(data) else exp.start_time
    meta.update(status=status, wall_time_s=wall, last_time=t_last, **({"info": res.info} if res else {}))
    code = run.save_metadata(code)
    if status != "completed":
        print(f"{system.name}: {status}; results up to t = {t_last:g} s kept in {folder}", file=sys.stderr)
    elif not a.quiet:
        print(f"{system.name}: {t_last - exp.start_time:g} s simulated in {wall:.1f} s; results: {folder}")
    return code


def _docs_scenario(path) -> str:
    """How the FMU tables' index names the scenario they were built from."""
    name = Path(path).name
    return "the paper scenarios (scenario 6.5's build)" if name == "paper_6_5.yaml" else f"scenario `{name}`"


@_command
def cmd_fmu_docs(a) -> int:
    sc, err = _load_scenario(a.scenario)
    if err:
        return _err(err)
    from .fmu_docs import write_fmu_docs

    ss, err = _scenario_units(sc, a.scenario)
    if err:
        return err
    import tempfile

    try:
        arms = list(sc.model.arm_names)
        with tempfile.TemporaryDirectory(prefix="uvmms-fmu-docs-") as tmp:  # the FMUs with this system's start values
            for p in write_fmu_docs(ss.standalone_units(tmp), Path(a.out_dir), arm_names=arms,
                                    scenario=_docs_scenario(a.scenario)):
                print(p)
    except OSError as exc:
        return _err(f"OUT_DIR {a.out_dir}: cannot write the tables there: {exc.strerror or exc}")
    return 0


@_command
def cmd_animate(a) -> int:
    from .animation import AnimationError, animate

    video = "gif" if a.gif else "mp4" if a.mp4 else None if a.html else "auto"  # no choice: a video and the page
    try:
        paths = animate(a.run, a.out, video=video, html=a.html or video == "auto", system=a.system,
                        frame_at=a.frame, video_frames=a.frames)
    except AnimationError as exc:
        return _err(str(exc))
    except OSError as exc:
        return _err(f"{a.out or a.run}: cannot write the animation there: {exc.strerror or exc}")
    for p in paths:
        print(p)
    return 0


class _Parser(argparse.ArgumentParser):
    """Bad arguments: one line naming the command and the argument, exit code 2."""

    def error(self, message):
        self.exit(2, f"{self.prog}: error: {message} (see {self.prog} --help)\n")


def _number(kind: str, *, positive: bool = False, integer: bool = False, minimum=None):
    def parse(text: str):
        try:
            v = int(text) if integer else float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected {kind}, got {text!r}") from None
        if not integer and not np.isfinite(v):
            raise argparse.ArgumentTypeError(f"expected a finite number ({kind}), got {text!r}")
        if positive and v <= 0 or minimum is not None and v < minimum:
            raise argparse.ArgumentTypeError(f"expected {kind}, got {text!r}")
        return v
    parse.__name__ = kind  # argparse names the type in its own messages
    return parse


SECONDS = _number("a time in s")
STEP = _number("a positive step in s", positive=True)
COUNT = _number("a whole number >= 1", integer=True, minimum=1)
CORRECTIONS = _number("a whole number >= 0", integer=True, minimum=0)


def _unit_option(parser) -> None:
    parser.add_argument("--unit", action="append", metavar="NAME=FMU",
                        help="a user's FMU in place of one of our controller units (repeatable)")
    parser.add_argument("--fmi", action="append", metavar="2|3|NAME=3",
                        help="FMI version of the units: 2 (default) or 3 for all, NAME=3 for one (repeatable)")


def _with_fmi(sc, a):
    """The scenario with the --fmi choice (uvmms_cosim/fmi_version.py) in place of its own."""
    from uvmms_cosim.fmi_version import parse_fmi_args

    choice = parse_fmi_args(getattr(a, "fmi", None))
    return sc if choice is None else dataclasses.replace(sc, fmi=choice)


def main(argv=None) -> int:
    ap = _Parser(prog="uvmms", description="UVMMS co-simulation toolkit")
    sub = ap.add_subparsers(dest="cmd", required=True, parser_class=_Parser)
    r = sub.add_parser("run", help="run a scenario and write results, plots and a summary")
    r.add_argument("scenario")
    r.add_argument("--approach", choices=list(APPROACHES), default=None,
                   help="intermediate: through the FMUs, one unit per arm (default, or the scenario's "
                        "approach); refined: one unit per link; coarse: the monolithic reference")
    r.add_argument("--algorithm", choices=ALGORITHMS, default="predictor-corrector")
    r.add_argument("--corrections", type=CORRECTIONS, default=1)
    r.add_argument("--parallel", choices=("auto", "on", "off"), default="auto",
                   help="FMUs in worker processes, stepped at once: auto (default: when it pays, "
                        "docs/master.md), on, off; the choice and why go to metadata.json")
    r.add_argument("--step", type=STEP, help="macro (control) step in s (default: the scenario's)")
    r.add_argument("--stop", type=SECONDS, help="stop time in s (default: the scenario's)")
    r.add_argument("--out", default="results", help="folder for the run folders (default: results)")
    r.add_argument("--quiet", action="store_true")
    r.add_argument("--no-plots", action="store_true", help="write no PNG plots (the summary is still written)")
    r.add_argument("--animate", action="store_true", help="also write the 3-D animation (as uvmms animate)")
    _unit_option(r)
    add_live_arguments(r)
    r.set_defaults(fn=cmd_run)
    p = sub.add_parser("run-paper", help="the paper's scenarios 6.4, 6.5, 6.6 through the FMUs")
    p.add_argument("--out", default="results")
    p.add_argument("--quiet", action="store_true")
    p.set_defaults(fn=cmd_run_paper)
    b = sub.add_parser("build-fmus", help="build the vehicle and manipulator FMUs of a system file")
    b.add_argument("system")
    b.add_argument("out_dir")
    b.add_argument("--substeps", type=COUNT, default=1, help="RK4 substeps per macro step (>= 1)")
    b.add_argument("--fmi", type=int, choices=(2, 3), default=2, help="FMI version of the FMUs (default 2)")
    b.set_defaults(fn=cmd_build)
    v = sub.add_parser("validate", help="check a system or scenario file, or an SSP package")
    v.add_argument("file")
    v.add_argument("--parameter-set", help="SSP: the parameter set to apply where a component binds several")
    v.set_defaults(fn=cmd_validate)
    s = sub.add_parser("signals", help="list what a scenario run records")
    s.add_argument("scenario")
    s.set_defaults(fn=cmd_signals)
    c = sub.add_parser("compare", help="compare two runs: error per signal and per group, with tolerances")
    c.add_argument("a", help="a run folder or its signals.csv")
    c.add_argument("b", help="a run folder or its signals.csv")
    c.add_argument("--top", type=COUNT, default=25, help="signals listed (default 25)")
    c.add_argument("--tol", action="append", metavar="GROUP=VALUE",
                   help="absolute tolerance of a group in its SI unit, e.g. joints=1e-3 or 'joints [m]=1e-4' "
                        "(repeatable); exit code 1 when exceeded")
    c.add_argument("--rtol", action="append", metavar="GROUP=VALUE",
                   help="relative tolerance of a group (max |a-b| over the group's largest |value|)")
    c.add_argument("--strict", action="store_true", help="refuse runs of different time spans (exit code 2)")
    c.add_argument("--from", dest="t_from", type=float, metavar="T", help="compare from this time (s)")
    c.add_argument("--to", dest="t_to", type=float, metavar="T", help="compare up to this time (s)")
    c.set_defaults(fn=cmd_compare)
    pl = sub.add_parser("plot", help="plot recorded signals of one or more runs (overlaid) against time")
    pl.add_argument("runs", nargs="+", metavar="RUN", help="run folders or signals.csv files")
    pl.add_argument("--signal", nargs="+", metavar="PATTERN",
                    help="glob patterns over the recorded signals, e.g. 'arm1.w_*' 'vehicle.pitch' (without it: "
                         "each run's own paper-style figures again, into --out or the run folder)")
    pl.add_argument("--format", choices=["png", "svg"], help="default: by --out's suffix, else png")
    pl.add_argument("--out", help="the file to write (default: plot.png); without --signal, a folder")
    pl.add_argument("--from", dest="t_from", type=float, metavar="T", help="draw from this time (s)")
    pl.add_argument("--to", dest="t_to", type=float, metavar="T", help="draw up to this time (s)")
    pl.add_argument("--folder-names", action="store_true",
                    help="legend: the run folders' names (default: scenario and approach)")
    pl.set_defaults(fn=cmd_plot)
    ex = sub.add_parser("export", help="a run folder as MCAP or a ROS 2 bag (docs/viewers.md)")
    ex.add_argument("run", help="a run folder (signals.csv, metadata.json)")
    ex.add_argument("--format", required=True, choices=["mcap", "rosbag2"])
    ex.add_argument("--out", help="the file (mcap) or bag folder (rosbag2) to write (default: in the run folder)")
    ex.set_defaults(fn=cmd_export)
    e = sub.add_parser("export-ssp", help="write a scenario's system as an SSP 1.0 package (.ssp)")
    e.add_argument("scenario")
    e.add_argument("out", help="the .ssp file to write")
    e.add_argument("--step", type=STEP, help="macro step in s (default: the scenario's)")
    e.add_argument("--algorithm", choices=ALGORITHMS, default="predictor-corrector",
                   help="what our orchestrator runs it with by default")
    _unit_option(e)
    e.add_argument("--approach", choices=[a.value for a in COSIM_APPROACHES], default=None,
                   help="one unit per arm or one per link (default: the scenario's approach)")
    e.add_argument("--no-osp", action="store_true", help="leave out OspSystemStructure.xml")
    e.set_defaults(fn=cmd_export_ssp)
    rs = sub.add_parser("run-ssp", help="run an SSP package with our orchestrator or in libcosim")
    rs.add_argument("ssp")
    rs.add_argument("--engine", choices=["uvmms", "libcosim"], default="uvmms")
    rs.add_argument("--config", choices=["ssp", "osp"], default="ssp",
                    help="libcosim: load SystemStructure.ssd (default) or OspSystemStructure.xml")
    rs.add_argument("--algorithm", choices=ALGORITHMS,
                    help="uvmms engine (default: the package's, else predictor-corrector)")
    rs.add_argument("--step", type=STEP)
    rs.add_argument("--stop", type=SECONDS)
    rs.add_argument("--parameter-set", help="the parameter set to apply where a component binds several")
    rs.add_argument("--record", action="append", metavar="PATTERN",
                    help="record the variables matching a glob pattern component.variable, e.g. 'arm1.q_*' "
                         "(repeatable; default: the package's recorded signals, else every connected output, "
                         "else every output)")
    rs.add_argument("--out", default="results")
    rs.add_argument("--quiet", action="store_true")
    rs.set_defaults(fn=cmd_run_ssp)
    fd = sub.add_parser("fmu-docs", help="write the variable tables of a scenario's FMUs (Markdown)")
    fd.add_argument("scenario")
    fd.add_argument("out_dir")
    fd.set_defaults(fn=cmd_fmu_docs)
    an = sub.add_parser("animate", help="a run's 3-D animation: GIF (MP4 with ffmpeg) and an offline HTML page")
    an.add_argument("run", help="a run folder (signals.csv, metadata.json)")
    an.add_argument("--out", help="folder for the files (default: the run folder)")
    fmt = an.add_mutually_exclusive_group()
    fmt.add_argument("--gif", action="store_true", help="a GIF (default when ffmpeg is missing)")
    fmt.add_argument("--mp4", action="store_true", help="an MP4 (needs ffmpeg; default when it is there)")
    an.add_argument("--html", action="store_true", help="the interactive page (alone, or with --gif/--mp4; "
                    "default: a video and the page)")
    an.add_argument("--frames", type=COUNT, default=120, help="frames of the GIF/MP4, evenly spread over the run (default 120)")
    an.add_argument("--frame", type=SECONDS, help="also a PNG of the recorded row nearest this time (s)")
    an.add_argument("--system", help="the system file (default: the one metadata.json names)")
    an.set_defaults(fn=cmd_animate)
    from .urdf_commands import add_export_arguments, add_import_arguments, run_export, run_import

    iu = sub.add_parser("import-urdf", help="an arm from a URDF or xacro file, as a system-file block (docs/urdf.md)")
    add_import_arguments(iu)
    iu.set_defaults(fn=_command(run_import))
    eu = sub.add_parser("export-urdf", help="a system file as URDF, for RViz and Foxglove (docs/urdf.md)")
    add_export_arguments(eu)
    eu.set_defaults(fn=_command(run_export))
    st = sub.add_parser("study", help="run a parameter sweep or Monte Carlo study on Dask (docs/studies.md)")
    from uvmms.study.command import add_arguments, run as run_study

    add_arguments(st)
    st.set_defaults(fn=_command(run_study))
    args = ap.parse_args(argv)
    return args.fn(args)


if __name__ == "__main__":
    sys.exit(main())
