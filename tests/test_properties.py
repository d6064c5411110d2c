"""Property-based tests (hypothesis): the system-file validator on random systems, the
serialised FMU state on random states, the exchange plan on random acyclic graphs.

Reproducible: every test runs under the ``PROPERTIES`` settings, ``derandomize=True``
(the examples are a function of the test's code, the same on every machine and every
run; no example database is written), with ``max_examples`` chosen so the file takes
about 10 s on one core of the CI machine (measured with ``--durations=0``). Hypothesis's
own cache (constants it draws from the code) goes to the system's temporary folder, not
into the source tree.
"""
from __future__ import annotations

import dataclasses
import math
import os
import struct
import tempfile
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest
import yaml
from hypothesis import HealthCheck, configuration, given, settings
from hypothesis import strategies as st

from fmus.common import fmu_state
from orchestrator.fmu import Transfer
from orchestrator.plan import ExchangePlan
from orchestrator.system import Connection
from orchestrator.unit import Capabilities
from random_systems import random_fossen, random_system
from uvmms_physics import SystemFileError
from uvmms_physics.hydro_block import block_to_dict
from uvmms_physics.system_file import parse_system, spec_to_dict

if not os.environ.get("HYPOTHESIS_STORAGE_DIRECTORY"):
    configuration.set_hypothesis_home_dir(Path(tempfile.gettempdir()) / "uvmms-hypothesis")
PROPERTIES = settings(derandomize=True, database=None, deadline=None,
                      suppress_health_check=[HealthCheck.too_slow])


# ---------------------------------------------------------------------------------------
# system files: random valid systems, and random corruptions of them

def _via_yaml(d: dict) -> dict:
    """What a file holding ``d`` reads back as (PyYAML writes floats with repr: exact;
    libyaml's emitter and parser where installed, 20 times faster than PyYAML's own)."""
    dumper, loader = getattr(yaml, "CSafeDumper", yaml.SafeDumper), getattr(yaml, "CSafeLoader", yaml.SafeLoader)
    return yaml.load(yaml.dump(d, Dumper=dumper, sort_keys=False), Loader=loader)


@st.composite
def system_dicts(draw):
    """A valid system file (as loaded from YAML) with the optional parts drawn too:
    thrusters with or without limits, joint stops, friction, armature, effort limits,
    Fossen hydrodynamics blocks, diagonal inertias, expressions, a fixed vehicle."""
    seed = draw(st.integers(0, 2**32 - 1))
    rng = np.random.default_rng(seed)
    d = random_system(rng, draw(st.integers(0, 3)), max_links=draw(st.integers(1, 4)),
                      fluid=draw(st.booleans()))
    veh = d["vehicle"]
    veh["fixed"] = draw(st.booleans())
    n_thr = draw(st.integers(0, 8))
    if n_thr:
        thr = veh["thrusters"] = {"configuration": rng.normal(size=(6, n_thr)).tolist()}
        limits = draw(st.sampled_from(["none", "scalar", "list"]))
        if limits == "scalar":
            thr.update(min_force=-float(rng.uniform(1, 50)), max_force=float(rng.uniform(1, 50)))
        elif limits == "list":
            thr.update(min_force=(-rng.uniform(1, 50, n_thr)).tolist(), max_force=rng.uniform(1, 50, n_thr).tolist())
    bodies = [veh["body"]] + [j["link"] for a in d["manipulators"] for j in a["joints"]]
    for body in bodies:
        form = draw(st.sampled_from(["paper", "fossen", "diagonal"]))
        if form == "fossen":
            for key in ("added_inertia", "linear_damping", "angular_damping"):
                del body[key]
            body["hydrodynamics"] = block_to_dict(random_fossen(rng, body["mass"], 0.1))
        elif form == "diagonal":
            body["inertia"] = rng.uniform(1.0, 1.5, 3).tolist()  # principal moments, triangle holds
    for arm in d["manipulators"]:
        for joint in arm["joints"]:
            if draw(st.booleans()):
                joint["effort_limit"] = float(rng.uniform(1, 20))
            if draw(st.booleans()):
                lo = float(rng.uniform(-3, 0))
                joint["limits"] = {"lower": lo, "upper": lo + float(rng.uniform(0.1, 3)),
                                   "stiffness": float(rng.uniform(1, 1e3)), "damping": float(rng.uniform(0, 10))}
            if draw(st.booleans()):
                joint["friction"] = {"viscous": float(rng.uniform(0, 1)), "coulomb": float(rng.uniform(0, 1)),
                                     "smoothing_velocity": float(rng.uniform(0.01, 0.1))}
            if draw(st.booleans()):
                joint["armature"] = float(rng.uniform(0, 0.1))
            if draw(st.booleans()):
                joint["dh"]["alpha"] = draw(st.sampled_from(["pi/2", "-pi/2", "pi", "-3*pi/4"]))
    if draw(st.booleans()):
        d["accept_warnings"] = ["vehicle.body.volume"]
    return d


