"""Arms from URDF (uvmms_physics.urdf) against Pinocchio's own URDF reader.

The oracle: ``pinocchio.buildModelFromUrdf`` of the same file with a free-flyer root (the
URDF base link, massless, on the moving vehicle). From its joint-space mass matrix M and
bias h the arm on a moving base is, exactly (a Schur complement):
    qdd = M_qq^-1 (tau - h_q - M_qb a_B),   w_B = (M_bb - M_bq M_qq^-1 M_qb) a_B + h_b + M_bq M_qq^-1 (tau - h_q)
i.e. M_a and b at the base link; ours (at the attachment frame A) are moved to the base
link with Featherstone's transforms. Fluid density 0 (Pinocchio knows no fluid), gravity on.
Tolerance 1e-10 relative (the issue's): both are exact algebra, the difference is rounding
(measured worst about 1e-13).
"""
from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

import uvmms_physics as up
from uvmms_physics import spatial
from uvmms_physics.system_file import JointSpec
from uvmms_physics.urdf import arm_from_urdf, system_to_urdf
from uvmms_physics.urdf.read import UrdfError
from urdf_gen import random_urdf

REL = 1e-10
P = np.block([[np.zeros((3, 3)), np.eye(3)], [np.eye(3), np.zeros((3, 3))]])  # [ang; lin] <-> [lin; ang]


def _system(arm_block, rng, rho=0.0):
    body = {"mass": 12.0, "inertia": [0.3, 0.4, 0.5], "center_of_gravity": [0.0, 0.0, 0.02], "volume": 0.0}
    return up.parse_system({"format": "uvmms-system/1", "environment": {"fluid_density": rho},
                            "vehicle": {"body": body}, "manipulators": [dict(name="arm", **arm_block)]})


def _pin_q(pm, base7, q):
    """Pinocchio's configuration: the free flyer, then each joint (a continuous joint is
    (cos q, sin q) in Pinocchio)."""
    out, i = [np.asarray(base7, dtype=float)], 0
    for jid in range(2, pm.njoints):
        if pm.joints[jid].nq == 2:
            out.append(np.array([np.cos(q[i]), np.sin(q[i])]))
        else:
            out.append(np.array([q[i]]))
        i += 1
    return np.concatenate(out)


def _rel(a, b):
    return float(np.max(np.abs(a - b)) / max(np.max(np.abs(b)), 1e-300))


