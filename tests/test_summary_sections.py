"""Every section of the run summary (uvmms.summary) against a direct computation on a
synthetic record, built on the committed scenarios (which arms and DOF are controlled,
the references' windows, the thruster limits) without running a simulation: each test
takes well under a second.

The records are shaped so that a statistic over the wrong samples, the wrong column or
the wrong norm differs from the direct one by far more than rounding: values before and
after a window edge differ by orders of magnitude, force and moment columns by a factor
of 100, peaks are negative where an ``abs`` could be lost. Equality is to 1e-15 relative
(the summary and the direct computation do the same arithmetic on the same samples;
measured 0), or exact where nothing is computed (times, counts, units, labels).
"""
from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
import yaml

from tests.conftest import ROOT
from uvmms.summary_record import output_peaks
from uvmms.summary import (Record, active_windows, arm_motion_windows, format_summary, summarize,
                           thruster_summary, vehicle_motion_start, wrap, _num)
from uvmms_control import load_scenario
from uvmms_control.scenario_reader import parse_scenario
from uvmms_control import signal_names as sn
from uvmms_control.allocation import ALLOC_ROWS

REL = 1e-15  # same arithmetic on the same samples (measured: 0)


@pytest.fixture(scope="module")
def scenarios():
    return {n: load_scenario(ROOT / "scenarios" / f"paper_{n}.yaml") for n in ("6_4", "6_5", "6_6")}


def _grid(t1: float, dt: float = 0.01) -> np.ndarray:
    return np.round(np.arange(0.0, t1 + 1e-9, dt), 10)


def _record(t, cols: dict, units: dict | None = None):
    units = units or {}
    names = ["time", *cols]
    return names, ["s", *(units.get(n, "rad") for n in cols)], np.column_stack([t, *cols.values()])


def _stats(e):
    return math.sqrt(np.mean(e ** 2)), float(np.abs(e).max())


# ------------------------------------------------------------------------ record, wrap, windows
def test_record_refuses_a_malformed_record_and_reads_columns():
    with pytest.raises(ValueError, match=r"^record has 2 columns but data is \(3, 3\)$"):
        Record(["time", "a"], ["s", "m"], np.zeros((3, 3)))
    with pytest.raises(ValueError, match=r"^column 0 of a record must be 'time'$"):
        Record(["a", "time"], ["m", "s"], np.zeros((3, 2)))
    with pytest.raises(ValueError, match=r"^column 0 of a record must be 'time'$"):
        Record([], [], np.zeros((3, 0)))
    r = Record(["time", "a", "b"], ["s", "m", "rad"], [1.5, 2.0, 3.0])  # one row as a flat list
    assert r.data.shape == (1, 3) and r.t0 == 1.5 and r.t1 == 1.5
    assert r["b"].tolist() == [3.0] and r.unit("a") == "m" and r.has("a") and not r.has("c")
    empty = Record(["time", "a"], ["s", "m"], np.zeros((0, 2)))
    assert empty.t0 == 0.0 and empty.t1 == 0.0
    r = Record(["time"], ["s"], np.array([[0.0], [1.0], [2.0], [3.0]]))
    assert r.t0 == 0.0 and r.t1 == 3.0
    assert r.mask(1.0, 2.0).tolist() == [False, True, True, False]  # closed window [a, b]


def test_wrap_maps_onto_minus_pi_exclusive_to_pi_inclusive():
    a = np.array([0.0, math.pi, -math.pi, 3 * math.pi, -3 * math.pi, 2 * math.pi, math.pi + 0.25, -math.pi - 0.25])
    want = np.array([0.0, math.pi, math.pi, math.pi, math.pi, 0.0, -math.pi + 0.25, math.pi - 0.25])
    np.testing.assert_allclose(wrap(a), want, rtol=0, atol=1e-15)  # rounding of the mod only
    assert wrap(-math.pi)[()] == math.pi and wrap(math.pi)[()] == math.pi  # pi is in, -pi is not


def test_active_windows_and_arm_motion_windows(scenarios):
    sc5, sc6 = scenarios["6_5"], scenarios["6_6"]
    q1 = sc5.arms[0].joint_reference[0]  # sine on 10 < t <= 20
    assert active_windows(q1, 0.0, 55.0) == [(10.0, 20.0)]
    assert active_windows(q1, 0.0, 15.0) == [(10.0, 15.0)]  # cut at the run's end
    assert active_windows(q1, 12.0, 12.0) == [] and active_windows(q1, 20.0, 55.0) == []
    z = sc6.vehicle_reference["z"]  # a ramp from t = 0: active everywhere, no breakpoint
    assert active_windows(z, 0.0, 20.0) == [(0.0, 20.0)]
    assert active_windows(sc5.vehicle_reference["z"], 0.0, 55.0) == []  # constant 0
    w5 = arm_motion_windows(sc5, 0.0, 55.0)
    assert [(w["start"], w["end"], w["label"]) for w in w5] == [
        (10.0, 20.0, "q1 (all arms)"), (25.0, 35.0, "q2 (all arms)"), (40.0, 50.0, "q3 (all arms)")]
    assert w5[0]["moving"] == [(f"arm{k}", "q1") for k in (1, 2, 3, 4)]
    w6 = arm_motion_windows(sc6, 0.0, 20.0)
    assert [(w["start"], w["end"], w["label"], w["moving"]) for w in w6] == [(0.0, 20.0, "task (arm1)", [("arm1", "task")])]
    # one arm moving q2 and another q1 in the same window: both named, neither "all arms"
    sc = dataclasses.replace(sc5, arms=(sc5.arms[0], dataclasses.replace(sc5.arms[1], joint_reference=(
        sc5.arms[1].joint_reference[1], sc5.arms[1].joint_reference[0], sc5.arms[1].joint_reference[2]))))
    w = arm_motion_windows(sc, 0.0, 55.0)
    assert [(x["start"], x["end"], x["label"]) for x in w] == [
        (10.0, 20.0, "q1 (arm1); q2 (arm2)"), (25.0, 35.0, "q2 (arm1); q1 (arm2)"), (40.0, 50.0, "q3 (all arms)")]
    two = dataclasses.replace(sc5, arms=(*sc5.arms[:2], *(dataclasses.replace(a, mode="passive", joint_reference=None)
                                                         for a in sc5.arms[2:])))
    assert [x["label"] for x in arm_motion_windows(two, 0.0, 55.0)] == ["q1 (arm1, arm2)", "q2 (arm1, arm2)",
                                                                        "q3 (arm1, arm2)"]
    one = dataclasses.replace(sc5, arms=sc5.arms[:1])  # a single arm is named, not "all arms"
    assert [x["label"] for x in arm_motion_windows(one, 0.0, 55.0)] == ["q1 (arm1)", "q2 (arm1)", "q3 (arm1)"]
    assert arm_motion_windows(scenarios["6_4"], 0.0, 40.0) == []  # passive arms never move by command
    assert vehicle_motion_start(scenarios["6_4"], 0.0, 40.0) == 2.5  # sway, eq. (41)
    assert vehicle_motion_start(scenarios["6_4"], 3.0, 40.0) == 3.0
    assert vehicle_motion_start(sc5, 0.0, 55.0) is None


