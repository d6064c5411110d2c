"""The messages of ``messages`` into an MCAP file or a ROS 2 bag.

MCAP (``mcap``'s Writer): one channel per topic, schema encoding ``ros2msg`` (the message
definition as ROS 2 writes it, from ``rosbags``' typestore), message encoding ``cdr``:
what Foxglove and PlotJuggler open directly. ROS 2 bag (``rosbags.rosbag2.Writer``): a
bag folder (metadata.yaml and an SQLite3 file, the Humble default), which ``ros2 bag
play`` and the same viewers read. Log time = header stamp = the row's time (ns).
"""
from __future__ import annotations

import json
import shutil
from pathlib import Path

from .messages import MissingSignal, RowMessages, layout, topics

FORMATS = ("mcap", "rosbag2")


class ExportError(ValueError):
    """One line naming the run folder (or file) and what is wrong."""


def _typestore():
    from rosbags.typesys import Stores, get_typestore

    return get_typestore(Stores.ROS2_HUMBLE)


def _run(run: Path):
    """(model, csv path, metadata) of a run folder; ExportError otherwise."""
    import uvmms_physics as up

    run = Path(run)
    meta_path, csv_path = run / "metadata.json", run / "signals.csv"
    for p in (meta_path, csv_path):
        if not p.is_file():
            raise ExportError(f"{run}: not a run folder (no {p.name})")
    try:
        meta = json.loads(meta_path.read_text())
    except ValueError as exc:
        raise ExportError(f"{meta_path}: not JSON: {exc}") from None
    system = meta.get("system")
    if not system:
        raise ExportError(f"{meta_path}: field 'system': missing (the system file of the run)")
    try:
        model = up.load_model(system)
    except (up.SystemFileError, OSError) as exc:
        raise ExportError(f"{meta_path}: field 'system': {exc}") from None
    return model, csv_path, meta


def export_run(run, fmt: str, out=None) -> Path:
    """Write run folder ``run`` as ``fmt`` (``mcap``: a file, default RUN/run.mcap;
    ``rosbag2``: a bag folder, default RUN/rosbag2) and return its path."""
    from uvmms.results import csv_chunks

    if fmt not in FORMATS:
        raise ExportError(f"--format {fmt!r}: expected one of {', '.join(FORMATS)}")
    run = Path(run)
    model, csv_path, meta = _run(run)
    out = Path(out) if out else run / ("run.mcap" if fmt == "mcap" else "rosbag2")
    if out.exists():
        raise ExportError(f"{out}: exists (remove it or give another --out)")
    try:
        columns, _units, chunks = csv_chunks(csv_path)
        lay = layout(columns, model)
    except (ValueError, MissingSignal) as exc:
        raise ExportError(f"{csv_path}: {exc}") from None
    sensor_topics, sc = [], None
    if any(c.startswith("navigation.") for c in columns):  # a run with sensors: their outputs (sensors.py)
        from . import sensors as _sensors

        def err(msg):
            raise ExportError(msg)

        sc, found = _sensors.scenario_sensors(meta, run / "metadata.json", err)
        try:
            sensor_topics = _sensors.layout(columns, sc, found)
        except MissingSignal as exc:
            raise ExportError(f"{csv_path}: {exc}") from None
        lay.true_imu = not any(s.kind == "imu" for s in sensor_topics)
        lay.true_pressure = not any(s.kind == "depth" for s in sensor_topics)
    ts = _typestore()
    build = RowMessages(model, lay, ts)
    sens = None
    if sensor_topics:
        from .sensors import SensorMessages

        sens = SensorMessages(sensor_topics, build, meta.get("start_time", sc.start_time), sc.step_size)
    all_topics = topics(lay) + [(s.topic, s.msgtype) for s in sensor_topics]
    writer = (_McapSink if fmt == "mcap" else _BagSink)(out, all_topics, ts)
    try:
        first = True
        for rows in chunks:
            for row in rows:
                if first:
                    static = build.static_tf(float(row[0]))
                    if sens is not None:
                        static.transforms.extend(sens.static_transforms(float(row[0])))
                    writer.write("/tf_static", static, float(row[0]))
                    first = False
                for topic, msg in build.messages(row) + (sens.messages(row) if sens is not None else []):
                    writer.write(topic, msg, float(row[0]))
    except BaseException as exc:  # nothing half-written is left behind (a torn file would block the next try)
        try:
            writer.close()
        finally:
            shutil.rmtree(out, ignore_errors=True) if out.is_dir() else out.unlink(missing_ok=True)
        if isinstance(exc, ValueError):
            raise ExportError(str(exc) if str(exc).startswith(str(csv_path)) else f"{csv_path}: {exc}") from None
        raise
    writer.close()
    return out


class _McapSink:
    def __init__(self, path: Path, topic_types, ts):
        from mcap.writer import Writer

        self.ts = ts
        self.fh = open(path, "wb")
        self.w = Writer(self.fh)
        self.w.start(profile="ros2", library="uvmms")
        self.channels = {}
        for topic, mtype in topic_types:
            msgdef, _ = ts.generate_msgdef(mtype, ros_version=2)
            sid = self.w.register_schema(name=mtype, encoding="ros2msg", data=msgdef.encode())
            self.channels[topic] = (self.w.register_channel(topic=topic, message_encoding="cdr", schema_id=sid), mtype)
        self.seq = 0

    def write(self, topic, msg, t):
        cid, mtype = self.channels[topic]
        ns = int(round(t * 1e9))
        self.w.add_message(channel_id=cid, log_time=ns, publish_time=ns, sequence=self.seq,
                           data=bytes(self.ts.serialize_cdr(msg, mtype)))
        self.seq += 1

    def close(self):
        self.w.finish()
        self.fh.close()


class _BagSink:
    def __init__(self, path: Path, topic_types, ts):
        from rosbags.rosbag2 import Writer

        self.ts = ts
        self.w = Writer(path, version=8)
        self.w.open()
        self.conns = {topic: (self.w.add_connection(topic, mtype, typestore=ts), mtype) for topic, mtype in topic_types}

    def write(self, topic, msg, t):
        conn, mtype = self.conns[topic]
        self.w.write(conn, int(round(t * 1e9)), self.ts.serialize_cdr(msg, mtype))

    def close(self):
        self.w.close()
