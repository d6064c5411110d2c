"""Ports: the variable groups the adapters declare as ports (kind, frame, unit, size) are
carried in the modelDescription (VendorAnnotations) and read back; the wiring connects
port to port and refuses, in one line naming both ports, a connection whose kinds,
frames, sizes, units or causalities differ.

The modelDescriptions are the ones the build writes (``fmus.build.model_description``:
the adapter instantiated as pythonfmu's builder does, then the build's completion), each
stored alone in a zip as an FMU file's modelDescription.xml, which is all a port reader
opens; no FMU is built, so these run in about a second.
"""
import dataclasses
import zipfile

import pytest

from fmus.build import model_description, plant_units, refined_units
from orchestrator.ports import PortBoard, PortMismatch, check, fmu_ports, parse_ports
from tests.conftest import ROOT
from uvmms_cosim.wiring import current_connections, hang, plant_connections, vehicle_controller_connections

PAPER = ROOT / "systems" / "paper_uvmms.yaml"


def _fmu(u, folder):
    """A file holding the modelDescription.xml the build writes for u (what the readers open)."""
    p = folder / f"{u.name}.fmu"
    with zipfile.ZipFile(p, "w") as z:
        z.writestr("modelDescription.xml", model_description(u))
    return p


@pytest.fixture(scope="module")
def board(tmp_path_factory):
    """The paper system's vehicle and arms, the refined approach's links of arm1, a current
    unit, scenario 6.5's controller units and references, and a vehicle controller with two
    thrusters fewer than the vehicle has."""
    from uvmms_control import load_scenario
    from uvmms_cosim.scenario_run import controller_units

    folder = tmp_path_factory.mktemp("ports")
    sc = load_scenario(ROOT / "scenarios" / "paper_6_5.yaml")
    units = plant_units(PAPER) + [u for u in refined_units(PAPER) if u.name.startswith("arm1_link")]
    ctrl = {u.name: u for u in controller_units(sc)}
    vc = ctrl["vehicle_controller"]
    d = dict(vc.defaults, thruster_matrix=[row[:-2] for row in vc.defaults["thruster_matrix"]],
             thrust_min=vc.defaults["thrust_min"][:-2], thrust_max=vc.defaults["thrust_max"][:-2])
    units += [*ctrl.values(), dataclasses.replace(vc, name="small_controller", defaults=d)]
    from fmus.build import UnitSpec
    units.append(UnitSpec("current", "current", {"current": {"type": "constant", "velocity": [0.1, 0, 0]},
                                                 "step_size": 0.01}))
    return PortBoard({u.name: _fmu(u, folder) for u in units}), {u.name: u for u in units}


def test_every_declared_port_is_its_table_group(board):
    """Each unit's annotation lists exactly its table's ports, with the group's variables
    in order, its units element by element, and its causality."""
    b, units = board
    from fmus.build import slave_type
    for name, u in units.items():
        tab = slave_type(u).table(u.defaults)
        ports = b.ports(name)
        assert set(ports) == set(tab.ports), name
        for g, decl in tab.ports.items():
            vs = tab.reals()[tab.groups[g]]
            p = ports[g]
            assert p.variables == tuple(v.name for v in vs)
            assert p.units == tuple(v.unit for v in vs)
            assert (p.kind, p.frame, p.causality) == (decl.kind, decl.frame, vs[0].causality)


def test_plant_ports_kinds_and_frames(board):
    b, _ = board
    v, a = b.ports("vehicle"), b.ports("arm1")
    assert (v["vA1"].kind, v["vA1"].frame, v["vA1"].size) == ("twist", "attachment", 6)
    assert (v["nu"].kind, v["nu"].frame) == ("twist", "body")
    assert (v["Ma1"].kind, v["Ma1"].size) == ("articulated_inertia", 21)
    assert (a["Ma"].kind, a["b"].kind, a["QA"].kind, a["QA"].size) == ("articulated_inertia", "wrench", "attitude", 4)
    assert (v["v_f"].frame, b.ports("current")["v_f"].frame) == ("world", "world")


