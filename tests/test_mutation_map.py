"""docs/testing.md's module -> tests map and [tool.mutmut]'s lists are generated from the
mutation groups in pyproject.toml (scripts/mutation_map.py): the committed ones must be
current, and the check must notice when they are not."""
import importlib.util
import shutil

from tests.conftest import ROOT

_spec = importlib.util.spec_from_file_location("mutation_map", ROOT / "scripts" / "mutation_map.py")
mm = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(mm)


def test_the_committed_map_and_mutmut_lists_are_current():
    assert mm.check() == []
    gs = mm.groups()
    only, tests = mm.mutmut_lists(gs)
    for path in only + [t.split("::")[0] for t in tests]:
        assert (ROOT / path).is_file(), path  # every module and test file named exists
    for mod in ("uvmms_physics/current.py", "uvmms_physics/thrusters.py", "uvmms/study/spec.py"):
        assert f"| `{mod}` |" in mm.current_doc()


def test_a_stale_map_or_list_is_reported(tmp_path):
    py, doc = tmp_path / "pyproject.toml", tmp_path / "testing.md"
    shutil.copy(ROOT / "pyproject.toml", py)
    shutil.copy(ROOT / "docs" / "testing.md", doc)
    assert mm.check(py, doc) == []
    text = py.read_text()
    head, cfg = text.rsplit("[tool.mutmut]", 1)
    py.write_text(head + "[tool.mutmut]" + cfg.replace('  "uvmms_physics/thrusters.py",\n', "", 1))  # only_mutate only
    (msg,) = mm.check(py, doc)
    assert "tool.mutmut.only_mutate" in msg and "missing ['uvmms_physics/thrusters.py']" in msg
    py.write_text(text)
    doc.write_text(doc.read_text().replace("| `uvmms_physics/current.py` |", "| `uvmms_physics/currents.py` |"))
    (msg,) = mm.check(py, doc)
    assert "module map is not current" in msg
    mm.narrow(["thrusters"], py)  # a local round over one group
    import tomllib
    cfg = tomllib.loads(py.read_text())["tool"]["mutmut"]
    assert cfg["only_mutate"] == ["uvmms_physics/thrusters.py"]
    assert cfg["pytest_add_cli_args_test_selection"][0] == "tests/test_thruster_maps.py"


def test_uncovered_lists_changed_modules_no_group_mutates():
    """Since the last session's base: every listed module exists, is a package module no group
    lists, and a module a group mutates that changed since then (current.py) is not listed."""
    import subprocess

    if subprocess.run(["git", "cat-file", "-e", "a0cd479^{commit}"], cwd=ROOT, capture_output=True).returncode:
        import pytest
        pytest.skip("a0cd479 is not in this clone's history")
    out = mm.uncovered("a0cd479")
    covered = set(mm.mutmut_lists(mm.groups())[0])
    assert out and out == sorted(out) and not covered & set(out)
    assert all((ROOT / f).is_file() and f.split("/")[0] in mm.PACKAGES for f in out)
    assert "uvmms_physics/current.py" not in out  # changed since, and mutated by its group
