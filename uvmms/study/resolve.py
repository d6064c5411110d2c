"""A run's inputs made concrete: the base system and scenario dicts with the run's values
put at their paths, validated by the existing readers, and the hash that keys the run."""
from __future__ import annotations

import contextlib
import hashlib
import json
import tempfile
from pathlib import Path

from . import paths
from .output import writing


def plain(obj):
    """A JSON-only copy: YAML anchors (``*arm``, several arms sharing one mapping) become
    separate copies, so that a path changes one place only."""
    return json.loads(json.dumps(obj, default=str))


def apply(system: dict, scenario: dict, values: list[tuple[str, object]]) -> tuple[dict, dict]:
    """Copies of the two dicts with each (path, value) put in place."""
    docs = {"system": plain(system), "scenario": plain(scenario)}
    for path, value in values:
        root, keys = paths.split(path)
        paths.put(docs[root], keys, value, path)
    return docs["system"], docs["scenario"]


def digest(obj) -> str:
    return hashlib.sha256(json.dumps(obj, sort_keys=True, separators=(",", ":")).encode()).hexdigest()


_CODE: list = []
HOST_FILES = ("resolve.py", "runner.py", "metrics.py")  # the study code that decides a row's numbers


def code_versions() -> dict:
    """What else decides a run's numbers: the code the FMUs carry and the host's (our
    packages' sources), and the versions of the libraries that run them."""
    if not _CODE:
        from fmus.build import PYTHONFMU_VERSION, ROOT, code_digest

        h = hashlib.sha1()
        files = [*sorted((ROOT / "orchestrator").rglob("*.py")), ROOT / "uvmms" / "summary.py",
                 *(ROOT / "uvmms" / "study" / f for f in HOST_FILES)]
        for f in files:
            h.update(str(f.relative_to(ROOT)).encode() + f.read_bytes())
        out = {"fmu_code": code_digest(), "host_code": h.hexdigest(), "pythonfmu": PYTHONFMU_VERSION}
        for mod in ("numpy", "numba", "fmpy", "scipy"):
            try:
                out[mod] = __import__(mod).__version__
            except ImportError:
                out[mod] = None
        _CODE.append(out)
    return dict(_CODE[0])


def input_hashes(system: dict, scenario: dict, settings: dict) -> dict:
    """sha256 of the resolved system, of the resolved scenario (its ``system`` key left
    out: the system is hashed by content) and of the whole run (both, the settings: approach,
    algorithm, corrections, and the code versions)."""
    sc = {k: v for k, v in scenario.items() if k != "system"}
    h_sys, h_sc = digest(system), digest(sc)
    return {"input_sha256": digest({"system": h_sys, "scenario": h_sc, "settings": settings,
                                    "code": code_versions()}),
            "system_sha256": h_sys, "scenario_sha256": h_sc}


@contextlib.contextmanager
def scenario_of(system: dict, scenario: dict, scenario_path: Path, system_name: str = "system.yaml"):
    """The validated Scenario of the two dicts (ScenarioFileError / SystemFileError when
    they are not valid), with the system written to a temporary file that lives as long as
    the block (the FMU builds read it)."""
    import yaml

    from uvmms_control import parse_scenario

    with tempfile.TemporaryDirectory(prefix="uvmms-study-") as tmp:
        sys_path = Path(tmp) / system_name
        with writing(sys_path):  # (a full temporary folder names this file)
            sys_path.write_text(yaml.safe_dump(system, sort_keys=False))
        sc = dict(scenario, system=str(sys_path))
        yield parse_scenario(sc, str(scenario_path), base_dir=Path(scenario_path).resolve().parent)
