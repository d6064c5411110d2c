"""uvmms plot: a time window (--from/--to) and legends named by scenario and approach."""
import json

import numpy as np
import pytest

from uvmms.signal_plot import signal_figure, plot_signals


def _run(tmp_path, folder, approach, algorithm="predictor-corrector", t_end=10.0):
    d = tmp_path / folder
    d.mkdir()
    t = np.arange(0.0, t_end + 1e-9, 0.5)
    rows = "\n".join(f"{float(x)!r},{float(np.sin(x))!r}" for x in t)
    (d / "signals.csv").write_text(f"time,vehicle.pitch\ns,rad\n{rows}\n")
    (d / "metadata.json").write_text(json.dumps({"approach": approach, "algorithm": algorithm, "step_size": 0.01}))
    return d


def _lines(fig):
    return [ln for ax in fig.axes for ln in ax.get_lines()]


def test_window_and_legend(tmp_path):
    a = _run(tmp_path, "paper_6_5-intermediate-20261224-101010", "intermediate")
    b = _run(tmp_path, "paper_6_5-coarse-20261224-101011", "coarse")
    fig = signal_figure([a, b], ["vehicle.pitch"], t_from=2.0, t_to=4.0)
    for ln in _lines(fig):
        x = ln.get_xdata()
        assert x.min() == 2.0 and x.max() == 4.0
    labels = [ln.get_label() for ln in _lines(fig)]
    assert labels == ["vehicle.pitch (paper_6_5 (intermediate))", "vehicle.pitch (paper_6_5 (coarse))"]
    assert fig._suptitle.get_text() == "paper_6_5 (intermediate) vs paper_6_5 (coarse)"
    fig = signal_figure([a, b], ["vehicle.pitch"], folder_names=True)
    assert [ln.get_label() for ln in _lines(fig)][0].endswith("(paper_6_5-intermediate-20261224-101010)")


def test_same_scenario_and_approach_is_told_apart_by_the_algorithm(tmp_path):
    a = _run(tmp_path, "x-intermediate-20261224-101010", "intermediate", "jacobi")
    b = _run(tmp_path, "x-intermediate-20261224-101011", "intermediate", "gauss-seidel")
    fig = signal_figure([a, b], ["vehicle.pitch"])
    assert fig._suptitle.get_text() == "x (intermediate), jacobi vs x (intermediate), gauss-seidel"


@pytest.mark.parametrize("t_from,t_to,msg", [(20.0, 30.0, "no recorded row"), (5.0, 1.0, "--from 5 is after --to 1")])
def test_a_window_without_rows_is_named(tmp_path, t_from, t_to, msg):
    a = _run(tmp_path, "r-coarse-20261224-101010", "coarse")
    with pytest.raises(ValueError, match=msg):
        plot_signals([a], ["vehicle.pitch"], tmp_path / "p.png", t_from=t_from, t_to=t_to)


def test_compare_in_a_window(tmp_path):
    """uvmms compare --from/--to: the error of the window only (two runs that differ after
    6 s agree within 2..4 s); a window past the runs is one line, exit 2."""
    import subprocess
    import sys
    a = _run(tmp_path, "s-intermediate-20261224-101010", "intermediate")
    b = _run(tmp_path, "s-coarse-20261224-101010", "coarse")
    csv = b / "signals.csv"
    lines = csv.read_text().splitlines()
    lines = lines[:2] + [ln if float(ln.split(",")[0]) <= 6.0 else ln.split(",")[0] + ",9.0" for ln in lines[2:]]
    csv.write_text("\n".join(lines) + "\n")

    def cmp(*extra):
        return subprocess.run([sys.executable, "-m", "uvmms", "compare", str(a), str(b), "--tol", "attitude=1e-12", *extra],
                              capture_output=True, text=True, timeout=120)
    assert cmp().returncode == 1
    r = cmp("--from", "2", "--to", "4")
    assert r.returncode == 0 and "compared t = 2..4 s (5 rows), the window --from/--to" in r.stdout, r.stdout + r.stderr
    r = cmp("--from", "30")
    assert r.returncode == 2 and "no recorded row" in r.stderr and "Traceback" not in r.stderr
