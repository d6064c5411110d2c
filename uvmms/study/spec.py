"""Study files (``uvmms-study/1``, YAML): a base scenario, the parameters to vary (paths
into the system or scenario file with a grid, a list or a distribution), how to sample,
the approach and algorithm, and the metrics per run. Format: ``docs/studies.md``.

    study = load_study("studies/bluerov2_added_mass.yaml")   # validated; errors name the field
    study.runs                                               # the resolved runs, in order
"""
from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from uvmms_control.scenario_reader import ScenarioFileError, _Reader as ScenarioReader
from uvmms_physics.approach import Approach

from . import metrics as mt
from . import paths, resolve, samplers, table

FORMAT = "uvmms-study/1"
# a study file's approach: an Approach's name or an alias of it
APPROACH_NAMES = {"intermediate": Approach.INTERMEDIATE, "fmus": Approach.INTERMEDIATE, "coarse": Approach.COARSE,
                  "monolithic": Approach.COARSE}
_TOP_REQUIRED = ("scenario", "metrics")
_TOP_OPTIONAL = ("format", "name", "description", "approach", "algorithm", "corrections", "stop_time", "step_size",
                 "set", "parameters", "sampling", "seed_paths", "keep_runs", "timeout")
DEFAULT_TIMEOUT = 3600.0  # s per run
# A study keeps every run's resolved system and scenario (about 30 kB a run, measured on
# studies/bluerov2_added_mass.yaml) and resolves and hashes them when read (about 3 ms a
# run): 10,000 runs are about 300 MB and half a minute. A larger design is refused when
# its size is computed, before anything of it is allocated: split it into several studies.
MAX_RUNS = 10_000
NAME = re.compile(r"^[A-Za-z0-9_][A-Za-z0-9_.+-]{0,63}$")  # a study's, a parameter's, a metric's name
_NAME_RULE = ("letters, digits, '_', '.', '+', '-', at most 64 characters, not starting with '.', '+' or '-' "
              "(it names files and folders)")


class StudyFileError(ScenarioFileError):
    """A study file is malformed: ``problems`` lists ``(field, message)`` pairs; ``str()``
    has one line ``file: field: message`` per problem (as for scenario files)."""


@dataclass(frozen=True)
class Parameter:
    name: str
    paths: tuple[str, ...]  # each gets the value (e.g. one factor on several coefficients)
    scale: bool  # the value multiplies each path's base value
    values: tuple | None = None  # grid or list
    distribution: samplers.Distribution | None = None
    unit: str = ""  # for labels and tables ("kg", "N m s/rad"); "" when not given


@dataclass(frozen=True)
class Run:
    index: int
    params: dict  # name -> value
    system: dict  # resolved
    scenario: dict
    seed: int
    hashes: dict  # input_sha256, system_sha256, scenario_sha256


@dataclass
class Study:
    name: str
    description: str
    source: Path
    scenario_path: Path
    system_name: str
    approach: str
    algorithm: str
    corrections: int
    parameters: list[Parameter]
    method: str | None
    samples: int
    seed: int
    sobol_indices: bool
    metrics: list[mt.Metric]
    keep_runs: bool
    timeout: float
    runs: list[Run] = field(default_factory=list)

    @property
    def settings(self) -> dict:
        cosim = Approach(self.approach).cosim
        return {"approach": self.approach, "algorithm": self.algorithm if cosim else None,
                "corrections": self.corrections if cosim else None}

    @property
    def grid_parameters(self) -> list[Parameter]:
        return [p for p in self.parameters if p.values is not None]

    @property
    def sampled_parameters(self) -> list[Parameter]:
        return [p for p in self.parameters if p.distribution is not None]

    def payload(self, run: Run, keep_dir: Path | None = None) -> dict:
        """What a worker needs to do one run (plain JSON)."""
        return {"index": run.index, "system": run.system, "scenario": run.scenario, "hashes": run.hashes,
                "scenario_path": str(self.scenario_path), "system_name": self.system_name,
                **self.settings, "metrics": [m.__dict__ for m in self.metrics], "timeout": self.timeout,
                "keep_dir": str(keep_dir) if keep_dir else None}


