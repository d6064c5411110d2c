"""The external controller over ZeroMQ (uvmms_bridge, docs/external-control.md).

Scenario 6.5 (its first joint motion, 9.8..10.4 s: arm joints 1 start their sine at 10 s)
with every controller served lock-step from outside, the vehicle controller and two arms'
by the Python client (uvmms_bridge.paper_clients) in one process, the other two arms' by
the C example client (clients/c, built here with gcc) in another, equals the in-process
run bit for bit: the clients compute the joint PID
with the same operations in the same order (the C one without FMA contraction). Killing
the client mid-run ends the run `failed: external controller ... timed out after ...`
with the rows before it intact.

Bad input on a small system of in-process units (a plant x' = u and a gain u = k x, the
gain served by a client thread that breaks the protocol on purpose at t = 0.05 s): every
breach fails the run with a message naming the field, and the rows up to it are kept and
right (x_{k+1} = x_k + h k x_k, the same arithmetic).
"""
from __future__ import annotations

import dataclasses
import json
import os
import shutil
import signal
import socket
import struct
import subprocess
import sys
import tempfile
import threading
from pathlib import Path

import numpy as np
import pytest

zmq = pytest.importorskip("zmq")

from orchestrator.inprocess import PythonUnit  # noqa: E402
from orchestrator.master import SimulationError  # noqa: E402
from orchestrator.run import run_system  # noqa: E402
from orchestrator.system import Component, Connection, SystemStructure  # noqa: E402
from orchestrator.unit import Variable  # noqa: E402
from uvmms_bridge import protocol as P  # noqa: E402
from uvmms_bridge.client import Controller, handle, serve  # noqa: E402
from uvmms_bridge.unit import BridgeError, ExternalSpec  # noqa: E402
from uvmms_bridge.wiring import externalize  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
ARMS = [f"arm{k}_controller" for k in range(1, 5)]
H = 0.01


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture
def ipc():
    d = tempfile.mkdtemp(prefix="uvb")  # short: ipc paths are limited to ~100 characters
    yield lambda name: f"ipc://{d}/{name}"
    shutil.rmtree(d, ignore_errors=True)


# -- the paper scenario --------------------------------------------------------------------------
@pytest.fixture(scope="module")
def scenario():
    from uvmms_control import load_scenario

    sc = load_scenario(ROOT / "scenarios" / "paper_6_5.yaml")
    return dataclasses.replace(sc, start_time=9.8, stop_time=10.4)


@pytest.fixture(scope="module")
def in_process(scenario):
    from uvmms_cosim.scenario_run import run_scenario_cosim

    return run_scenario_cosim(scenario)


PYTHON_CLIENT = [sys.executable, "-m", "uvmms_bridge.paper_clients"]


@pytest.fixture(scope="module")
def c_client(tmp_path_factory):
    """The C example client, built here with gcc (None where gcc or libzmq's headers are
    missing; under CI=true that fails)."""
    if shutil.which("gcc") is None or not Path("/usr/include/zmq.h").is_file():
        if os.environ.get("CI") == "true":
            pytest.fail("the C client needs gcc and libzmq's headers (Debian: libzmq3-dev; .ci/run installs it)")
        return None
    exe = tmp_path_factory.mktemp("c_client") / "joint_pid_client"
    subprocess.run(["gcc", "-std=c11", "-O2", "-Wall", "-Wextra", "-Werror", "-ffp-contract=off", "-o", str(exe),
                    str(ROOT / "clients" / "c" / "joint_pid_client.c"), "-lzmq"], check=True)
    return exe


def _external_system(scenario, timeout, units=ARMS):
    from uvmms_cosim.scenario_run import scenario_system

    ss = scenario_system(scenario)
    specs = {n: ExternalSpec(f"tcp://127.0.0.1:{free_port()}", timeout=timeout, connect_timeout=20.0) for n in units}
    externalize(ss.system, specs)
    return ss, [s.endpoint for s in specs.values()]