# ------------------------------------------------------------------------ tracking
def test_joint_tracking_per_controlled_joint_over_the_window(scenarios):
    """6.5: arm1's references are recorded, arm2's are the scenario's (evaluated at the
    samples); the error is 1e-3 inside [12, 30] s and 0.3 outside, joint 3 of arm2 is
    given the unit m (no degree companions)."""
    sc = scenarios["6_5"]
    t = _grid(40.0)
    inside = (t >= 12.0) & (t <= 30.0)
    cols, units = {}, {}
    for arm in ("arm1", "arm2"):
        for j in (1, 2, 3):
            ref = 0.2 * np.sin(0.3 * j * t)
            err = np.where(inside, 1e-3 * np.cos(j * t), 0.3 * np.sin(t + j))
            if arm == "arm1":
                cols[sn.column(sn.REFERENCES, sn.joint_reference(arm, j))] = ref
                cols[f"{arm}.q_{j}"] = ref - err
            else:
                r = sc.arms[1].joint_reference[j - 1]
                cols[f"{arm}.q_{j}"] = np.array([r.value(float(x)) for x in t]) - err
    units["arm2.q_3"] = "m"
    s = summarize(*_record(t, cols, units), sc, tracking_window=(12.0, 30.0))
    assert s["tracking_window"] == [12.0, 30.0]
    assert sorted(s["joint_tracking"]) == [f"{a}.q{j}" for a in ("arm1", "arm2") for j in (1, 2, 3)]
    for arm in ("arm1", "arm2"):
        for j in (1, 2, 3):
            row = s["joint_tracking"][f"{arm}.q{j}"]
            err = np.where(inside, 1e-3 * np.cos(j * t), 0.3 * np.sin(t + j))[inside]
            rms, mx = _stats(err)
            assert row["rms"] == pytest.approx(rms, rel=1e-12) and row["max"] == pytest.approx(mx, rel=1e-12)
            assert row["mode"] == "joint"
            if (arm, j) == ("arm2", 3):
                assert row["unit"] == "m" and "rms_deg" not in row and "max_deg" not in row
            else:
                assert row["unit"] == "rad"
                assert row["rms_deg"] == math.degrees(row["rms"]) and row["max_deg"] == math.degrees(row["max"])
    # the error near the reference is 1e-3 at most: not the 0.3 outside the window
    assert max(r["max"] for r in s["joint_tracking"].values()) <= 1e-3
    # a window reaching past the record is cut to it
    assert summarize(*_record(t, cols, units), sc, tracking_window=(-5.0, 99.0))["tracking_window"] == [0.0, 40.0]


def test_vehicle_tracking_wraps_angle_errors_across_the_seam(scenarios):
    """6.6 controls yaw: reference just below +pi, vehicle just above -pi; the error is
    the short way round, 2e-3 rad, not 2 pi - 2e-3."""
    sc = scenarios["6_6"]
    t = _grid(2.0)
    yaw_ref = np.full(t.shape, math.pi - 1e-3)
    yaw = np.full(t.shape, -math.pi + 1e-3)
    s = summarize(*_record(t, {"references.eta_d_yaw": yaw_ref, "vehicle.yaw": yaw}), sc)
    row = s["vehicle_tracking"]["yaw"]
    assert row["unit"] == "rad" and list(s["vehicle_tracking"]) == ["yaw"]
    assert row["max"] == pytest.approx(2e-3, rel=1e-9)  # 2 pi - (pi - 1e-3) - (pi - 1e-3) in rounding
    assert row["max_deg"] == math.degrees(row["max"]) and row["rms_deg"] == math.degrees(row["rms"])
    assert s["controlled_dofs"] == ["x", "y", "z", "roll", "pitch", "yaw"]


def test_depth_hold_over_the_whole_record(scenarios):
    """6.5 holds z = 0 (the scenario's reference, nothing recorded): max and RMS of
    |z - z_ref| over every sample, the largest error negative."""
    sc = scenarios["6_5"]
    t = _grid(10.0)
    z = 1e-3 * np.sin(t)
    z[700] = -0.02
    s = summarize(*_record(t, {"vehicle.p_3": z}, {"vehicle.p_3": "m"}), sc, tracking_window=(0.0, 1.0))
    dh = s["depth_hold"]
    assert dh["max_error"] == 0.02 and dh["time"] == t[700] and dh["unit"] == "m"
    assert dh["rms"] == pytest.approx(math.sqrt(np.mean(z ** 2)), rel=REL)
    assert s["controlled_dofs"] == ["z"]
    assert s["vehicle_tracking"]["z"]["max"] == pytest.approx(np.abs(z[t <= 1.0]).max(), rel=REL)
    assert summarize(*_record(t, {"vehicle.p_1": z}, {"vehicle.p_1": "m"}), sc)["depth_hold"] is None


# ------------------------------------------------------------------------ passive arms
def test_passive_excursion_before_and_after_the_vehicle_moves(scenarios):
    """6.4: the vehicle's sway starts at 2.5 s. Joint excursions from q(t0) are 1e-4 until
    2.5 s and 0.1 after, with q(t0) = 0.3 (an excursion from 0 would differ)."""
    sc = scenarios["6_4"]
    t = _grid(6.0)
    cols = {}
    for j in (1, 2, 3):
        amp = np.where(t <= 2.5, 1e-4 * j, 0.1 * j)
        cols[f"arm2.q_{j}"] = 0.3 - amp * np.sin(5.0 * t + 0.1)
    s = summarize(*_record(t, cols, {"arm2.q_3": "m"}), sc)
    pe = s["passive_excursion"]
    assert pe["t_vehicle_moves"] == 2.5 and sorted(pe["joints"]) == ["arm2.q1", "arm2.q2", "arm2.q3"]
    assert s["joint_tracking"] == {}  # passive joints are not tracked
    for j in (1, 2, 3):
        q = cols[f"arm2.q_{j}"]
        dq = np.abs(q - q[0])
        row = pe["joints"][f"arm2.q{j}"]
        assert row["before"] == pytest.approx(dq[t <= 2.5].max(), rel=REL)
        assert row["after"] == pytest.approx(dq[t >= 2.5].max(), rel=REL)
        if j == 3:
            assert row["unit"] == "m" and "before_deg" not in row
        else:
            assert row["before_deg"] == math.degrees(row["before"]) and row["after_deg"] == math.degrees(row["after"])
    # a record that ends before the vehicle moves: nothing after
    short = summarize(*_record(t[:100], {k: v[:100] for k, v in cols.items()}), sc)["passive_excursion"]
    assert short["joints"]["arm2.q1"]["after"] is None and short["joints"]["arm2.q1"]["after_deg"] is None
    assert short["joints"]["arm2.q1"]["before"] > 0
    # the vehicle reference constant (controller off): every sample is "before"
    still = dataclasses.replace(sc, vehicle_controller=dataclasses.replace(sc.vehicle_controller, enabled=False))
    pe = summarize(*_record(t, cols), still)["passive_excursion"]
    q = cols["arm2.q_1"]
    assert pe["t_vehicle_moves"] is None and pe["joints"]["arm2.q1"]["after"] is None
    assert pe["joints"]["arm2.q1"]["before"] == pytest.approx(np.abs(q - q[0]).max(), rel=REL)
    assert summarize(*_record(t, cols), scenarios["6_5"])["passive_excursion"] is None  # no passive arm