def _same(a, b, where="spec"):
    """Exactly equal specifications: every field, every array element (bit for bit)."""
    if dataclasses.is_dataclass(a):
        assert type(a) is type(b), where
        for f in dataclasses.fields(a):
            _same(getattr(a, f.name), getattr(b, f.name), f"{where}.{f.name}")
    elif isinstance(a, np.ndarray):
        assert a.shape == b.shape and np.array_equal(a, b), (where, a, b)
    elif isinstance(a, tuple):
        assert len(a) == len(b), where
        for i, (x, y) in enumerate(zip(a, b)):
            _same(x, y, f"{where}[{i}]")
    else:
        assert a == b, (where, a, b)


@settings(PROPERTIES, max_examples=40)
@given(system_dicts())
def test_valid_system_round_trips(d):
    """parse -> spec_to_dict -> (a file) -> parse gives the same specification, exactly,
    and writing it out again gives the same file."""
    first = parse_system(_via_yaml(d), "random.yaml")
    written = spec_to_dict(first)
    second = parse_system(_via_yaml(written), "random.yaml")
    _same(first, second)
    assert _via_yaml(spec_to_dict(second)) == _via_yaml(written)


def _rotation(rng):
    Q, R = np.linalg.qr(rng.normal(size=(3, 3)))
    return Q * np.sign(np.diag(R))


def _inertia_with(rng, moments):
    R = _rotation(rng)
    M = R @ np.diag(moments) @ R.T
    return (0.5 * (M + M.T)).tolist()


# Corruptions of one field of a body: (name, function(body, rng) -> the path suffix that
# must be reported). Each is a mistake of the kind the validator exists to catch.
def _wrong_shape_vector(body, rng):
    key = str(rng.choice(["center_of_gravity", "center_of_buoyancy"]))
    body[key] = body[key][: int(rng.integers(0, 3))] if rng.random() < 0.5 else body[key] + [0.0]
    return key


def _wrong_shape_inertia(body, rng):
    body["inertia"] = [row[:2] for row in body["inertia"]] if isinstance(body["inertia"][0], list) else [1.0, 1.0]
    return "inertia"


def _negative_mass(body, rng):
    body["mass"] = -float(rng.uniform(0, 10)) if rng.random() < 0.8 else 0.0
    return "mass"


def _nan_vector(body, rng):
    i = int(rng.integers(3))
    body["center_of_gravity"][i] = math.nan
    return f"center_of_gravity[{i}]"


def _nan_inertia(body, rng):
    i, j = (int(x) for x in rng.integers(3, size=2))
    body["inertia"] = _inertia_with(rng, rng.uniform(1.0, 1.5, 3))
    body["inertia"][i][j] = math.nan
    return f"inertia[{i}][{j}]"


def _indefinite_inertia(body, rng):
    a = float(rng.uniform(0.1, 1.0))
    body["inertia"] = _inertia_with(rng, [-a * float(rng.uniform(0.01, 1.0)), a, a])
    return "inertia"


def _singular_inertia(body, rng):
    """A rod of zero thickness: principal moments (0, s, s), rotated; after rounding the
    smallest eigenvalue is anything within ~1e-16 s of 0, either sign."""
    s = float(10 ** rng.uniform(-5, 1))
    body["inertia"] = _inertia_with(rng, [0.0, s, s])
    return "inertia"


def _unknown_key(body, rng):
    key = str(rng.choice(["colour", "density", "centre_of_gravity", "Mass"]))
    body[key] = 1.0
    return key


def _negative_volume(body, rng):
    body["volume"] = -float(rng.uniform(1e-6, 1.0))
    return "volume"


