"""The speed bench in one run (issue 11), written to docs/performance.md.

    python bench/bench_speed.py --seconds 4 --write-docs   # the whole file, one run (about 15 min quiet)
    python bench/bench_speed.py [--seconds T] [--engines-stop T] [--no-write] [--no-cold (prints only)]

Per paper scenario, at its default settings (step, predictor-corrector): the RTF through
the FMUs, monolithic, their ratio, and the *floor*: the same topology of trivial
pythonfmu FMUs (the same units, variables, declared dependencies and connections, built
from our slave base class, bodies that only copy inputs to outputs and integrate
nothing) through the same master and recorder. Then our Jacobi and predictor-corrector
against libcosim on the exported 6.5 package, each in its own process on one core
(``bench_engines``). RTF = simulated time / wall time of the step loop (after loading).
Then bench/bench_cold.py's cold start (install to first result, a second process, a
fresh Dask worker) and study throughput (a 100-sample Monte Carlo, 1 and 2 workers).
The machine's load (``os.getloadavg``) is printed next to each number: on a shared
machine, read the ratios (measured side by side) rather than the absolute RTFs.
"""
from __future__ import annotations

import argparse
import dataclasses
import datetime
import hashlib
import os
import platform
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "bench"))

SCENARIOS = ("paper_6_4", "paper_6_5", "paper_6_6")

# Appended to the generated slave class of each floor FMU: the same variable table (so the
# same modelDescription, dependencies and bulk get/set paths), no physics. Every output
# is a copy of an input (cyclically; a unit without inputs keeps its start values).
TRIVIAL_BODY = '''
    def initialize(self):
        import numpy as _np
        self._out_i = _np.nonzero(self._output_mask)[0]
        n = max(1, self._input_idx.size)
        self._src_i = self._input_idx[_np.arange(self._out_i.size) % n] if self._input_idx.size else self._out_i

    def step(self, t, dt):
        pass

    def compute_outputs(self):
        self.r[self._out_i] = self.r[self._src_i]

    def compute_outputs_partial(self):
        self.compute_outputs()

    def compute_state_outputs(self):
        self.compute_outputs()

    def compute_monitors(self):
        pass

    def extra_state(self):
        return None

    def restore_extra_state(self, s):
        pass
'''
_TAG = hashlib.sha1(TRIVIAL_BODY.encode()).hexdigest()[:6]


def floor_system(sc):
    """The scenario's ScenarioSystem with every FMU replaced by its trivial twin."""
    import uvmms_cosim.scenario_run as sr
    from fmus import build as fb

    real_script, real_cached = fb._script, sr.cached_fmu

    def script(u):
        s = real_script(u)
        return s + TRIVIAL_BODY if u.name.startswith(f"floor{_TAG}_") else s

    def cached(u, cache_dir=None):
        return real_cached(fb.UnitSpec(u.kind, f"floor{_TAG}_{u.name}", u.defaults), cache_dir)

    fb._script, sr.cached_fmu = script, cached
    try:
        return sr.scenario_system(sc)
    finally:
        fb._script, sr.cached_fmu = real_script, real_cached


def load() -> str:
    return "load %.1f" % os.getloadavg()[0]


class CpuClock:
    """Observer: the process's CPU time over the step loop (from the end of the first step,
    as the run's step_loop_s, to the last): unlike the wall time, hardly moved by other
    processes on a loaded machine."""

    def start(self, ex):
        self.t1 = self.last = None

    def observe(self, ex):
        self.last = time.process_time()
        if ex.k == 1:
            self.t1 = self.last

    def seconds(self) -> float:
        return self.last - self.t1


def timed_cosim(sc, system=None) -> tuple[float, str, float]:
    """(wall s, load, CPU s) of the step loop."""
    from uvmms_cosim.scenario_run import run_scenario_cosim

    clock = CpuClock()
    res = run_scenario_cosim(sc, system=system, progress=clock)
    return res.info["step_loop_s"], load(), clock.seconds()


