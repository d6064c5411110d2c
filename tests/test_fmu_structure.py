"""FMUs per structure, numbers as parameters (issue 21 item 5).

An FMU's identity (``UnitSpec.digest``) is the structure it implements, not its numbers:
a Monte Carlo over the vehicle's mass and added mass builds each FMU once and leaves the
cache about as it was; the FMU of a structure with another system's numbers set as start
values runs exactly as an FMU freshly built with those numbers."""
from __future__ import annotations

import copy
import os
from pathlib import Path

import numpy as np
import pytest
import yaml

from fmus import build as fb
from fmus.build import UnitSpec, plant_units
from uvmms_physics.system_file import parse_system

ROOT = Path(__file__).resolve().parents[1]
BLUEROV2 = ROOT / "systems" / "bluerov2_heavy.yaml"
PAPER = ROOT / "systems" / "paper_uvmms.yaml"
SCENARIO = ROOT / "scenarios" / "bluerov2_station_keeping.yaml"  # the smallest system: vehicle and one arm
ADDED_MASS = ("X_udot", "Y_vdot", "Z_wdot", "K_pdot", "M_qdot", "N_rdot")


def _system(path=BLUEROV2) -> dict:
    return yaml.safe_load(Path(path).read_text())


def _spec(d: dict):
    return parse_system(d, "test system")


def _changed_numbers(d: dict) -> dict:
    """Another BlueROV2: other masses, added mass, damping, arm link, DH and initial data."""
    d = copy.deepcopy(d)
    body = d["vehicle"]["body"]
    body["mass"] *= 1.03
    for k in ADDED_MASS:
        body["hydrodynamics"]["added_mass"][k] *= 0.85
    body["hydrodynamics"]["linear_damping"]["X_u"] *= 1.2
    body["inertia"] = [x * 1.1 for x in body["inertia"]]
    arm = d["manipulators"][0]
    arm["joints"][1]["link"]["mass"] *= 1.2
    arm["joints"][1]["dh"]["a"] = arm["joints"][1]["dh"].get("a", 0.0) + 0.01
    d["environment"]["fluid_density"] = 1025.0
    return d


def _digests(units) -> dict:
    return {u.name: u.digest for u in units}


def test_identity_is_the_structure_not_the_numbers():
    """Numbers (masses, added mass, damping, link data, DH, density, gains) leave every
    unit's identity; structure (a joint's kind, an arm less, the hydrodynamic model, a
    thruster less) changes the identity of exactly the units it changes."""
    base = _system()
    ids = _digests(plant_units(_spec(base)))
    assert _digests(plant_units(_spec(_changed_numbers(base)))) == ids
    assert _digests(plant_units(_spec(base), x0={"p": [1, 2, 3]})) == ids  # the initial state is a parameter

    prismatic = copy.deepcopy(base)
    prismatic["manipulators"][0]["joints"][0]["type"] = "prismatic"
    got = _digests(plant_units(_spec(prismatic)))
    arm = base["manipulators"][0]["name"]
    assert got[arm] != ids[arm] and got["vehicle"] == ids["vehicle"]

    no_arm = copy.deepcopy(base)
    no_arm["manipulators"] = []
    assert _digests(plant_units(_spec(no_arm)))["vehicle"] != ids["vehicle"]  # one port less

    paper_hydro = copy.deepcopy(base)  # the paper's added inertia and damping instead of Fossen's
    del paper_hydro["vehicle"]["body"]["hydrodynamics"]
    paper_hydro["accept_warnings"] = ["*"]
    got = _digests(plant_units(_spec(paper_hydro)))
    assert got["vehicle"] != ids["vehicle"] and got[arm] == ids[arm]

    # a controller: gains are parameters; the thruster count is structure
    T = np.eye(6)[:, :4]
    vc = {"thruster_matrix": T.tolist(), "kp": [1.0] * 6, "kd": [2.0] * 6, "dof_mask": [True] * 6, "mode": "full",
          "allocation": "pseudo-inverse", "thrust_min": [-1.0] * 4, "thrust_max": [1.0] * 4}
    u = UnitSpec("vehicle_controller", "vehicle_controller", vc)
    assert UnitSpec(u.kind, u.name, {**vc, "kp": [5.0] * 6, "thrust_max": [3.0] * 4}).digest == u.digest
    assert UnitSpec(u.kind, u.name, {**vc, "thruster_matrix": np.eye(6)[:, :3].tolist(), "thrust_min": [-1.0] * 3,
                                     "thrust_max": [1.0] * 3}).digest != u.digest
    # a current: its velocities and process numbers are parameters; its kind is structure
    gm = {"type": "gauss_markov", "mean": [0.1, 0.0, 0.0], "std": [0.02, 0.02, 0.01], "mu": [0.05] * 3, "seed": 3,
          "initial": "mean"}
    cur = UnitSpec("current", "current", {"current": gm, "step_size": 0.01})
    assert UnitSpec("current", "current", {"current": {**gm, "mean": [0.3, 0.1, 0.0], "seed": 4},
                                           "step_size": 0.02}).digest == cur.digest
    assert UnitSpec("current", "current", {"current": {**gm, "initial": "stationary"},
                                           "step_size": 0.01}).digest != cur.digest
    assert UnitSpec("current", "current", {"current": {"type": "constant", "velocity": [0.1, 0, 0]},
                                           "step_size": 0.01}).digest != cur.digest
    # a kind whose adapter reads numbers from its data keeps them in its identity
    from uvmms_control import load_scenario
    from uvmms_cosim.scenario_run import controller_units

    thr = next(u for u in controller_units(load_scenario(ROOT / "scenarios" / "bluerov2_t200_steps.yaml"))
               if u.kind == "thrusters")
    slower = copy.deepcopy(thr.defaults)
    slower["time_constant"][0] *= 2
    assert UnitSpec(thr.kind, thr.name, slower).digest != thr.digest