def test_connections_are_the_ports_serialisation_in_order(board):
    """vehicle port 1 -> arm1 expands to the scalar names the FMUs have always had
    (vA_1_i -> vA_i, ..., Ma_ij -> Ma_1_ij, b_i -> b_1_i), in element order."""
    b, _ = board
    cons = [(c.src, c.src_var, c.dst, c.dst_var) for c in plant_connections(b, "vehicle", ["arm1"])]
    sym6 = [f"{i}{j}" for i in range(1, 7) for j in range(i, 7)]
    want = [("vehicle", f"{o}_1_{i}", "arm1", f"{o}_{i}") for o, n in (("vA", 6), ("aA", 6), ("QA", 4), ("pA", 3))
            for i in range(1, n + 1)]
    want += [("arm1", f"Ma_{ij}", "vehicle", f"Ma_1_{ij}") for ij in sym6]
    want += [("arm1", f"b_{i}", "vehicle", f"b_1_{i}") for i in range(1, 7)]
    assert cons == want
    wrench = plant_connections(b, "vehicle", ["arm1"], coupling="wrench")
    assert [(c.src_var, c.dst_var) for c in wrench[-6:]] == [(f"w_{i}", f"w_1_{i}") for i in range(1, 7)]
    link = hang(b, "arm1_link1", "C1", "arm1_link2")
    assert (link[0].src_var, link[0].dst_var, link[-1].src_var, link[-1].dst_var) == ("vC_1_1", "vA_1", "b_6", "bC_1_6")
    cur = current_connections(b, "current", ["vehicle"])
    assert [(c.src_var, c.dst_var) for c in cur] == [(f"{v}_{i}", f"{v}_{i}") for v in ("v_f", "a_f") for i in (1, 2, 3)]
    from uvmms_control import signal_names as sn
    from uvmms_cosim.scenario_run import DOFS

    vc = vehicle_controller_connections(b)
    assert [(c.src, c.src_var, c.dst_var) for c in vc[:6]] == [("references", sn.vehicle_reference(d),
                                                               sn.vehicle_reference(d)) for d in DOFS]
    assert [(c.src, c.dst, c.dst_var) for c in vc[-2:]] == [("vehicle_controller", "vehicle", "u_7"),
                                                           ("vehicle_controller", "vehicle", "u_8")]


def _one_line(exc, *names):
    msg = str(exc.value)
    assert "\n" not in msg
    for n in names:
        assert n in msg, (n, msg)
    return msg


def test_kind_mismatch_names_both_ports(board):
    b, _ = board
    with pytest.raises(PortMismatch) as e:
        b.connect("vehicle", "aA1", "arm1", "vA")
    msg = _one_line(e, "vehicle.aA1", "arm1.vA")
    assert "kinds differ (spatial_acceleration vs twist)" in msg


def test_frame_mismatch_names_both_ports(board):
    """The vehicle's body twist (at O_0, vehicle axes) is not the twist of the arm's base."""
    b, _ = board
    with pytest.raises(PortMismatch) as e:
        b.connect("vehicle", "nu", "arm1", "vA")
    msg = _one_line(e, "vehicle.nu (twist, body, 6)", "arm1.vA (twist, attachment, 6)")
    assert "frames differ (body vs attachment)" in msg


def test_size_mismatch_names_both_ports(board):
    """A controller allocating over 6 thrusters cannot drive the paper vehicle's 8."""
    b, _ = board
    n = b.ports("vehicle")["u"].size
    with pytest.raises(PortMismatch) as e:
        b.connect("small_controller", "u", "vehicle", "u")
    msg = _one_line(e, "small_controller.u", "vehicle.u")
    assert f"sizes differ ({n - 2} vs {n})" in msg
    assert len(b.connect("vehicle_controller", "u", "vehicle", "u")) == n  # the matching one connects


