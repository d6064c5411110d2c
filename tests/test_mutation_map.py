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


def test_report_keeps_other_modules_rows_and_drops_rows_of_moved_functions():
    """scripts/mutation_report.py's merge of an earlier report: rows of modules this run did not
    mutate are kept with their verdicts looked up again; a row whose function has left its module
    is dropped and counted, and the count is carried by later reports."""
    spec = importlib.util.spec_from_file_location("mutation_report", ROOT / "scripts" / "mutation_report.py")
    mr = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mr)
    old = "\n".join([
        "| uvmms/summary.py | 10 | 8 | 2 |",
        "| uvmms/summary.py | summarize | survived | `-a => +b` | x |",
        "| uvmms/summary.py | Record.mask | survived | `-a => +c` | x |",  # Record moved to summary_record.py
        "| uvmms_physics/current.py | make_current | survived | `-a => +d` | x |",
        mr.STALE + "fmus/common/slave.py 3.",
    ])
    text, missing = mr.report([], [(mr.re.compile("."), "*", "equivalent: test")], {},
                              {"uvmms_physics/current.py": {"killed": 5}}, old)
    assert "| uvmms/summary.py | summarize | survived | `-a => +b` | equivalent: test |" in text
    assert "Record.mask" not in text and "make_current" not in text  # moved; and current.py ran again
    assert mr.STALE + "fmus/common/slave.py 3, uvmms/summary.py 1." in text and missing == []
    again, _ = mr.report([], [(mr.re.compile("."), "*", "v")], {}, {"fmus/common/slave.py": {"killed": 1}}, text)
    assert mr.STALE + "uvmms/summary.py 1." in again  # a module run again loses its count