def test_start_values_are_every_number_of_the_unit():
    """start_values carries the system's numbers under the FMI names (what the master sets)."""
    d = _changed_numbers(_system())
    v = plant_units(_spec(d))[0].start_values()
    assert v["m_0"] == d["vehicle"]["body"]["mass"]
    assert v["M_A0_11"] == -d["vehicle"]["body"]["hydrodynamics"]["added_mass"]["X_udot"]  # M_A = -X_udot ...
    assert v["rho"] == 1025.0


@pytest.fixture(scope="module")
def private_cache(tmp_path_factory):
    """A cache of this module's own (cold): the builds and the cache's growth are this
    module's alone, whatever other tests ran before or run beside it."""
    root = tmp_path_factory.mktemp("uvmms-cache")
    with pytest.MonkeyPatch.context() as mp:
        mp.setenv("UVMMS_CACHE_DIR", str(root))
        yield root


def _size(root: Path) -> int:
    return sum(f.stat().st_size for f in root.rglob("*") if f.is_file())


@pytest.mark.slow
def test_monte_carlo_over_mass_and_added_mass_builds_each_fmu_once(private_cache):
    """100 samples of the BlueROV2 station-keeping scenario over the vehicle's mass
    (+-3 %) and its six added-mass derivatives (+-20 %, each its own factor), put in place
    by the study's resolver and run through the FMUs (one communication step each): every
    unit's FMU is built once (by the first sample), every sample runs the same FMU files,
    and the whole cache (built FMUs, unpacked FMUs, the FMUs' code) grows by less than 20 MB
    (before: one new vehicle FMU, 1.3 MB built and about as much unpacked, per sample). The
    samples' signals differ (the numbers reached the units). About 80 s from a cold cache
    (the six builds about 15 s, each sample about 0.6 s on a loaded machine)."""
    from uvmms_cosim.scenario_run import run_scenario_cosim
    from uvmms.study.resolve import apply, scenario_of

    system, scenario = _system(), yaml.safe_load(SCENARIO.read_text())
    rng = np.random.default_rng(21)
    before_builds, before_size = fb.BUILDS.copy(), _size(private_cache)
    units, finals = set(), set()
    for k in range(100):
        values = [("system.vehicle.body.mass", 13.5 * rng.uniform(0.97, 1.03))]
        values += [(f"system.vehicle.body.hydrodynamics.added_mass.{n}",
                    system["vehicle"]["body"]["hydrodynamics"]["added_mass"][n] * rng.uniform(0.8, 1.2))
                   for n in ADDED_MASS]
        sys_k, sc_k = apply(system, scenario, values)
        with scenario_of(sys_k, sc_k, SCENARIO) as sc:
            res = run_scenario_cosim(sc, stop_time=sc.start_time + sc.step_size)
        units.add(tuple(sorted(res.info["units"].items())))
        # the FMUs declare no DefaultExperiment: no note about a step other than theirs (the
        # 1 ms they declared made one at this scenario's 10 ms step)
        assert not [n for n in res.info.get("notes", []) if "DefaultExperiment" in n]
        finals.add(tuple(res.data[-1]))
        if k == 0:
            first = fb.BUILDS - before_builds
    built = fb.BUILDS - before_builds
    assert len(units) == 1, "the samples ran different FMU files"
    names = dict(next(iter(units)))
    assert sorted(built) == sorted({"vehicle", "manipulator", "references", "vehicle_controller",
                                    "joint_controller", "current"}) and set(built.values()) == {1}, built
    assert built == first, "a sample after the first built an FMU"
    assert len(names) == sum(built.values())
    growth = _size(private_cache) - before_size
    assert growth < 20 * 2 ** 20, f"the cache grew by {growth / 2 ** 20:.1f} MB"
    assert len(finals) == 100  # every sample's numbers changed its signals