def test_python_and_c_clients_each_in_its_own_process_equal_the_in_process_controllers(
        scenario, in_process, c_client, tmp_path):
    """Every controller of 6.5 served from outside: the vehicle controller, arm1 and arm2 by
    the Python client's process, arm3 and arm4 by the C client's (all five by the Python
    client where the C client cannot be built): the run equals the in-process one bit for bit."""
    from uvmms_cosim.scenario_run import run_scenario_cosim

    ss, ends = _external_system(scenario, 2.0, ["vehicle_controller"] + ARMS)
    split = 3 if c_client is not None else 5
    clients = [subprocess.Popen(PYTHON_CLIENT + ends[:split])]
    if c_client is not None:
        clients.append(subprocess.Popen([str(c_client)] + ends[split:]))
    try:
        res = run_scenario_cosim(scenario, system=ss, csv_path=tmp_path / "signals.csv")
        assert [c.wait(10) for c in clients] == [0] * len(clients)  # every unit's END: completed
    finally:
        for c in clients:
            c.kill()
            c.wait()
    assert res.columns == in_process.columns
    tau = in_process.data[:, [in_process.columns.index(f"arm{k}.tau_1") for k in range(1, 5)]]
    assert np.abs(tau).max() > 1e-4  # the controllers act (q1's sine starts at 10 s)
    u = in_process.data[:, [i for i, c in enumerate(in_process.columns) if c.startswith("vehicle.u_")]]
    assert u.shape[1] == 8 and np.abs(u).max() > 1e-3  # the depth controller acts
    np.testing.assert_array_equal(res.data, in_process.data)  # bit for bit
    rep = ss.system.components[[c.name for c in ss.system.components].index("arm4_controller")].unit.unit.report()
    assert rep["mode"] == "lock-step" and rep["requests"] >= 2 * 60 and rep["round_trip_max_s"] < 2.0


def test_c_header_is_the_one_the_protocol_table_makes():
    assert (ROOT / "clients" / "c" / "uvmms_bridge.h").read_text() == P.c_header()


class _KillAt:
    """Observer: SIGKILL the client process once the run reaches t_kill."""

    def __init__(self, t_kill):
        self.t_kill, self.proc, self.killed_at = t_kill, None, None

    def start(self, ex):
        pass

    def observe(self, ex):
        if self.killed_at is None and ex.time >= self.t_kill - 1e-9:
            os.kill(self.proc.pid, signal.SIGKILL)
            self.proc.wait()
            self.killed_at = ex.time

    def close(self):
        pass


def test_killed_client_ends_the_run_failed_with_the_rows_kept(scenario, in_process, c_client, tmp_path):
    """The client (C, else Python) SIGKILLed when the run reaches 10 s."""
    from uvmms.results import csv_chunks
    from uvmms_cosim.scenario_run import run_scenario_cosim

    ss, ends = _external_system(scenario, 0.5)
    client = subprocess.Popen(([str(c_client)] if c_client is not None else PYTHON_CLIENT) + ends)
    killer = _KillAt(10.0)
    killer.proc = client
    try:
        with pytest.raises(SimulationError) as err:
            run_scenario_cosim(scenario, system=ss, csv_path=tmp_path / "signals.csv", observers=[killer])
    finally:
        client.kill()
        client.wait()
    msg = str(err.value)
    assert msg.startswith("external controller 'arm1_controller' at tcp://127.0.0.1:") and "timed out after 0.5 s" in msg
    assert killer.killed_at == pytest.approx(10.0)
    _, _, chunks = csv_chunks(tmp_path / "signals.csv")
    rows = np.concatenate(list(chunks))
    n = len(rows)
    assert rows[-1, 0] == pytest.approx(10.0) and n == 21  # 9.8 .. 10.0: every row before the kill
    np.testing.assert_array_equal(rows, in_process.data[:n])  # intact: the in-process run's rows
    np.testing.assert_array_equal(err.value.partial.data, rows)


def test_cli_run_with_a_killed_client_says_failed_and_keeps_the_rows(tmp_path, cli):
    """Through ``uvmms run --external``: status ``failed: external controller ... timed out
    after ...`` in metadata.json, the rows written so far in signals.csv."""
    port = free_port()
    client = subprocess.Popen([sys.executable, "-c", _DYING_CLIENT, f"tcp://127.0.0.1:{port}"])
    try:
        code, err, out = cli("run", ROOT / "scenarios" / "paper_6_5.yaml", "--stop", "0.3", "--out", tmp_path,
                             "--no-plots", "--quiet", "--external", f"arm2_controller=tcp://127.0.0.1:{port}",
                             "--external-timeout", "0.5", "--external-connect-timeout", "20")
    finally:
        client.kill()
        client.wait()
    assert code == 1
    folder = next(tmp_path.iterdir())
    meta = json.loads((folder / "metadata.json").read_text())
    assert meta["status"].startswith("failed: external controller 'arm2_controller' at tcp://127.0.0.1:")
    assert "timed out after 0.5 s" in meta["status"]
    assert meta["last_time"] == pytest.approx(0.1)  # the client died after its reply at t = 0.1 s
    lines = (folder / "signals.csv").read_text().splitlines()
    assert len(lines) == 2 + 11 and float(lines[-1].split(",")[0]) == pytest.approx(0.1)
    assert meta["external"]["arm2_controller"]["mode"] == "lock-step"


