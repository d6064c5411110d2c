"""An SSP package run in Ecos (ecospy) as docs/one-fmu.md says (its parameter set named),
the given variables ("component.variable") read after every step, saved as rows
[t, values...] in an .npy file (tests/test_foreign_engines.py).

``python tests/ecos_run.py PACKAGE STEP N_STEPS SIGNALS_JSON OUT.npy``"""
import json
import sys

import numpy as np
from ecospy import EcosSimulation

ssp, h, n_steps, signals, out = sys.argv[1], float(sys.argv[2]), int(sys.argv[3]), json.loads(sys.argv[4]), sys.argv[5]
ids = [s.replace(".", "::", 1) for s in signals]
rows = []
with EcosSimulation(ssp_path=ssp, step_size=h) as sim:
    if not sim.init(parameter_set="initial"):
        raise SystemExit("Ecos: init failed")
    for k in range(n_steps):
        t = sim.step(1)
        rows.append([t] + [sim.get_real(i) for i in ids])
    sim.terminate()
np.save(out, np.array(rows))
