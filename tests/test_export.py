"""``uvmms export RUN --format mcap|rosbag2`` (uvmms/export/).

A run of scenario 6.6 (the monolithic reference, 0.1 s, 11 rows: the export reads any run folder;
its four arms and 2 ms steps are what matter) is exported both ways and read back with
the ``mcap`` reader and ``rosbags``' rosbag2 reader, the messages deserialised by
``rosbags``' typestore: every field equals the CSV's value exactly (every field of these
message types is float64), the stamps are the rows' times, and the TF tree composed from
world_ned to each end effector equals the forward kinematics and the run's own recorded
end-effector positions to 1e-9 m.
"""
from __future__ import annotations

import json
import shutil
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("mcap")
pytest.importorskip("rosbags")

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def run66(tmp_path_factory):
    from uvmms.cli import main

    out = tmp_path_factory.mktemp("run66")
    assert main(["run", str(ROOT / "scenarios" / "paper_6_6.yaml"), "--approach", "coarse", "--stop", "0.1",
                 "--out", str(out), "--no-plots", "--quiet"]) == 0
    folder = next(out.iterdir())
    cols = (folder / "signals.csv").read_text().splitlines()[0].split(",")
    rows = np.loadtxt(folder / "signals.csv", delimiter=",", skiprows=2)
    return folder, cols, rows


def _typestore():
    from rosbags.typesys import Stores, get_typestore

    return get_typestore(Stores.ROS2_HUMBLE)


def read_mcap(path):
    from mcap.reader import make_reader

    ts = _typestore()
    out = {}
    with open(path, "rb") as fh:
        for schema, channel, message in make_reader(fh).iter_messages():
            assert schema.encoding == "ros2msg" and channel.message_encoding == "cdr"
            out.setdefault(channel.topic, []).append((message.log_time, ts.deserialize_cdr(message.data, schema.name)))
    return out


def read_bag(path):
    from rosbags.rosbag2 import Reader

    ts = _typestore()
    out = {}
    with Reader(path) as r:
        for conn, stamp, raw in r.messages():
            out.setdefault(conn.topic, []).append((stamp, ts.deserialize_cdr(raw, conn.msgtype)))
    return out


@pytest.fixture(scope="module")
def exported(run66):
    from uvmms.export import export_run

    folder, _, _ = run66
    return {"mcap": read_mcap(export_run(folder, "mcap")), "rosbag2": read_bag(export_run(folder, "rosbag2"))}


def _quat_matrix(q):
    x, y, z, w = q.x, q.y, q.z, q.w
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