class _Reader(ScenarioReader):
    def integer(self, obj, path, *, minimum: int, default=None) -> int:
        if obj is None and default is not None:
            return default
        if isinstance(obj, float) and math.isfinite(obj) and obj.is_integer():
            obj = int(obj)  # 1e3 (YAML reads it as a float) is a whole number
        if isinstance(obj, bool) or not isinstance(obj, int) or obj < minimum:
            self.bad(path, f"expected a whole number >= {minimum}, got {obj!r}")
            return minimum
        return obj

    def choice(self, obj, path, options, default):
        if obj is None:
            return default
        if obj not in options:
            self.bad(path, f"expected one of {', '.join(map(repr, options))}, got {obj!r}")
            return default
        return obj

    def window(self, obj, path) -> tuple[float, float] | None:
        if obj is None:
            return None
        if not isinstance(obj, (list, tuple)) or len(obj) != 2:
            self.bad(path, f"expected [start, end] in s, got {obj!r}")
            return None
        a, b = self.number(obj[0], f"{path}[0]"), self.number(obj[1], f"{path}[1]")
        if a >= b:
            self.bad(path, f"the window's end ({b:g} s) must be after its start ({a:g} s)")
            return None
        return (a, b)


def _distribution(rd: _Reader, obj, path) -> samplers.Distribution | None:
    if not isinstance(obj, dict) or "type" not in obj:
        rd.bad(f"{path}.type" if isinstance(obj, dict) else path,
               f"expected a mapping with type ({', '.join(samplers.DISTRIBUTIONS)}) and its keys")
        return None
    kind = obj["type"]
    if kind not in samplers.DISTRIBUTIONS:
        rd.bad(f"{path}.type", f"unknown distribution {kind!r}; expected one of {', '.join(samplers.DISTRIBUTIONS)}")
        return None
    ka, kb = samplers.DISTRIBUTIONS[kind]
    n = len(rd.problems)  # before the keys: a missing key is refused once, not read as nan
    rd.mapping(obj, path, ("type", ka, kb))
    a, b = rd.number(obj.get(ka), f"{path}.{ka}"), rd.number(obj.get(kb), f"{path}.{kb}")
    if len(rd.problems) > n:
        return None
    if kind == "uniform" and not a < b:
        rd.bad(f"{path}.high", f"must be greater than low ({a:g}); got {b:g} (bounds reversed or equal)")
        return None
    if kind != "uniform" and not b > 0:
        rd.bad(f"{path}.{kb}", f"expected a positive spread, got {b:g}")
        return None
    return samplers.Distribution(kind, a, b)


def _name(rd: _Reader, name, path: str, what: str) -> bool:
    """A name that becomes part of a file name or a table's column: refused (False) unless NAME."""
    if not isinstance(name, str) or not NAME.match(name):
        rd.bad(path, f"{what} must be {_NAME_RULE}; got {_short(name)}")
        return False
    if name in table.FIXED_COLUMNS:
        rd.bad(path, f"{what} {name!r} is a column of the results table already (choose another)")
        return False
    return True


def _short(obj) -> str:
    r = repr(obj)
    return r if len(r) <= 80 else r[:77] + "..."


def _grid(rd: _Reader, obj, path) -> tuple | None:
    g = rd.mapping(obj, path, ("low", "high", "num"))
    if g is None or any(k not in g for k in ("low", "high", "num")):
        return None
    lo, hi = rd.number(g["low"], f"{path}.low"), rd.number(g["high"], f"{path}.high")
    num = rd.integer(g["num"], f"{path}.num", minimum=2)
    if num > MAX_RUNS:  # refused before np.linspace allocates it
        rd.bad(f"{path}.num", f"{num} grid points: a study has at most {MAX_RUNS} runs")
        return None
    if math.isfinite(lo) and math.isfinite(hi) and not lo < hi:
        rd.bad(f"{path}.high", f"must be greater than low ({lo:g}); got {hi:g} (bounds reversed or equal)")
        return None
    # grid points to 12 significant digits: the values the runs use and the tables show
    # (166.666666667, not the division's 166.66666666666669); the ends exactly as given
    pts = [float(f"{x:.12g}") for x in np.linspace(lo, hi, num)]
    pts[0], pts[-1] = lo, hi
    return tuple(pts)


_MISSING = object()


def _lookup(rd: _Reader, docs: dict, ps, field: str):
    """The base files' value at path ``ps``, or _MISSING (and the problem, at ``field``)."""
    try:
        root, keys = paths.split(ps)
        return paths.get(docs[root], keys, ps)
    except paths.PathError as exc:
        rd.bad(field, f"unknown path: {exc}")
        return _MISSING


