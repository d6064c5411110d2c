"""The coarse (monolithic) run hands its rows over as they come (run_monolithic's
on_rows, coarse.simulate's chunks), and the CLI writes them to signals.csv as it goes: the
same rows as the whole run, bit for bit, a diverging run's rows up to its failure, and a
run killed outright (SIGKILL: nothing at the end can write) keeps the rows so far.
"""
from __future__ import annotations

import dataclasses
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

from orchestrator.peaks import merge_peaks
from orchestrator.recording import read_csv
from tests.conftest import ROOT
from uvmms.results import keep_whole_rows
from uvmms_control import load_scenario, run_monolithic
from uvmms_cosim.scenario_run import monolithic_control_peaks, monolithic_record

SC66 = ROOT / "scenarios" / "paper_6_6.yaml"


def _streamed(sc, chunk_rows):
    """(rows, merged control peaks, control samples per chunk, returned result) of a run in chunks."""
    got, peaks, samples = [], {}, []

    def on_rows(chunk):
        nonlocal peaks
        samples.append(len(chunk.info["control_samples"]["t"]))
        peaks = merge_peaks(peaks, monolithic_control_peaks(sc, chunk))
        got.append(monolithic_record(sc, chunk))

    left = run_monolithic(sc, on_rows=on_rows, chunk_rows=chunk_rows)
    return got, peaks, samples, left


@pytest.mark.parametrize("chunk_rows", [7, 10])
def test_coarse_rows_in_chunks_equal_the_whole_run(chunk_rows):
    # 0.3 s at 10 ms: 31 rows; chunks of 7 end with 3 rows, chunks of 10 with 11 (never one row)
    sc = dataclasses.replace(load_scenario(SC66), stop_time=0.3)
    whole = run_monolithic(sc)
    cols, units, want = monolithic_record(sc, whole)
    got, peaks, samples, left = _streamed(sc, chunk_rows)
    assert [len(d) for _, _, d in got] == {7: [7, 7, 7, 7, 3], 10: [10, 10, 11]}[chunk_rows]
    assert all((c, u) == (cols, units) for c, u, _ in got)
    assert len(left.t) == 0 and left.info["peak_thrust"] == whole.info["peak_thrust"]
    np.testing.assert_array_equal(np.vstack([d for _, _, d in got]), want)  # the same rows, bit for bit
    assert peaks == monolithic_control_peaks(sc, whole)
    every = round(sc.record.interval / sc.step_size)
    assert max(samples) <= 11 * every + 1 and sum(samples) == len(whole.info["control_samples"]["t"])


def test_a_diverging_run_hands_over_its_rows_up_to_the_failure():
    # 6.6 at a 20 ms control step: the attitude PD is unstable (it needs <= ~5 ms) and the
    # state leaves the finite numbers after 0.08 s (5 rows); in chunks of 3 rows, one goes
    # out before the failure and the other 2 rows with it
    sc = dataclasses.replace(load_scenario(SC66), step_size=0.02, stop_time=1.0)
    with pytest.raises(FloatingPointError) as whole:
        run_monolithic(sc, record_interval=0.02)
    part = whole.value.__cause__.partial
    cols, units, want = monolithic_record(sc, dataclasses.replace(part, info={**part.info, "references": {}}))
    got = []
    with pytest.raises(FloatingPointError) as streamed:
        run_monolithic(sc, record_interval=0.02, on_rows=lambda c: got.append(monolithic_record(sc, c)),
                       chunk_rows=3)
    assert str(streamed.value) == str(whole.value)  # the same time of failure in the message
    rows = np.vstack([d for _, _, d in got])
    names = list(got[0][0])
    assert [len(d) for _, _, d in got] == [3, 2] and len(rows) == len(want)
    for j, c in enumerate(cols):  # the columns the partial record has (no references, as the CLI writes it)
        np.testing.assert_array_equal(rows[:, names.index(c)], want[:, j], err_msg=c)


def test_a_killed_coarse_run_keeps_the_rows_written_so_far(tmp_path):
    # rows go to signals.csv every 100 rows (1 s simulated): the file has rows while the
    # run goes on, and SIGKILL (no handler, nothing written at the end) leaves them
    proc = subprocess.Popen([sys.executable, "-m", "uvmms", "run", str(SC66), "--approach", "coarse", "--stop", "600",
                             "--out", str(tmp_path), "--quiet", "--no-plots"], cwd=ROOT,
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    try:
        deadline = time.time() + 300
        csv = None
        while time.time() < deadline and proc.poll() is None:
            found = list(tmp_path.glob("*/signals.csv"))
            if found and found[0].stat().st_size > 0 and len(found[0].read_bytes().splitlines()) > 302:
                csv = found[0]
                break
            time.sleep(0.1)
        assert csv is not None, proc.stderr.read() if proc.poll() is not None else "no rows after 300 s"
        proc.send_signal(signal.SIGKILL)
        proc.wait(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
        proc.stderr.close()
    keep_whole_rows(csv)  # (a chunk being written when the kill came may leave a torn row)
    cols, _, data = read_csv(csv)
    assert len(data) >= 300 and data.shape[1] == len(cols) and np.all(np.isfinite(data))
    assert data[-1, 0] < 599.0 and np.allclose(np.diff(data[:, 0]), 0.01, atol=1e-9)