@pytest.mark.parametrize("fmt", ["mcap", "rosbag2"])
def test_messages_equal_the_csv(fmt, run66, exported, paper_model):
    folder, cols, rows = run66
    msgs = exported[fmt]
    c = {n: i for i, n in enumerate(cols)}
    n = len(rows)
    assert n == 11  # 0 .. 0.1 s, recorded every 10 ms
    expected_topics = {"/tf_static", "/tf", "/vehicle/pose", "/vehicle/twist", "/vehicle/imu", "/vehicle/pressure",
                       "/vehicle/thrust_wrench"} | {f"/arm{k}/{s}" for k in range(1, 5) for s in ("joint_states", "wrench")}
    assert set(msgs) == expected_topics
    assert len(msgs["/tf_static"]) == 1 and all(len(msgs[t]) == n for t in expected_topics - {"/tf_static"})
    col = lambda name: rows[:, c[name]]  # noqa: E731
    for i, (stamp, pose) in enumerate(msgs["/vehicle/pose"]):
        t = rows[i, 0]
        assert stamp == round(t * 1e9) and pose.header.stamp.sec * 10**9 + pose.header.stamp.nanosec == stamp
        assert pose.header.frame_id == "world_ned"
        assert [pose.pose.position.x, pose.pose.position.y, pose.pose.position.z] == \
            [col(f"vehicle.p_{j}")[i] for j in (1, 2, 3)]
        from uvmms_physics import spatial

        R = _quat_matrix(pose.pose.orientation)
        np.testing.assert_allclose(R, spatial.rot_from_rpy(*[col(f"vehicle.{a}")[i] for a in ("roll", "pitch", "yaw")]),
                                   rtol=0, atol=1e-12)
    for i, (_, tw) in enumerate(msgs["/vehicle/twist"]):
        got = [tw.twist.angular.x, tw.twist.angular.y, tw.twist.angular.z, tw.twist.linear.x, tw.twist.linear.y,
               tw.twist.linear.z]
        assert got == [col(f"vehicle.nu_{j}")[i] for j in range(1, 7)]
        imu = msgs["/vehicle/imu"][i][1]
        assert [imu.angular_velocity.x, imu.angular_velocity.y, imu.angular_velocity.z] == got[:3]
        assert imu.linear_acceleration_covariance[0] == -1.0  # not given (the run records no acceleration)
        pr = msgs["/vehicle/pressure"][i][1]
        assert pr.fluid_pressure == 101325.0 + paper_model.rho * paper_model.gravity * col("vehicle.p_3")[i]
    for k in range(1, 5):
        for i, (_, js) in enumerate(msgs[f"/arm{k}/joint_states"]):
            assert list(js.name) == [f"arm{k}_joint{l}" for l in (1, 2, 3)]
            for field, var in (("position", "q"), ("velocity", "qd"), ("effort", "tau")):
                assert list(getattr(js, field)) == [col(f"arm{k}.{var}_{l}")[i] for l in (1, 2, 3)]
            w = msgs[f"/arm{k}/wrench"][i][1]
            assert w.header.frame_id == f"arm{k}_attachment"
            assert [w.wrench.torque.x, w.wrench.torque.y, w.wrench.torque.z, w.wrench.force.x, w.wrench.force.y,
                    w.wrench.force.z] == [col(f"arm{k}.w_{j}")[i] for j in range(1, 7)]
    for i, (_, w) in enumerate(msgs["/vehicle/thrust_wrench"]):
        assert [w.wrench.torque.x, w.wrench.torque.y, w.wrench.torque.z, w.wrench.force.x, w.wrench.force.y,
                w.wrench.force.z] == [col(f"vehicle.w_thr_{j}")[i] for j in range(1, 7)]


@pytest.mark.parametrize("fmt", ["mcap", "rosbag2"])
def test_tf_tree_equals_the_forward_kinematics(fmt, run66, exported, paper_model):
    import uvmms_physics as up
    from uvmms_physics import spatial

    _, cols, rows = run66
    c = {n: i for i, n in enumerate(cols)}
    m, data = paper_model, up.create_data(paper_model)
    static = exported[fmt]["/tf_static"][0][1].transforms[0]
    assert (static.header.frame_id, static.child_frame_id) == ("world", "world_ned")
    np.testing.assert_allclose(_quat_matrix(static.transform.rotation), [[0, 1, 0], [1, 0, 0], [0, 0, -1]], atol=1e-15)
    worst = 0.0
    for i, (_, tf) in enumerate(exported[fmt]["/tf"]):
        row = rows[i]
        pose = {"world_ned": (np.eye(3), np.zeros(3))}
        for tr in tf.transforms:  # parents come before children
            Rp, pp = pose[tr.header.frame_id]
            v = tr.transform.translation
            pose[tr.child_frame_id] = (Rp @ _quat_matrix(tr.transform.rotation), pp + Rp @ np.array([v.x, v.y, v.z]))
        q = np.array([row[c[f"arm{k}.q_{l}"]] for k in range(1, 5) for l in (1, 2, 3)])
        Q = spatial.quat_from_rpy(*[row[c[f"vehicle.{a}"]] for a in ("roll", "pitch", "yaw")])
        kin = up.forward_kinematics(m, data, row[[c[f"vehicle.p_{j}"] for j in (1, 2, 3)]], Q, np.zeros(6), q,
                                    np.zeros(m.nq))
        frames = ["vehicle"] + [f"arm{k}_link{l}" for k in range(1, 5) for l in (1, 2, 3)]
        for b, name in enumerate(frames):
            R, p = pose[name]
            worst = max(worst, np.abs(R - kin.R[b]).max(), np.abs(p - kin.p[b]).max())
        for k in range(1, 5):
            p_ee = pose[f"arm{k}_end_effector"][1]
            worst = max(worst, np.abs(p_ee - kin.p_ee[k - 1]).max())
            np.testing.assert_allclose(p_ee, [row[c[f"arm{k}.p_ee_{j}"]] for j in (1, 2, 3)], rtol=0, atol=1e-9)
    assert worst < 1e-9