def _parameter(rd: _Reader, obj, path, docs: dict) -> Parameter | None:
    kinds = ("values", "grid", "distribution")
    p = rd.mapping(obj, path, ("path",), ("name", "scale", "unit") + kinds)
    if p is None or "path" not in p:
        return None
    given = [k for k in kinds if k in p]
    if len(given) != 1:
        rd.bad(path, f"expected exactly one of {', '.join(kinds)}, got {', '.join(given) or 'none'}")
        return None
    raw = p["path"] if isinstance(p["path"], list) else [p["path"]]
    scale = rd.boolean(p.get("scale"), f"{path}.scale", False)
    ok = []
    for i, ps in enumerate(raw):
        where = f"{path}.path" + (f"[{i}]" if isinstance(p["path"], list) else "")
        base = _lookup(rd, docs, ps, where)
        if base is _MISSING:
            continue
        if isinstance(base, (dict, list)):
            rd.bad(where, f"{ps!r} is a {'mapping' if isinstance(base, dict) else 'list'}, not a value; "
                          "name one number (a list item as [i])")
            continue
        if scale:
            n = len(rd.problems)
            rd.number(base, where)
            if len(rd.problems) > n:
                rd.problems[-1] = (where, f"scale: true needs a number at {ps!r} in the base file, "
                                          f"it has {base!r}")
                continue
        ok.append(ps)
    if len(ok) != len(raw) or not raw:
        if not raw:
            rd.bad(f"{path}.path", "expected a path or a list of paths")
        return None
    keys = paths.split(ok[0])[1]
    # default: the last key, with the indices after it ("kp[2]" -> "kp_2"; a name becomes file names)
    tail = []
    for k in reversed(keys):
        tail.insert(0, str(k))
        if not isinstance(k, int):
            break
    name = p.get("name", "_".join(tail))
    if not _name(rd, name, f"{path}.name", "a parameter's name" + ("" if "name" in p else
                                                                  " (default: the path's last key)")):
        return None
    values = dist = None
    if "values" in p:
        v = p["values"]
        if not isinstance(v, list) or not v:
            rd.bad(f"{path}.values", f"expected a non-empty list, got {v!r}")
            return None
        if scale:
            v = [rd.number(x, f"{path}.values[{i}]") for i, x in enumerate(v)]
        values = tuple(v)
    elif "grid" in p:
        values = _grid(rd, p["grid"], f"{path}.grid")
        if values is None:
            return None
    else:
        dist = _distribution(rd, p["distribution"], f"{path}.distribution")
        if dist is None:
            return None
    unit = p.get("unit", "")
    if not isinstance(unit, str) or len(unit) > 32 or "\n" in unit:
        rd.bad(f"{path}.unit", f"expected a short unit string such as 'kg' or 'N m/rad', got {unit!r}")
        return None
    if scale and unit:
        rd.bad(f"{path}.unit", "a scale factor has no unit (scale: true multiplies the base values)")
        return None
    return Parameter(name, tuple(ok), scale, values, dist, unit)


def _unit(rd: _Reader, m: dict, path: str) -> str:
    unit = m.get("unit", "")
    if not isinstance(unit, str) or len(unit) > 32 or "\n" in unit:
        rd.bad(f"{path}.unit", f"expected a short unit string such as 'rad' or 'N', got {unit!r}")
        return ""
    return unit


