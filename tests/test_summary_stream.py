"""The streaming run summary (uvmms/summary_stream.py) against the whole-array summary it
replaced (tests/summary_oracle.py, the code of a0cd479).

The records are synthetic, with the real columns of each scenario (those of a 20 ms
coarse run) and rows that exercise every section: random walks (angles over several
turns, so that the wrapping matters), thruster forces clipped to their limits (saturated
shares), allocation residuals above and below their threshold, and, in one case, a NaN.
Each is fed in chunks of several sizes (one row at a time, 7, 250 rows: window edges and
peaks fall inside and across chunks), on the whole record, on a record cut inside a
window, and with a tracking window.

Tolerance: maxima, minima, counts, shares and times are the same numbers (exact); an RMS
is a sum of squares added chunk by chunk where the oracle sums pairwise: equal to
rounding, bounded by n * eps = 6e-13 relative for the 5,500 samples here and measured at
~1e-16, so 1e-12 relative. Fed all at once, the streaming summary gives the oracle's bits
(asserted exactly).
"""
from __future__ import annotations

import dataclasses
import math
import tracemalloc

import numpy as np
import pytest

from tests.conftest import ROOT
from tests.summary_oracle import summarize_full
from uvmms.summary import summarize
from uvmms.summary_stream import SummaryStream
from uvmms_control import load_scenario, run_monolithic

REL = 1e-12  # see the module docstring: chunked sums of squares, ~n eps at most

SCENARIOS = ("paper_6_4", "paper_6_5", "paper_6_6", "bluerov2_t200_steps")


@pytest.fixture(scope="module")
def records():
    """{name: (scenario, columns, units, data)}: real columns, synthetic rows over the run."""
    from uvmms_cosim.scenario_run import monolithic_record

    out = {}
    rng = np.random.default_rng(22)
    for name in SCENARIOS:
        sc = load_scenario(ROOT / "scenarios" / f"{name}.yaml")
        cols, units, _ = monolithic_record(sc, run_monolithic(dataclasses.replace(sc, stop_time=0.02)))
        t = np.round(np.arange(sc.start_time, sc.stop_time + 1e-9, 0.01), 10)
        data = np.cumsum(rng.normal(size=(len(t), len(cols))), axis=0) * 0.05
        data[:, 0] = t
        for j, (c, u) in enumerate(zip(cols, units)):
            if u == "rad":
                data[:, j] *= 20.0  # several turns: wrap() matters
            if c.startswith("vehicle.u_") or c.startswith("vehicle_controller.u_"):
                k = int(c.rsplit("_", 1)[1]) - 1
                vc = sc.vehicle_controller
                data[:, j] = np.clip(data[:, j] * 200.0, vc.thrust_min[k], vc.thrust_max[k])
            if c.startswith("vehicle_controller.alloc_residual_"):
                data[:, j] *= rng.random(len(t)) < 0.3  # mostly zero: some samples reachable
        out[name] = (sc, cols, units, data)
    return out


def _compare(a, b, path="summary"):
    """a == b, floats to REL relative (NaN equal to NaN); returns the worst relative difference."""
    if isinstance(a, dict):
        assert isinstance(b, dict) and list(a) == list(b), (path, list(a), list(b))
        return max([0.0] + [_compare(a[k], b[k], f"{path}.{k}") for k in a])
    if isinstance(a, (list, tuple)):
        assert isinstance(b, (list, tuple)) and len(a) == len(b), path
        return max([0.0] + [_compare(x, y, f"{path}[{i}]") for i, (x, y) in enumerate(zip(a, b))])
    if isinstance(a, float) and not isinstance(a, bool):
        assert isinstance(b, float), (path, a, b)
        if math.isnan(a) or math.isnan(b):
            assert math.isnan(a) and math.isnan(b), (path, a, b)
            return 0.0
        r = 0.0 if a == b else abs(a - b) / max(abs(a), abs(b))
        assert r <= REL, (path, a, b)
        if not path.rsplit(".", 1)[-1].startswith("rms"):
            assert a == b, (path, a, b)  # maxima, minima, shares and times: the same numbers
        return r
    assert a == b, (path, a, b)
    return 0.0


def _streamed(sc, cols, units, data, chunk, **kw):
    st = SummaryStream(cols, units, sc, tracking_window=kw.pop("tracking_window", None))
    for i in range(0, len(data), chunk):
        st.add(data[i:i + chunk])
    return st.result(**kw)


PEAKS = {"vehicle.u_1": {"peak": 12.5, "time": 3.002, "samples": 10001, "at_bound": 17}}