def test_cli_export_writes_both_and_refuses_what_it_cannot_do(run66, tmp_path, cli):
    folder, _, _ = run66
    run = tmp_path / "run"
    shutil.copytree(folder, run, ignore=shutil.ignore_patterns("run.mcap", "rosbag2"))
    code, err, out = cli("export", run, "--format", "mcap")
    assert code == 0 and out.strip() == str(run / "run.mcap") and (run / "run.mcap").stat().st_size > 0
    code, err, out = cli("export", run, "--format", "rosbag2", "--out", tmp_path / "bag")
    assert code == 0 and (tmp_path / "bag" / "metadata.yaml").is_file()
    code, err, _ = cli("export", run, "--format", "mcap")
    assert code == 2 and err == [f"uvmms: {run / 'run.mcap'}: exists (remove it or give another --out)"]
    code, err, _ = cli("export", tmp_path / "nothing", "--format", "mcap")
    assert code == 2 and err == [f"uvmms: {tmp_path / 'nothing'}: not a run folder (no metadata.json)"]
    code, err, _ = cli("export", run, "--format", "bag")
    assert code == 2 and "invalid choice: 'bag'" in err[-1]


def test_bad_run_folders_are_named(run66, tmp_path, cli):
    folder, cols, _ = run66
    run = tmp_path / "run"
    shutil.copytree(folder, run, ignore=shutil.ignore_patterns("run.mcap", "rosbag2"))
    meta = json.loads((run / "metadata.json").read_text())
    (run / "metadata.json").write_text(json.dumps({k: v for k, v in meta.items() if k != "system"}))
    code, err, _ = cli("export", run, "--format", "mcap")
    assert code == 2 and err == [f"uvmms: {run / 'metadata.json'}: field 'system': missing (the system file of the run)"]
    (run / "metadata.json").write_text(json.dumps(meta))
    lines = (run / "signals.csv").read_text().splitlines()
    drop = cols.index("arm2.q_3")
    (run / "signals.csv").write_text("\n".join(",".join(v for j, v in enumerate(ln.split(",")) if j != drop)
                                               for ln in lines) + "\n")
    code, err, _ = cli("export", run, "--format", "rosbag2")
    assert code == 2 and err == [f"uvmms: {run / 'signals.csv'}: signals.csv has no column 'arm2.q_3' (an export "
                                 "needs the vehicle's position and roll, pitch, yaw and every joint position)"]
    assert not (run / "rosbag2").exists()


def test_tf_frames_are_the_exported_urdfs_link_frames(run66, exported, paper_model, tmp_path):
    """A viewer draws ``uvmms export-urdf``'s model with this TF: at a recorded row, every
    arm frame relative to ``vehicle`` from the TF equals the URDF's (yourdfpy, the row's
    joint positions on the URDF's joints) to 1e-9."""
    yourdfpy = pytest.importorskip("yourdfpy")
    from uvmms_physics.urdf.export import system_to_urdf

    path = tmp_path / "paper.urdf"
    path.write_text(system_to_urdf(paper_model.spec))
    robot = yourdfpy.URDF.load(str(path), load_meshes=False, build_scene_graph=True)
    _, cols, rows = run66
    c = {n: i for i, n in enumerate(cols)}
    i = len(rows) - 1
    js = {}
    for k in range(1, 5):
        _, msg = exported["mcap"][f"/arm{k}/joint_states"][i]
        js.update(zip(msg.name, msg.position))
    robot.update_cfg(js)
    pose = {"vehicle": (np.eye(3), np.zeros(3))}
    for tr in exported["mcap"]["/tf"][i][1].transforms[1:]:  # from the vehicle on
        Rp, pp = pose[tr.header.frame_id]
        v = tr.transform.translation
        pose[tr.child_frame_id] = (Rp @ _quat_matrix(tr.transform.rotation), pp + Rp @ np.array([v.x, v.y, v.z]))
    names = [f"arm{k}_{f}" for k in range(1, 5) for f in ("attachment", "link1", "link2", "link3", "end_effector")]
    assert set(names) <= set(pose)
    for name in names:
        T = robot.get_transform(name, "vehicle")
        np.testing.assert_allclose(pose[name][0], T[:3, :3], rtol=0, atol=1e-9, err_msg=name)
        np.testing.assert_allclose(pose[name][1], T[:3, 3], rtol=0, atol=1e-9, err_msg=name)
    assert js["arm1_joint1"] == rows[i, c["arm1.q_1"]]


