"""Compile the numba kernels of an installation ahead of their first use (the install's
build step, setup.py; ``make setup`` through scripts/warm_cache.py).

The kernels are compiled by running what a user runs first, the README's quick start and
the monolithic reference, for a few steps, over the very sources being installed
(``--root``: the build's ``build/lib``, or a clone): numba writes each compiled kernel
into the ``__pycache__`` next to its source (``cache=True``, uvmms_physics/_jit.py), and
the wheel carries those files. numba keys them by the source file's content (sha256), the
function's bytecode, the argument types, its own version and this processor, so they are
valid wherever the same sources are installed on this kind of machine; where one of those
differs (another numba, another processor) numba ignores them and the kernel compiles at
its first use, saying so (one line). Every later process, FMUs included (their code copy
is given these files, fmus/code_seed.py), loads them.

Two groups of runs, in two processes at once (2 cores: about half the time):

* ``validate``: ``uvmms validate`` of the paper system (the hand check), then scenario 6.5
  with ``--approach coarse`` (the monolithic reference), then what a study's fork server
  loads on a fresh Dask worker (uvmms/study/warm.py);
* ``fmus``: scenario 6.5 through its FMUs (the quick start's run) for a few steps, its
  FMUs built into the user's cache (``$UVMMS_CACHE_DIR``, else ``~/.cache/uvmms``: where
  every run looks for them, keyed by their content, which is the installed sources'), so
  that the first run does not build them either (11 builds, about 10 s).

The two take about as long (a minute of CPU each). What else a run needs compiles at its
first use, saying so: scenario 6.6's task-space controllers (inverse kinematics, about
20 s), the tether, payloads, the refined approach. ``make setup`` (scripts/warm_cache.py)
adds scenarios 6.4 and 6.6.

Both write into the same ``__pycache__`` folders: numba writes each file whole (a
temporary name, then a rename) and re-reads an index before adding to it, so the two only
lose an entry if they add to one kernel's index in the same instant; that kernel then
compiles at its first use. Prints one line when it starts and one with what it compiled
and how long it took. A failure is reported and leaves the install as it would be without
this step (the kernels then compile at first use).

    python -m uvmms.precompile --root build/lib --project .
    python -m uvmms.precompile --root build/lib --from CLONE   # copy a clone's compiled kernels

``--from`` (setup.py: ``UVMMS_PRECOMPILED_FROM=CLONE pip install .``) is for an install of
sources that a clone on this machine has compiled already (tests/test_install.py installs
a fresh clone of this checkout: pip's wheel cache does not cover a local folder).
"""
from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

PACKAGES = ("fmus", "uvmms_physics", "uvmms_control", "uvmms_environment", "uvmms_sensors")  # fmus/build.py's
STEPS = 0.05  # simulated seconds per run: a few control steps reach every kernel of the loop


# what a study's fork server loads on a fresh Dask worker (uvmms/study/warm.py: the units of both
# systems, whose kernels the paper scenario's runs do not all reach)
WARM = ["-c", "import uvmms.study.warm"]


def groups(project: Path, out: Path, more: tuple[str, ...] = (), refined: bool = False) -> dict[str, list[list[str]]]:
    """The uvmms commands of each group (arguments after ``python -m uvmms``); ``more``:
    further scenarios (file stems) run both ways, coarse in the first group and through
    the FMUs in the second; ``refined``: 6.5 with one unit per link too."""
    import yaml

    system = str(project / "systems" / "paper_uvmms.yaml")

    def run(name, *extra):
        path = project / "scenarios" / f"{name}.yaml"
        t0 = float((yaml.safe_load(path.read_text()) or {}).get("start_time", 0.0) or 0.0)
        return ["run", str(path), *extra, "--stop", f"{t0 + STEPS:g}", "--out", str(out), "--no-plots", "--quiet"]
    return {
        "validate": [["validate", system]] + [run(n, "--approach", "coarse") for n in ("paper_6_5",) + more]
                    + [WARM],
        "fmus": [run(n) for n in ("paper_6_5",) + more] + ([run("paper_6_5", "--approach", "refined")] if refined
                                                             else []),
    }


def numba_files(root: Path) -> list[Path]:
    return [p for pkg in PACKAGES for p in (root / pkg).rglob("__pycache__/*") if p.suffix in (".nbi", ".nbc")]