# a client that serves one joint PID and kills itself (SIGKILL) once it has stepped past t = 0.1 s
_DYING_CLIENT = """
import os, signal, sys
from uvmms_bridge.paper_clients import JointPIDClient
from uvmms_bridge.client import serve
class Dying(JointPIDClient):
    def outputs(self, t, u):
        if t > 0.1 + 1e-9:
            os.kill(os.getpid(), signal.SIGKILL)
        return super().outputs(t, u)
serve({sys.argv[1]: Dying()})
"""


# -- a small system: bad input ---------------------------------------------------------------------
class Plant(PythonUnit):
    VARIABLES = [Variable("u", "Real", "input", "m/s"), Variable("x", "Real", "output", "m", 1.0)]

    def do_step(self, t, h):
        self["x"] = self["x"] + h * self["u"]


class Gain(PythonUnit):
    VARIABLES = [Variable("k", "Real", "parameter", "1/s", -2.0), Variable("x", "Real", "input", "m"),
                 Variable("u", "Real", "output", "m/s")]
    DEPENDENCIES = {"u": ["x"]}

    def calculate(self):
        self["u"] = self["k"] * self["x"]

    def do_step(self, t, h):
        pass


class GainClient(Controller):
    def setup(self, unit, parameters, inputs, outputs, step):
        assert (inputs, outputs) == (["x"], ["u"])
        self.k = parameters["k"]

    def outputs(self, t, u):
        return [self.k * u[0]]


def small_system():
    return SystemStructure("small", [Component("plant", unit=Plant), Component("gain", unit=Gain)],
                           [Connection("plant", "x", "gain", "x"), Connection("gain", "u", "plant", "u")])


def expected_x(n):
    x, out = 1.0, []
    for _ in range(n):
        out.append(x)
        x = x + H * (-2.0 * x)
    return np.array(out)


def run_small(endpoint, client_fn, tmp_path, *, mode="lock-step", timeout=1.0, stop=0.1, observers=(), join=5.0):
    system = small_system()
    fac = externalize(system, {"gain": ExternalSpec(endpoint, mode, timeout, 5.0)})["gain"]
    th = threading.Thread(target=client_fn, args=(endpoint,), daemon=True)
    th.start()
    try:
        res = run_system(system, step_size=H, stop_time=stop, signals=["plant.x", "gain.u"],
                         csv_path=tmp_path / "s.csv", observers=observers)
    finally:
        th.join(join)
    return res, fac


def bad_client(corrupt, t_bad=0.05):
    """A REP client that answers right until an OUTPUTS request at t >= t_bad, which it
    answers with ``corrupt(head, good_frames) -> frames``."""
    def run(endpoint):
        s = zmq.Context.instance().socket(zmq.REP)
        s.setsockopt(zmq.LINGER, 0)
        s.connect(endpoint)
        ctl = GainClient()
        try:
            while s.poll(3000):
                frames = s.recv_multipart()
                head, _ = P.decode(frames[0])
                reply, how = handle(ctl, frames)
                if head["kind"] == P.KINDS["OUTPUTS"] and head["t"] >= t_bad - 1e-12:
                    s.send_multipart(corrupt(head, reply))
                    break
                s.send_multipart(reply)
                if how:
                    break
        finally:
            s.close()
    return run


def _header(head, **over):
    f = {"magic": P.MAGIC, "version": P.VERSION, "kind": head["kind"], "seq": head["seq"], "t": head["t"],
         "h": 0.0, "n": 1, "flags": 0, **over}
    return struct.pack(P.FORMAT, *[f[k] for k in P.FIELDS])