def test_a_bad_row_leaves_nothing_half_written(run66, tmp_path, cli):
    folder, _, _ = run66
    run = tmp_path / "run"
    shutil.copytree(folder, run, ignore=shutil.ignore_patterns("run.mcap", "rosbag2"))
    with open(run / "signals.csv", "a") as fh:
        fh.write("0.11," + ",".join(["oops"] * 123) + "\n")
    for fmt, made in (("mcap", run / "run.mcap"), ("rosbag2", run / "rosbag2")):
        code, err, _ = cli("export", run, "--format", fmt)
        assert code == 2 and err == [f"uvmms: {run / 'signals.csv'}: line 14: expected numbers"]
        assert not made.exists()


# -- a run with sensors: their outputs, at their sample times ------------------------------------
SENSORS = {"imu": {"type": "imu", "rate": 100, "latency": 0.004, "seed": 1,
                   "gyro": {"noise_density": 7e-5, "bias_model": "gauss_markov", "bias_instability": 5e-5,
                            "correlation_time": 100}, "accel": {"noise_density": 9.8e-4}},
           "imu_l2": {"type": "imu", "frame": "arm1.link2", "position": [0.05, 0.0, 0.01], "rpy": [0.1, 0.0, 0.0],
                      "rate": "control", "seed": 2, "gyro": {"noise_density": 7e-5}, "accel": {"noise_density": 1e-3}},
           "depth": {"type": "depth", "rate": 50, "latency": 0.01, "seed": 3, "noise": 20.0, "resolution": 2.0},
           "dvl": {"type": "dvl", "rate": 10, "seed": 4, "noise": 2e-3}}


@pytest.fixture(scope="module")
def run66_sensors(tmp_path_factory):
    """Scenario 6.6 with an IMU at 100 Hz (every 5th 2 ms step) and 4 ms latency, an IMU on
    arm1's link 2 at the control rate, a depth cell at 50 Hz with 10 ms latency, a DVL (no
    standard message here), 0.1 s recorded at every step (the monolithic reference)."""
    import yaml

    from uvmms.cli import main

    d = yaml.safe_load((ROOT / "scenarios" / "paper_6_6.yaml").read_text())
    d["system"] = str(ROOT / "systems" / "paper_uvmms.yaml")
    d["sensors"] = SENSORS
    d["record"]["interval"] = d["step_size"]
    tmp = tmp_path_factory.mktemp("run66s")
    (tmp / "s.yaml").write_text(yaml.safe_dump(d))
    assert main(["run", str(tmp / "s.yaml"), "--approach", "coarse", "--stop", "0.1", "--out", str(tmp / "out"),
                 "--no-plots", "--quiet"]) == 0
    folder = next((tmp / "out").iterdir())
    from uvmms.export import export_run

    cols = (folder / "signals.csv").read_text().splitlines()[0].split(",")
    rows = np.loadtxt(folder / "signals.csv", delimiter=",", skiprows=2)
    return folder, cols, rows, {"mcap": read_mcap(export_run(folder, "mcap")),
                                "rosbag2": read_bag(export_run(folder, "rosbag2"))}