def copy_compiled(src: Path, root: Path) -> int:
    """Copy numba's cache files of the packages under ``src`` (a clone whose kernels are
    compiled: ``make setup``) to the same place under ``root``, those of each source file
    only when ``root`` has that very file (byte for byte); returns how many were copied.
    numba would ignore the others (it keys its files by the source's sha256), so this
    only keeps them out of the wheel."""
    n, same = 0, {}
    for f in numba_files(src):
        rel = f.relative_to(src)
        py = rel.parent.parent / (f.name.split(".")[0] + ".py")  # pkg/__pycache__/<module>.<qualname>-<line>...
        if py not in same:
            a, b = src / py, root / py
            same[py] = a.is_file() and b.is_file() and a.read_bytes() == b.read_bytes()
        if same[py]:
            (root / rel).parent.mkdir(exist_ok=True)
            shutil.copyfile(f, root / rel)
            n += 1
    return n


def _say(msg: str) -> None:
    print(f"uvmms: {msg}", file=sys.stderr, flush=True)


def precompile(root: Path, project: Path, *, build: bool = True, more: tuple[str, ...] = (),
               refined: bool = False) -> int:
    """Run the groups over the packages under ``root`` (put first on the children's
    ``PYTHONPATH``); returns the number of functions with numba cache files now under
    ``root``, or -1 when the scenario files are missing or a group's run failed (said on
    stderr). ``build``: an install's build folder: numba files of earlier builds there are
    deleted first."""
    root, project = root.resolve(), project.resolve()
    if not (project / "systems" / "paper_uvmms.yaml").is_file():
        _say(f"not compiling the numba kernels ahead: {project} has no systems/paper_uvmms.yaml")
        return -1
    if build:
        for p in numba_files(root):  # from an earlier build of other sources (numba would ignore them)
            p.unlink()
    t0 = time.perf_counter()
    _say("compiling the numba kernels of " + ("this installation" if build else str(root)) + " ahead of their "
         "first use (the quick start's and the monolithic reference's, two processes; about a minute on 2 cores)")
    tmp = Path(tempfile.mkdtemp(prefix="uvmms-precompile-"))
    try:
        env = {k: v for k, v in os.environ.items() if k not in ("UVMMS_NO_JIT", "NUMBA_CACHE_DIR", "NUMBA_DISABLE_JIT")}
        env["PYTHONPATH"] = os.pathsep.join([str(root)] + [p for p in [os.environ.get("PYTHONPATH")] if p])
        env["MPLBACKEND"] = "Agg"
        script = ("import resource, subprocess, sys\nbad = []\nfor cmd in %r:\n"
                  "    if subprocess.run([sys.executable, *(cmd if cmd[0] == '-c' else ['-m', 'uvmms', *cmd])])"
                  ".returncode:\n"
                  "        bad.append(' '.join(cmd[:2]))\n"
                  "r = resource.getrusage(resource.RUSAGE_CHILDREN)\n"
                  "print('failed:', '; '.join(bad)) if bad else print('cpu_s', r.ru_utime + r.ru_stime)\n"
                  "sys.exit(1 if bad else 0)\n")
        procs = {}
        for name, cmds in groups(project, tmp / "out", more, refined).items():
            log = open(tmp / f"{name}.log", "w+")
            procs[name] = (subprocess.Popen([sys.executable, "-c", script % (cmds,)], env=env, cwd=tmp,
                                            stdout=log, stderr=subprocess.STDOUT), log)
        failed, cpu = [], {}
        for name, (p, log) in procs.items():
            code = p.wait()
            log.seek(0)
            lines = log.read().strip().splitlines()
            if code != 0:
                failed.append(f"{name}: " + " | ".join(lines[-3:]))
            elif lines and lines[-1].startswith("cpu_s "):
                cpu[name] = float(lines[-1].split()[1])
            log.close()
        n = len([p for p in numba_files(root) if p.suffix == ".nbi"])
        took = time.perf_counter() - t0
        if failed:
            _say(f"compiling the numba kernels ahead failed after {took:.0f} s ({'; '.join(failed)}); what "
                 "that left out compiles at its first use instead")
            return -1
        _say(f"compiled the numba kernels of {n} functions in {took:.0f} s (CPU s: "
             + ", ".join(f"{k} {v:.0f}" for k, v in cpu.items()) + ")"
             + ("; they are installed with the package" if build else ""))
        return n
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--root", type=Path, required=True, help="the folder holding the packages (build/lib)")
    ap.add_argument("--project", type=Path, default=Path.cwd(), help="the source tree (its systems/, scenarios/)")
    ap.add_argument("--from", dest="src", type=Path,
                    help="copy the compiled kernels of this clone (same sources) instead of compiling")
    a = ap.parse_args(argv)
    if a.src:
        for p in numba_files(a.root.resolve()):
            p.unlink()
        n = copy_compiled(a.src.resolve(), a.root.resolve())
        _say(f"copied {n} numba cache files of the same sources from {a.src} (not compiled here)")
        return 0
    precompile(a.root, a.project)
    return 0  # never fails the install: without the files the kernels compile at first use


if __name__ == "__main__":
    sys.exit(main())
