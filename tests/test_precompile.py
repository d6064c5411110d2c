"""The install's kernel step (uvmms/precompile.py, run by setup.py): what it runs, and
the copy of a clone's compiled kernels into a build (``--from``), which takes the numba
files of a source only where the build has that very source. Files only: milliseconds."""
from pathlib import Path

from uvmms.precompile import copy_compiled, groups

ROOT = Path(__file__).resolve().parents[1]


def test_the_groups_run_the_quick_start_and_the_monolithic_reference_once_each():
    g = groups(ROOT, Path("/out"))
    assert g["validate"][0] == ["validate", str(ROOT / "systems" / "paper_uvmms.yaml")]
    assert g["validate"][-1] == ["-c", "import uvmms.study.warm"]  # a fresh Dask worker's fork server
    runs = [c for cmds in g.values() for c in cmds if c[0] == "run"]
    assert [(Path(c[1]).stem, "coarse" if "coarse" in c else "fmus") for c in runs] == \
        [("paper_6_5", "coarse"), ("paper_6_5", "fmus")]
    assert all(c[c.index("--stop") + 1] == "0.05" and "--no-plots" in c for c in runs)
    # make setup's: every further scenario both ways, and 6.5 refined
    g = groups(ROOT, Path("/out"), ("paper_6_6",), refined=True)
    assert [Path(c[1]).stem for c in g["fmus"]] == ["paper_6_5", "paper_6_6", "paper_6_5"]
    assert "refined" in g["fmus"][-1] and "coarse" in g["validate"][-2]


def test_copy_takes_the_kernels_of_identical_sources_only(tmp_path):
    src, dst = tmp_path / "clone", tmp_path / "build"
    for d, body in ((src, "same"), (dst, "same")):
        (d / "uvmms_physics" / "__pycache__").mkdir(parents=True)
        (d / "uvmms_physics" / "kernels.py").write_text(body)
        (d / "uvmms_physics" / "hydro.py").write_text(f"{d.name}'s own")  # differs
    cache = src / "uvmms_physics" / "__pycache__"
    for name in ("kernels.aba_t-12.py311.nbi", "kernels.aba_t-12.py311.1.nbc", "hydro.wrench-9.py311.nbi",
                 "hydro.wrench-9.py311.1.nbc", "kernels.cpython-311.pyc"):
        (cache / name).write_bytes(name.encode())
    assert copy_compiled(src, dst) == 2
    assert sorted(p.name for p in (dst / "uvmms_physics" / "__pycache__").iterdir()) == \
        ["kernels.aba_t-12.py311.1.nbc", "kernels.aba_t-12.py311.nbi"]
    assert (dst / "uvmms_physics" / "__pycache__" / "kernels.aba_t-12.py311.nbi").read_bytes() == \
        b"kernels.aba_t-12.py311.nbi"
