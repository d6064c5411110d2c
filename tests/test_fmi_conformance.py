"""The FMI contract as a foreign host tests it (tests/fmi_conformance.py): every unit kind,
built as an FMU and run through fmpy's low-level API by a strict, adversarial host (reads
one at a time in random orders and in bulk, inputs set in random orders and again, the
state saved and restored at random points, in initialization mode and after each doStep),
gives exactly what a bulk read of our master's kind gives.

Checked by hand that it can fail: run on a0cd479's tree (``git archive a0cd479``, this
module copied in, ``python -m tests.fmi_conformance``), the arm and last-link FMUs of that
commit fail it: M_a read alone is 0 in initialization mode (Ma_26 = 0.0, a bulk read gives
9.17e-4) and one step old after doStep; every other kind passes there as here."""
import pytest

from tests.fmi_conformance import check_unit, unit_specs

pytestmark = pytest.mark.integration

KINDS = ["vehicle", "manipulator", "carrier", "link", "last_link", "payload", "references", "vehicle_controller",
         "joint_controller", "current", "thrusters", "disturbance", "torque_profile", "fluid", "navigation", "tether",
         "seabed"]


@pytest.fixture(scope="module")
def specs():
    return unit_specs()


def test_every_unit_kind_is_covered(specs):
    from fmus.build import SLAVES

    assert set(specs) == set(KINDS)
    assert {u.kind for u in specs.values()} == set(SLAVES)  # a new unit kind must be added here


@pytest.mark.parametrize("name", KINDS)
def test_a_strict_host_reads_what_a_bulk_read_gives(specs, name):
    from fmus.build import cached_fmu

    found = check_unit(name, cached_fmu(specs[name]), seed=KINDS.index(name))
    assert not found, "\n".join(map(str, found))