# ------------------------------------------------------------------------ wrenches and peaks
def test_reaction_peaks_are_norms_of_the_right_columns(scenarios):
    """w_1..3 is the moment (N m), w_4..6 the force (N); force components are 100 times
    the moment's, with peaks at different times and negative components."""
    sc = scenarios["6_5"]
    t = _grid(3.0)
    rng = np.random.default_rng(3)
    w = {f"arm3.w_{i}": rng.uniform(-1.0, 1.0, t.size) * (1.0 if i <= 3 else 100.0) for i in range(1, 7)}
    w["arm3.w_2"][50] = -9.0
    w["arm3.w_6"][200] = -900.0
    partial = {f"arm1.w_{i}": np.ones(t.size) for i in range(1, 6)}  # no w_6: skipped
    units = {**{f"arm3.w_{i}": "N.m" for i in (1, 2, 3)}, **{f"arm3.w_{i}": "N" for i in (4, 5, 6)}}
    s = summarize(*_record(t, {**w, **partial}, units), sc)
    assert list(s["reactions"]) == ["arm3"]
    r = s["reactions"]["arm3"]
    n = np.linalg.norm(np.column_stack([w[f"arm3.w_{i}"] for i in (1, 2, 3)]), axis=1)
    f = np.linalg.norm(np.column_stack([w[f"arm3.w_{i}"] for i in (4, 5, 6)]), axis=1)
    assert r["force_peak"] == f.max() and r["force_peak_time"] == t[200] and r["force_min"] == f.min()
    assert r["moment_peak"] == n.max() and r["moment_peak_time"] == t[50] and r["moment_min"] == n.min()
    assert r["force_unit"] == "N" and r["moment_unit"] == "N.m"


def test_thrust_and_joint_torque_peaks_from_rows_and_from_control_samples(scenarios):
    sc = scenarios["6_5"]
    t = _grid(2.0)
    n_thr = sc.model.thruster_matrix.shape[1]
    u = {f"vehicle.u_{j}": np.sin(t + j) for j in range(1, n_thr + 1)}
    u["vehicle.u_3"][120] = -7.5  # the peak: negative
    tau = {"arm1.tau_1": 0.1 * np.cos(t), "arm1.tau_2": -0.2 * np.cos(t), "arm1.tau_3": 0.3 * np.sin(t)}
    cols = {**u, **tau}
    s = summarize(*_record(t, cols), sc)
    assert s["thrust"] == {"peak": 7.5, "thruster": 3, "time": t[120], "unit": "N", "n_thrusters": n_thr,
                           "samples": t.size, "basis": f"recorded rows only ({t.size})"}
    jt = s["joint_torque"]
    assert sorted(jt) == ["arm1.tau1", "arm1.tau2", "arm1.tau3"]
    for l in (1, 2, 3):
        v = np.abs(tau[f"arm1.tau_{l}"])
        assert jt[f"arm1.tau{l}"] == {"peak": v.max(), "time": t[int(np.argmax(v))], "samples": t.size,
                                      "basis": f"recorded rows only ({t.size})", "at_limit_share": None,
                                      "unit": "N.m"}
    cp = {"vehicle.u_5": {"peak": 9.0, "time": 1.234, "samples": 1001},  # beats the rows' 7.5
          "arm1.tau_1": {"peak": 1.1376, "time": 0.5, "samples": 1000, "at_bound": 250},
          "arm1.tau_2": {"peak": 0.5, "time": 0.7, "samples": 0, "at_bound": 0}}
    s = summarize(*_record(t, cols), sc, control_peaks=cp)
    assert s["thrust"] == {"peak": 9.0, "thruster": 5, "time": 1.234, "unit": "N", "n_thrusters": n_thr,
                           "samples": 1001, "basis": "every control sample (1001)"}
    assert s["joint_torque"]["arm1.tau1"] == {"peak": 1.1376, "time": 0.5, "samples": 1000, "at_limit_share": 0.25,
                                              "basis": "every control sample (1000)", "unit": "N.m"}
    assert s["joint_torque"]["arm1.tau2"]["at_limit_share"] is None  # no samples: no share
    assert s["joint_torque"]["arm1.tau3"]["basis"] == f"recorded rows only ({t.size})"
    # passive arms have no torque peaks; a disabled vehicle controller no thrust
    assert summarize(*_record(t, cols), scenarios["6_4"])["joint_torque"] == {}
    off = dataclasses.replace(sc, vehicle_controller=dataclasses.replace(sc.vehicle_controller, enabled=False))
    assert summarize(*_record(t, cols), off)["thrust"] is None


def test_thruster_saturation_share_and_peaks(scenarios):
    """Limits -40 / +50 N: demands at a limit, within 1e-9 relative of it, beyond it,
    and 1e-8 relative inside it (not saturated). Thruster 1 records its demand, the others
    count their force."""
    base = scenarios["6_5"]
    n_thr = base.model.thruster_matrix.shape[1]
    vc = dataclasses.replace(base.vehicle_controller, thrust_min=np.full(n_thr, -40.0), thrust_max=np.full(n_thr, 50.0))
    sc = dataclasses.replace(base, vehicle_controller=vc)
    t = _grid(0.09)  # 10 samples
    dem = np.array([50.0, 50.0 * (1 - 5e-10), 60.0, 50.0 * (1 - 1e-8), -40.0, -40.0 * (1 - 5e-10), -45.0,
                    -40.0 * (1 - 1e-8), 0.0, 10.0])
    sat = np.array([1, 1, 1, 0, 1, 1, 1, 0, 0, 0], bool)
    force = np.clip(dem, -40.0, 50.0) * 0.5
    cols = {"vehicle.u_1": force, "vehicle_controller.u_1": dem, "vehicle.u_2": dem}
    units = {"vehicle.u_1": "N", "vehicle.u_2": "N"}
    rows = thruster_summary(Record(*_record(t, cols, units)), sc)
    assert len(rows) == 2  # thruster 3 has no recorded force: the list stops
    r1, r2 = rows
    assert r1 == {"thruster": 1, "peak": 25.0, "peak_time": t[0], "saturation_share": np.mean(sat),
                  "min_limit": -40.0, "max_limit": 50.0, "unit": "N"}
    assert r2["thruster"] == 2 and r2["peak"] == 60.0 and r2["peak_time"] == t[2]
    assert r2["saturation_share"] == np.mean(sat)
    assert summarize(*_record(t, cols, units), sc)["thrusters"] == rows
    assert thruster_summary(Record(*_record(t, {"vehicle_controller.u_1": dem})), sc) is None