@pytest.mark.parametrize("name", SCENARIOS)
def test_streaming_summary_equals_the_whole_array_summary(records, name):
    sc, cols, units, data = records[name]
    want = summarize_full(cols, units, data, sc, control_peaks=PEAKS, warnings=["w"])
    assert summarize(cols, units, data, sc, control_peaks=PEAKS, warnings=["w"]) == want  # one chunk: same bits
    assert want["induced_motion"] or want["passive_excursion"] or want["vehicle_tracking"]
    for chunk in (7, 250):
        _compare(_streamed(sc, cols, units, data, chunk, control_peaks=PEAKS, warnings=["w"]), want)
    tw = (2.0, 0.6 * sc.stop_time)
    want = summarize_full(cols, units, data, sc, tracking_window=tw)
    _compare(_streamed(sc, cols, units, data, 250, tracking_window=tw), want)


@pytest.mark.parametrize("name", SCENARIOS)
def test_streaming_summary_of_a_record_cut_short_and_one_row_at_a_time(records, name):
    sc, cols, units, data = records[name]
    cut = data[data[:, 0] <= 0.43 * sc.stop_time + 1e-9]  # ends inside a window (6.5: 10-20 s, 6.4: 5-15 s ...)
    _compare(_streamed(sc, cols, units, cut, 250), summarize_full(cols, units, cut, sc))
    head = cut[:400]
    _compare(_streamed(sc, cols, units, head, 1), summarize_full(cols, units, head, sc))


def test_a_nan_in_a_record_gives_the_whole_array_summary(records):
    sc, cols, units, data = records["paper_6_5"]
    d = data.copy()
    for c in ("vehicle.roll", "arm1.w_4", "vehicle.p_1", "arm1.q_1"):
        d[1234, cols.index(c)] = np.nan
    want = summarize_full(cols, units, d, sc)
    _compare(_streamed(sc, cols, units, d, 250), want)
    _compare(_streamed(sc, cols, units, d, 1000), want)


def test_streaming_summary_memory_does_not_grow_with_the_rows(records):
    sc, cols, units, data = records["paper_6_6"]
    block = data[:500]
    span = block[-1, 0] - block[0, 0] + 0.01

    def peak(n_chunks):
        st = SummaryStream(cols, units, sc)
        tracemalloc.start()
        for k in range(n_chunks):
            rows = block.copy()
            rows[:, 0] += k * span  # later and later rows, as a long run gives them
            st.add(rows)
        st.result()
        out = tracemalloc.get_traced_memory()[1]
        tracemalloc.stop()
        return out

    short, long = peak(2), peak(20)  # 1,000 rows against 10,000 (10x the record: 100 s against 10 s)
    assert long < 1.1 * short + 64 * 1024, (short, long)


def test_summary_of_a_results_csv_read_in_chunks_equals_the_summary_of_its_rows(records, tmp_path):
    from uvmms.results import write_csv
    from uvmms.summary import summarize_csv

    sc, cols, units, data = records["paper_6_5"]
    path = tmp_path / "signals.csv"
    write_csv(path, cols, units, data)  # repr of every float: read back exactly
    want = summarize_full(cols, units, data, sc, control_peaks=PEAKS)
    _compare(summarize_csv(path, sc, chunk_rows=333, control_peaks=PEAKS), want)


def test_column_store_gives_back_every_column_and_the_plots_thin_only_long_lines(records):
    from uvmms.column_store import ColumnStore, StoredRecord
    from uvmms.plots import _THIN_BINS, _keep

    sc, cols, units, data = records["paper_6_6"]
    store = ColumnStore(len(cols))
    for i, n in ((0, 1), (1, 700), (701, 5000)):  # chunks of different sizes, one of a single row
        store.add(data[i:i + n])
    try:
        rec = StoredRecord(cols, units, store)
        np.testing.assert_array_equal(rec.t, data[:, 0])
        for j, c in enumerate(cols):
            np.testing.assert_array_equal(rec[c], data[:, j])
        assert rec.unit(cols[3]) == units[3] and rec.has(cols[-1]) and not rec.has("nothing")
    finally:
        store.close()
    short = data[:4 * _THIN_BINS, 5]
    assert _keep(short) is None  # every paper scenario's lines (<= 5,500 rows) are drawn whole
    rng = np.random.default_rng(3)
    y = np.cumsum(rng.normal(size=50_001))
    y[20_000:20_010] = np.nan  # a gap
    k = _keep(y)
    assert len(k) <= 4 * _THIN_BINS + 2 and k[0] == 0 and k[-1] == len(y) - 1  # (+ the gap's first NaN per bin)
    kept = set(k.tolist())
    assert int(np.nanargmax(y)) in kept and int(np.nanargmin(y)) in kept and 20_000 in kept
    s = -(-len(y) // _THIN_BINS)
    for b in range(0, len(y), s):  # every bin's own extremes are drawn: the envelope is the line's
        seg = y[b:b + s]
        if not np.all(np.isnan(seg)):
            assert b + int(np.nanargmax(seg)) in kept and b + int(np.nanargmin(seg)) in kept
