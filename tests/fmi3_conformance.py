"""The strict FMI host of ``tests/fmi_conformance.py``, for the FMI 3.0 builds of our units.

The same contract and the same adversarial host, through fmpy's low-level ``FMU3Slave``:
FMI 3.0 moves an array whole, so the unit of a set or a one-at-a-time read is a variable
(an array or a scalar) instead of a scalar:

* every output variable read one at a time in random orders, random subsets in bulk;
* input variables set one at a time in random orders, some first to a wrong value;
* an output read before and after each set;
* the FMU state saved (once serialised and read back) and restored at random points;
* in initialization mode and after each fmi3DoStep.

Each value read is compared exactly with a reference instance of the same FMU driven in
bulk (all inputs in one fmi3SetFloat64, all outputs in one fmi3GetFloat64).

``python -m tests.fmi3_conformance [KIND ...]`` runs it on the FMI 3.0 builds of this tree.
"""
from __future__ import annotations

import dataclasses
import sys
from pathlib import Path

import numpy as np

from tests.fmi_conformance import Finding, _random_inputs, unit_specs


class _Instance3:
    def __init__(self, fmu: Path, unzip: str, name: str):
        from fmpy import read_model_description
        from fmpy.fmi3 import FMU3Slave

        md = read_model_description(str(fmu))
        self.md = md
        self.vars = [v for v in md.modelVariables if v.type == "Float64" and v.causality in ("input", "output")]
        self.fmu = FMU3Slave(guid=md.guid, unzipDirectory=unzip, modelIdentifier=md.coSimulation.modelIdentifier,
                             instanceName=name)
        self.fmu.instantiate(loggingOn=True)
        self.fmu.enterInitializationMode(startTime=0.0)

    def close(self):
        try:
            self.fmu.terminate()
        finally:
            self.fmu.freeInstance()


def _size(v) -> int:
    return int(np.prod([int(d.start) for d in v.dimensions])) if v.dimensions else 1


def _starts(v) -> np.ndarray:
    n = _size(v)
    s = str(v.start).split() if v.start is not None else ["0"] * n
    return np.array([float(x) for x in s])