def _plant_run(paths: dict, params: dict, arm: str) -> np.ndarray:
    """The vehicle and its arm alone (no controllers) for 40 steps of 10 ms from a
    non-rest state: every recorded output of both units."""
    from orchestrator.fmu_files import variables
    from orchestrator.run import run_system
    from orchestrator.system import Component, SystemStructure
    from orchestrator.ports import PortBoard
    from uvmms_cosim.wiring import plant_connections

    comps = [Component(n, str(paths[n]), params[n]) for n in ("vehicle", arm)]
    signals = [f"{n}.{v}" for n in ("vehicle", arm) for v, var in variables(paths[n]).items()
               if var.causality == "output"]
    res = run_system(SystemStructure("plant", comps, plant_connections(PortBoard({n: paths[n] for n in ("vehicle", arm)}), "vehicle", [arm])), step_size=0.01,
                     stop_time=0.4, signals=signals, algorithm="predictor-corrector")
    return res.data


def _declared(path) -> list:
    from fmpy import read_model_description

    return [(v.name, v.causality, v.variability, v.type, v.start, v.unit) for v in
            read_model_description(str(path)).modelVariables]


def test_changed_numbers_on_the_structure_fmu_equal_a_fresh_build(private_cache, tmp_path):
    """The cached FMUs of the BlueROV2's vehicle and arm (built with its numbers), given
    another system's numbers as start values, give bit for bit the signals of FMUs built
    afresh for that other system and run with their own start values, and so do per-system
    copies of the cached FMUs (``standalone_fmu``) run as they are. (The fresh FMUs are
    built under other unit names: a different identity, hence a slave module of their own,
    so the run cannot borrow the cached FMU's class in this process.)"""
    from uvmms_cosim.scenario_run import unit_start_values

    base, other = _system(), _changed_numbers(_system())
    arm = base["manipulators"][0]["name"]
    x0 = {"p": [0.0, 0.0, 0.5], "rpy": [0.05, -0.02, 0.1], "nu": [0.01, 0.0, 0.02, 0.1, 0.0, 0.05],
          "arms": {arm: {"q": [0.3, -0.2, 0.4, 0.1], "qd": [0.1, 0.0, -0.1, 0.2]}}}
    cached = {u.name: fb.cached_fmu(u) for u in plant_units(_spec(base))}
    target = {u.name: u for u in plant_units(_spec(other), x0=x0)}
    shared = _plant_run(cached, {n: unit_start_values(target[n], cached[n]) for n in cached}, arm)
    fresh_paths = {n: fb.build_fmu(UnitSpec(u.kind, f"{n}_fresh", u.defaults), tmp_path) for n, u in target.items()}
    fresh = _plant_run(fresh_paths, {n: {} for n in fresh_paths}, arm)
    assert shared.shape == fresh.shape and np.array_equal(shared, fresh)
    # a per-system copy of the cached FMUs (no build) runs as the fresh FMUs with no start
    # values set, here in the process that loaded the cached FMUs' class (the copy's start
    # values are its own); its variables are what a build for that system declares
    copies = {n: fb.standalone_fmu(target[n], cached[n], tmp_path / "copies" / f"{n}.fmu") for n in cached}
    assert np.array_equal(_plant_run(copies, {n: {} for n in copies}, arm), fresh)
    for n in copies:
        want = tmp_path / f"{n}.xml"
        want.write_bytes(fb.model_description(target[n]))
        assert _declared(copies[n]) == _declared(want), n
    # and the numbers mattered: the base system's own start values give other signals
    own = _plant_run(cached, {n: unit_start_values(UnitSpec(u.kind, u.name, u.defaults), cached[n])
                              for n, u in ((n, next(x for x in plant_units(_spec(base), x0=x0) if x.name == n))
                                           for n in cached)}, arm)
    assert not np.array_equal(own, shared)