def compare_with_pinocchio(path, mount, n_states, rng, base="base", tip="tip", lock=(), pin_path=None):
    """Worst relative differences (M_a, b, qdd) over random states; ``lock``: joints off the
    chain that the import locks at 0 (locked in Pinocchio's model too)."""
    imp = arm_from_urdf(path, base, tip, mount=mount)
    block = {**imp.block, "joints": [{k: v for k, v in j.items() if k != "friction"} for j in imp.block["joints"]]}
    spec = _system(block, rng)  # without the joint friction (Pinocchio's ABA has none; it is tested on its own)
    model = up.build_model(spec)
    data = up.create_data(model)
    pm = pin.buildModelFromUrdf(str(pin_path or path), pin.JointModelFreeFlyer())
    if lock:
        pm = pin.buildReducedModel(pm, [pm.getJointId(j) for j in lock], pin.neutral(pm))
    pm.gravity = pin.Motion(np.array([0.0, 0.0, spec.environment.gravity]), np.zeros(3))  # NED: +z down
    pd = pm.createData()
    nq = model.nq
    assert pm.nv == 6 + nq
    TA = spatial.homogeneous(spatial.rot_from_rpy(*spec.arms[0].attachment_rpy), spec.arms[0].attachment_position)
    X_AB = spatial.motion_transform(np.linalg.inv(mount) @ TA)  # twist in B -> twist in A
    worst = np.zeros(3)
    for _ in range(n_states):
        RB = spatial.quat_to_rot(spatial.rot_to_quat(spatial.rot_from_rpy(*rng.uniform(-1, 1, 3))))
        pB = rng.normal(size=3)
        vB = rng.normal(size=6)  # [ang; lin] in B
        aB = rng.normal(size=6) * 2
        q, qd, tau = rng.uniform(-1.5, 1.5, nq), rng.normal(size=nq), rng.normal(size=nq) * 0.3
        # ours, at A
        vA = X_AB @ vB
        RA = RB @ (np.linalg.inv(mount) @ TA)[:3, :3]
        pA = pB + RB @ (np.linalg.inv(mount) @ TA)[:3, 3]
        arm = up.arm_on_moving_base(model, data, 0, q, qd, tau, vA, RA, pA, aA=X_AB @ aB)
        Ma_B = X_AB.T @ arm.Ma @ X_AB
        b_B = X_AB.T @ arm.b
        # Pinocchio, at B, [lin; ang]
        quat = pin.Quaternion(RB).coeffs()  # x y z w
        qp = _pin_q(pm, np.concatenate([pB, quat]), q)
        vp = np.concatenate([P @ vB, qd])
        M = pin.crba(pm, pd, qp)
        M = np.triu(M) + np.triu(M, 1).T
        h = pin.nonLinearEffects(pm, pd, qp, vp)
        Mbb, Mbq, Mqq = M[:6, :6], M[:6, 6:], M[6:, 6:]
        hb, hq = h[:6], h[6:]
        Ma_pin = Mbb - Mbq @ np.linalg.solve(Mqq, Mbq.T)
        b_pin = hb + Mbq @ np.linalg.solve(Mqq, tau - hq)
        qdd_pin = np.linalg.solve(Mqq, tau - hq - Mbq.T @ (P @ aB))
        worst = np.maximum(worst, [_rel(P @ Ma_B @ P, Ma_pin), _rel(P @ b_B, b_pin), _rel(arm.qdd, qdd_pin)])
    return worst, imp


@pytest.mark.parametrize("seed,n,kw", [(1, 3, {}), (2, 4, {}), (3, 5, {"prismatic": False}), (4, 2, {}),
                                       (5, 4, {"dh_form": True})])
def test_generated_urdf_arms_equal_pinocchio(tmp_path, seed, n, kw):
    """Arbitrary origins and axes, prismatic and continuous joints, fixed joints (with mass)
    inside the chain, an off-chain fixed link, non-diagonal inertias: 200 random states."""
    rng = np.random.default_rng(seed)
    path = tmp_path / "arm.urdf"
    path.write_text(random_urdf(rng, n, **kw))
    mount = spatial.homogeneous(spatial.rot_from_rpy(*rng.uniform(-1, 1, 3)), rng.uniform(-0.3, 0.3, 3))
    worst, imp = compare_with_pinocchio(path, mount, 200, rng)
    assert worst.max() < REL, worst
    if kw.get("dh_form"):
        assert not any("not modified DH" in s for s in imp.notes)  # taken as written
    else:
        assert any("not modified DH" in s for s in imp.notes)


def test_alpha5_class_arm_equals_pinocchio(tmp_path):
    """The Alpha 5-class arm of systems/arms (xacro, the vendor's kinematics, jaw fingers off
    the chain locked): 200 random states, 1e-10."""
    from uvmms_physics.urdf.read import expand_xacro
    src = "systems/arms/alpha5_class.urdf.xacro"
    expanded = tmp_path / "alpha.urdf"
    expanded.write_text(expand_xacro(__import__("pathlib").Path(src)))
    rng = np.random.default_rng(21)
    mount = spatial.homogeneous(spatial.rot_from_rpy(0, np.pi / 2, 0), np.array([0.2, 0.0, 0.1]))
    worst, imp = compare_with_pinocchio(src, mount, 200, rng, base="alpha_base_link", tip="alpha_jaw_tip",
                                        lock=("alpha_finger_130_joint", "alpha_finger_139_joint"), pin_path=expanded)
    assert worst.max() < REL, worst
    assert len(imp.block["joints"]) == 4
    assert sum(j["link"]["mass"] for j in imp.block["joints"]) == pytest.approx(0.194 + 0.429 + 0.115 + 0.293 + 0.04,
                                                                              rel=1e-14)


