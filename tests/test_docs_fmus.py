"""docs/fmus/ is generated from the FMUs' modelDescription.xml: it must be exactly what
``uvmms fmu-docs scenarios/paper_6_5.yaml docs/fmus`` writes from the current build, so
that no table is edited by hand or left behind when a variable changes."""
import pytest

from orchestrator.scenario_run import scenario_system
from tests.conftest import ROOT
from uvmms.fmu_docs import write_fmu_docs
from uvmms_control import load_scenario

pytestmark = pytest.mark.integration


def test_fmu_variable_tables_are_current(tmp_path):
    units = scenario_system(load_scenario(ROOT / "scenarios" / "paper_6_5.yaml")).units
    written = write_fmu_docs(units, tmp_path)
    committed = ROOT / "docs" / "fmus"
    assert sorted(p.name for p in committed.glob("*.md")) == sorted(p.name for p in written)
    for p in written:
        assert (committed / p.name).read_text() == p.read_text(), (
            f"docs/fmus/{p.name} is stale: run `uvmms fmu-docs scenarios/paper_6_5.yaml docs/fmus`")
    vehicle = (committed / "vehicle.md").read_text()
    assert "| `nu_4` | m/s |" in vehicle and "| `u_1` | Real | N |" in vehicle