def test_cache_is_bounded_least_recently_used_first(tmp_path, monkeypatch):
    """evict removes the least recently used entries until the cache fits its bound, never
    the entry in use nor one used within RECENT_S; the bound is read from UVMMS_FMU_CACHE_MB."""
    root = tmp_path / "fmu-build"
    now = 1.0e9
    for i, name in enumerate(("a-1", "b-2", "c-3", "d-4")):
        e = root / name
        e.mkdir(parents=True)
        (e / "x.fmu").write_bytes(b"\0" * 1000)
        os.utime(e, (now + i, now + i))
    (root / ".e-tmp-x").mkdir()  # a folder being filled: never counted or removed
    removed = fb.evict(root, bound=2500, keep=root / "a-1")
    assert [p.name for p in removed] == ["b-2", "c-3"]
    assert sorted(p.name for p in root.iterdir()) == [".e-tmp-x", "a-1", "d-4"]
    os.utime(root / "d-4")  # just used
    assert fb.evict(root, bound=0) == [root / "a-1"]
    monkeypatch.setenv("UVMMS_FMU_CACHE_MB", "0.5")
    assert fb.cache_bound() == 2 ** 19
    monkeypatch.setenv("UVMMS_FMU_CACHE_MB", "lots")
    with pytest.raises(ValueError, match="UVMMS_FMU_CACHE_MB: expected a size in megabytes"):
        fb.cache_bound()


def test_changed_current_on_the_structure_fmu_equals_a_fresh_build(private_cache, tmp_path):
    """The same for the current unit: the scenario's Gauss-Markov current FMU given another
    mean, deviation, time constant and seed, against a fresh build with those numbers."""
    from orchestrator.run import run_system
    from orchestrator.system import Component, SystemStructure
    from uvmms_control import load_scenario
    from uvmms_cosim.scenario_run import controller_units, unit_start_values

    base = next(u for u in controller_units(load_scenario(SCENARIO)) if u.kind == "current")
    cur = copy.deepcopy(base.defaults)
    cur["current"].update(mean=[0.05, -0.1, 0.02], std=[0.03, 0.01, 0.02], mu=[0.2, 0.1, 0.5], seed=99)
    other = UnitSpec(base.kind, base.name, cur)
    cached = fb.cached_fmu(base)
    fresh = fb.build_fmu(UnitSpec(base.kind, "current_fresh", cur), tmp_path)

    def run(path, params):
        sig = [f"current.{v}_{i}" for v in ("v_f", "a_f") for i in (1, 2, 3)]
        h = cur["step_size"]
        return run_system(SystemStructure("current", [Component("current", str(path), params)], []), step_size=h,
                          stop_time=50 * h, signals=sig, algorithm="jacobi").data

    shared = run(cached, unit_start_values(other, cached))
    assert np.array_equal(shared, run(fresh, {}))
    assert not np.array_equal(shared, run(cached, unit_start_values(base, cached)))