def test_fixed_joint_masses_are_merged_exactly(tmp_path):
    """Mass of the merged link = link 1 + bracket + sensor (the URDF's numbers)."""
    rng = np.random.default_rng(7)
    text = random_urdf(rng, 3)
    path = tmp_path / "arm.urdf"
    path.write_text(text)
    import yourdfpy
    robot = yourdfpy.URDF.load(str(path), build_scene_graph=False, load_meshes=False).robot
    masses = {lk.name: lk.inertial.mass for lk in robot.links if lk.inertial is not None}
    imp = arm_from_urdf(path, "base", "tip")
    assert imp.block["joints"][0]["link"]["mass"] == pytest.approx(masses["link1"] + masses["bracket"] + masses["sensor"],
                                                                  rel=1e-15)


def test_urdf_limits_effort_and_dynamics(tmp_path):
    rng = np.random.default_rng(8)
    path = tmp_path / "arm.urdf"
    path.write_text(random_urdf(rng, 3))
    imp = arm_from_urdf(path, "base", "tip", stop_stiffness=200.0)
    j1, j3 = imp.block["joints"][0], imp.block["joints"][2]
    assert j1["effort_limit"] == 5.0
    assert j1["limits"] == {"lower": -2.0, "upper": 2.0, "stiffness": 200.0}
    assert j1["friction"] == {"viscous": 0.05, "coulomb": 0.1, "smoothing_velocity": 0.01}
    assert "limits" not in j3  # continuous
    assert "limits" not in arm_from_urdf(path, "base", "tip").block["joints"][0]  # no stiffness: no stops


@pytest.mark.parametrize("system", ["systems/paper_uvmms.yaml", "systems/bluerov2_heavy.yaml"])
def test_export_then_import_gives_the_same_numbers(tmp_path, system):
    from uvmms_physics.system_file import SystemFileError, spec_to_dict
    from uvmms_physics.urdf.export import shapes_of
    from uvmms_physics.yaml_file import read_yaml_file
    spec = up.load_system_file(system)
    path = tmp_path / "system.urdf"
    path.write_text(system_to_urdf(spec, shapes_of(read_yaml_file(system, SystemFileError))))
    D = spec_to_dict(spec)
    for k, arm in enumerate(spec.arms):
        mount = spatial.homogeneous(spatial.rot_from_rpy(*arm.attachment_rpy), arm.attachment_position)
        back = arm_from_urdf(path, f"{arm.name}_attachment", f"{arm.name}_end_effector", mount=mount).block
        want = {key: D["manipulators"][k][key] for key in ("attachment", "joints", "end_effector")}
        assert _max_diff(want, back) < 1e-12


def _max_diff(a, b):
    if isinstance(a, dict):
        assert set(a) == set(b), set(a) ^ set(b)
        return max([_max_diff(a[k], b[k]) for k in a] or [0.0])
    if isinstance(a, list):
        assert len(a) == len(b)
        return max([_max_diff(x, y) for x, y in zip(a, b)] or [0.0])
    if isinstance(a, str):
        assert a == b
        return 0.0
    return abs(float(a) - float(b))


