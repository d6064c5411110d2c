"""A study's parameter paths and the hashes that key its runs (uvmms/study/paths.py,
resolve.py): every refused path with its exact message; the hashes from their definition
(sha256 of canonical JSON: sorted keys, no spaces), what each one covers, and the code
versions that enter the run's key."""
import hashlib
import json

import pytest

from uvmms.study import paths, resolve

DOC = {"vehicle_controller": {"kp": [1, 2, 3], "mode": "full"}, "arms": [{"name": "a"}], "n": 1}
NAME = "expected a path like 'scenario.vehicle_controller.kp[0]', got"
SPLIT = [
    ("", f"{NAME} ''"), ("  ", f"{NAME} '  '"), (None, f"{NAME} None"),
    ("vehicle.kp", "'vehicle.kp': must start with system. or scenario. (the file it changes)"),
    ("scenario", "'scenario': names the whole scenario file; expected a value inside it"),
    ("scenario.[0]", "'scenario.[0]': cannot read '[0]' (keys are separated by '.', list items are [i])"),
    ("scenario.kp[x]", "'scenario.kp[x]': cannot read 'kp[x]' (keys are separated by '.', list items are [i])"),
    ("scenario..a", "'scenario..a': cannot read '' (keys are separated by '.', list items are [i])"),
]


@pytest.mark.parametrize("path,msg", SPLIT)
def test_a_malformed_path_is_refused_with_its_reason(path, msg):
    with pytest.raises(paths.PathError) as ei:
        paths.split(path)
    assert str(ei.value) == msg


def test_paths_split_into_keys_and_list_items():
    assert paths.split(" scenario.arms[0].gains.kp[2] ") == ("scenario", ["arms", 0, "gains", "kp", 2])
    assert paths.split("system.a[1][2]") == ("system", ["a", 1, 2])
    assert paths.split("scenario.x.[3]") == ("scenario", ["x", 3])  # a list item after a key


LOOKUP = [
    (["vehicle_controller", "kd"], "'p': vehicle_controller has no key 'kd' (it has: kp, mode)"),
    (["vehicle_controller", "kp", 3], "'p': vehicle_controller.kp has 3 items, no [3]"),
    (["vehicle_controller", "mode", 0], "'p': vehicle_controller.mode is not a list"),
    (["n", "x"], "'p': n is not a mapping, so it has no key 'x'"),
    (["missing"], "'p': the file has no key 'missing' (it has: vehicle_controller, arms, n)"),
    (["arms", 0, "name", "x"], "'p': arms[0].name is not a mapping, so it has no key 'x'"),
]


@pytest.mark.parametrize("keys,msg", LOOKUP)
def test_a_path_that_names_nothing_says_which_part(keys, msg):
    with pytest.raises(paths.PathError) as ei:
        paths.get(DOC, keys, "p")
    assert str(ei.value) == msg
    with pytest.raises(paths.PathError):
        paths.put(json.loads(json.dumps(DOC)), keys, 0, "p")


def test_a_long_mapping_lists_its_first_twelve_keys_and_put_changes_one_place():
    for n, tail in ((12, "k11)"), (13, "k11, ...)")):  # twelve keys in full; a thirteenth is '...'
        with pytest.raises(paths.PathError) as ei:
            paths.get({f"k{i}": i for i in range(n)}, ["z"], "p")
        assert str(ei.value).endswith(f"has no key 'z' (it has: k0, k1, k2, k3, k4, k5, k6, k7, k8, k9, k10, {tail}")
    doc = json.loads(json.dumps(DOC))
    paths.put(doc, ["vehicle_controller", "kp", 1], 20, "p")
    paths.put(doc, ["n"], 5, "p")
    assert doc["vehicle_controller"]["kp"] == [1, 20, 3] and doc["n"] == 5 and DOC["vehicle_controller"]["kp"][1] == 2
    shared = {"gains": [1, 2]}
    system, scenario = resolve.apply({"a": 1}, {"arm1": shared, "arm2": shared}, [("scenario.arm1.gains[0]", 9)])
    assert scenario["arm1"]["gains"] == [9, 2] and scenario["arm2"]["gains"] == [1, 2]  # anchors copied apart
    assert resolve.plain({"p": __import__("pathlib").Path("/x")}) == {"p": "/x"}


def test_digest_is_sha256_of_canonical_json():
    """Stored run keys must read back across sessions: the digest is sha256 of the JSON with
    sorted keys and no spaces, whatever the keys' order in the dict."""
    a = {"b": [1, 2.5, "x"], "a": {"z": None, "y": True}}
    want = hashlib.sha256(b'{"a":{"y":true,"z":null},"b":[1,2.5,"x"]}').hexdigest()
    assert resolve.digest(a) == want == resolve.digest({"a": {"z": None, "y": True}, "b": [1, 2.5, "x"]})


def test_input_hashes_cover_what_they_name():
    """system_sha256 = digest(system), scenario_sha256 = digest(scenario without its
    'system' key: the system is hashed by content), input_sha256 = digest of both, the
    settings and the code versions."""
    system, scenario, settings = {"m": 1.0}, {"system": "/a/s.yaml", "k": [1]}, {"approach": "coarse"}
    h = resolve.input_hashes(system, scenario, settings)
    assert set(h) == {"input_sha256", "system_sha256", "scenario_sha256"}
    assert h["system_sha256"] == resolve.digest(system)
    assert h["scenario_sha256"] == resolve.digest({"k": [1]})
    assert h["input_sha256"] == resolve.digest({"system": h["system_sha256"], "scenario": h["scenario_sha256"],
                                                "settings": settings, "code": resolve.code_versions()})
    assert resolve.input_hashes(system, {**scenario, "system": "/b/other.yaml"}, settings) == h


def test_code_versions_name_the_code_and_the_libraries(monkeypatch):
    """Computed once per process (cached) from the FMU code digest, a sha1 over the host's
    sources (orchestrator/, uvmms/summary.py and the study files that decide a row's
    numbers, each with its path) and the versions of numpy, numba, fmpy and scipy; a
    library that is missing is None. Recomputed here with the cache emptied."""
    import numpy
    import scipy

    from fmus.build import PYTHONFMU_VERSION, ROOT, code_digest

    monkeypatch.setattr(resolve, "_CODE", [])
    v = resolve.code_versions()
    assert set(v) == {"fmu_code", "host_code", "pythonfmu", "numpy", "numba", "fmpy", "scipy"}
    assert v["fmu_code"] == code_digest() and v["pythonfmu"] == PYTHONFMU_VERSION
    assert v["numpy"] == numpy.__version__ and v["scipy"] == scipy.__version__
    h = hashlib.sha1()
    for f in [*sorted((ROOT / "orchestrator").rglob("*.py")), ROOT / "uvmms" / "summary.py",
              *(ROOT / "uvmms" / "study" / f for f in ("resolve.py", "runner.py", "metrics.py"))]:
        h.update(str(f.relative_to(ROOT)).encode() + f.read_bytes())
    assert v["host_code"] == h.hexdigest()
    assert resolve.code_versions() == v and resolve.code_versions() is not resolve.code_versions()  # copies
    real_import = __import__

    def no_fmpy(name, *a, **k):
        if name == "fmpy":
            raise ImportError(name)
        return real_import(name, *a, **k)

    monkeypatch.setattr(resolve, "_CODE", [])
    monkeypatch.setattr("builtins.__import__", no_fmpy)
    assert resolve.code_versions()["fmpy"] is None