@pytest.mark.parametrize("fmt", ["mcap", "rosbag2"])
def test_sensor_messages_are_the_sensor_outputs_at_their_sample_times(fmt, run66_sensors):
    """With sensors, sensor_msgs/Imu and FluidPressure are the sensor models' outputs (noise,
    bias, rate, latency), read back with the ``mcap`` and ``rosbags`` readers: one message per
    sample, its header stamp the sample's time (the IMU at 0, 10, 20 ... ms; the depth cell at 0,
    20, 40 ... ms), its log time the row where it is first out (+ latency; the IMU one step more:
    it samples the acceleration over the step from its tick), every value the CSV's bit for bit,
    the covariance the white noise's variance per sample (N^2 / T, + resolution^2 / 12); the
    true-state /vehicle/imu and /vehicle/pressure are gone; each sensor's frame on /tf_static
    at its mount (a link's IMU under that link)."""
    from uvmms_physics import spatial

    folder, cols, rows, exported = run66_sensors
    msgs = exported[fmt]
    c = {n: i for i, n in enumerate(cols)}
    assert len(rows) == 51  # every 2 ms step
    assert "/vehicle/imu" not in msgs and "/vehicle/pressure" not in msgs
    assert {"/sensors/imu/imu", "/sensors/imu_l2/imu", "/sensors/depth/pressure"} <= set(msgs)
    h = 0.002
    for topic, name, every, late, outs in (("/sensors/imu/imu", "imu", 5, 2 + 1, None),
                                           ("/sensors/imu_l2/imu", "imu_l2", 1, 0 + 1, None),
                                           ("/sensors/depth/pressure", "depth", 10, 5, None)):
        got = msgs[topic]
        samples = [s for s in range(0, 51, every) if s + late <= 50]  # the samples out within the run
        assert len(got) == len(samples), (topic, len(got), len(samples))
        for (log, m), s in zip(got, samples):
            k = s + late  # the row that first shows it
            assert log == round(rows[k, 0] * 1e9)
            assert m.header.stamp.sec * 10**9 + m.header.stamp.nanosec == round(s * h * 1e9)
            assert m.header.frame_id == name
            if name.startswith("imu"):
                assert [m.angular_velocity.x, m.angular_velocity.y, m.angular_velocity.z,
                        m.linear_acceleration.x, m.linear_acceleration.y, m.linear_acceleration.z] == \
                    [rows[k, c[f"navigation.{name}_{v}"]] for v in ("gyro_x", "gyro_y", "gyro_z", "accel_x", "accel_y",
                                                                  "accel_z")]
                assert rows[k, c[f"navigation.{name}_gyro_x"]] != rows[k - 1, c[f"navigation.{name}_gyro_x"]] or k == 1
                T = every * h
                nd = SENSORS[name]["gyro"]["noise_density"]
                assert m.angular_velocity_covariance[0] == pytest.approx(nd ** 2 / T, rel=1e-12)
                assert m.orientation_covariance[0] == -1.0
            else:
                assert m.fluid_pressure == rows[k, c["navigation.depth_pressure"]]
                assert m.variance == pytest.approx(20.0 ** 2 + 2.0 ** 2 / 12, rel=1e-12)  # (noise given per sample)
    # the IMU's reading is not the true state's: its gyro carries noise about the true rate
    i = c["navigation.imu_gyro_x"]
    assert np.abs(rows[5:, i] - rows[5:, c["vehicle.nu_1"]]).max() > 1e-4
    static = {tf.child_frame_id: tf for tf in msgs["/tf_static"][0][1].transforms}
    assert static["imu"].header.frame_id == "vehicle" and static["imu_l2"].header.frame_id == "arm1_link2"
    tr = static["imu_l2"].transform
    assert [tr.translation.x, tr.translation.y, tr.translation.z] == [0.05, 0.0, 0.01]
    np.testing.assert_allclose(_quat_matrix(tr.rotation), spatial.rot_from_rpy(0.1, 0.0, 0.0), rtol=0, atol=1e-12)


def test_sensor_export_needs_the_runs_scenario(run66_sensors, tmp_path, cli):
    """The sensors' rates and latencies come from the scenario file metadata.json names: a
    changed (or missing) file is refused with one line naming the field; nothing is written."""
    folder, *_ = run66_sensors
    run = tmp_path / "run"
    shutil.copytree(folder, run, ignore=shutil.ignore_patterns("run.mcap", "rosbag2"))
    meta = json.loads((run / "metadata.json").read_text())
    (run / "metadata.json").write_text(json.dumps({**meta, "scenario_sha256": "0" * 64}))
    code, err, _ = cli("export", run, "--format", "mcap")
    assert code == 2 and err == [f"uvmms: {run / 'metadata.json'}: field 'scenario': {meta['scenario']} changed since "
                                 "the run (sha256 differs); the sensor messages need the run's sensor rates and "
                                 "latencies"]
    (run / "metadata.json").write_text(json.dumps({**meta, "scenario": str(tmp_path / "gone.yaml")}))
    code, err, _ = cli("export", run, "--format", "rosbag2")
    assert code == 2 and "field 'scenario'" in err[0] and "is not a file" in err[0]
    assert not (run / "run.mcap").exists() and not (run / "rosbag2").exists()