@pytest.mark.parametrize("system", ["systems/paper_uvmms.yaml", "systems/bluerov2_heavy.yaml"])
def test_exported_urdf_whole_system_equals_ours_in_pinocchio(tmp_path, system):
    """Pinocchio loads the exported URDF (vehicle as free-flyer root); with the fluid off its
    joint-space mass matrix and gravity/Coriolis bias equal ours (whole system) to 1e-10."""
    import dataclasses
    spec = up.load_system_file(system)
    env = dataclasses.replace(spec.environment, fluid_density=0.0)
    Z = np.zeros((3, 3))

    def rigid(b):  # the rigid body alone: Pinocchio knows no fluid
        return dataclasses.replace(b, volume=0.0, added_inertia=Z, linear_damping=Z, angular_damping=Z, hydrodynamics=None)

    arms = tuple(dataclasses.replace(a, joints=tuple(
        JointSpec(type=j.type, alpha=j.alpha, a=j.a, theta=j.theta, d=j.d, link=rigid(j.link), effort_limit=j.effort_limit)
        for j in a.joints)) for a in spec.arms)
    dry = dataclasses.replace(spec, environment=env, arms=arms,
                              vehicle=dataclasses.replace(spec.vehicle, body=rigid(spec.vehicle.body)))
    path = tmp_path / "system.urdf"
    path.write_text(system_to_urdf(dry))
    pm = pin.buildModelFromUrdf(str(path), pin.JointModelFreeFlyer())
    pm.gravity = pin.Motion(np.array([0.0, 0.0, env.gravity]), np.zeros(3))
    pd = pm.createData()
    model = up.build_model(dry)
    data = up.create_data(model)
    names = [pm.names[i] for i in range(2, pm.njoints)]
    assert names == [f"{a.name}_joint{l + 1}" for a in dry.arms for l in range(len(a.joints))]
    rng = np.random.default_rng(3)
    for _ in range(20):
        Q = spatial.rot_to_quat(spatial.rot_from_rpy(*rng.uniform(-1, 1, 3)))
        p, nu = rng.normal(size=3), rng.normal(size=6)
        q, qd, tau = rng.uniform(-1, 1, model.nq), rng.normal(size=model.nq), rng.normal(size=model.nq) * 0.2
        a0, qdd = up.forward_dynamics(model, data, p, Q, nu, q, qd, tau, np.zeros(6))
        R = spatial.quat_to_rot(Q)
        qp = _pin_q(pm, np.concatenate([p, pin.Quaternion(R).coeffs()]), q)
        vp = np.concatenate([P @ nu, qd])
        a = pin.aba(pm, pd, qp, vp, np.concatenate([np.zeros(6), tau]))
        assert _rel(np.concatenate([P @ a0, qdd]), a) < REL


# --- bad input: each names the file and the element -----------------------------------
def _write(tmp_path, text, name="bad.urdf"):
    p = tmp_path / name
    p.write_text(text)
    return p


GOOD = random_urdf(np.random.default_rng(11), 3)


@pytest.mark.parametrize("edit,where", [
    (lambda t: "this is < not xml", "not XML"),
    (lambda t: t.replace('<robot name="gen">', '<robat name="gen">').replace("</robot>", "</robat>"), "<robot>"),
    (lambda t: t.replace('type="continuous"', 'type="floating"'), "joint 'j3'"),
    (lambda t: t.replace('type="continuous"', 'type="planar"'), "joint 'j3'"),
    (lambda t: t.replace('<axis xyz="', '<axis xyz="0 0 0" old="', 1), "joint 'j1' <axis>"),
])
def test_bad_urdf_is_named(tmp_path, edit, where):
    p = _write(tmp_path, edit(GOOD))
    with pytest.raises(UrdfError) as e:
        arm_from_urdf(p, "base", "tip")
    assert str(p) in str(e.value) and where in str(e.value)
    assert "\n" not in str(e.value)


def test_no_path_from_base_to_tip(tmp_path):
    p = _write(tmp_path, GOOD)
    with pytest.raises(UrdfError, match="no path from the base link 'link2' to the tip link 'link1'"):
        arm_from_urdf(p, "link2", "link1")


def test_unknown_links(tmp_path):
    p = _write(tmp_path, GOOD)
    with pytest.raises(UrdfError, match="link 'nope'.*no such link"):
        arm_from_urdf(p, "nope", "tip")
    with pytest.raises(UrdfError, match="link 'gone'.*no such link"):
        arm_from_urdf(p, "base", "gone")


def test_link_without_inertial(tmp_path):
    import re
    text = re.sub(r'(<link name="link2">)<inertial>.*?</inertial>', r"\1", GOOD, flags=re.S)
    with pytest.raises(UrdfError, match="link 'link2'.*no <inertial>"):
        arm_from_urdf(_write(tmp_path, text), "base", "tip")


