"""The FMI 3.0 acceptance check of every unit kind (issue 29), too long for the test suite.

For each unit kind of ``tests/fmi_conformance.unit_specs`` (every kind and variant):

1. build it as FMI 2.0 and as FMI 3.0 (``fmus/build3.py``);
2. validate the 3.0 FMU: fmpy's FMI 3.0 validation (the modelDescription against the
   FMI 3.0 XSD, variable names, model structure, start values, units) and its
   terminalsAndIcons.xml against fmpy's copy of the FMI 3.0 terminals XSD;
3. run each alone in ``fmpy.simulate_fmu`` (same start values, step, stop) and compare
   every output of the 3.0 run with the 2.0 run's scalars (elements by the annotation);
4. ``--runs N``: N runs of the 3.0 FMU in a fresh plain fmpy host process each
   (``python -c "fmpy.simulate_fmu(...)"``), counting the processes that did not exit 0
   (an abort at exit shows as a signal).

    python scripts/fmi3_check.py [--runs 50] [KIND ...]

Prints one line per kind and exits 1 if any check fails.
"""
from __future__ import annotations

import argparse
import dataclasses
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

TOL = 1e-12  # the same code on the same numbers: equal up to nothing in practice; 1e-12 is the bound
HOST = "import fmpy, sys; fmpy.simulate_fmu(sys.argv[1], stop_time=0.05, step_size=0.01, output_interval=0.01)"


def terminals_problems(fmu: Path) -> list[str]:
    import zipfile

    import fmpy
    from lxml import etree

    with zipfile.ZipFile(fmu) as z:
        if "terminalsAndIcons/terminalsAndIcons.xml" not in z.namelist():
            return []
        doc = etree.fromstring(z.read("terminalsAndIcons/terminalsAndIcons.xml"))
    xsd = Path(fmpy.__file__).parent / "schema" / "fmi3" / "fmi3TerminalsAndIcons.xsd"
    schema = etree.XMLSchema(etree.parse(str(xsd)))
    return [] if schema.validate(doc) else [str(e) for e in schema.error_log]


def simulate(fmu: Path, stop=0.05, h=0.01):
    import fmpy

    return fmpy.simulate_fmu(str(fmu), stop_time=stop, step_size=h, output_interval=h)


def flat_outputs(res, fmu: Path) -> dict[str, np.ndarray]:
    """scalar (FMI 2.0) name -> time series, from an fmpy result of a 2.0 or 3.0 FMU."""
    from orchestrator.fmi3_description import _annotated_arrays

    names = _annotated_arrays(str(fmu))
    out = {}
    for f in res.dtype.names:
        if f == "time":
            continue
        col = np.asarray(res[f])
        if col.ndim == 1:
            out[f] = col
        else:
            for k, n in enumerate(names.get(f, [f"{f}[{i + 1}]" for i in range(col.shape[1])])):
                out[n] = col.reshape(len(col), -1)[:, k]
    return out


def check_kind(name, spec, runs: int, tmp: Path) -> tuple[bool, str]:
    from fmpy.validation import validate_fmu

    from fmus.build import cached_fmu, standalone_fmu

    f2 = standalone_fmu(spec, cached_fmu(spec), tmp / f"{name}_2.fmu")
    s3 = dataclasses.replace(spec, fmi=3)
    f3 = standalone_fmu(s3, cached_fmu(s3), tmp / f"{name}_3.fmu")
    problems = validate_fmu(str(f3)) + terminals_problems(f3)
    r2, r3 = flat_outputs(simulate(f2), f2), flat_outputs(simulate(f3), f3)
    diff = max((float(np.max(np.abs(r2[k] - r3[k]))) for k in r2), default=0.0) if set(r2) == set(r3) else np.inf
    aborts, why = 0, []
    for _ in range(runs):
        p = subprocess.run([sys.executable, "-c", HOST, str(f3)], capture_output=True, text=True)
        if p.returncode != 0:
            aborts += 1
            why.append(f"exit {p.returncode}: {p.stderr.strip().splitlines()[-1:] if p.stderr.strip() else ''}")
    ok = not problems and diff <= TOL and aborts == 0
    text = (f"{name:18s} validation: {len(problems)} problems  outputs {len(r3)}  max |3.0 - 2.0| = {diff:.3g}"
            f"  runs {runs}: {aborts} aborts" + ("" if not problems else f"  ({problems[:2]})")
            + ("" if not why else f"  ({why[:2]})"))
    return ok, text


def main(argv=None) -> int:
    from tests.fmi_conformance import unit_specs

    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("kinds", nargs="*")
    ap.add_argument("--runs", type=int, default=0, help="runs per kind in a plain fmpy host (e.g. 50)")
    a = ap.parse_args(argv)
    specs = unit_specs()
    bad = 0
    with tempfile.TemporaryDirectory(prefix="uvmms-fmi3-check-") as tmp:
        for name, spec in specs.items():
            if a.kinds and name not in a.kinds:
                continue
            ok, text = check_kind(name, spec, a.runs, Path(tmp))
            print(("ok   " if ok else "FAIL ") + text, flush=True)
            bad += not ok
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