BREACHES = {
    "short": (lambda h, r: [b"UVMB\x01\x00"], "field 'header': 6 bytes, expected at least 40"),
    "magic": (lambda h, r: [b"XXXX" + r[0][4:]], "field 'magic': b'XXXX', expected b'UVMB'"),
    "version": (lambda h, r: [_header(h, version=7) + struct.pack("<d", 0.0)], "field 'version': 7, expected 1"),
    "kind": (lambda h, r: [_header(h, kind=9) + struct.pack("<d", 0.0)], "field 'kind': 9, expected one of"),
    "n_vs_body": (lambda h, r: [_header(h, n=3) + struct.pack("<d", 0.0)],
                  "field 'n': 3 values announced, the frame carries 8 bytes after the header"),
    "too_few_outputs": (lambda h, r: [_header(h, n=0)], "field 'n': 0 values, expected 1 (u)"),
    "seq": (lambda h, r: [_header(h, seq=h["seq"] + 5) + struct.pack("<d", 0.0)], "field 'seq':"),
    "t": (lambda h, r: [_header(h, t=h["t"] + 1.0) + struct.pack("<d", 0.0)], "field 't':"),
    "nan": (lambda h, r: [_header(h) + struct.pack("<d", float("nan"))], "field 'values[0]': u is nan"),
    "wrong_reply_kind": (lambda h, r: [_header(h, kind=P.KINDS["STEP"]) + struct.pack("<d", 0.0)],
                         "field 'kind': 3 (STEP), expected 2 (OUTPUTS)"),
    "extra_frame": (lambda h, r: r + [b"more"], "field 'frames': 2 frames after the delimiter, expected 1"),
    "error": (lambda h, r: [P.encode("ERROR", h["seq"], h["t"], 0.0), b"sensor bus down"],
              "reported an error at t = 0.05 s: sensor bus down"),
}


@pytest.mark.parametrize("breach", list(BREACHES))
def test_malformed_reply_fails_the_run_naming_the_field_and_keeps_the_rows(breach, ipc, tmp_path):
    corrupt, expected = BREACHES[breach]
    endpoint = ipc("gain")
    with pytest.raises(SimulationError) as err:
        run_small(endpoint, bad_client(corrupt), tmp_path)
    msg = str(err.value)
    assert msg.startswith(f"external controller 'gain' at {endpoint} ")
    assert expected in msg, msg
    assert "\n" not in msg
    rows = np.loadtxt(tmp_path / "s.csv", delimiter=",", skiprows=2, ndmin=2)
    assert rows[-1, 0] == pytest.approx(0.04)  # the failure came at t = 0.05 s: every row before it
    np.testing.assert_array_equal(rows[:, 1], expected_x(5))
    np.testing.assert_array_equal(err.value.partial.data, rows)


def test_lock_step_small_system_equals_the_in_process_gain(ipc, tmp_path):
    res, fac = run_small(ipc("gain"), lambda e: serve({e: GainClient()}), tmp_path)
    np.testing.assert_array_equal(res.column("plant.x"), expected_x(11))
    np.testing.assert_array_equal(res.column("gain.u"), -2.0 * expected_x(11))
    assert fac.unit.report()["requests"] == 1 + 11 + 10  # HELLO, OUTPUTS per point, STEP per step (END not counted)


def test_free_running_uses_the_newest_reply_and_records_its_staleness(ipc, tmp_path):
    """A client that takes 25 ms per reply, the master paced at real time (10 ms steps):
    the outputs are those of replies to earlier samples (staleness >= 1 step), each a
    reply to a real sample (its value -2 x at that sample's time)."""
    import time as _time

    from orchestrator.pacing import Pacer

    class Slow(GainClient):
        def outputs(self, t, u):
            _time.sleep(0.025)
            return [t]  # the time of the sample it answers, to check which reply is used

    res, fac = run_small(ipc("gain"), lambda e: serve({e: Slow()}), tmp_path, mode="free-running", stop=0.2,
                         observers=[Pacer(1.0)])
    used = res.column("gain.u")
    t = res.column("time")
    assert np.all(used <= t + 1e-12)  # never a reply from the future
    k = used / H
    np.testing.assert_allclose(k, np.round(k), atol=1e-9)  # each one a reply to a sample point
    rep = fac.unit.report()
    assert rep["mode"] == "free-running" and rep["staleness_max_s"] >= 2 * H - 1e-12
    assert rep["staleness_p50_s"] >= H - 1e-12


def test_no_client_times_out_at_connection(ipc, tmp_path):
    system = small_system()
    externalize(system, {"gain": ExternalSpec(ipc("nobody"), "lock-step", 1.0, 0.3)})
    with pytest.raises(SimulationError, match=r"external controller 'gain' at ipc://.* timed out after 0\.3 s: "
                                              r"no client connected to send HELLO at t = 0 s"):
        run_system(system, step_size=H, stop_time=0.1, signals=["plant.x"])