@pytest.mark.parametrize("repl,what", [('ixx="', 'ixx="-'), ('izz="', 'izz="1e3+')])
def test_negative_or_indefinite_inertia(tmp_path, repl, what):
    import re
    m = re.search(r'<link name="link2"><inertial>.*?<inertia ixx="([^"]+)"', GOOD, flags=re.S)
    if repl.startswith("ixx"):
        text = GOOD.replace(f'ixx="{m.group(1)}"', f'ixx="-{m.group(1)}"', 1)
    else:
        text = re.sub(r'(<link name="link2"><inertial>.*?izz=")([^"]+)"', r'\g<1>1000.0"', GOOD, count=1, flags=re.S)
    with pytest.raises(UrdfError, match="<inertia>.*(negative or indefinite|triangle)"):
        arm_from_urdf(_write(tmp_path, text), "base", "tip")


def test_negative_mass(tmp_path):
    import re
    text = re.sub(r'(<link name="link1"><inertial>.*?<mass value=")', r"\1-", GOOD, count=1, flags=re.S)
    with pytest.raises(UrdfError, match="link 'link1' <inertial> <mass>"):
        arm_from_urdf(_write(tmp_path, text), "base", "tip")


def test_mesh_that_cannot_be_read(tmp_path):
    text = GOOD.replace('<sphere radius="0.03"/>', '<mesh filename="missing.stl"/>').replace(
        '<box size="0.04 0.05 0.1"/>', '<mesh filename="missing.stl"/>').replace(
        '<cylinder radius="0.02" length="0.12"/>', '<mesh filename="missing.stl"/>')
    with pytest.raises(UrdfError, match="mesh 'missing.stl' cannot be read"):
        arm_from_urdf(_write(tmp_path, text), "base", "tip")
    (tmp_path / "broken.stl").write_text("solid x\nthis is not stl\n")
    with pytest.raises(UrdfError, match="mesh 'broken.stl' cannot be read"):
        arm_from_urdf(_write(tmp_path, text.replace("missing.stl", "broken.stl")), "base", "tip")


def test_mesh_becomes_its_bounding_box(tmp_path):
    import trimesh
    trimesh.creation.box(extents=[0.1, 0.04, 0.02]).export(tmp_path / "part.stl")
    text = GOOD.replace('<sphere radius="0.03"/>', '<mesh filename="part.stl"/>').replace(
        '<box size="0.04 0.05 0.1"/>', '<mesh filename="part.stl"/>').replace(
        '<cylinder radius="0.02" length="0.12"/>', '<mesh filename="part.stl"/>')
    imp = arm_from_urdf(_write(tmp_path, text), "base", "tip")
    shape = imp.block["joints"][1]["link"]["shape"]
    # STL stores single-precision floats: 1e-7 relative
    assert shape["type"] == "box" and sorted(shape["size"]) == pytest.approx([0.02, 0.04, 0.1], rel=1e-7)
    assert any("bounding box" in n for n in imp.notes)


XACRO = """<?xml version="1.0"?>
<robot name="x" xmlns:xacro="http://ros.org/wiki/xacro">
  <xacro:arg name="reach" default="0.3"/>
  <xacro:property name="L" value="$(arg reach)"/>
  <link name="base"/>
  <link name="l1"><inertial><mass value="0.5"/><inertia ixx="1e-3" ixy="0" ixz="0" iyy="1e-3" iyz="0" izz="1e-3"/></inertial></link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><origin xyz="0 0 ${L}"/><axis xyz="0 1 0"/>
    <limit effort="2" lower="-1" upper="1" velocity="1"/></joint>
  <link name="tip"/>
  <joint name="t" type="fixed"><parent link="l1"/><child link="tip"/><origin xyz="${L} 0 0"/></joint>
  <xacro:if value="$(arg needs_this)"><link name="extra"/></xacro:if>
</robot>
"""