def _metric(rd: _Reader, name, obj, path, columns: set, summary: dict) -> mt.Metric | None:
    if not _name(rd, name, path, "a metric's name"):
        return None
    m = rd.mapping(obj, path, (), ("summary", "expr", "window", "unit"))
    if m is None:
        return None
    if ("summary" in m) == ("expr" in m):
        rd.bad(path, "expected exactly one of summary (a path into the run's summary) or expr (an expression "
                     "over recorded signals)")
        return None
    window = rd.window(m.get("window"), f"{path}.window")
    if "expr" in m:
        try:
            tree = mt.parse_expression(m["expr"])
        except mt.MetricError as exc:
            rd.bad(f"{path}.expr", str(exc))
            return None
        unknown = sorted(mt.signal_names(tree) - columns)
        if unknown:
            rd.bad(f"{path}.expr", f"unknown signal(s) {', '.join(unknown)}; a run records: "
                                   f"{', '.join(sorted(columns)[:40])}" + (" ..." if len(columns) > 40 else ""))
            return None
        return mt.Metric(str(name), expr=m["expr"], window=window, unit=_unit(rd, m, path))
    sp = m["summary"]
    try:
        if not isinstance(sp, str):
            raise paths.PathError(f"expected a path like 'vehicle_tracking.x.rms', got {sp!r}")
        first = paths.split(f"system.{sp}")[1][0]
        if first not in mt.SUMMARY_SECTIONS:
            raise paths.PathError(f"{sp!r}: unknown summary quantity {first!r}; expected one of "
                                  f"{', '.join(mt.SUMMARY_SECTIONS)}")
        v = mt.summary_get(summary, sp)
        if isinstance(v, (dict, list)):
            raise paths.PathError(f"{sp!r} is a {'mapping' if isinstance(v, dict) else 'list'} of the summary"
                                  + (f" with keys {', '.join(map(str, v))}" if isinstance(v, dict) else "")
                                  + "; name one number")
        if v is None:
            raise paths.PathError(f"{sp!r}: this scenario's summary has no such quantity (it is None)")
        if not isinstance(v, (int, float)) or isinstance(v, bool):
            raise paths.PathError(f"{sp!r} is {v!r}, not a number")
    except paths.PathError as exc:
        rd.bad(f"{path}.summary", f"unknown metric: {exc}")
        return None
    return mt.Metric(str(name), summary=sp, window=window, unit=_unit(rd, m, path))


def _base_summary(sc) -> tuple[set, dict]:
    """The recorded columns of a run of scenario ``sc`` and the shape of its summary (the
    summary of a record of zeros over the scenario's time span)."""
    from uvmms_cosim.scenario_run import default_signals
    from uvmms.summary import summarize

    cols = ["time"] + default_signals(sc, sc.vehicle_controller.enabled)
    n = max(2, min(2001, int(round((sc.stop_time - sc.start_time) / sc.record.interval)) + 1))
    data = np.zeros((n, len(cols)))
    data[:, 0] = np.linspace(sc.start_time, sc.stop_time, n)
    return set(cols), summarize(cols, ["1"] * len(cols), data, sc)


