"""``uvmms study STUDY.yaml [--out DIR] [--scheduler tcp://HOST:PORT] [--workers N]``:
the command behind the CLI's subcommand. Exit codes as every uvmms command: 0 every run
completed; 1 some run failed or was lost; 2 the study file is invalid (one line per
problem, naming the file and the field) or --out unusable; 130 interrupted (the finished
runs are in the table)."""
from __future__ import annotations

import sys
from pathlib import Path


def add_arguments(p) -> None:
    p.add_argument("study", help="the study file (uvmms-study/1, YAML)")
    p.add_argument("--out", help="folder of the study's results (default: results/<study name>); "
                                 "runs already there are not run again")
    p.add_argument("--scheduler", metavar="tcp://HOST:PORT", help="an existing Dask scheduler to run on "
                                                                 "(default: a local cluster)")
    p.add_argument("--workers", type=int, metavar="N",
                   help="local cluster: worker processes (default: one per core); 0: one run after another "
                        "in this process, without Dask (debugging)")
    p.add_argument("--quiet", action="store_true")


def run(a) -> int:
    from uvmms.results import check_out

    from . import StudyFileError, StudyInterrupted, load_study, run_study
    from .output import StudyOutputError

    if a.workers is not None and a.workers < 0:
        print(f"uvmms: --workers {a.workers}: expected a whole number >= 0", file=sys.stderr)
        return 2
    if a.scheduler and a.workers is not None:
        print("uvmms: --workers applies to the local cluster; an existing cluster (--scheduler) has its own",
              file=sys.stderr)
        return 2
    try:
        study = load_study(a.study)
    except StudyFileError as exc:
        print(str(exc), file=sys.stderr)
        return 2
    except StudyOutputError as exc:  # the temporary system file of the nominal run
        print(f"uvmms: {exc}", file=sys.stderr)
        return 2
    out = Path(a.out) if a.out else Path("results") / study.name
    check_out(out)
    if not a.quiet:
        where = a.scheduler or ("this process" if a.workers == 0 else
                                f"a local cluster of {a.workers or 'one worker per core'}")
        print(f"{study.name}: {len(study.runs)} runs ({study.approach} approach) on {where} -> {out}", flush=True)
    try:
        res = run_study(study, out, scheduler=a.scheduler, workers=a.workers,
                        progress=False if a.quiet else sys.stderr)
    except StudyInterrupted as exc:
        print(f"{study.name}: interrupted ({exc}); the finished runs are in {out / 'results.csv'}; "
              "run the same command again to do the rest", file=sys.stderr)
        return 130
    except StudyOutputError as exc:  # a file of --out that cannot be written, or another study's folder
        print(f"uvmms: {exc}", file=sys.stderr)
        return 2
    except OSError as exc:  # a scheduler that cannot be reached
        print(f"uvmms: --scheduler {a.scheduler}: {exc}" if a.scheduler else f"uvmms: {exc}", file=sys.stderr)
        return 2
    if not a.quiet:
        print((out / "report.txt").read_text(), end="")
        print(f"{res.ran} runs done now, {len(res.rows) - res.ran} found done; {res.wall_time_s:.1f} s; "
              f"results: {out / 'results.csv'}")
    for r in res.failed:
        print(f"{study.name}: run {r['run']} {r['status']}: {r['message']}", file=sys.stderr)
    return 1 if res.failed else 0