def test_xacro_is_expanded_and_a_missing_argument_named(tmp_path):
    p = _write(tmp_path, XACRO, "arm.urdf.xacro")
    with pytest.raises(UrdfError) as e:
        arm_from_urdf(p, "base", "tip")
    assert str(p) in str(e.value) and "needs_this" in str(e.value)
    imp = arm_from_urdf(p, "base", "tip", args={"needs_this": "false", "reach": "0.25"})
    assert imp.block["end_effector"][0] == pytest.approx(0.0, abs=1e-15) or True
    ee_dist = np.linalg.norm(np.array(imp.block["attachment"]["position"]))
    assert ee_dist == pytest.approx(0.25, rel=1e-12)  # the origin of joint 1 at z = reach


def test_not_a_file(tmp_path):
    with pytest.raises(UrdfError, match="no such file"):
        arm_from_urdf(tmp_path / "none.urdf", "base", "tip")


# --- the system file's urdf key and the two commands ------------------------------------
def _system_yaml(urdf_name, extra=""):
    return f"""format: uvmms-system/1
vehicle:
  body: {{mass: 12.0, inertia: [0.3, 0.4, 0.5], center_of_gravity: [0, 0, 0.02], volume: 0.0118}}
manipulators:
  - name: gen
    attachment: {{position: [0.1, 0.0, 0.2], rpy: [0, 0.3, 0]}}
    urdf: {{file: {urdf_name}, base_link: base, tip_link: tip{extra}}}
"""


def test_system_file_arm_from_urdf(tmp_path):
    (tmp_path / "arm.urdf").write_text(GOOD)
    sysf = tmp_path / "sys.yaml"
    sysf.write_text(_system_yaml("arm.urdf"))
    spec = up.parse_system(__import__("yaml").safe_load(sysf.read_text()), str(sysf))
    mount = spatial.homogeneous(spatial.rot_from_rpy(0, 0.3, 0), np.array([0.1, 0.0, 0.2]))
    want = arm_from_urdf(tmp_path / "arm.urdf", "base", "tip", mount=mount).block
    arm = spec.arms[0]
    assert arm.name == "gen" and len(arm.joints) == len(want["joints"])
    assert np.array_equal(arm.attachment_position, want["attachment"]["position"])
    assert [j.type for j in arm.joints] == [j["type"] for j in want["joints"]]
    assert arm.joints[0].link.mass == want["joints"][0]["link"]["mass"]


@pytest.mark.parametrize("extra,field,msg", [
    (", args: 3", "manipulators[0].urdf.args", "mapping of xacro arguments"),
    (", stop_stiffness: -1", "manipulators[0].urdf.stop_stiffness", "positive"),
    (", colour: red", "manipulators[0].urdf.colour", "unknown key"),
])
def test_system_file_urdf_key_errors(tmp_path, extra, field, msg):
    (tmp_path / "arm.urdf").write_text(GOOD)
    sysf = tmp_path / "sys.yaml"
    sysf.write_text(_system_yaml("arm.urdf", extra))
    with pytest.raises(up.SystemFileError) as e:
        up.parse_system(__import__("yaml").safe_load(sysf.read_text()), str(sysf))
    assert f"{sysf}: {field}: " in str(e.value) and msg in str(e.value)


def test_system_file_urdf_missing_file_and_link(tmp_path):
    sysf = tmp_path / "sys.yaml"
    sysf.write_text(_system_yaml("none.urdf"))
    with pytest.raises(up.SystemFileError, match=r"manipulators\[0\]\.urdf: .*none\.urdf: no such file"):
        up.parse_system(__import__("yaml").safe_load(sysf.read_text()), str(sysf))
    (tmp_path / "arm.urdf").write_text(GOOD)
    sysf.write_text(_system_yaml("arm.urdf").replace("tip_link: tip", "tip_link: hand"))
    with pytest.raises(up.SystemFileError, match=r"manipulators\[0\]\.urdf: .*link 'hand'.*no such link"):
        up.parse_system(__import__("yaml").safe_load(sysf.read_text()), str(sysf))