def test_allocation_residual_share_and_peaks(scenarios):
    """Residual force or moment above 1e-6 (N, N m) counts as unreachable; exactly 1e-6 does not."""
    sc = scenarios["6_6"]
    t = _grid(0.09)
    res = np.zeros((t.size, 6))
    res[1, 0] = 2e-6  # force only
    res[3, 4] = -3e-3  # moment only, the moment's peak
    res[5, :3] = [1e-6, 0.0, 0.0]  # at the threshold: reachable
    res[6, 3:] = [0.0, 0.0, 1e-6]
    res[8, :3] = [0.3, -0.4, 0.0]  # |f| = 0.5, the force's peak
    cols = {f"vehicle_controller.alloc_residual_{r}": res[:, i] for i, r in enumerate(ALLOC_ROWS)}
    al = summarize(*_record(t, cols), sc)["allocation"]
    assert al == {"unreachable_share": 0.3, "force_peak": pytest.approx(0.5, rel=REL), "force_peak_time": t[8],
                  "moment_peak": 3e-3, "moment_peak_time": t[3], "threshold": 1e-6}
    del cols["vehicle_controller.alloc_residual_Mz"]
    assert summarize(*_record(t, cols), sc)["allocation"] is None


# ------------------------------------------------------------------------ the table
def test_number_format():
    assert _num(None) == " " * 9 + "-" and _num(math.nan) == " " * 9 + "-" and _num(math.inf, 4) == "   -"
    assert _num(0.0) == " " * 9 + "0" and _num(1.234567) == "     1.235" and _num(-12345.0) == "-1.234e+04"
    assert _num(1e-3) == "     0.001" and _num(9.99e-4) == "  9.99e-04" and _num(-2e-5) == " -2.00e-05"
    assert _num(9999.0) == "      9999" and _num(1e5) == "  1.00e+05" and _num(3, 5) == "    3"


def test_table_shows_every_section(scenarios):
    """The fixed-width table carries each section's numbers (angles in degrees,
    translations of the induced motion in mm), the partial-run note, warnings and extras."""
    sc = scenarios["6_5"]
    t = _grid(30.0, 0.05)
    cols = {"vehicle.p_1": 1e-3 * np.sin(t), "vehicle.p_3": 2e-3 * np.cos(t), "vehicle.roll": 0.01 * np.sin(t),
            **{f"arm1.q_{j}": 0.01 * np.sin(t) for j in (1, 2, 3)},
            **{f"arm1.w_{i}": np.full(t.size, float(i)) for i in range(1, 7)},
            **{f"vehicle.u_{j}": np.full(t.size, 2.0 * j) for j in (1, 2)},
            **{f"vehicle_controller.alloc_residual_{r}": np.zeros(t.size) for r in ALLOC_ROWS}}
    units = {"vehicle.p_1": "m", "vehicle.p_3": "m"}
    s = summarize(*_record(t, cols, units), sc, warnings=["the run was cut short " * 8],
                  extra={"RTF": 3.25, "note": "ok", "none": None, "flag": True})
    text = format_summary(s, extra={"wall time [s]": 12.0})
    lines = text.splitlines()
    assert lines[0] == f"Scenario paper_6_5: t = 0 .. 30 s, {t.size} samples  (partial: scenario ends at 55 s)"
    z = s["vehicle_tracking"]["z"]
    assert f"  {'z':<12}{'m':<6}{_num(z['rms'])}{_num(z['max'])}" in lines
    q = s["joint_tracking"]["arm1.q2"]
    assert f"  {'arm1.q2':<12}{'deg':<6}{_num(q['rms_deg'])}{_num(q['max_deg'])}  joint" in lines
    w = s["induced_motion"][1]  # the q1 window
    assert w["label"] == "q1 (all arms)"
    assert any(ln.startswith(f"  {'10-20':<12}{'q1 (all arms)':<18}{'|v|':<5}") and
               ln.endswith(_num(w["dofs"]["x"]["peak"] * 1e3, 11) + _num(w["dofs"]["roll"]["peak_deg"], 11))
               for ln in lines)
    r = s["reactions"]["arm1"]
    assert (f"  {'arm1':<12}{_num(r['force_peak'], 14)}{_num(r['force_peak_time'])}"
            f"{_num(r['moment_peak'], 16)}{_num(r['moment_peak_time'])}") in lines
    th = s["thrusters"][1]
    assert any(ln.startswith(f"  {2:<10}{_num(4.0)}{_num(0.0)}") for ln in lines), th
    tq = s["joint_torque"]
    assert tq == {}  # no torque columns: no torque section
    assert "Joint torque peaks" not in text
    assert "  allocation   demanded wrench always reachable (bounded allocation: residual <= 1e-06 N, N m)" in lines
    dh = s["depth_hold"]
    assert (f"  depth hold   max |z - z_ref| = {dh['max_error'] * 1e3:.3g} mm (t = {dh['time']:g} s), "
            f"RMS {dh['rms'] * 1e3:.3g} mm") in lines
    assert f"  peak thrust  4 N (thruster 2 of {s['thrust']['n_thrusters']}, t = 0 s; over recorded rows only ({t.size}))" in lines
    assert "  ! the run was cut short the run was cut short" in text and "Warnings" in lines
    for k, v in (("RTF", "3.25"), ("note", "ok"), ("none", "-"), ("flag", "True"), ("wall time [s]", "12")):
        assert f"  {k:<24}{v}" in lines
    # a full record has no partial note; unreachable demands are reported with their share
    cols["vehicle_controller.alloc_residual_Fy"][:3] = 1.0
    cp = {"arm1.tau_2": {"peak": 1.1, "time": 2.0, "samples": 100, "at_bound": 5}}
    s = summarize(*_record(t, cols, units), dataclasses.replace(sc, stop_time=30.0), control_peaks=cp)
    text = format_summary(s)
    assert text.splitlines()[0] == f"Scenario paper_6_5: t = 0 .. 30 s, {t.size} samples"
    assert (f"  allocation   demanded wrench unreachable in {3 / t.size * 100:.3g} % of samples: "
            f"peak residual |f| 1 N (t = 0 s), |n| 0 N m (t = 0 s)") in text.splitlines()
    assert f"  {'arm1.tau2':<12}{'N.m':<6}{_num(1.1)}{_num(2.0)}{5.0:>9.3g}%" in text.splitlines()
    assert "Joint torque peaks (over every control sample (100))" in text


