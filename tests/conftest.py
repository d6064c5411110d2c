import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(Path(__file__).resolve().parent))

PAPER_SYSTEM = ROOT / "systems" / "paper_uvmms.yaml"


@pytest.fixture(scope="session")
def paper_model():
    import uvmms_physics as up

    return up.load_model(PAPER_SYSTEM)


@pytest.fixture(scope="session")
def paper_fmus(tmp_path_factory):
    """The paper system's vehicle and manipulator FMUs, built once per test session."""
    from fmus.build import build_system_fmus

    out = tmp_path_factory.mktemp("paper_fmus")
    return build_system_fmus(PAPER_SYSTEM, out, n_substeps=5)


@pytest.hookimpl(tryfirst=True)
def pytest_sessionfinish(session, exitstatus):
    session.config._uvmms_exitstatus = int(exitstatus)


@pytest.hookimpl(trylast=True)
def pytest_unconfigure(config):
    """A test process that loaded pythonfmu FMUs ends without interpreter finalisation
    (see orchestrator.fmu.exit_process: the pythonfmu 0.7.0 binary can corrupt the heap
    in the final clean-up); the summary is printed by then."""
    import sys

    mod = sys.modules.get("orchestrator.fmu")
    if mod is not None and mod.fmus_were_loaded():
        mod.exit_process(getattr(config, "_uvmms_exitstatus", 0))