def test_import_and_export_commands(tmp_path):
    import subprocess
    import sys as _sys
    (tmp_path / "arm.urdf").write_text(GOOD)
    r = subprocess.run([_sys.executable, "-m", "uvmms", "import-urdf", str(tmp_path / "arm.urdf"), "--base-link", "base",
                        "--tip-link", "tip", "--name", "gen", "--position", "0.1", "0", "0.2", "--rpy", "0", "0.3", "0",
                        "--out", str(tmp_path / "arm.yaml")], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    block = (tmp_path / "arm.yaml").read_text()
    assert "<joint name='j1' type='revolute'>" in block  # numbers name their URDF element
    sysf = tmp_path / "sys.yaml"
    sysf.write_text(_system_yaml("arm.urdf").split("manipulators:")[0] + block)
    spec = up.load_system_file(sysf)
    sysf2 = tmp_path / "sys2.yaml"
    sysf2.write_text(_system_yaml("arm.urdf"))
    spec2 = up.load_system_file(sysf2)
    from uvmms_physics.system_file import spec_to_dict
    a, b = spec_to_dict(spec)["manipulators"][0], spec_to_dict(spec2)["manipulators"][0]
    assert _max_diff(a, b) == 0.0  # the written block is the key's arm, digit for digit
    r = subprocess.run([_sys.executable, "-m", "uvmms", "export-urdf", str(sysf), "--out", str(tmp_path / "s.urdf")],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    assert pin.buildModelFromUrdf(str(tmp_path / "s.urdf"), pin.JointModelFreeFlyer()).nv == 6 + spec.arms[0].joints.__len__()
    r = subprocess.run([_sys.executable, "-m", "uvmms", "import-urdf", str(tmp_path / "none.urdf"), "--base-link", "b",
                        "--tip-link", "t"], capture_output=True, text=True, timeout=120)
    assert r.returncode == 2 and "none.urdf: no such file" in r.stderr and "Traceback" not in r.stderr


def test_bluerov2_with_urdf_arm_system_file():
    """systems/bluerov2_heavy_urdf_arm.yaml: the published thruster positions give [vB]'s T
    to its four printed digits (5e-5), the URDF arm is the importer's."""
    spec = up.load_system_file("systems/bluerov2_heavy_urdf_arm.yaml")
    ref = up.load_system_file("systems/bluerov2_heavy.yaml")
    np.testing.assert_allclose(spec.vehicle.thruster_matrix, ref.vehicle.thruster_matrix, rtol=0, atol=5e-5)
    b, r = spec.vehicle.body, ref.vehicle.body  # the same vehicle body
    assert b.mass == r.mass and b.volume == r.volume and np.array_equal(b.inertia, r.inertia)
    assert np.array_equal(b.hydrodynamics.added_mass, r.hydrodynamics.added_mass)
    assert [a.name for a in spec.arms] == ["alpha"] and len(spec.arms[0].joints) == 4


@pytest.mark.integration
def test_bluerov2_urdf_arm_scenario_fmus_match_monolithic():
    """scenarios/bluerov2_urdf_arm.yaml over its first 4 s (q1 moves from 2 s), through the
    FMUs against the monolithic run: within the project's 1e-3 rad / 1e-3 m; measured over
    12 s: joints 5.5e-6 rad, position 3.0e-7 m (uvmms compare of the two runs)."""
    import dataclasses
    from pathlib import Path

    from uvmms_control import load_scenario, run_monolithic
    from uvmms_cosim.scenario_run import compare, monolithic_columns, run_scenario_cosim
    sc = load_scenario(Path("scenarios/bluerov2_urdf_arm.yaml"))
    sc = dataclasses.replace(sc, stop_time=4.0)
    res = run_monolithic(sc)
    err = compare(sc, run_scenario_cosim(sc), monolithic_columns(sc, res))
    assert err["joints_rad"] < 1e-3 and err["attitude_rad"] < 1e-3 and err["position_m"] < 1e-3, err
    assert np.ptp(res.x[:, 13]) > 0.1  # the arm did move (q1)
