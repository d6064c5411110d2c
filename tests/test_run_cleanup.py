"""What a run leaves behind in its process (orchestrator/master.py, Execution.close): the
FMUs' freed slaves (reference cycles inside their Python) are collected at close, while
their libraries are loaded, and the garbage collector is left as it was found (the run
freezes the older objects so that this collection looks only at what the run made,
unless the host froze objects itself)."""
import gc

import pytest

from tests.conftest import ROOT

pytestmark = pytest.mark.integration


def _slaves() -> int:
    return sum(1 for o in gc.get_objects() if any(c.__name__ == "BulkSlave" for c in type(o).__mro__))


def test_a_run_collects_its_slaves_and_unfreezes_the_collector():
    from uvmms_control import load_scenario
    from uvmms_cosim.scenario_run import run_scenario_cosim

    sc = load_scenario(ROOT / "scenarios" / "bluerov2_station_keeping.yaml")
    gc.unfreeze()  # (left frozen by a test that initialises an Execution by hand and never closes it)
    gc.collect()
    alive = _slaves()  # slaves other tests keep (made in this process without an FMU)
    for host_freezes in (False, True, False):
        if host_freezes:
            gc.freeze()
        res = run_scenario_cosim(sc, stop_time=sc.start_time + 3 * sc.step_size)
        assert len(res.data) == 4
        assert _slaves() == alive
        # nothing left frozen by the run; the host's own freeze kept (its objects still frozen)
        assert (gc.get_freeze_count() > 0) == host_freezes
        gc.unfreeze()