def read_study(data: Any, source: str, base_dir: Path) -> Study:
    from orchestrator import ALGORITHMS
    from uvmms_physics import SystemFileError
    from uvmms_physics.system_file import read_yaml_file

    rd = _Reader(source)
    top = rd.mapping(data, "", _TOP_REQUIRED, _TOP_OPTIONAL)
    if top is None:
        raise StudyFileError(source, rd.problems)
    if "format" in top and top["format"] != FORMAT:
        rd.bad("format", f"expected {FORMAT!r}, got {top['format']!r}")
    approach = APPROACH_NAMES.get(rd.choice(top.get("approach"), "approach", tuple(APPROACH_NAMES), "intermediate"))
    algorithm = rd.choice(top.get("algorithm"), "algorithm", ALGORITHMS, "predictor-corrector")
    corrections = rd.integer(top.get("corrections"), "corrections", minimum=0, default=1)
    keep = rd.boolean(top.get("keep_runs"), "keep_runs", False)
    timeout = rd.number(top.get("timeout"), "timeout", positive=True, default=DEFAULT_TIMEOUT)

    # -- the base scenario and system ------------------------------------------------------
    scp = top.get("scenario")
    if not isinstance(scp, str):
        rd.bad("scenario", f"expected the path of a scenario file, got {scp!r}")
        raise StudyFileError(source, rd.problems)
    scenario_path = (base_dir / scp).resolve()
    try:
        sc_doc = read_yaml_file(scenario_path, ScenarioFileError)
        if not isinstance(sc_doc, dict) or not isinstance(sc_doc.get("system"), str):
            raise ScenarioFileError(str(scenario_path), [("system", "expected the path of a system file")])
        system_path = (scenario_path.parent / sc_doc["system"]).resolve()
        sys_doc = read_yaml_file(system_path, SystemFileError)
    except (ScenarioFileError, SystemFileError) as exc:
        rd.bad("scenario", f"{scp!r} cannot be read: {str(exc).splitlines()[0]}")
        raise StudyFileError(source, rd.problems) from None
    docs = {"system": resolve.plain(sys_doc), "scenario": resolve.plain(sc_doc)}
    for key in ("stop_time", "step_size"):  # top-level scenario settings, which need not be in the base
        if key in top:
            docs["scenario"][key] = rd.number(top[key], key, positive=True)
    st = top.get("set") or {}
    if not isinstance(st, dict):
        rd.bad("set", f"expected a mapping of paths to values, got {type(st).__name__}")
        st = {}
    fixed = [(ps, v) for ps, v in st.items() if _lookup(rd, docs, ps, f"set.{ps}") is not _MISSING]
    seed_paths = top.get("seed_paths") or []
    if not isinstance(seed_paths, list):
        rd.bad("seed_paths", f"expected a list of paths, got {seed_paths!r}")
        seed_paths = []
    for i, ps in enumerate(seed_paths):
        _lookup(rd, docs, ps, f"seed_paths[{i}]")

    # -- parameters and sampling ---------------------------------------------------------
    params = []
    plist = top.get("parameters") or []
    if not isinstance(plist, list):
        rd.bad("parameters", f"expected a list of parameters, got {type(plist).__name__}")
        plist = []
    for i, po in enumerate(plist):
        p = _parameter(rd, po, f"parameters[{i}]", docs)
        if p is not None:
            if any(q.name == p.name for q in params):
                rd.bad(f"parameters[{i}].name", f"{p.name!r} is already the name of another parameter")
            params.append(p)
    sampled = [p for p in params if p.distribution is not None]
    so = top.get("sampling")
    s = rd.mapping(so if so is not None else {}, "sampling", (), ("method", "samples", "seed", "sobol_indices")) or {}
    method = rd.choice(s.get("method"), "sampling.method", samplers.METHODS, "random")
    samples = rd.integer(s.get("samples"), "sampling.samples", minimum=1, default=1)
    seed = rd.integer(s.get("seed"), "sampling.seed", minimum=0, default=0)
    sobol = rd.boolean(s.get("sobol_indices"), "sampling.sobol_indices", False)
    if sampled and "samples" not in s:
        rd.bad("sampling.samples", f"parameter(s) {', '.join(p.name for p in sampled)} have a distribution: "
                                   "say how many samples to draw")
    if so is not None and not any(isinstance(po, dict) and "distribution" in po for po in plist):
        rd.bad("sampling", "no parameter has a distribution to sample (grids and lists are run in full)")
    if sobol and len(sampled) != len(params):
        rd.bad("sampling.sobol_indices", "Sobol indices need every parameter given by a distribution "
                                         f"(grid or list: {', '.join(p.name for p in params if p not in sampled)})")
    if sobol and len(sampled) < 2 and sampled:
        rd.bad("sampling.sobol_indices", "Sobol indices need at least two parameters")
    n_runs = _size(rd, params, samples if sampled else 1, len(sampled) + 2 if sobol and sampled else 1)
    if n_runs > MAX_RUNS:
        raise StudyFileError(source, rd.problems)  # nothing of the design allocated

    # -- the nominal run, for the metrics' checks ---------------------------------------------
    scenario = None
    if not rd.problems:
        nominal_sys, nominal_sc = resolve.apply(docs["system"], docs["scenario"], fixed)
        try:
            with resolve.scenario_of(nominal_sys, nominal_sc, scenario_path, system_path.name) as scn:
                columns, summary = _base_summary(scn)
                scenario = scn
        except (ScenarioFileError, SystemFileError) as exc:
            for line in str(exc).splitlines()[:5]:  # up to five of its problems, all at "scenario"
                rd.problems.append(("scenario", f"the base scenario with the study's settings is invalid: {line}"))
    mets = []
    mo = top.get("metrics")
    if not isinstance(mo, dict) or not mo:
        rd.bad("metrics", "expected a mapping of metric names to {summary: PATH} or {expr: EXPRESSION}")
    elif scenario is not None:
        for name, obj in mo.items():
            where = f"metrics.{name}" if isinstance(name, str) and NAME.match(name) else f"metrics[{_short(name)}]"
            m = _metric(rd, name, obj, where, columns, summary)
            if m is not None and any(p.name == m.name for p in params):
                rd.bad(f"metrics.{name}", f"{name!r} is the name of a parameter already (both are columns of the "
                                          "table)")
            elif m is not None:
                mets.append(m)
    _name(rd, top.get("name", Path(source).stem), "name",
          "the study's name" + ("" if "name" in top else " (default: the file's stem)"))
    if rd.problems:
        raise StudyFileError(source, rd.problems)

    study = Study(name=top.get("name", Path(source).stem), description=str(top.get("description", "")),
                  source=Path(source), scenario_path=scenario_path, system_name=system_path.name, approach=approach,
                  algorithm=algorithm, corrections=corrections, parameters=params,
                  method=method if sampled else None, samples=samples if sampled else 1, seed=seed,
                  sobol_indices=sobol, metrics=mets, keep_runs=keep, timeout=timeout)
    study.runs = _runs(study, docs, fixed, seed_paths, rd)
    if rd.problems:
        raise StudyFileError(source, rd.problems)
    return study