def test_causality_and_unknown_port(board):
    b, _ = board
    with pytest.raises(PortMismatch) as e:
        b.connect("arm1", "vA", "arm2", "vA")
    assert "expected an output to an input, got input to input" in _one_line(e, "arm1.vA", "arm2.vA")
    with pytest.raises(PortMismatch) as e:
        b.connect("vehicle", "vA9", "arm1", "vA")
    _one_line(e, "'vehicle'", "'vA9'")


def test_unit_mismatch():
    """Same kind, frame and size but another unit (a revolute joint's effort into a
    prismatic joint's): refused, naming the element."""
    from orchestrator.ports import Port

    src = Port("tau", "output", "joint_effort", "none", ("N.m", "N.m"), ("tau_1", "tau_2"))
    dst = Port("tau", "input", "joint_effort", "none", ("N.m", "N"), ("tau_1", "tau_2"))
    with pytest.raises(PortMismatch, match=r"^cannot connect c\.tau .* to arm\.tau .*: units of element 2 differ "
                                           r"\(N\.m vs N\)$"):
        check("c", src, "arm", dst)


def test_unit_without_ports_takes_its_peers_serialisation(tmp_path, board):
    """A user's FMU that declares no ports is wired by the scalar names of its peer's port
    of the same name; other port names are refused in one line."""
    b, units = board
    plain = tmp_path / "user.fmu"
    with zipfile.ZipFile(plain, "w") as z:  # a modelDescription without the annotation
        xml = model_description(units["vehicle_controller"]).decode()
        i, j = xml.index("<VendorAnnotations>"), xml.index("</VendorAnnotations>") + len("</VendorAnnotations>")
        z.writestr("modelDescription.xml", xml[:i] + xml[j:])
    assert fmu_ports(plain) == {}
    pb = PortBoard({"vehicle": b.path("vehicle"), "user": plain})
    cons = pb.connect("vehicle", "nu", "user", "nu")
    assert [(c.src_var, c.dst_var) for c in cons] == [(f"nu_{i}", f"nu_{i}") for i in range(1, 7)]
    with pytest.raises(PortMismatch) as e:
        pb.connect("user", "thrust", "vehicle", "u")
    _one_line(e, "user.thrust", "vehicle.u", "not declared")


def test_unit_without_ports_has_those_of_the_unit_it_replaces(tmp_path, board):
    """A user's payload FMU without port annotations is wired (and checked) by the ports of
    our payload unit, whose names differ from its peer's (the carrier's vC1 -> its vA)."""
    from uvmms_cosim.wiring import table_ports
    from fmus.build import UnitSpec

    b, units = board
    plain = tmp_path / "user.fmu"
    with zipfile.ZipFile(plain, "w") as z:
        z.writestr("modelDescription.xml", "<fmiModelDescription/>")
    ours = UnitSpec("payload", "payload", {"environment": units["arm1"].defaults["environment"],
                                           "body": {"mass": 1.0, "inertia": [1e-3, 1e-3, 1e-3],
                                                    "center_of_gravity": [0, 0, 0], "volume": 0.0},
                                           "release_time": 1e30})
    pb = PortBoard({"arm1_link2": b.path("arm1_link2"), "payload": plain}, {"payload": table_ports(ours)})
    cons = hang(pb, "arm1_link2", "C1", "payload")
    assert (cons[0].src_var, cons[0].dst_var, cons[-1].src_var, cons[-1].dst_var) == ("vC_1_1", "vA_1", "b_6",
                                                                                       "bC_1_6")
    with pytest.raises(PortMismatch) as e:
        pb.connect("payload", "b", "arm1_link2", "MaC1")
    _one_line(e, "payload.b (wrench, attachment, 6)", "arm1_link2.MaC1", "kinds differ")


def test_malformed_annotation_is_refused():
    xml = ('<fmiModelDescription><VendorAnnotations><Tool name="uvmms"><Ports format="uvmms-ports/1">'
           '<Port name="p" causality="output" kind="position" frame="body" size="3" unit="m" variables="p_1 p_2"/>'
           '</Ports></Tool></VendorAnnotations></fmiModelDescription>')
    with pytest.raises(ValueError, match=r"x\.xml: port 'p': expected kind, frame, size = the number of variables"):
        parse_ports(xml, "x.xml")


