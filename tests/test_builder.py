"""ScenarioBuilder (uvmms_control/builder.py): the docs' example runs as printed, and a
built scenario is the file's scenario (same reader, same run)."""
import re

import numpy as np

from tests.conftest import ROOT
from uvmms_control import ScenarioBuilder, load_scenario, run_monolithic


def test_docs_builder_example_runs(monkeypatch):
    text = (ROOT / "docs" / "scenario-file.md").read_text()
    blocks = [b for b in re.findall(r"```python\n(.*?)```", text, re.S) if "ScenarioBuilder(" in b]
    assert len(blocks) == 1, "docs/scenario-file.md: expected one ScenarioBuilder example"
    monkeypatch.chdir(ROOT)
    exec(compile(blocks[0], "docs/scenario-file.md", "exec"), {})


def test_builder_round_trip_is_the_file(tmp_path):
    """6.5 through from_file -> save -> load_scenario runs bitwise like the file itself
    (the first 1 s: same reader, same data, so the bound is 0)."""
    src = ROOT / "scenarios" / "paper_6_5.yaml"
    b = ScenarioBuilder.from_file(src).set("stop_time", 1.0)
    saved = load_scenario(b.save(tmp_path / "copy.yaml"))
    direct = b.build(str(src))
    assert saved.system_path == direct.system_path
    r1, r2 = run_monolithic(saved), run_monolithic(direct)
    assert np.array_equal(r1.x, r2.x) and np.array_equal(r1.tau, r2.tau)


def test_builder_validate_names_the_field():
    b = (ScenarioBuilder(ROOT / "systems" / "paper_uvmms.yaml", stop_time=1.0)
         .arm("arm1", "dance").arm("arm2", "joint", reference={"q1": 0}))
    problems = dict(b.validate())
    assert "unknown arm mode 'dance'" in problems["arms.arm1.mode"]
    assert "missing reference for 'q2'" in problems["arms.arm2.reference.q2"]
