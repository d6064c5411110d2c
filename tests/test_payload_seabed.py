"""Issue 24: a payload resting on the seabed before its pick-up. The free payload gets
the seabed's compliant contact (``uvmms_environment.contact`` on spheres at its shape's
corners, ``payload_contact``), in the FMU and the monolithic reference alike (both run
``PayloadUnit`` with the same contact), its contact force recorded."""
import dataclasses

import numpy as np
import pytest

from tests.conftest import ROOT
from uvmms_control import load_scenario

WORKCLASS = ROOT / "scenarios" / "workclass_pickup.yaml"
K, C = 1.0e4, 100.0  # N/m, N s/m per sphere: a held contact needs k h < 2 c (docs/environment.md)
T1, T_END = 0.02, 0.04


def _net_weight(sc) -> float:
    b = sc.payload.body
    env = sc.model.spec.environment
    return (b.mass - env.fluid_density * b.volume) * env.gravity


def _scenario(tmp_path, z_bed_offset: float, lift: float = 0.0):
    """workclass_pickup with its box free (level, at the jaw's start position, ``lift`` m
    higher) and a flat seabed under it whose bottom corners sit ``z_bed_offset`` m into it."""
    import yaml

    d = yaml.safe_load(WORKCLASS.read_text())
    d["system"] = str(ROOT / "systems" / "workclass_two_arms.yaml")
    sc0 = load_scenario(WORKCLASS)
    p0 = sc0.payload.free_start(sc0.model, sc0.x0())[:3]
    d["payload"].pop("fixture", None)
    d["payload"].pop("release_time", None)
    d["payload"]["pickup"]["at"] = T1
    d["payload"]["initial_state"] = {"position": [float(p0[0]), float(p0[1]), float(p0[2] - lift)], "rpy": [0, 0, 0]}
    d["seabed"] = {"depth": float(p0[2] + 0.05 - z_bed_offset),
                   "contact": {"stiffness": K, "damping": C, "friction": 0.5, "slip_velocity": 0.01}}
    d["stop_time"] = T_END
    d["record"] = {"interval": d["step_size"]}
    path = tmp_path / "seabed_pickup.yaml"
    path.write_text(yaml.safe_dump(d))
    return load_scenario(path)


def test_payload_comes_to_rest_at_the_static_penetration(tmp_path):
    """Dropped 1 cm above a flat seabed, the box settles on its 4 lower corners at the
    static penetration delta = (m - rho V) g / (4 k) within 0.5 s (1e-9 m; measured
    2.5e-17 m, 2.5e-15 m/s: the held contact is damped, k h < 2 c), at rest (1e-6 m/s),
    the recorded normal force its net weight (1e-6 relative)."""
    from uvmms_environment.payload_contact import PayloadContact
    from uvmms_physics.payload import PayloadUnit

    sc = _scenario(tmp_path, 0.0, lift=0.01)
    pc = PayloadContact.for_scenario(sc)
    x0 = sc.payload.free_start(sc.model, sc.x0())
    u = PayloadUnit(sc.model.spec, sc.payload.body, carried=False, x0=x0, n_substeps=2, contact=pc)
    for _ in range(250):
        u.step(sc.step_size)
    delta = _net_weight(sc) / (4 * K)
    z_bottom = u.x[2] + 0.05
    assert z_bottom - sc.seabed.seabed.depth == pytest.approx(delta, abs=1e-9)
    assert np.max(np.abs(u.x[7:13])) < 1e-6
    pc(u.x)
    assert pc.normal == pytest.approx(_net_weight(sc), rel=1e-6)
    np.testing.assert_allclose(pc.force, [0, 0, -_net_weight(sc)], rtol=1e-6, atol=1e-6)


@pytest.fixture(scope="module")
def on_bed(tmp_path_factory):
    from uvmms_control.payload_reference import run_monolithic_payload
    from uvmms_cosim.scenario_run import monolithic_columns, run_scenario_cosim

    sc = _scenario(tmp_path_factory.mktemp("seabed"), 0.0)
    delta = _net_weight(sc) / (4 * K)
    sc = dataclasses.replace(sc, seabed=dataclasses.replace(sc.seabed, seabed=dataclasses.replace(
                                 sc.seabed.seabed, depth=sc.seabed.seabed.depth - delta)))
    res, states, ev = run_monolithic_payload(sc, with_events=True)
    return sc, run_scenario_cosim(sc), monolithic_columns(sc, res), states, ev, res


@pytest.mark.integration
def test_payload_on_the_seabed_is_picked_up(on_bed):
    """The box at rest at its static penetration: through the FMUs its recorded contact
    force is its net weight until the pick-up (1e-6 relative) and zero once carried; it
    is picked up at t1; FMUs and monolithic agree on the joints (1e-6 rad), the vehicle
    (1e-7 m) and the box's path (1e-7 m)."""
    from uvmms_cosim.scenario_run import compare

    from uvmms_control.payload_reference import payload_record

    sc, co, mono, states, ev, res = on_bed
    t = co.data[:, 0]
    fn = co.column("payload.fn_c")
    Fz = co.column("payload.F_c_3")
    before, after = t < T1 - 1e-9, t > T1 + 1e-9
    np.testing.assert_allclose(fn[before], _net_weight(sc), rtol=1e-6)
    np.testing.assert_allclose(Fz[before], -_net_weight(sc), rtol=1e-6)
    assert np.all(fn[after] == 0.0)
    assert [e["event"] for e in co.info["events"]] == ["pick-up"] == [e["event"] for e in ev]
    names, _, cols = payload_record(sc, res, states)  # the monolithic record, as the uvmms run writes it
    np.testing.assert_allclose(cols[:, names.index("payload.fn_c")], fn, rtol=1e-6, atol=1e-9)
    err = compare(sc, co, mono)
    P = np.column_stack([co.column(f"payload.p_{i}") for i in (1, 2, 3)])
    e_pl = float(np.max(np.abs(P - states[:, :3])))
    print(err, e_pl)
    assert err["joints_rad"] < 1e-6 and err["position_m"] < 1e-7 and e_pl < 1e-7
