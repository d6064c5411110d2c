"""Serialised FMU state (fmi2SerializeFMUstate / fmi2DeSerializeFMUstate) of our FMUs,
through the real fmpy and the real FMU binary (pythonfmu's, exit destructor dropped): an
exact round trip, and every buffer the FMU did not write refused with the reason, no
pickle run, the instance left as it was and working.

A refused buffer is fmi2Error: fmi2DeSerializeFMUstate returns fmi2Error and gives no
state, fmi2SetFMUstate of a state another FMU gave (or of NULL, a host that ignored the
refusal) returns fmi2Error, each with the reason logged, and the instance goes on as it
was. That rests on our edit of pythonfmu 0.7.0's binary (fmus/export_binary.py: the
exception no longer drops the instance's references, the two state functions' catch
returns fmi2Error, not fmi2Fatal); asserted from fmpy and from a C host
(tests/host/state_host.c), and over repeated processes (no crash at exit).

Exactness: the state is the Real buffer, the Integer values, the time and the unit's own
state as float64 arrays; restoring it and stepping again repeats the same floating-point
operations on the same numbers, so the outputs agree bit for bit (no tolerance)."""
import ast
import math
import pickle
import shutil
import sysconfig
from pathlib import Path

import numpy as np
import pytest

from orchestrator.fmu import FmuInstance

pytestmark = pytest.mark.integration
ROOT = Path(__file__).resolve().parents[1]
H = 0.01
LIBPYTHON = Path(sysconfig.get_config_var("LIBDIR") or "") / (sysconfig.get_config_var("LDLIBRARY") or "")


def _started(name, path):
    fmu = FmuInstance(name, path)
    fmu.setup(0.0, 10.0)
    fmu.enter_init()
    fmu.exit_init()
    return fmu


def _run(fmu, out, t0, n):
    tau = fmu.transfer(["tau_1", "tau_2", "tau_3"])
    rows = []
    for k in range(n):
        tau.values[:] = [0.2, -0.1 * np.sin(t0 + k * H), 0.05]
        fmu.set(tau)
        fmu.do_step(t0 + k * H, H)
        rows.append(fmu.get(out).copy())
    return np.array(rows)


@pytest.fixture(scope="module")
def arm(paper_fmus):
    fmu = _started("arm1", paper_fmus["arm1"])
    out = fmu.transfer(["q_1", "q_2", "q_3", "qd_1", "qd_2", "qd_3", "qdd_1", "qdd_2", "qdd_3"])
    _run(fmu, out, 0.0, 10)
    state = fmu.get_state()
    blob = fmu.fmu.serializeFMUstate(state)
    fmu.free_state(state)
    yield fmu, out, blob
    fmu.close()


def test_round_trip_is_exact(arm):
    fmu, out, blob = arm
    first = _run(fmu, out, 10 * H, 10)
    state = fmu.fmu.deSerializeFMUstate(blob)
    assert fmu.fmu.serializeFMUstate(state) == blob  # decode/encode is the identity
    fmu.set_state(state)
    fmu.free_state(state)
    again = _run(fmu, out, 10 * H, 10)
    assert np.array_equal(first, again)
    assert np.ptp(first[:, 0]) > 0  # the arm moved over the compared steps


class _Exploit:
    """Under pickle.loads this would create the marker file."""

    def __init__(self, marker):
        self.marker = str(marker)

    def __reduce__(self):
        return (Path.touch, (Path(self.marker),))


def _snapshot(fmu):
    """The instance's whole state as bytes (Reals, Integers, time, the unit's own state)."""
    state = fmu.get_state()
    blob = fmu.fmu.serializeFMUstate(state)
    fmu.free_state(state)
    return blob


FMI2_OK, FMI2_ERROR = 0, 3


def _refused(fmu, data):
    """Hand ``data`` to the FMU as a state; returns the messages it logged. Asserts that
    fmi2DeSerializeFMUstate returns fmi2Error and that nothing changed."""
    from fmpy.fmi1 import FMICallException

    before = _snapshot(fmu)
    fmu.messages.clear()  # a bounded deque of the unit's last log lines
    with pytest.raises(FMICallException) as exc:  # fmpy raises on any status worse than fmi2Warning
        fmu.fmu.deSerializeFMUstate(data)
    assert exc.value.status == FMI2_ERROR, exc.value
    log = list(fmu.messages)
    assert _snapshot(fmu) == before  # the instance untouched
    return log