# ------------------------------------------------------------------------ edges the mutation run found
def test_summary_keys_and_record_dtype(scenarios):
    t = _grid(1.0)
    s = summarize(*_record(t, {"vehicle.p_3": 0 * t}, {"vehicle.p_3": "m"}), scenarios["6_5"])
    assert set(s) == {"scenario", "time", "tracking_window", "controlled_dofs", "vehicle_tracking", "joint_tracking",
                      "induced_motion", "passive_excursion", "reactions", "thrust", "joint_torque", "allocation",
                      "thrusters", "depth_hold", "task_space", "extra", "warnings"}
    assert s["time"] == {"start": 0.0, "stop": 1.0, "samples": 101, "scenario_stop": 55.0}
    r = Record(["time", "a"], ["s", "m"], [[0, 1], [1, 2]])  # integers in: a float record out
    assert r.data.dtype == np.float64


def test_scenario_references_where_none_is_recorded(scenarios):
    """6.6's x reference (a sine) and z reference (a ramp) evaluated at the samples when
    the record has no reference columns; depth error z - z_ref over the whole record."""
    sc = scenarios["6_6"]
    t = _grid(4.0)
    x_ref = np.array([sc.vehicle_reference["x"].value(float(v)) for v in t])
    z_ref = np.array([sc.vehicle_reference["z"].value(float(v)) for v in t])
    x = x_ref - 1e-3 * np.cos(t)
    z = z_ref + 2e-3 * np.sin(3 * t)
    s = summarize(*_record(t, {"vehicle.p_1": x, "vehicle.p_3": z}, {"vehicle.p_1": "m", "vehicle.p_3": "m"}), sc)
    rms, mx = _stats(x_ref - x)
    assert s["vehicle_tracking"]["x"]["rms"] == pytest.approx(rms, rel=1e-12)
    assert s["vehicle_tracking"]["x"]["max"] == pytest.approx(mx, rel=1e-12)
    ez = z - z_ref
    i = int(np.argmax(np.abs(ez)))
    assert s["depth_hold"]["max_error"] == pytest.approx(abs(ez[i]), rel=1e-12) and s["depth_hold"]["time"] == t[i]
    assert s["depth_hold"]["rms"] == pytest.approx(math.sqrt(np.mean(ez ** 2)), rel=1e-12)


def test_joint_units_task_arms_and_arm_order(scenarios):
    """Angle units spelled out count as angles; a task arm's joints have no recorded
    reference here and are left out; a passive arm before a controlled one is skipped,
    not the end of the list."""
    sc = scenarios["6_6"]
    t = _grid(2.0)
    cols, units = {}, {}
    for arm in ("arm1", "arm2"):
        for j in (1, 2, 3):
            cols[f"{arm}.q_{j}"] = 0.01 * np.sin(t + j)
    units.update({"arm2.q_1": "radian", "arm2.q_2": " Radians ", "arm2.q_3": "deg"})
    s = summarize(*_record(t, cols, units), sc)
    jt = s["joint_tracking"]
    assert sorted(jt) == ["arm2.q1", "arm2.q2", "arm2.q3"]  # arm1 is the task arm: no IK output recorded
    assert "rms_deg" in jt["arm2.q1"] and "rms_deg" in jt["arm2.q2"] and "rms_deg" not in jt["arm2.q3"]
    assert summarize(*_record(t, cols, units), sc, tracking_window=(5.0, 6.0))["joint_tracking"] == {}
    passive_first = dataclasses.replace(sc, arms=(dataclasses.replace(sc.arms[0], mode="passive"), *sc.arms[1:]))
    cols.update({f"arm2.tau_{j}": 0.1 * j * np.cos(t) for j in (1, 2, 3)})
    s = summarize(*_record(t, cols), passive_first)
    assert sorted(s["joint_tracking"]) == ["arm2.q1", "arm2.q2", "arm2.q3"]
    assert sorted(s["joint_torque"]) == ["arm2.tau1", "arm2.tau2", "arm2.tau3"]


def test_task_space_section_uses_the_tracking_window(scenarios):
    sc = scenarios["6_6"]
    t = _grid(10.0)
    inside = (t >= 2.0) & (t <= 8.0)
    e = {f"references.arm1_e_ee_{i}": np.where(inside, 1e-3 * np.sin(i * t), 0.2) for i in (1, 2, 3)}
    s = summarize(*_record(t, {**e, "references.arm1_ik_residual": 1e-9 * t}), sc, tracking_window=(2.0, 8.0))
    pos = s["task_space"]["arm1"]["position"]
    n = np.linalg.norm(np.column_stack(list(e.values())), axis=1)[inside]
    assert pos["max"] == pytest.approx(n.max(), rel=REL) and pos["rms"] == pytest.approx(math.sqrt(np.mean(n ** 2)), rel=REL)


def test_induced_motion_rows_windows_and_wrapping(scenarios):
    """6.5's arm windows as rows (start, end, moving), a window with no sample skipped
    while the later ones are kept, translations never wrapped (x = 4 m), angles wrapped
    across the seam."""
    sc = scenarios["6_5"]
    t = np.array([0.0, 5.0, 9.0, 22.0, 30.0, 38.0, 45.0, 55.0])  # no sample in [10, 20]
    x = 4.0 + 0.5 * t  # changes by more than pi: a wrap would show
    roll = wrap(math.pi - 0.01 + 0.002 * t)  # crosses +pi at t = 5 s
    rows = summarize(*_record(t, {"vehicle.p_1": x, "vehicle.roll": roll}, {"vehicle.p_1": "m"}), sc)["induced_motion"]
    assert [(r["label"], r["start"], r["end"]) for r in rows] == [
        ("before arms move", 0.0, 10.0), ("q2 (all arms)", 25.0, 35.0), ("q3 (all arms)", 40.0, 50.0)]
    assert rows[0]["moving"] == [] and rows[1]["moving"] == ["arm1.q2", "arm2.q2", "arm3.q2", "arm4.q2"]
    before = rows[0]["dofs"]
    assert before["x"]["unit"] == "m" and before["roll"]["unit"] == "rad"
    assert before["x"]["peak"] == 4.0 + 0.5 * 9.0 and before["x"]["change"] == 4.5
    assert before["roll"]["change"] == pytest.approx(0.018, rel=1e-9)  # the short way round, not 2 pi - 0.018
    assert before["roll"]["peak"] == math.pi  # at t = 5 s, on the seam
    for key in ("peak", "change", "range"):
        assert before["roll"][f"{key}_deg"] == math.degrees(before["roll"][key])
        assert f"{key}_deg" not in before["x"]
    # a task arm moves from the start: no quiet interval before it
    free = dataclasses.replace(scenarios["6_6"], vehicle_controller=dataclasses.replace(
        scenarios["6_6"].vehicle_controller, dof_mask=np.array([True, True, True, False, False, False])))
    t = _grid(2.0)
    rows = summarize(*_record(t, {"vehicle.roll": 0.01 * t}), free)["induced_motion"]
    assert [(r["label"], r["start"], r["end"]) for r in rows] == [("task (arm1)", 0.0, 2.0)]