CORRUPTIONS = [_wrong_shape_vector, _wrong_shape_inertia, _negative_mass, _nan_vector, _nan_inertia,
               _indefinite_inertia, _singular_inertia, _unknown_key, _negative_volume]


def _body_paths(d):
    yield "vehicle.body", d["vehicle"]["body"]
    for k, arm in enumerate(d["manipulators"]):
        for j, joint in enumerate(arm["joints"]):
            yield f"manipulators[{k}].joints[{j}].link", joint["link"]


@settings(PROPERTIES, max_examples=60)
@given(seed=st.integers(0, 2**32 - 1), picks=st.lists(st.tuples(st.integers(0, 20), st.sampled_from(CORRUPTIONS)),
                                                     min_size=1, max_size=5))
def test_every_corrupted_field_is_reported(seed, picks):
    """A valid random system with one to five fields of its bodies corrupted: exactly the
    corrupted fields are reported, each on its own line naming the file and the field."""
    rng = np.random.default_rng(seed)
    d = random_system(rng, int(rng.integers(1, 3)), max_links=3)
    bodies = list(_body_paths(d))
    expected, used = set(), set()
    for index, corrupt in picks:
        path, body = bodies[index % len(bodies)]
        if path in used:  # one corruption per body: two could hit one field
            continue
        used.add(path)
        expected.add(f"{path}.{corrupt(body, rng)}")
    with pytest.raises(SystemFileError) as info:
        parse_system(_via_yaml(d), "corrupt.yaml")
    exc = info.value
    assert {f for f, _ in exc.problems} == expected, exc.problems
    lines = str(exc).split("\n")
    assert len(lines) == len(exc.problems)
    for (fld, _), line in zip(exc.problems, lines):
        assert line.startswith(f"corrupt.yaml: {fld}: "), line


def test_singular_inertia_is_refused_whatever_the_rounding():
    """The case the property above found: a rotated (0, s, s) inertia whose smallest
    eigenvalue rounds to a tiny positive number (measured: 810 of 2,000 random rotations
    gave eig.min() > 0, up to ~1e-16 s) used to pass as positive definite."""
    rng = np.random.default_rng(3)
    for _ in range(50):
        d = random_system(np.random.default_rng(1), 1, max_links=1)
        M = _inertia_with(rng, [0.0, 2e-3, 2e-3])
        d["manipulators"][0]["joints"][0]["link"]["inertia"] = M
        with pytest.raises(SystemFileError) as info:
            parse_system(_via_yaml(d), "rod.yaml")
        [(fld, msg)] = info.value.problems
        assert fld == "manipulators[0].joints[0].link.inertia" and "positive-definite" in msg, info.value.problems


# ---------------------------------------------------------------------------------------
# serialised FMU state: fmus/common/fmu_state.py

_FLOATS = st.floats(allow_nan=True, allow_infinity=True, width=64)
_ARRAYS = st.lists(_FLOATS, max_size=40).map(lambda v: np.array(v, dtype=float))
_EXTRAS = st.one_of(st.none(), _ARRAYS, st.lists(_ARRAYS, max_size=4))


def _bits(x) -> bytes:
    return np.asarray(x, dtype="<f8").tobytes()


@settings(PROPERTIES, max_examples=150)
@given(fp=st.binary(min_size=8, max_size=8), time=_FLOATS, reals=_ARRAYS,
       ints=st.lists(st.integers(-2**63, 2**63 - 1), max_size=20), extra=_EXTRAS)
def test_fmu_state_round_trip_is_exact(fp, time, reals, ints, extra):
    """Any state (NaN and infinities included, every NaN payload kept) decodes to itself,
    bit for bit."""
    blob = fmu_state.encode(fp, time, reals, ints, extra)
    out = fmu_state.decode(blob, fp, reals.size, len(ints))
    assert struct.pack("<d", out["time"]) == struct.pack("<d", time)
    assert _bits(out["r"]) == _bits(reals) and out["ints"] == ints
    if extra is None:
        assert out["extra"] is None
    elif isinstance(extra, np.ndarray):
        assert _bits(out["extra"]) == _bits(extra)
    else:
        assert [_bits(a) for a in out["extra"]] == [_bits(a) for a in extra]


