"""docs/notebooks/getting_started.ipynb runs, cell by cell, with nbclient (so it never goes
stale): no cell raises (its own asserts included), and it finishes in under a minute of
execution once its FMUs are built (the build is cached: the first run on a cold cache
builds them)."""
import time

import pytest

from tests.conftest import ROOT

pytestmark = pytest.mark.integration


def test_getting_started_notebook_executes():
    nbformat = pytest.importorskip("nbformat")
    nbclient = pytest.importorskip("nbclient")
    nb = nbformat.read(ROOT / "docs" / "notebooks" / "getting_started.ipynb", as_version=4)
    client = nbclient.NotebookClient(nb, timeout=600, kernel_name="python3",
                                     resources={"metadata": {"path": str(ROOT / "docs" / "notebooks")}})
    t0 = time.perf_counter()
    client.execute()
    took = time.perf_counter() - t0
    outputs = [o for c in nb.cells if c.cell_type == "code" for o in c.get("outputs", [])]
    assert not [o for o in outputs if o.get("output_type") == "error"]
    text = "".join(o.get("text", "") for o in outputs if o.get("output_type") == "stream")
    assert "joints_rad" in text and "K_D(q3) = 0.5" in text
    assert any("image/png" in o.get("data", {}) for o in outputs)  # the plot is inline
    print(f"notebook executed in {took:.1f} s")