def timed_mono(sc) -> tuple[float, str, float]:
    from uvmms_control import run_monolithic

    t0, c0 = time.perf_counter(), time.process_time()
    run_monolithic(sc)
    return time.perf_counter() - t0, load(), time.process_time() - c0


def machine() -> str:
    cpu = platform.processor() or "?"
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return f"{platform.system()} {platform.machine()}, {os.cpu_count()} cores ({cpu}), Python {platform.python_version()}"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--seconds", type=float, help="simulate the first T s of each scenario (default: all of it)")
    ap.add_argument("--engines-stop", type=float, default=20.0, help="stop time of the engine comparison (s)")
    ap.add_argument("--engine-rounds", type=int, default=2,
                    help="timed rounds of the engine comparison (the best of them is taken)")
    ap.add_argument("--no-write", action="store_true", help="print only; leave docs/performance.md as it is")
    ap.add_argument("--write-docs", action="store_true", help="write docs/performance.md (the default)")
    ap.add_argument("--no-cold", action="store_true",
                    help="leave out bench/bench_cold.py's sections (cold start, study throughput: 8-10 min)")
    ap.add_argument("--samples", type=int, default=100, help="runs of each Monte Carlo of the study throughput")
    ap.add_argument("--no-engines", action="store_true",
                    help="the paper scenarios' lines only (no engine comparison; implies --no-write)")
    a = ap.parse_args(argv)
    from uvmms_cosim.scenario_run import run_scenario_cosim
    from uvmms_control import load_scenario

    started = datetime.datetime.now(datetime.timezone.utc)
    rows = []
    for name in SCENARIOS:
        sc = load_scenario(ROOT / "scenarios" / f"{name}.yaml")
        if a.seconds:
            sc = dataclasses.replace(sc, stop_time=min(sc.stop_time, sc.start_time + a.seconds))
        T = sc.stop_time - sc.start_time
        floor = floor_system(sc)
        warm = dataclasses.replace(sc, stop_time=sc.start_time + 10 * sc.step_size)
        from uvmms_control import run_monolithic

        run_scenario_cosim(warm), run_scenario_cosim(warm, system=floor), run_monolithic(warm)  # load, numba cache
        (t_co, l_co, c_co), (t_fl, l_fl, c_fl), (t_mo, l_mo, c_mo) = timed_cosim(sc), timed_cosim(sc, floor), \
            timed_mono(sc)
        rows.append((name, T, sc.step_size, t_co, l_co, t_fl, l_fl, t_mo, l_mo, c_co, c_fl, c_mo))
        print(f"{name}: FMU RTF {T / t_co:.2f} ({l_co}), floor RTF {T / t_fl:.2f} ({l_fl}), "
              f"mono RTF {T / t_mo:.2f} ({l_mo}); FMU/floor {t_co / t_fl:.2f}, FMU/mono {t_co / t_mo:.2f}; "
              f"on CPU time: RTF {T / c_co:.2f} / {T / c_fl:.2f} / {T / c_mo:.2f}; FMU/floor {c_co / c_fl:.2f}, "
              f"1 + 2 mono/floor {1 + 2 * c_mo / c_fl:.2f} (the FMU/floor of units whose physics cost the "
              "monolithic's, stepped twice by the predictor-corrector, with no other cost)", flush=True)
    if a.no_engines:
        return 0
    import bench_engines
    from uvmms_cosim.scenario_run import export_scenario_ssp
    import tempfile

    sc = load_scenario(ROOT / "scenarios" / "paper_6_5.yaml")
    sc = dataclasses.replace(sc, stop_time=min(sc.stop_time, a.engines_stop))
    ssp = export_scenario_ssp(sc, Path(tempfile.mkdtemp(prefix="uvmms-bench-")) / "paper_6_5.ssp")
    cpu = min(os.sched_getaffinity(0))
    engines = ["libcosim", "jacobi", "predictor-corrector"]
    short_stop = min(1.0, sc.stop_time)
    got = bench_engines.measure(engines, ssp, short_stop, sc.stop_time, cpu, rounds=a.engine_rounds)
    eng = {}
    for e in engines:
        eng[e] = (got[e]["wall"], load(), got[e]["steps_wall"], got[e]["steps_cpu"])
        fmt = lambda x: "n/a (swamped by the load)" if x is None else f"{x:.2f} s"  # noqa: E731
        print(f"6.5 package, {e}: {eng[e][0]:.2f} s ({eng[e][1]}); steps after {short_stop:g} s: wall "
              f"{fmt(eng[e][2])}, CPU {fmt(eng[e][3])}", flush=True)
    sim = sc.stop_time - sc.start_time
    lines = [
        "# Performance (generated by `bench/bench_speed.py --write-docs`, one run; do not edit)",
        "",
        f"Measured {started:%Y-%m-%d %H:%M} UTC on {machine()}. "
        "Load: the 1-minute load average when the number was taken (this machine is shared: "
        "compare the ratios, measured side by side, rather than the absolute RTFs).",
        "",
        "RTF = simulated time / wall time of the step loop (loading and initialisation excluded). "
        "*Floor*: the same units, variables, dependencies and connections as trivial pythonfmu FMUs "
        "(our slave base class; outputs copy inputs, no physics) through the same master and recorder.",
        "",
        "| scenario | simulated s | step ms | FMU RTF | floor RTF | monolithic RTF | FMU / floor (time) | "
        "FMU / monolithic (time) | load (FMU, floor, mono) |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for name, T, h, t_co, l_co, t_fl, l_fl, t_mo, l_mo, *_ in rows:
        lines.append(f"| {name} | {T:g} | {h * 1e3:g} | {T / t_co:.2f} | {T / t_fl:.2f} | {T / t_mo:.2f} | "
                     f"{t_co / t_fl:.2f} | {t_co / t_mo:.2f} | {l_co[5:]}, {l_fl[5:]}, {l_mo[5:]} |")
    lines += ["", "The same runs on the process's CPU time (the step loop's; other processes on a loaded "
              "machine move it far less than the wall time):", "",
              "| scenario | FMU RTF | floor RTF | monolithic RTF | FMU / floor | FMU / monolithic |",
              "|---|---|---|---|---|---|"]
    for name, T, h, *_, c_co, c_fl, c_mo in rows:
        lines.append(f"| {name} | {T / c_co:.2f} | {T / c_fl:.2f} | {T / c_mo:.2f} | {c_co / c_fl:.2f} | "
                     f"{c_co / c_mo:.2f} |")
    base, base_w, base_c = eng["libcosim"][0], eng["libcosim"][2], eng["libcosim"][3]
    lines += ["", f"Exported 6.5 package ({sim:g} s simulated), each engine in its own process on cpu {cpu}. "
              f"*wall s*: the run's own time (ours includes loading and initialising the units, libcosim's "
              f"not); *steps*: the steps after {short_stop:g} s alone (the best of {a.engine_rounds} run(s) to "
              f"{sim:g} s minus the best of as many to {short_stop:g} s, after a warm-up, alternating: start-up "
              "cancelled), on the wall clock and on the child's CPU time; n/a where the load swamped the "
              "difference:", "",
              "| engine | wall s | RTF | time / libcosim's | steps: wall / libcosim's | steps: CPU / libcosim's "
              "| load |", "|---|---|---|---|---|---|---|"]
    for e in engines:
        w, ld, sw, sc_ = eng[e]
        lines.append(f"| {e} | {w:.2f} | {sim / w:.2f} | {w / base:.2f} | {bench_engines.ratio(sw, base_w)} | "
                     f"{bench_engines.ratio(sc_, base_c)} | {ld[5:]} |")
    if not a.no_cold:  # same run, same file (issue 28, item 4)
        import bench_cold

        lines += bench_cold.sections(samples=a.samples)
    text = "\n".join(lines) + "\n"
    print("\n" + text)
    if not a.no_write and not a.no_cold:
        (ROOT / "docs" / "performance.md").write_text(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