def test_address_in_use_is_refused_before_the_run(tmp_path):
    port = free_port()
    taken = zmq.Context.instance().socket(zmq.REP)
    taken.bind(f"tcp://127.0.0.1:{port}")
    try:
        with pytest.raises(BridgeError, match=rf"unit 'gain': external controller: cannot bind "
                                              rf"tcp://127.0.0.1:{port}: Address already in use"):
            externalize(small_system(), {"gain": ExternalSpec(f"tcp://127.0.0.1:{port}")})
    finally:
        taken.close()


def test_cli_address_in_use_exits_2_and_makes_no_folder(tmp_path, cli):
    port = free_port()
    taken = zmq.Context.instance().socket(zmq.REP)
    taken.bind(f"tcp://127.0.0.1:{port}")
    try:
        code, err, _ = cli("run", ROOT / "scenarios" / "paper_6_5.yaml", "--stop", "0.1", "--out", tmp_path,
                           "--external", f"arm1_controller=tcp://127.0.0.1:{port}")
    finally:
        taken.close()
    assert code == 2 and len(err) == 1
    assert f"unit 'arm1_controller': external controller: cannot bind tcp://127.0.0.1:{port}: " \
           "Address already in use" in err[0]
    assert not any(tmp_path.iterdir())


@pytest.mark.parametrize("args, expected", [
    (["--external", "arm1_controller"], "--external 'arm1_controller': expected UNIT=ENDPOINT"),
    (["--external", "arm1_controller=localhost:5555"], "endpoint 'localhost:5555': expected a ZeroMQ endpoint"),
    (["--external", "nosuch=tcp://127.0.0.1:1"], "--external nosuch: no such unit"),
    (["--external", "arm1_controller=tcp://127.0.0.1:1", "--external", "arm2_controller=tcp://127.0.0.1:1"],
     "endpoint tcp://127.0.0.1:1 given to more than one unit"),
    (["--external", "arm1_controller=tcp://127.0.0.1:1", "--external-timeout", "-1"],
     "--external-timeout '-1': expected a positive number of seconds"),
    (["--external", "arm1_controller=tcp://127.0.0.1:1", "--external-connect-timeout", "soon"],
     "--external-connect-timeout 'soon': expected a positive number of seconds"),
    (["--external", "arm1_controller=tcp://127.0.0.1:1", "--approach", "coarse"],
     "--realtime and --external run through the FMUs, not --approach coarse"),
])
def test_cli_bad_external_options_are_one_line(args, expected, tmp_path, cli):
    code, err, _ = cli("run", ROOT / "scenarios" / "paper_6_5.yaml", "--stop", "0.1", "--out", tmp_path, *args)
    assert code == 2 and len(err) == 1 and expected in err[0], err
    assert not any(tmp_path.iterdir())


def test_spec_problems_name_the_field():
    assert ExternalSpec("tcp://127.0.0.1:1", mode="sometimes").problems() == [
        "mode 'sometimes': expected one of lock-step, free-running"]
    assert ExternalSpec("tcp://127.0.0.1:1", timeout=0).problems() == [
        "timeout 0: expected a positive number of seconds"]
    with pytest.raises(BridgeError, match="connect_timeout inf"):
        externalize(small_system(), {"gain": ExternalSpec("tcp://127.0.0.1:1", connect_timeout=float("inf"))})


def test_ctrl_c_while_waiting_for_a_reply_interrupts_the_run_with_the_rows_kept(ipc, tmp_path):
    """A client that stops answering (a reply 3 s late, the timeout 5 s): SIGINT during the
    wait ends the run as interrupted within the poll slice (0.1 s), not after the timeout."""
    import time as _time

    from orchestrator.master import Interrupted

    def late(head, reply):
        _time.sleep(3.0)
        return reply

    timer = threading.Timer(0.3, os.kill, (os.getpid(), signal.SIGINT))
    timer.start()
    t0 = _time.perf_counter()
    with pytest.raises(Interrupted) as err:
        run_small(ipc("gain"), bad_client(late), tmp_path, timeout=5.0, join=0.0)
    assert _time.perf_counter() - t0 < 2.0 and err.value.signal_name == "SIGINT"
    rows = np.loadtxt(tmp_path / "s.csv", delimiter=",", skiprows=2, ndmin=2)
    np.testing.assert_array_equal(rows[:, 1], expected_x(5))
