"""Seabed FMU: the bottom's compliant contact (``uvmms_environment.contact``) on the
vehicle's contact spheres, at the vehicle's port at O_0 (vehicle axes), as
``uvmms_environment.attached.SeabedRun``: no state; the wrench follows the port's pose
and twist at each communication point and is held over the step."""
from __future__ import annotations

import numpy as np

from uvmms_environment.attached import SeabedRun
from uvmms_environment.contact import ContactModel
from uvmms_environment.scenario_keys import SeabedSpec
from uvmms_environment.seabed import Seabed

from ..common.input_checks import bad_quaternion
from ..common.slave import BulkSlave, UnitError
from ..common.variables import MA6, SYM6, TWIST, WRENCH, Table

_CONTACT = (("stiffness", "N/m", "penalty stiffness k per contact"), ("damping", "N.s/m", "penalty damping c"),
            ("friction", "1", "Coulomb friction coefficient mu"),
            ("slip_velocity", "m/s", "friction regularisation v_eps"))


def seabed_params(t: Table, d: dict, prefix: str = "") -> None:
    """The bottom's and the contact's parameters (``seabed_data``'s dict d), named with
    ``prefix`` (the seabed unit: none; a manipulator unit: ``seabed_``)."""
    t.add(f"{prefix}depth", f"{prefix}depth", "parameter", "m", "depth of the bottom under the origin (positive down)",
          d["depth"])
    t.add(f"{prefix}slope", [f"{prefix}slope_1", f"{prefix}slope_2"], "parameter", "rad",
          "tilt of the bottom plane (about x, about y)", list(d["slope"]))
    for name, unit, what in _CONTACT:
        t.add(f"{prefix}{name}", f"{prefix}{name}", "parameter", unit, f"contact: {what}", d["contact"][name])


def seabed_from_params(g, d: dict, prefix: str = "") -> tuple[Seabed, ContactModel]:
    """(Seabed, ContactModel) from the parameters ``seabed_params`` declared (g(group) ->
    values) and the build data d (its height map); UnitError naming a bad parameter."""
    c = {name: float(g(f"{prefix}{name}")[0]) for name, _, _ in _CONTACT}
    for name, v in c.items():
        if not (np.isfinite(v) and v >= 0) or (name in ("stiffness", "slip_velocity") and v <= 0):
            what = "positive" if name in ("stiffness", "slip_velocity") else "non-negative"
            raise UnitError(f"parameter {prefix}{name}: expected a {what} number, got {v!r}")
    bed = Seabed(depth=float(g(f"{prefix}depth")[0]), slope=tuple(g(f"{prefix}slope")))
    if d.get("height_map") is not None:  # a map is build data (its grid fixes nothing in the table)
        hm = d["height_map"]
        bed = Seabed(depth=bed.depth, grid_x=tuple(hm["x"]), grid_y=tuple(hm["y"]),
                     depths=tuple(map(tuple, hm["depths"])))
    return bed, ContactModel(**c)


def seabed_table(d: dict) -> Table:
    n = len(d["radii"])
    t = Table()
    seabed_params(t, d)
    t.add("points", [f"point_{i}_{c}" for i in range(1, n + 1) for c in (1, 2, 3)], "parameter", "m",
          "contact sphere centres, vehicle axes from O_0", list(np.ravel(d["points"])))
    t.add("radii", [f"radius_{i}" for i in range(1, n + 1)], "parameter", "m", "contact sphere radii", list(d["radii"]))
    t.add("QA", [f"QA_{i}" for i in range(1, 5)], "input", "1", "attitude of the port (vehicle axes at O_0), to world",
          [1, 0, 0, 0], kind="attitude", frame="attachment")
    t.add("pA", [f"pA_{i}" for i in (1, 2, 3)], "input", "m", "origin of the port (O_0), world",
          kind="position", frame="attachment")
    t.add("vA", [f"vA_{i}" for i in range(1, 7)], "input", TWIST, "twist of the port [omega; v], vehicle axes",
          kind="twist", frame="attachment")
    dep = tuple(t.names("QA")) + tuple(t.names("pA")) + tuple(t.names("vA"))
    t.add("Ma", [f"Ma_{ij}" for ij in SYM6], "output", MA6, "articulated inertia at the port: 0 (massless)",
          depends_on=(), kind="articulated_inertia", frame="attachment")
    t.add("b", [f"b_{i}" for i in range(1, 7)], "output", WRENCH, "bias wrench at the port: minus the contact wrench",
          depends_on=dep, kind="wrench", frame="attachment")
    t.add("w", [f"w_{i}" for i in range(1, 7)], "output", WRENCH,
          "the contact wrench on the vehicle at O_0 [n; f], vehicle axes (wrench coupling)", depends_on=dep,
          kind="wrench", frame="attachment")
    t.add("f_n", [f"f_n_{i}" for i in range(1, n + 1)], "output", "N", "normal force of each contact", depends_on=dep)
    t.add("slip", [f"slip_{i}" for i in range(1, n + 1)], "output", "m/s", "slip speed of each contact in touch",
          depends_on=dep)
    return t


class SeabedSlave(BulkSlave):
    """UVMMS seabed: penalty contact with regularised Coulomb friction on the vehicle's
    contact spheres."""

    @classmethod
    def table(cls, defaults):
        return seabed_table(defaults)

    def initialize(self):
        d = self.DEFAULTS
        bed, cm = seabed_from_params(self.g, d)
        n = len(d["radii"])
        spec = SeabedSpec(bed, cm, self.g("points").reshape(n, 3).copy(), self.g("radii").copy())
        self.run = SeabedRun(spec)

    def step(self, t, dt):  # no state
        pass

    def compute_outputs(self):
        Q = self.g("QA")
        n = float(np.linalg.norm(Q))
        if not (np.isfinite(n) and n > 0):
            raise UnitError(bad_quaternion("QA", Q, "the attitude of the vehicle's port at O_0",
                                           "the vehicle's QA<k>_* output"))
        W = self.run.wrench(self.g("pA"), Q / n, self.g("vA"))
        self.g("Ma")[:] = 0.0
        self.g("b")[:] = -W
        self.g("w")[:] = W
        self.g("f_n")[:] = self.run.fn
        self.g("slip")[:] = self.run.slip
