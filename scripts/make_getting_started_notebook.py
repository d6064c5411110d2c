"""Writes docs/notebooks/getting_started.ipynb (its cells are kept here, as code, so a
change is reviewed as a diff; run from the repository root). The test suite executes the
notebook: tests/test_notebook.py."""
import nbformat as nbf
nb = nbf.v4.new_notebook()
md, code = nbf.v4.new_markdown_cell, nbf.v4.new_code_cell
nb.cells = [
md("""# Getting started with uvmms in Python

The paper's vehicle with four arms (`systems/paper_uvmms.yaml`), a scenario written in
Python, run two ways (the monolithic reference and the FMUs under our master), plotted,
compared, and a small sweep of one gain. Every cell runs as it stands; the test suite
executes this notebook (`tests/test_notebook.py`)."""),
code("""from pathlib import Path
import os

import matplotlib.pyplot as plt
import numpy as np

# the repository's root: this notebook lives in docs/notebooks/
ROOT = Path.cwd()
while not (ROOT / "systems" / "paper_uvmms.yaml").is_file() and ROOT != ROOT.parent:
    ROOT = ROOT.parent
os.chdir(ROOT)

import uvmms_physics as up
from uvmms_control import ScenarioBuilder, run_monolithic
from uvmms_cosim.scenario_run import compare, monolithic_columns, run_scenario_cosim"""),
md("""## The system

`load_system_file` validates the file; the hand check is what `uvmms validate` prints."""),
code("""spec = up.load_system_file("systems/paper_uvmms.yaml")
from uvmms_physics.hand_check import format_hand_check, hand_check
print(format_hand_check(hand_check(spec)).splitlines()[0])
print(f"{len(spec.arms)} arms, {sum(len(a.joints) for a in spec.arms)} joints")"""),
md("""## A scenario in Python

Key for key what a scenario file holds (`docs/scenario-file.md`): the vehicle holds its
depth, every arm lifts its shoulder (q2) through one period of a sine from 0.5 s. The gains
are the paper's Table 5 with q1 as PD. The control (and co-simulation) step is 2 ms: at
10 ms the elbow's derivative gain is within a factor 1.7 of the sampled loop's stability
limit, and `check_scenario` (what `uvmms validate` prints) says so."""),
code("""def scenario(kd_q3=0.5, stop=3.0):
    arm = {"gains": {"kp": [5e-3, 0.8, 0.5], "ki": [0.0, 5e-2, 0.1], "kd": [3e-3, 4e-4, kd_q3]},
           "effort_limit": "system",
           "reference": {"q1": 0.0, "q2": {"type": "sine", "amplitude": "pi/4", "period": 2, "start": 0.5, "end": 2.5},
                         "q3": 0.0}}
    b = (ScenarioBuilder("systems/paper_uvmms.yaml", stop_time=stop, step_size=0.002, name="notebook")
         .vehicle_controller(mode="world_depth", kp=[300] * 6, kd=[100] * 6, thrust_limits="paper")
         .vehicle_reference(z=0))
    for k in range(1, 5):
        b.arm(f"arm{k}", "joint", **arm)
    return b.build()

sc = scenario()
print(sc.name, sc.stop_time, "s, step", sc.step_size, "s")
from uvmms_control.gain_check import check_scenario
import dataclasses
print("at 2 ms:", check_scenario(sc) or "every loop well inside its stability limit")
print("at 10 ms:", check_scenario(dataclasses.replace(sc, step_size=0.01))[0].message[:160], "...")"""),
md("""## Run it two ways

`run_monolithic` integrates the whole system at once (the coarse approach);
`run_scenario_cosim` builds the FMUs (once; they are cached) and runs them under our master
(the intermediate approach, predictor-corrector coupling)."""),
code("""mono = run_monolithic(sc)
cosim = run_scenario_cosim(sc)
t = cosim.column("time")
fig, ax = plt.subplots(1, 2, figsize=(10, 3.5))
ax[0].plot(mono.t, np.degrees(mono.x[:, 14]), label="arm1 q2, monolithic")
ax[0].plot(t, np.degrees(cosim.column("arm1.q_2")), "--", label="arm1 q2, FMUs")
ax[0].set(xlabel="t [s]", ylabel="[deg]"); ax[0].legend()
ax[1].plot(mono.t, np.degrees(mono.rpy[:, 1]), label="monolithic")
ax[1].plot(t, np.degrees(cosim.column("vehicle.pitch")), "--", label="FMUs")
ax[1].set(xlabel="t [s]", ylabel="vehicle pitch [deg]"); ax[1].legend()
plt.tight_layout()"""),
md("""## Compare

The largest difference between the two approaches over the run (the coupling's error)."""),
code("""err = compare(sc, cosim, monolithic_columns(sc, mono))
print({k: f"{v:.2e}" for k, v in err.items()})
assert err["joints_rad"] < 1e-3 and err["position_m"] < 1e-3  # the project's coupling tolerance"""),
md("""## A small sweep

The elbow's derivative gain against the vehicle's peak pitch, monolithic (fast). For sweeps
and Monte Carlo at scale, with a table, plots and Sobol indices, use `uvmms study`
(`docs/studies.md`)."""),
code("""rows = []
for kd in (0.1, 0.3, 0.5):
    r = run_monolithic(scenario(kd_q3=kd))
    rows.append((kd, np.degrees(np.abs(r.rpy[:, 1]).max()), np.degrees(np.abs(r.x[:, 15]).max())))
for kd, pitch, q3 in rows:
    print(f"K_D(q3) = {kd:.1f} N m s/rad: peak pitch {pitch:.3f} deg, peak |q3| {q3:.3f} deg")"""),
]
nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3", "language": "python"}
nbf.write(nb, "docs/notebooks/getting_started.ipynb")
