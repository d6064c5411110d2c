"""docs/fmus/ is generated from the FMUs' modelDescription.xml: it must be exactly what
``uvmms fmu-docs scenarios/paper_6_5.yaml docs/fmus`` (and, for a Fossen vehicle and arm
with a current unit, ``uvmms fmu-docs scenarios/bluerov2_station_keeping.yaml
docs/fmus/bluerov2``) writes from the current build, so that no table is edited by hand or
left behind when a variable changes."""
import pytest

from uvmms_cosim.scenario_run import scenario_system
from tests.conftest import ROOT
from uvmms.fmu_docs import write_fmu_docs
from uvmms_control import load_scenario

pytestmark = pytest.mark.integration


def test_fmu_variable_tables_are_current(tmp_path):
    units = scenario_system(load_scenario(ROOT / "scenarios" / "paper_6_5.yaml")).standalone_units(tmp_path / "fmus")
    written = write_fmu_docs(units, tmp_path)
    committed = ROOT / "docs" / "fmus"
    assert sorted(p.name for p in committed.glob("*.md")) == sorted(p.name for p in written)
    for p in written:
        assert (committed / p.name).read_text() == p.read_text(), (
            f"docs/fmus/{p.name} is stale: run `uvmms fmu-docs scenarios/paper_6_5.yaml docs/fmus`")
    vehicle = (committed / "vehicle.md").read_text()
    assert "| `nu_4` | m/s |" in vehicle and "| `u_1` | Real | N |" in vehicle


def _generated_like_committed(scenario: str, folder: str, tmp_path):
    """``uvmms fmu-docs scenarios/<scenario> <tmp>`` writes exactly docs/fmus/<folder>/."""
    from uvmms import cli

    committed = ROOT / "docs" / "fmus" / folder
    assert cli.main(["fmu-docs", str(ROOT / "scenarios" / scenario), str(tmp_path)]) == 0
    written = sorted(tmp_path.glob("*.md"))
    assert sorted(p.name for p in committed.glob("*.md")) == [p.name for p in written]
    for p in written:
        assert (committed / p.name).read_text() == p.read_text(), (
            f"docs/fmus/{folder}/{p.name} is stale: run `uvmms fmu-docs scenarios/{scenario} docs/fmus/{folder}`")
    return committed


def test_bluerov2_fmu_variable_tables_are_current(tmp_path):
    """The same for the BlueROV2 build: Fossen parameters of the vehicle and the arm's
    shape-derived links, and the current unit."""
    committed = _generated_like_committed("bluerov2_station_keeping.yaml", "bluerov2", tmp_path)
    vehicle = (committed / "vehicle.md").read_text()
    assert "| `M_A0_11` | Real | kg |" in vehicle and "current.md" in (committed / "README.md").read_text()


def test_refined_and_payload_fmu_variable_tables_are_current(tmp_path):
    """The same for the refined approach with a payload (scenarios/payload_pickup.yaml):
    the link FMU's and the payload FMU's tables among them."""
    committed = _generated_like_committed("payload_pickup.yaml", "refined", tmp_path)
    assert {"link.md", "payload.md"} <= {p.name for p in committed.glob("*.md")}
    assert "Used as: arm1_link1, arm1_link2, arm1_link3, arm2_link1" in (committed / "link.md").read_text()
    assert "| `attach_time` |" in (committed / "payload.md").read_text()


def test_tether_and_seabed_fmu_variable_tables_are_current(tmp_path):
    """The same for the tethered, landing BlueROV2 (scenarios/bluerov2_tether_seabed.yaml):
    the tether's and the seabed's tables among them, the tether's wrench depending on the
    port's attitude only (its force is its state's)."""
    committed = _generated_like_committed("bluerov2_tether_seabed.yaml", "tether_seabed", tmp_path)
    tether = (committed / "tether.md").read_text()
    assert "x_node_50_3" in tether
    b1 = next(line for line in tether.splitlines() if line.startswith("| `b_1` |"))
    assert b1.endswith("| QA_1..4 |"), b1
    assert {"tether.md", "seabed.md"} <= {p.name for p in committed.glob("*.md")}