def test_foreign_truncated_tampered_and_pickle_buffers_are_refused(arm, paper_fmus, tmp_path):
    fmu, out, blob = arm
    marker = tmp_path / "pickle-ran"
    tampered = bytearray(blob)
    tampered[len(blob) // 2] ^= 0x01
    vehicle = _started("vehicle", paper_fmus["vehicle"])
    try:
        vstate = vehicle.get_state()
        foreign = vehicle.fmu.serializeFMUstate(vstate)
        vehicle.free_state(vstate)
    finally:
        vehicle.close()
    cases = {
        "truncated": (blob[:-9], "header describes"),
        "tampered": (bytes(tampered), "checksum"),
        "foreign": (foreign, "another FMU"),
        "pickle": (pickle.dumps(_Exploit(marker)), "not a uvmms FMU state"),
        "empty header": (b"UVMMSST", "shorter than"),
    }
    for what, (data, reason) in cases.items():
        log = _refused(fmu, data)
        errors = [m for m in log if m.startswith("[ERROR]")]
        assert errors and "fmi2DeSerializeFMUstate" in errors[-1], (what, log)
        assert reason in errors[-1], (what, log)
        assert not [m for m in log if m.startswith("[FATAL]")], (what, log)
    assert not marker.exists()  # no pickle ran
    # the instance is intact: the saved state still restores and steps (the refusals'
    # messages read, as a master would)
    fmu.messages.clear()
    state = fmu.fmu.deSerializeFMUstate(blob)
    fmu.set_state(state)
    fmu.free_state(state)
    assert np.all(np.isfinite(_run(fmu, out, 10 * H, 2)))


def test_a_state_of_another_fmu_is_refused_by_set(arm, paper_fmus):
    """fmi2SetFMUstate with the state the vehicle FMU gave (one process, both pythonfmu):
    fmi2Error, the reason logged as an error, the arm unchanged and still stepping."""
    fmu, out, blob = arm
    vehicle = _started("vehicle", paper_fmus["vehicle"])
    try:
        vstate = vehicle.get_state()
        before = _snapshot(fmu)
        fmu.messages.clear()
        from fmpy.fmi1 import FMICallException

        with pytest.raises(FMICallException) as exc:
            fmu.fmu.fmi2SetFMUstate(fmu.fmu.component, vstate)
        assert exc.value.status == FMI2_ERROR, exc.value
        assert any("not taken from this FMU" in m for m in fmu.messages if m.startswith("[ERROR]")), fmu.messages
        assert _snapshot(fmu) == before
        vehicle.free_state(vstate)
    finally:
        vehicle.close()
    fmu.messages.clear()  # read, as a master would
    assert np.all(np.isfinite(_run(fmu, out, 10 * H, 2)))


@pytest.mark.skipif(shutil.which("gcc") is None, reason="no C compiler on this machine")
@pytest.mark.skipif(not sysconfig.get_config_var("Py_ENABLE_SHARED") or not LIBPYTHON.is_file(),
                    reason="this Python has no shared libpython")
def test_refused_buffers_in_a_c_host(arm, paper_fmus, tmp_path):
    """The same refusals seen by a native host (tests/host/state_host.c): every bad buffer
    refused by fmi2DeSerializeFMUstate with fmi2Error and the reason logged, fmi2SetFMUstate
    of the NULL it gave fmi2Error too; then its own state restores and it steps on (fmi2OK),
    exit 0, never fmi2Fatal."""
    import os
    import subprocess
    import sys
    import zipfile

    from fmpy import read_model_description

    _, _, blob = arm
    host = tmp_path / "state_host"
    subprocess.run(["gcc", "-O1", "-o", str(host), str(ROOT / "tests" / "host" / "state_host.c"), "-ldl"], check=True)
    bad = {"random": os.urandom(len(blob)), "truncated": blob[:-9], "pickle": pickle.dumps({"x": 1}),
           "tampered": blob[:40] + bytes([blob[40] ^ 1]) + blob[41:]}  # an arm state of another run
    for k, v in bad.items():
        (tmp_path / k).write_bytes(v)
    fmu = paper_fmus["arm1"]
    md = read_model_description(str(fmu))
    unz = tmp_path / "arm1"
    zipfile.ZipFile(fmu).extractall(unz)
    so = unz / "binaries" / "linux64" / f"{md.coSimulation.modelIdentifier}.so"
    env = dict(os.environ, PYTHONHOME=sys.base_prefix, PYTHONPATH=sysconfig.get_paths()["purelib"], UVMMS_NO_JIT="1")
    res = subprocess.run([str(host), str(LIBPYTHON), str(so), (unz / "resources").as_uri(), md.guid, repr(H),
                          *[str(tmp_path / k) for k in bad]], capture_output=True, text=True, env=env, timeout=300,
                         cwd=tmp_path)
    assert res.returncode == 0, res.stdout + res.stderr
    lines = res.stdout.splitlines()
    want = [line for k in bad for line in (f"deserialize {tmp_path / k} {FMI2_ERROR}", f"set {tmp_path / k} {FMI2_ERROR}")]
    assert lines == want + ["restore 0", "step 0"], res.stdout + res.stderr
    assert res.stderr.count("fmi2DeSerializeFMUstate: ") >= len(bad), res.stderr
    assert "status 4]" not in res.stderr, res.stderr


def test_refusals_repeated_then_the_process_exits_normally(paper_fmus):
    """Two host processes, each refusing 40 buffers and states (fmi2Error every time),
    restoring its own state and stepping on, exit 0. With the binary edited as before
    (fmi2Error, but handle_py_exception still dropping the instance's references) every
    such process crashed (rc 139, 12 of 12 measured); with the edit, 0 of 50."""
    import subprocess
    import sys

    script = ROOT / "tests" / "host" / "refuse_states.py"
    for _ in range(2):
        res = subprocess.run([sys.executable, str(script), str(paper_fmus["arm1"]), str(paper_fmus["vehicle"]), "10"],
                             capture_output=True, text=True, timeout=300, cwd=ROOT)
        assert res.returncode == 0 and res.stdout.split() == ["ok", "0"], (res.returncode, res.stdout, res.stderr[-2000:])


def test_no_pickle_on_the_state_path():
    for rel in ("fmus/common/slave.py", "fmus/common/fmu_state.py"):
        tree = ast.parse((ROOT / rel).read_text())
        names = {a.name for n in ast.walk(tree) if isinstance(n, (ast.Import, ast.ImportFrom)) for a in n.names}
        mods = {n.module for n in ast.walk(tree) if isinstance(n, ast.ImportFrom)}
        assert "pickle" not in names | mods, rel


def test_nested_unit_state_packs_to_float64_and_back_exactly():
    """A unit's own nested state (the navigation unit's: generator states with 128-bit
    integers, per-sensor queues, the filter's history) as one float64 array and back: the
    same values and types bit for bit (a NaN's payload and -0.0 included); every malformed
    buffer is StateRejected, never anything built but the listed types."""
    from collections import deque

    from fmus.common import fmu_state as fs

    nan = np.frombuffer(np.array([0x7FF8000000000123], dtype="<u8").tobytes(), dtype="<f8")
    tree = {"rng": {"bit_generator": "PCG64", "state": {"state": 2 ** 127 + 12345, "inc": -(2 ** 100)}},
            "queue": deque([(3, np.array([1.5, -0.0])), (4, np.arange(6, dtype=np.int64).reshape(2, 3))]),
            "flags": [True, False, None], "x": -0.0, "nan": nan, "mask": np.array([True, False]), "k": 0,
            "name": "dvl\u00e9", "empty": {}, "none_list": []}
    packed = fs.pack_tree(tree)
    assert packed.dtype == np.dtype("<f8") and packed.ndim == 1
    back = fs.unpack_tree(packed)
    assert back["rng"] == tree["rng"] and back["flags"] == [True, False, None] and back["k"] == 0
    assert back["name"] == "dvl\u00e9" and back["empty"] == {} and back["none_list"] == []
    assert math.copysign(1.0, back["x"]) == -1.0
    assert back["nan"].tobytes() == nan.tobytes() and back["mask"].dtype == bool
    (k0, y0), (k1, y1) = back["queue"]
    assert (k0, k1) == (3, 4) and y0.tobytes() == tree["queue"][0][1].tobytes() and y1.dtype == np.int64
    assert y1.shape == (2, 3) and np.array_equal(y1, np.arange(6).reshape(2, 3))
    assert fs.pack_tree(back).tobytes() == packed.tobytes()  # packing the read-back value gives the same bytes
    raw = packed.tobytes()
    bad = {"truncated": raw[:-16], "long": raw[:8] + b"\xff" * 8 + raw[16:], "tag": raw[:8] + b"Z" + raw[9:],
           "short": b"\x01"}
    for what, data in bad.items():
        data += b"\0" * (-len(data) % 8)
        with pytest.raises(fs.StateRejected):
            fs.unpack_tree(np.frombuffer(data, dtype="<f8"))
    for thing in (object(), {1: 2}, np.array(["a"])):
        with pytest.raises(ValueError):
            fs.pack_tree(thing)