def test_passive_excursion_at_the_moment_the_vehicle_moves(scenarios):
    """The sample at t = 2.5 s (the sway's start) belongs to both 'before' and 'after'
    (joint 1's largest excursion is there); joint 2's at 2.0 s to 'before' only."""
    sc = scenarios["6_4"]
    t = _grid(5.0)
    q1, q2 = np.zeros(t.size), np.zeros(t.size)
    q1[t == 2.5], q1[t == 2.0], q1[t == 4.0] = 0.7, 0.3, 0.1
    q2[t == 2.0], q2[t == 4.0] = 0.7, 0.1
    pe = summarize(*_record(t, {"arm1.q_1": q1, "arm1.q_2": q2}), sc)["passive_excursion"]["joints"]
    assert (pe["arm1.q1"]["before"], pe["arm1.q1"]["after"]) == (0.7, 0.7)
    assert (pe["arm1.q2"]["before"], pe["arm1.q2"]["after"]) == (0.7, 0.1)


def test_reactions_need_all_six_columns_and_allocation_norms_split_force_and_moment(scenarios):
    sc = scenarios["6_6"]
    t = _grid(0.04)
    w = {f"arm1.w_{i}": np.ones(t.size) for i in range(2, 7)}  # no w_1
    assert summarize(*_record(t, w), sc)["reactions"] == {}
    res = np.zeros((t.size, 6))
    res[1, 2] = 0.4  # Fz: force only
    res[3, 3] = 0.6  # Mx: moment only
    cols = {f"vehicle_controller.alloc_residual_{r}": res[:, i] for i, r in enumerate(ALLOC_ROWS)}
    al = summarize(*_record(t, cols), sc)["allocation"]
    assert (al["force_peak"], al["force_peak_time"], al["moment_peak"], al["moment_peak_time"]) == (0.4, t[1], 0.6, t[3])


def test_saturation_threshold_edges(scenarios):
    """Within 1e-9 of the limit, relative to max(1 N, |limit|): exactly at that distance is
    saturated; limits below 1 N use 1e-9 N. Each thruster has limits of its own."""
    base = scenarios["6_5"]
    n_thr = base.model.thruster_matrix.shape[1]
    lo = -np.arange(1.0, n_thr + 1.0) * 0.5  # -0.5, -1.0, -1.5 ... N
    hi = np.arange(1.0, n_thr + 1.0) * 0.75
    sc = dataclasses.replace(base, vehicle_controller=dataclasses.replace(base.vehicle_controller, thrust_min=lo,
                                                                          thrust_max=hi))
    t = _grid(0.03)
    cols = {}
    for j in (1, 2, 3):
        h, l = hi[j - 1], lo[j - 1]
        cols[f"vehicle.u_{j}"] = np.array([h - 1e-9 * max(1.0, abs(h)), h - 1.2e-9 * max(1.0, abs(h)),
                                           l + 1e-9 * max(1.0, abs(l)), l + 1.2e-9 * max(1.0, abs(l))])
    rows = thruster_summary(Record(*_record(t, cols)), sc)
    assert [(r["min_limit"], r["max_limit"]) for r in rows] == [(lo[j], hi[j]) for j in range(3)]
    assert [r["saturation_share"] for r in rows] == [0.5, 0.5, 0.5]
    cols = {"vehicle.u_1": np.array([0.75 - 1.5e-9, -0.5 + 1.5e-9, 0.0, 0.0])}  # |limit| < 1 N: 1e-9 N
    assert thruster_summary(Record(*_record(t, cols)), sc)[0]["saturation_share"] == 0.0


def test_prismatic_joint_torque_is_a_force(tmp_path, scenarios):
    d = yaml.safe_load((ROOT / "systems" / "paper_uvmms.yaml").read_text())
    d["manipulators"][0]["joints"][2]["type"] = "prismatic"
    (tmp_path / "prismatic.yaml").write_text(yaml.safe_dump(d))
    sd = yaml.safe_load((ROOT / "scenarios" / "paper_6_5.yaml").read_text())
    sd["system"] = str(tmp_path / "prismatic.yaml")
    sc = parse_scenario(sd, str(tmp_path / "s.yaml"))
    t = _grid(0.05)
    s = summarize(*_record(t, {f"arm1.tau_{j}": np.ones(t.size) for j in (1, 2, 3)}), sc)
    assert [s["joint_torque"][f"arm1.tau{j}"]["unit"] for j in (1, 2, 3)] == ["N.m", "N.m", "N"]


def test_active_windows_merge_adjacent_pieces():
    """A sequence: ramp up on [0, 5], ramp down on [5, 8] (adjacent active pieces: one
    window), constant on [8, 9], a sine from 9 s."""
    from uvmms_control.references import make_reference

    r = make_reference({"type": "sequence", "segments": [
        {"start": 0, "reference": {"type": "ramp", "slope": 1, "t0": 0}},
        {"start": 5, "reference": {"type": "ramp", "slope": -1, "t0": 10}},
        {"start": 8, "reference": 2}, {"start": 9, "reference": {"type": "sine", "amplitude": 1, "period": 2}}]}, "x", None)
    assert r.breakpoints() == (5.0, 8.0, 9.0)
    assert active_windows(r, 0.0, 12.0) == [(0.0, 8.0), (9.0, 12.0)]
    assert active_windows(r, 6.0, 12.0) == [(6.0, 8.0), (9.0, 12.0)]