def check_unit3(name: str, fmu: Path, *, seed: int = 0, steps: int = 6, h: float = 0.01,
                max_findings: int = 20) -> list[Finding]:
    from fmpy import extract

    rng = np.random.default_rng(seed)
    unzip = extract(str(fmu))
    A, B = _Instance3(fmu, unzip, f"{name}_strict"), _Instance3(fmu, unzip, f"{name}_reference")
    try:
        ins = [v for v in A.vars if v.causality == "input"]
        outs = [v for v in A.vars if v.causality == "output"]
        in_vr, out_vr = [v.valueReference for v in ins], [v.valueReference for v in outs]
        in_sl, k = [], 0
        for v in ins:
            in_sl.append(slice(k, k + _size(v)))
            k += _size(v)
        out_sl, k = [], 0
        for v in outs:
            out_sl.append(slice(k, k + _size(v)))
            k += _size(v)
        n_out = k
        # element names for _random_inputs' unit quaternions: the array's own annotation names
        from orchestrator.fmi3_description import _annotated_arrays

        el = _annotated_arrays(str(fmu))
        in_names = [n for v in ins for n in el.get(v.name, [f"{v.name}_{i + 1}" for i in range(_size(v))])]
        start = np.concatenate([_starts(v) for v in ins]) if ins else np.zeros(0)
        cur = start.copy()
        findings: list[Finding] = []
        ref_cache: dict = {}

        def reference():
            key = cur.tobytes()
            if key not in ref_cache:
                ref_cache.clear()
                if in_vr:
                    B.fmu.setFloat64(in_vr, list(cur))
                ref_cache[key] = np.array(B.fmu.getFloat64(out_vr, n_out))
            return ref_cache[key]

        def check(where, picks, bulk=False):
            want = reference()
            if bulk:
                flat = np.array(A.fmu.getFloat64([out_vr[j] for j in picks],
                                                 sum(out_sl[j].stop - out_sl[j].start for j in picks)))
                got, k = [], 0
                for j in picks:
                    n = out_sl[j].stop - out_sl[j].start
                    got.append(flat[k:k + n])
                    k += n
            else:
                got = [np.array(A.fmu.getFloat64([out_vr[j]], out_sl[j].stop - out_sl[j].start)) for j in picks]
            for j, g in zip(picks, got):
                w = want[out_sl[j]]
                bad = ~((g == w) | (np.isnan(g) & np.isnan(w)))
                if bad.any() and len(findings) < max_findings:
                    i = int(np.argmax(bad))
                    findings.append(Finding(name, where, f"{outs[j].name}[{i + 1}]", float(g[i]), float(w[i])))

        def read_all_one_by_one(where):
            check(where, list(rng.permutation(len(outs))))

        def set_inputs_adversarially(where, new):
            for j in rng.permutation(len(ins)):
                sl = in_sl[j]
                if rng.random() < 0.3:
                    cur[sl] = new[sl] + 1.0
                    A.fmu.setFloat64([in_vr[j]], list(cur[sl]))
                    check(f"{where}, after setting {ins[j].name} to a value set again next", [rng.integers(len(outs))])
                check(f"{where}, before setting {ins[j].name}", [rng.integers(len(outs))])
                cur[sl] = new[sl]
                A.fmu.setFloat64([in_vr[j]], list(cur[sl]))
                check(f"{where}, after setting {ins[j].name}", [rng.integers(len(outs))])
            picks = list(rng.choice(len(outs), size=min(len(outs), 7), replace=False))
            check(f"{where}, a bulk read in random order", picks, bulk=True)

        read_all_one_by_one("initialization mode, before any input is set")
        if ins:
            set_inputs_adversarially("initialization mode", _random_inputs(rng, in_names, start))
        read_all_one_by_one("initialization mode, after the inputs were set")
        A.fmu.exitInitializationMode()
        B.fmu.exitInitializationMode()
        read_all_one_by_one("after exit initialization mode")
        saved = None
        t = 0.0
        for n in range(steps):
            if ins:
                set_inputs_adversarially(f"step {n} at t = {t:g}", _random_inputs(rng, in_names, start))
            if saved is None and rng.random() < 0.5 or n == 1:
                sa, sb = A.fmu.getFMUState(), B.fmu.getFMUState()
                if n == 1:  # once through the serialised form
                    blob = A.fmu.serializeFMUState(sa)
                    A.fmu.freeFMUState(sa)
                    sa = A.fmu.deserializeFMUState(blob)
                saved = (sa, sb, t, cur.copy())
                read_all_one_by_one(f"after saving the state at t = {t:g}")
            if in_vr:
                B.fmu.setFloat64(in_vr, list(cur))
            A.fmu.doStep(t, h)
            B.fmu.doStep(t, h)
            t = round(t + h, 12)
            ref_cache.clear()
            read_all_one_by_one(f"after doStep to t = {t:g}, inputs as they were")
            if saved is not None and (rng.random() < 0.4 or n == steps - 2):
                sa, sb, t_saved, cur_saved = saved
                A.fmu.setFMUState(sa)
                B.fmu.setFMUState(sb)
                A.fmu.freeFMUState(sa)
                B.fmu.freeFMUState(sb)
                saved = None
                cur[:] = cur_saved
                t = t_saved
                ref_cache.clear()
                read_all_one_by_one(f"after restoring the state of t = {t:g}")
        return findings
    finally:
        A.close()
        B.close()


def main(argv=None) -> int:
    from fmus.build import cached_fmu

    names = list(argv if argv is not None else sys.argv[1:])
    specs = unit_specs()
    bad = 0
    for name in names or specs:
        found = check_unit3(name, cached_fmu(dataclasses.replace(specs[name], fmi=3)))
        bad += bool(found)
        print(f"{name} (FMI 3.0): {'ok' if not found else f'{len(found)} stale or wrong values, first: {found[0]}'}")
        for f in found[1:4]:
            print(f"    {f}")
    return 1 if bad else 0


if __name__ == "__main__":
    raise SystemExit(main())