@settings(PROPERTIES, max_examples=150)
@given(reals=_ARRAYS, ints=st.lists(st.integers(-2**31, 2**31 - 1), max_size=8), extra=_EXTRAS,
       where=st.integers(0, 10**6), flip=st.integers(1, 255), cut=st.integers(-9, 9))
def test_fmu_state_altered_buffer_is_refused(reals, ints, extra, where, flip, cut):
    """Any one byte changed, or the buffer cut or extended, is refused with StateRejected
    (never another exception, never a wrong state)."""
    fp = b"\x01" * 8
    blob = fmu_state.encode(fp, 0.5, reals, ints, extra)
    bad = bytearray(blob)
    bad[where % len(bad)] ^= flip
    with pytest.raises(fmu_state.StateRejected):
        fmu_state.decode(bytes(bad), fp, reals.size, len(ints))
    if cut:
        resized = blob[:cut] if cut < 0 else blob + b"\0" * cut
        with pytest.raises(fmu_state.StateRejected):
            fmu_state.decode(resized, fp, reals.size, len(ints))


_U32 = st.integers(0, 2**32 - 1)
# a header this FMU accepts up to its sizes and descriptor (so that the later checks are
# reached), with any counts and any bytes after it; or bytes from anywhere
_HEADED = st.builds(lambda nr, ni, kind, nx, tail: (fmu_state._HEAD.pack(fmu_state.MAGIC, fmu_state.VERSION,
                                                                         b"\0" * 8, nr, ni, kind, nx) + tail, nr, ni),
                    st.integers(0, 40) | _U32, st.integers(0, 8) | _U32, st.integers(0, 3) | _U32,
                    st.integers(0, 4) | _U32, st.binary(max_size=400))


@settings(PROPERTIES, max_examples=200)
@given(case=_HEADED | st.tuples(st.binary(max_size=200), st.just(0), st.just(0)))
def test_fmu_state_any_bytes_refused_cleanly(case):
    """Bytes from anywhere either decode (only if they are a valid state of this layout)
    or raise StateRejected: no struct/numpy/memory exception escapes to the FMU binary."""
    data, n_real, n_int = case
    try:
        out = fmu_state.decode(data, b"\0" * 8, n_real, n_int)
    except fmu_state.StateRejected:
        return
    assert out["r"].size == n_real and len(out["ints"]) == n_int  # accepted: a state of this layout


# ---------------------------------------------------------------------------------------
# the exchange plan (orchestrator/master.py) on random acyclic variable graphs

class _TrivialUnit:
    """A unit without an FMU, with the interface the plan and the sweep use: each output
    is its constant plus a weighted sum of the inputs it declares it depends on
    (evaluated when read); every get and set is logged."""

    def __init__(self, name, n_in, outputs, log):
        self.name, self.log, self.can_get_set_state = name, log, True
        self.inputs = {f"u{i}": 0.0 for i in range(n_in)}
        self.outputs = outputs  # name -> (constant, [(input, weight)]) or (constant, None: every input)
        var = [SimpleNamespace(name=n, causality="input", type="Real", valueReference=i)
               for i, n in enumerate(self.inputs)]
        var += [SimpleNamespace(name=n, causality="output", type="Real", valueReference=n_in + i)
                for i, n in enumerate(outputs)]
        self.variables = {v.name: v for v in var}
        self.dependencies = {n: None if deps is None else [i for i, _ in deps] for n, (_, deps) in outputs.items()}
        self.capabilities = Capabilities(can_get_set_state=True)

    def type_of(self, name):
        return self.variables[name].type

    def transfer(self, names):
        return Transfer(list(names), np.array([self.variables[n].valueReference for n in names]), "Real")

    def value(self, out):
        c, deps = self.outputs[out]
        deps = [(i, 1.0) for i in self.inputs] if deps is None else deps
        return c + sum(w * self.inputs[i] for i, w in deps)

    def get(self, t):
        self.log.append(("get", self.name, tuple(t.names)))
        t.values[:] = [self.value(n) for n in t.names]
        return t.values

    def set(self, t):
        self.log.append(("set", self.name, tuple(t.names)))
        self.inputs.update(zip(t.names, t.values.tolist()))