TABLE_SUMMARY = {
    "scenario": "demo", "time": {"start": 0.0, "stop": 12.5, "samples": 1251, "scenario_stop": 20.0},
    "tracking_window": [2.0, 12.5],
    "vehicle_tracking": {"z": {"unit": "m", "rms": 0.0123, "max": 0.0456},
                         "yaw": {"unit": "rad", "rms": 0.01, "max": 0.02, "rms_deg": 0.573, "max_deg": 1.146}},
    "joint_tracking": {"arm1.q1": {"unit": "rad", "mode": "joint", "rms": 1e-4, "max": 2e-4, "rms_deg": 0.00573,
                                   "max_deg": 0.01146},
                       "arm1.q2": {"rms": 3.0, "max": 4.0}},  # no unit, no mode: blank
    "induced_motion": [
        {"start": 0.0, "end": 10.0, "label": "before arms move", "moving": [],
         "dofs": {"x": {"unit": "m", "peak": 0.0012, "change": 0.0003},
                  "roll": {"unit": "rad", "peak": 0.01, "change": 0.002, "peak_deg": 0.573, "change_deg": 0.115}}},
        {"start": 10.0, "end": 12.5, "label": "q1 (arm1, arm2); q2 (arm3)", "moving": ["arm1.q1"],
         "dofs": {"x": {"unit": "m", "peak": 0.5, "change": 0.25},
                  "roll": {"unit": "rad", "peak": 0.1, "change": 0.05, "peak_deg": 5.73, "change_deg": 2.86}}}],
    "passive_excursion": {"t_vehicle_moves": 2.5, "joints": {
        "arm2.q1": {"unit": "rad", "before": 1e-4, "after": 0.2, "before_deg": 0.00573, "after_deg": 11.5},
        "arm2.q3": {"unit": "m", "before": None, "after": 0.05}}},
    "task_space": {"arm3": {"position": {"rms": 0.0012, "max": 0.0034, "max_time": 5.0}, "orientation": None,
                            "ik_residual": 1e-9, "ik_residual_rotation": None}},
    "reactions": {"arm1": {"force_peak": 12.5, "force_peak_time": 3.25, "moment_peak": 0.75, "moment_peak_time": 4.0}},
    "thrusters": [{"thruster": 1, "peak": 40.0, "peak_time": 1.5, "saturation_share": 0.125, "min_limit": -40.0,
                   "max_limit": 50.0, "unit": "N"}],
    "joint_torque": {"arm1.tau1": {"peak": 1.1376, "time": 2.5, "basis": "every control sample (6251)", "unit": "N.m",
                                   "at_limit_share": 0.0125},
                     "arm1.tau2": {"peak": 0.5, "time": 3.0, "basis": "recorded rows only (1251)", "unit": "N.m",
                                   "at_limit_share": None}},
    "thrust": {"peak": 40.0, "unit": "N", "thruster": 1, "n_thrusters": 8, "time": 1.5,
               "basis": "every control sample (6251)"},
    "allocation": {"unreachable_share": 0.015, "force_peak": 2.5, "force_peak_time": 6.0, "moment_peak": 0.125,
                   "moment_peak_time": 7.5, "threshold": 1e-6},
    "depth_hold": {"max_error": 0.0999, "time": 9.5, "rms": 0.0999, "unit": "m"},  # 99.9 mm: a factor 1.001 shows
    "warnings": ["the run stopped at 12.5 s of 20 s: the vehicle's state is not finite (a diverging controller, or a "
                 "step size too large for the gains)", "y" * 70 + " the co-simulation-versus-monolithic-reference check"],
    "extra": {"RTF": 3.25},
}

TABLE_TEXT = """\
Scenario demo: t = 0 .. 12.5 s, 1251 samples  (partial: scenario ends at 20 s)
------------------------------------------------------------------------
Vehicle tracking, controlled DOF (t = 2 .. 12.5 s)
  DOF         unit     RMS err   max err
  z           m         0.0123    0.0456
  yaw         deg        0.573     1.146
------------------------------------------------------------------------
Joint tracking, controlled joints
  joint       unit     RMS err   max err  mode
  arm1.q1     deg      0.00573   0.01146  joint
  arm1.q2                    3         4  
------------------------------------------------------------------------
Motion of the uncontrolled DOF while arms move: peak |value|, peak |change| from window start
  window [s]  moving                      x [mm] roll [deg]
  0-10        before arms move  |v|          1.2      0.573
                                |dv|         0.3      0.115
  10-12.5     q1 (arm1, arm2);~ |v|          500       5.73
                                |dv|         250       2.86
------------------------------------------------------------------------
Passive joints: peak |q - q(t0)| (vehicle reference starts moving at t = 2.5 s)
  joint       unit      before     after
  arm2.q1     deg      0.00573      11.5
  arm2.q3     m              -      0.05
------------------------------------------------------------------------
End-effector tracking (task-space arms; |p_ref - p|, |rotation error|; IK residual = its own miss)
  arm         RMS [mm]  max [mm]  RMS [deg]  max [deg]  IK res [m]  IK res [rad]
  arm3             1.2       3.4          -          -       1e-09             -
------------------------------------------------------------------------
Reaction wrench of each arm on the vehicle (norms)
  arm           peak |f| [N]  at t [s]  peak |n| [N m]  at t [s]
  arm1                  12.5      3.25            0.75         4
------------------------------------------------------------------------
Thrusters: peak |force|, share of samples with the demand at a limit
  thruster    peak [N]  at t [s]  saturated            limits [N]
  1                 40       1.5      12.5%             -40 .. 50
------------------------------------------------------------------------
Joint torque peaks (over every control sample (6251), recorded rows only (1251))
  joint       unit  peak |tau|  at t [s]  at limit
  arm1.tau1   N.m        1.138       2.5     1.25%
  arm1.tau2   N.m          0.5         3         -
------------------------------------------------------------------------
  peak thrust  40 N (thruster 1 of 8, t = 1.5 s; over every control sample (6251))
  allocation   demanded wrench unreachable in 1.5 % of samples: peak residual |f| 2.5 N (t = 6 s), |n| 0.125 N m (t = 7.5 s)
  depth hold   max |z - z_ref| = 99.9 mm (t = 9.5 s), RMS 99.9 mm
------------------------------------------------------------------------
Warnings
  ! the run stopped at 12.5 s of 20 s: the vehicle's state is not finite (a diverging
    controller, or a step size too large for the gains)
  ! yyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyy the
    co-simulation-versus-monolithic-reference check
------------------------------------------------------------------------
  RTF                     3.25
  wall time [s]           8"""


