"""A user's own FMU, written and built the way a user would: a plain pythonfmu slave
(nothing of this project), here a joint PD for a 3-joint arm with the connectors of our
joint controller (inputs q_l, qd_l, q_d_l, qd_d_l; outputs tau_l), no integral term and no
saturation, torques computed from the inputs when read (direct feedthrough; pythonfmu
declares no dependencies, so the master takes every input as one). Variants break the
interface on purpose, to test that a mismatch is reported before a run."""
from __future__ import annotations

import re
import subprocess
import sys
import textwrap
import zipfile
from pathlib import Path

PD_SCRIPT = '''
from pythonfmu import Fmi2Causality, Fmi2Slave, Fmi2Variability, Real


class {cls}(Fmi2Slave):
    """A user's joint PD controller (3 joints), direct feedthrough."""

    author = "a user"
    description = "joint PD"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.kp, self.kd = {kp!r}, {kd!r}
        self.v = {{}}
        for name, caus in {ports!r}:
            self.v[name] = 0.0
            if caus == "output":
                var = Real(name, causality=Fmi2Causality.output, description=name,
                           getter=lambda n=name: self.torque(n))
            elif caus == "parameter":
                var = Real(name, causality=Fmi2Causality.parameter, variability=Fmi2Variability.tunable,
                           description=name, getter=lambda n=name: self.v[n],
                           setter=lambda x, n=name: self.v.__setitem__(n, x))
            else:
                var = Real(name, causality=Fmi2Causality.input, description=name,
                           getter=lambda n=name: self.v[n], setter=lambda x, n=name: self.v.__setitem__(n, x))
            self.register_variable(var)

    def torque(self, name):
        l = name.rsplit("_", 1)[1]
        g = self.v.get
        i = int(l) - 1
        return self.kp[i] * (g("q_d_" + l, 0.0) - g("q_" + l, 0.0)) + self.kd[i] * (g("qd_d_" + l, 0.0) - g("qd_" + l, 0.0))

    def do_step(self, current_time, step_size):
        return True
'''


def pd_ports(n_joints=3, drop=(), as_parameter=()):
    ports = []
    for l in range(1, n_joints + 1):
        for p in ("q", "qd", "q_d", "qd_d"):
            name = f"{p}_{l}"
            if name not in drop:
                ports.append((name, "parameter" if name in as_parameter else "input"))
        if f"tau_{l}" not in drop:
            ports.append((f"tau_{l}", "output"))
    return ports


TABLE5_KP = [5.0e-3, 8.0e-1, 5.0e-1]  # the paper's Table 5, as our joint controllers use them
TABLE5_KD = [3.0e-3, 4.0e-4, 5.0e-1]


def build_user_pd(out_dir: Path, module: str, *, kp=TABLE5_KP, kd=TABLE5_KD, drop=(), as_parameter=(),
                  units: dict | None = None) -> Path:
    """Build the PD with pythonfmu (a module name of its own: two FMUs whose scripts share
    one collide in a process). ``units``: variable -> unit written into the
    modelDescription afterwards, as another tool's FMU would declare them (pythonfmu 0.7.0
    cannot)."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    cls = "".join(p.capitalize() for p in module.split("_"))
    script = out_dir / f"{module}.py"
    script.write_text(textwrap.dedent(PD_SCRIPT.format(cls=cls, kp=kp, kd=kd,
                                                       ports=pd_ports(drop=drop, as_parameter=as_parameter))))
    res = subprocess.run([sys.executable, "-m", "pythonfmu", "build", "-f", str(script), "-d", str(out_dir)],
                         cwd=out_dir, capture_output=True, text=True)
    assert res.returncode == 0, res.stdout + res.stderr
    fmu = out_dir / f"{cls}.fmu"
    if units:
        _declare_units(fmu, units)
    return fmu


def _declare_units(fmu: Path, units: dict) -> None:
    with zipfile.ZipFile(fmu) as z:
        items = {n: z.read(n) for n in z.namelist()}
    md = items["modelDescription.xml"].decode()
    defs = "".join(f'<Unit name="{u}"/>' for u in sorted(set(units.values())))
    md = re.sub(r"(<CoSimulation[^>]*/>)", r"\1<UnitDefinitions>" + defs + "</UnitDefinitions>", md, count=1)
    for var, unit in units.items():
        md = re.sub(rf'(<ScalarVariable name="{var}"[^>]*>\s*<Real)', rf'\1 unit="{unit}"', md, count=1)
    items["modelDescription.xml"] = md.encode()
    with zipfile.ZipFile(fmu, "w", zipfile.ZIP_DEFLATED) as z:
        for n, data in items.items():
            z.writestr(n, data)