def test_table_refuses_an_unknown_kind_or_frame():
    from fmus.common.variables import Table

    t = Table()
    with pytest.raises(ValueError, match="port kind 'speed'"):
        t.add("v", ["v_1"], "output", "m/s", "v", kind="speed", frame="world")
    with pytest.raises(ValueError, match="port frame 'earth'"):
        t.add("w", ["w_1"], "output", "m/s", "w", kind="linear_velocity", frame="earth")
    with pytest.raises(ValueError, match="needs both a kind and a frame"):
        t.add("x", ["x_1"], "output", "m", "x", kind="position")


@pytest.mark.integration
def test_ssd_connectors_carry_the_ports(tmp_path):
    """The SSP export of scenario 6.5: every connector of a port carries its port's name,
    kind, frame, size and element index; the SSD stays valid SSP 1.0 (fmpy's schema), and
    our reader takes the package back."""
    from lxml import etree
    from fmpy.ssp.ssd import validate_tree

    from orchestrator.ssp import connector_ports, read_ssp
    from uvmms_control import load_scenario
    from uvmms_cosim.scenario_run import export_scenario_ssp, scenario_system

    sc = load_scenario(ROOT / "scenarios" / "paper_6_5.yaml")
    path = export_scenario_ssp(sc, tmp_path / "p.ssp", osp_config=False)
    with zipfile.ZipFile(path) as z:
        ssd = z.read("SystemStructure.ssd")
    validate_tree(etree.fromstring(ssd), "SystemStructureDescription.xsd")
    ann = connector_ports(ssd)
    assert ann[("vehicle", "vA_1_4")] == {"name": "vA1", "kind": "twist", "frame": "attachment", "size": "6",
                                          "index": "4"}
    assert ann[("arm1", "Ma_12")]["kind"] == "articulated_inertia" and ann[("arm1", "Ma_12")]["index"] == "2"
    ss = scenario_system(sc)
    for c in ss.system.connections:  # both ends of every plant connection are port elements, same index
        a, b = ann.get((c.src, c.src_var)), ann.get((c.dst, c.dst_var))
        if a is not None and b is not None:
            assert (a["kind"], a["frame"], a["size"], a["index"]) == (b["kind"], b["frame"], b["size"], b["index"]), c
    assert len(read_ssp(path)[0].connections) == len(ss.system.connections)


def test_the_uniform_current_feeds_every_body_of_every_plant(board):
    """``body_flow_ports``: the vehicle's own body (v_f, a_f, p_b) and every link l of an
    arm (v_f<l>, a_f<l>, p_b<l>); the current unit's v_f_i, a_f_i go to each of them."""
    from uvmms_cosim.flow_wiring import body_flow_ports

    b, _ = board
    veh, arm = body_flow_ports(b, "vehicle"), body_flow_ports(b, "arm1")
    assert [(p.link, p.v_f, p.a_f, p.p_b) for p in veh] == [(0, "v_f", "a_f", "p_b")]
    L = b.ports("arm1")["tau"].size  # links of arm1
    assert [(p.link, p.v_f, p.a_f, p.p_b) for p in arm] == [(l, f"v_f{l}", f"a_f{l}", f"p_b{l}") for l in range(1, L + 1)]
    for p in arm:
        assert (b.port("arm1", p.p_b).kind, b.port("arm1", p.p_b).frame) == ("position", "body")
        assert (b.port("arm1", p.v_f).kind, b.port("arm1", p.a_f).frame) == ("linear_velocity", "world")
    cons = current_connections(b, "current", ["arm1"])
    assert [(c.src_var, c.dst_var) for c in cons] == [(f"{v}_{i}", f"{v}_{l}_{i}") for l in range(1, L + 1)
                                                      for v in ("v_f", "a_f") for i in (1, 2, 3)]