def test_the_table_exactly():
    """The whole table of a hand-made summary (every section, both forms of each optional
    cell), compared line by line with the layout as reviewed: headings and units (deg for
    angles, mm for the induced translations, % for shares), the 17-character cut of a
    window label, '-' for a missing value."""
    got = format_summary(TABLE_SUMMARY, extra={"wall time [s]": 8})
    assert got.splitlines() == TABLE_TEXT.splitlines()
    # the rest of the forms: a complete run, a reachable allocation, no motion start, no basis given
    s = {**TABLE_SUMMARY, "time": {"start": 0.0, "stop": 20.0, "samples": 2001, "scenario_stop": 20.0},
         "vehicle_tracking": {}, "joint_tracking": {}, "induced_motion": [], "reactions": {}, "thrusters": None,
         "joint_torque": {}, "depth_hold": None, "warnings": [], "extra": {}, "task_space": {},
         "passive_excursion": {"t_vehicle_moves": None, "joints": {}},
         "thrust": {"peak": 4.0, "unit": "N", "thruster": 2, "n_thrusters": 8, "time": 0.5},
         "allocation": {**TABLE_SUMMARY["allocation"], "unreachable_share": 0.0}}
    assert format_summary(s).splitlines() == [
        "Scenario demo: t = 0 .. 20 s, 2001 samples",
        "-" * 72,
        "Passive joints: peak |q - q(t0)| (vehicle reference constant)",
        f"  {'joint':<12}{'unit':<6}{'before':>10}{'after':>10}",
        "-" * 72,
        "  peak thrust  4 N (thruster 2 of 8, t = 0.5 s; over the recorded rows)",
        "  allocation   demanded wrench always reachable (bounded allocation: residual <= 1e-06 N, N m)"]
    bare = {**s, "passive_excursion": None, "thrust": None, "allocation": None}
    assert format_summary(bare) == "Scenario demo: t = 0 .. 20 s, 2001 samples"
    only_depth = {**bare, "depth_hold": TABLE_SUMMARY["depth_hold"]}
    assert format_summary(only_depth).splitlines()[1:] == ["-" * 72, "  depth hold   max |z - z_ref| = 99.9 mm (t = 9.5 s), "
                                                                      "RMS 99.9 mm"]
    only_alloc = {**bare, "allocation": TABLE_SUMMARY["allocation"]}
    assert format_summary(only_alloc).splitlines()[1] == "-" * 72
    nearly = {**bare, "time": {"start": 0.0, "stop": 19.5, "samples": 1951, "scenario_stop": 20.0}}
    assert format_summary(nearly) == "Scenario demo: t = 0 .. 19.5 s, 1951 samples  (partial: scenario ends at 20 s)"
    long18 = {**TABLE_SUMMARY, "induced_motion": [{**TABLE_SUMMARY["induced_motion"][1], "label": "q1 (arm1, arm2) xy"}]}
    assert any(ln.startswith("  10-12.5     q1 (arm1, arm2) ~ |v|") for ln in format_summary(long18).splitlines())
    one = {**TABLE_SUMMARY, "induced_motion": [{**TABLE_SUMMARY["induced_motion"][1], "label": "q1 (arm1, arm2) x"}]}
    assert any(ln.startswith("  10-12.5     q1 (arm1, arm2) x |v|") for ln in format_summary(one).splitlines())  # kept whole


def test_adjacent_arm_windows_with_different_joints_stay_apart(scenarios):
    """arm1 moves q1 on (10, 20], arm2 moves q1 on (20, 30]: two windows that touch, each
    with its own label (not one merged window)."""
    from uvmms_control.references import make_reference

    sc5 = scenarios["6_5"]
    late = make_reference({"type": "sine", "amplitude": 0.5, "period": 5, "start": 20, "end": 30}, "q1", None)
    still = make_reference(0.0, "q", None)
    arms = (dataclasses.replace(sc5.arms[0], joint_reference=(sc5.arms[0].joint_reference[0], still, still)),
            dataclasses.replace(sc5.arms[1], joint_reference=(late, still, still)))
    w = arm_motion_windows(dataclasses.replace(sc5, arms=arms), 0.0, 55.0)
    assert [(x["start"], x["end"], x["label"]) for x in w] == [(10.0, 20.0, "q1 (arm1)"), (20.0, 30.0, "q1 (arm2)")]


# -- the controller outputs' peaks (output_peaks) ------------------------------------------------
def _peaks_rec(t, cols):
    return Record(["time", *cols], ["s"] + ["N"] * len(cols), np.column_stack([t, *cols.values()]))


def test_peaks_from_the_rows_name_the_thruster_joint_time_and_basis(scenarios):
    scenario = scenarios["6_5"]
    t = np.linspace(0.0, 1.0, 11)
    cols = {f"vehicle.u_{j}": 0.1 * j * np.sin(3 * t + j) for j in range(1, 9)}
    cols["vehicle.u_6"] = np.where(np.arange(11) == 7, -9.0, 0.5)  # the largest magnitude, negative, at 0.7 s
    cols["arm2.tau_3"] = np.where(np.arange(11) == 3, 4.0, -1.0)
    thrust, torque = output_peaks(_peaks_rec(t, cols), scenario, None)
    assert thrust == {"peak": 9.0, "thruster": 6, "time": t[7], "unit": "N", "n_thrusters": 8, "samples": 11,
                      "basis": "recorded rows only (11)"}
    assert torque == {"arm2.tau3": {"peak": 4.0, "time": t[3], "samples": 11, "basis": "recorded rows only (11)",
                                    "at_limit_share": None, "unit": "N.m"}}


def test_control_samples_take_precedence_over_the_rows(scenarios):
    scenario = scenarios["6_5"]
    t = np.linspace(0.0, 1.0, 11)
    cols = {"vehicle.u_1": np.full(11, 2.0), "arm1.tau_1": np.full(11, 1.0)}
    cp = {"vehicle.u_3": {"peak": 132.0, "time": 15.002, "samples": 500},
          "arm1.tau_1": {"peak": 7.5, "time": 0.42, "samples": 500, "at_bound": 50}}
    thrust, torque = output_peaks(_peaks_rec(t, cols), scenario, cp)
    assert (thrust["peak"], thrust["thruster"], thrust["time"], thrust["basis"]) == (
        132.0, 3, 15.002, "every control sample (500)")
    assert torque["arm1.tau1"]["basis"] == "every control sample (500)" and torque["arm1.tau1"]["at_limit_share"] == 0.1


def test_no_peaks_without_the_controller_or_the_rows(scenarios):
    scenario = scenarios["6_5"]
    t = np.linspace(0.0, 1.0, 11)
    cols = {f"vehicle.u_{j}": np.full(11, 3.0) for j in range(1, 9)}
    off = dataclasses.replace(scenario, vehicle_controller=dataclasses.replace(scenario.vehicle_controller, enabled=False))
    thrust, _ = output_peaks(_peaks_rec(t, cols), off, None)
    assert thrust is None  # recorded thrusts of a vehicle without its controller are no controller's peaks
    empty = Record(["time", "vehicle.u_1", "arm1.tau_1"], ["s", "N", "N.m"], np.zeros((0, 3)))
    assert output_peaks(empty, scenario, None) == (None, {})
    assert output_peaks(_peaks_rec(t, {"other": np.ones(11)}), scenario, None) == (None, {})