@st.composite
def acyclic_systems(draw):
    """Units with inputs and outputs, every connected input fed by an output of another
    unit, and output dependencies that respect one random order of all outputs: acyclic
    between variables, though the units themselves usually form cycles (as the vehicle
    and an arm do: M_a and b up, motion down)."""
    n_units = draw(st.integers(1, 6))
    shape = [(draw(st.integers(0, 3)), draw(st.integers(1, 3))) for _ in range(n_units)]
    outs = [(u, f"y{j}") for u, (_, n_out) in enumerate(shape) for j in range(n_out)]
    order = draw(st.permutations(range(len(outs))))
    rank = {outs[i]: r for r, i in enumerate(order)}
    feed = {}  # (unit, input) -> source output
    for u, (n_in, _) in enumerate(shape):
        others = [o for o in outs if o[0] != u]
        for i in range(n_in):
            if others and draw(st.booleans()):
                feed[(u, f"u{i}")] = draw(st.sampled_from(others))
    outputs = []
    for u, (n_in, n_out) in enumerate(shape):
        per = {}
        for j in range(n_out):
            me = rank[(u, f"y{j}")]
            allowed = [f"u{i}" for i in range(n_in) if (u, f"u{i}") not in feed or rank[feed[(u, f"u{i}")]] < me]
            deps = [(i, float(draw(st.integers(-3, 3)))) for i in allowed if draw(st.booleans())]
            if len(allowed) == n_in and draw(st.integers(0, 3)) == 0:
                deps = None  # no dependencies declared: every input (as pythonfmu writes it)
            per[f"y{j}"] = (float(draw(st.integers(-5, 5))), deps)
        outputs.append(per)
    return shape, feed, outputs


def _planned(shape, feed, outputs):
    log: list = []
    units = [_TrivialUnit(f"c{u}", n_in, outputs[u], log) for u, (n_in, _) in enumerate(shape)]
    cons = [Connection(f"c{su}", sv, f"c{du}", dv) for (du, dv), (su, sv) in sorted(feed.items())]
    return ExchangePlan(units, cons), units, log  # the plan and the sweep only: no FMU is loaded


@settings(PROPERTIES, max_examples=120)
@given(acyclic_systems())
def test_one_sweep_delivers_every_value_in_dependency_order(system):
    """After one sweep every input holds its source output's value at this instant (the
    outputs evaluated on the graph directly), no loop is reported, every connected output
    is read exactly once, and never before each input it depends on was set."""
    shape, feed, outputs = system
    ex, units, log = _planned(shape, feed, outputs)
    assert ex.loops == []
    ex.sweep()

    expected: dict = {}  # output -> its value with every input consistent

    def value(u, out):
        if (u, out) not in expected:
            c, deps = outputs[u][out]
            deps = [(i, 1.0) for i in units[u].inputs] if deps is None else deps
            expected[(u, out)] = c + sum(w * (value(*feed[(u, i)]) if (u, i) in feed else 0.0) for i, w in deps)
        return expected[(u, out)]

    for (du, dv), src in feed.items():
        assert units[du].inputs[dv] == value(*src), ((du, dv), src)

    reads = [(name, v) for kind, name, vs in log if kind == "get" for v in vs]
    assert sorted(reads) == sorted({(f"c{su}", sv) for su, sv in feed.values()})
    set_at = {}
    for k, (kind, name, vs) in enumerate(log):
        for v in vs:
            if kind == "set":
                set_at[(name, v)] = k
            else:
                u = int(name[1:])
                _, deps = outputs[u][v]
                needed = units[u].inputs if deps is None else [i for i, _ in deps]
                for i in needed:
                    if (u, i) in feed:
                        assert set_at.get((name, i), math.inf) < k, f"{name}.{v} read before {name}.{i} was set"


def test_trivial_unit_graph_with_a_loop_is_reported():
    """The same plan on a graph with an algebraic loop (c0.y0 <- c0.u0 <- c1.y0 <- c1.u0 <-
    c0.y0) reports the loop instead of claiming one sweep suffices."""
    outputs = [{"y0": (1.0, [("u0", 1.0)])}, {"y0": (2.0, [("u0", 1.0)])}]
    ex, _, _ = _planned([(1, 1), (1, 1)], {(0, "u0"): (1, "y0"), (1, "u0"): (0, "y0")}, outputs)
    assert ex.loops