def _size(rd: _Reader, params: list[Parameter], samples: int, per_sample: int) -> int:
    """The number of runs of the design (grid/list values multiplied, times the samples,
    times d + 2 for Saltelli's design), computed from the counts alone; a design above
    MAX_RUNS is a problem at the field that makes it so."""
    counts = [(i, len(p.values)) for i, p in enumerate(params) if p.values is not None]
    n_grid = math.prod(n for _, n in counts)
    n = n_grid * samples * per_sample
    if n <= MAX_RUNS:
        return n
    if samples * per_sample > MAX_RUNS or (n_grid <= MAX_RUNS and samples > 1):
        extra = f" x {per_sample} (Saltelli's design: d + 2 runs a sample)" if per_sample > 1 else ""
        extra += f" x {n_grid} grid/list points" if n_grid > 1 else ""
        rd.bad("sampling.samples", f"{samples} samples{extra} make {n:.4g} runs; a study has at most {MAX_RUNS}")
    else:
        shown = " x ".join(str(c) for _, c in counts)
        rd.bad("parameters", f"the grids and lists make {shown} = {n_grid:.4g} runs"
               + (f" (x {samples * per_sample} samples: {n:.4g})" if samples * per_sample > 1 else "")
               + f"; a study has at most {MAX_RUNS}")
    return n


def design(study: Study) -> list[dict]:
    """name -> value of each run: the grid/list product (last parameter fastest), times the
    samples of the distributions (Saltelli's design when Sobol indices are asked for)."""
    grid, sampled = study.grid_parameters, study.sampled_parameters
    if sampled:
        d = len(sampled)
        u = (samplers.saltelli(study.method, study.samples, d, study.seed) if study.sobol_indices
             else samplers.unit_samples(study.method, study.samples, d, study.seed))
        cols = [p.distribution.ppf(u[:, i]) for i, p in enumerate(sampled)]
        draws = [{p.name: float(cols[i][k]) for i, p in enumerate(sampled)} for k in range(len(u))]
    else:
        draws = [{}]
    out = []
    for combo in samplers.factorial([list(p.values) for p in grid]):
        for dr in draws:
            out.append({**{p.name: v for p, v in zip(grid, combo)}, **dr})
    return out


def run_seed(seed: int, index: int) -> int:
    """The seed of run ``index`` (for ``seed_paths``): independent streams per run."""
    return int(np.random.SeedSequence([seed, index]).generate_state(1)[0] % (2 ** 31 - 1))


def _runs(study: Study, docs: dict, fixed, seed_paths, rd: _Reader) -> list[Run]:
    runs = []
    for i, point in enumerate(design(study)):
        vals = list(fixed)
        for p in study.parameters:
            for ps in p.paths:
                v = point[p.name]
                if p.scale:
                    root, keys = paths.split(ps)
                    v = float(rd.number(paths.get(docs[root], keys, ps), ps)) * float(v)
                vals.append((ps, v))
        seed = run_seed(study.seed, i)
        vals += [(ps, seed) for ps in seed_paths]
        system, scenario = resolve.apply(docs["system"], docs["scenario"], vals)
        runs.append(Run(i, point, system, scenario, seed, resolve.input_hashes(system, scenario, study.settings)))
    return runs


def load_study(path: str | Path) -> Study:
    """Read and validate a study file. Raises :class:`StudyFileError`."""
    from uvmms_physics.system_file import read_yaml_file

    path = Path(path)
    data = read_yaml_file(path, StudyFileError)
    return read_study(data, str(path), path.resolve().parent)
