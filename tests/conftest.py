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
