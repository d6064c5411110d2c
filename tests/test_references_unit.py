"""The references unit (fmus/controllers/references.py) driven in this process: every
time-only output is its own reference definition's value and rate, bit for bit, when
arms share a definition (evaluated once per time) and when one of them differs."""
from __future__ import annotations

import copy
from pathlib import Path

import pytest

from fmus.build import UnitSpec
from tests.inprocess_slave import InProcessSlave
from uvmms_control import load_scenario
from uvmms_control.references import make_reference
from uvmms_cosim.scenario_run import controller_units

ROOT = Path(__file__).resolve().parents[1]
DOFS = ("x", "y", "z", "roll", "pitch", "yaw")


@pytest.fixture(scope="module")
def refs_defaults():
    sc = load_scenario(ROOT / "scenarios" / "paper_6_5.yaml")  # four arms with one definition (a YAML anchor)
    d = copy.deepcopy(next(u for u in controller_units(sc) if u.kind == "references").defaults)
    assert all(a["joint_reference"] == d["arms"][0]["joint_reference"] for a in d["arms"])
    d["arms"][2]["joint_reference"][1] = {**d["arms"][2]["joint_reference"][1], "amplitude": 0.3}  # arm3's q2 apart
    d["vehicle"]["z"] = {"type": "ramp", "slope": 0.05, "start": 1.0}
    return d


def test_shared_and_distinct_references_give_each_output_its_own_definition(refs_defaults):
    d = refs_defaults
    s = InProcessSlave(UnitSpec("references", "references", d))
    s.initialize()
    want_specs = {}
    for x, sv, sr in zip(DOFS, s.slave.tab.names("eta_d"), s.slave.tab.names("eta_d_dot")):
        want_specs[sv], want_specs[sr] = (d["vehicle"][x], "value"), (d["vehicle"][x], "rate")
    for a in d["arms"]:
        names = zip(s.slave.tab.names(f"{a['name']}_q_d"), s.slave.tab.names(f"{a['name']}_qd_d"), a["joint_reference"])
        for qn, qdn, spec in names:
            want_specs[qn], want_specs[qdn] = (spec, "value"), (spec, "rate")
    names = list(want_specs)
    q2 = [s.slave.tab.names(f"{a['name']}_q_d")[1] for a in d["arms"]]
    t = 0.0
    for t_next in (12.3, 27.05, 33.3, 41.0):
        assert s.do_step(t, t_next - t)
        t = t_next
        got = s.get(names)
        want = [getattr(make_reference(spec), kind)(t) for spec, kind in want_specs.values()]
        assert list(got) == want, [(n, g, w) for n, g, w in zip(names, got, want) if g != w]
        if t == 27.05:  # inside q2's window: arm3's own definition, the other three the shared one
            a1, a2, a3, a4 = s.get(q2)
            assert a1 == a2 == a4 != 0.0 and a3 != a1
