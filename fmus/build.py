"""Build FMUs from a system file (and, for controller units, a scenario).

An FMU is built once per *structure*: its identity (``UnitSpec.digest``) is the unit's kind
and name, its variable table without start values (which variables exist, their causality,
type, unit, description and dependencies: the number of arms, thrusters and joints, the
joint kinds, which hydrodynamic terms are present), the unit's build data that is no FMI
variable (``BUILD_DATA``), the bundled code, the binary and the pythonfmu version. Not its
numbers: every number of the system is an FMI parameter (or an input's start value) that
the master sets before initialisation (``UnitSpec.start_values``); the unit is built from
its parameters when it leaves initialization mode. So a study over masses, added masses,
gains or initial states builds each FMU once. The FMU in the build cache carries the numbers
of the system it was first built for as its start values; an FMU handed to another host
(``build_system_fmus``, SSP export, docs/fmus) is a per-system copy of it
(``standalone_fmu``: the modelDescription's start values and a small file in its
resources rewritten, no build) that runs on its own with that system's numbers.

Every FMU gets a generated slave module with a unique name (``uvmms_<kind>_<name>_<hash>``):
pythonfmu FMUs whose modules share a name silently share one class in a process (harmless
between FMUs of one identity: the structure FMU and its per-system copies, whose instances
take their start values from their own resources, and whose numbers our master sets). The module subclasses the slave of ``fmus/`` and embeds the unit's data as
``DEFAULTS``; the FMU carries ``fmus/`` and ``uvmms_physics/`` (and ``uvmms_control/``) in
its resources, so it runs with only Python, numpy and an FMI importer. After pythonfmu has
built it, the modelDescription.xml is completed: SI units (UnitDefinitions), output
dependencies and InitialUnknowns, none of which pythonfmu writes (no DefaultExperiment: the
step is the scenario's, and a cached FMU serves every scenario). Its Linux binary is
pythonfmu's own export library with the destructor that corrupted the heap at process exit
dropped from its fini array (fmus/export_binary.py); other platforms' binaries are kept as
pythonfmu ships them.

A ``UnitSpec`` with ``fmi=3`` is built as FMI 3.0 with pythonfmu3 (``fmus/build3.py``: arrays,
terminals, the same adapters); its identity includes the FMI version, so its module name
differs from the FMI 2.0 build's (the two can then share a process).

Each build runs pythonfmu in its own process (its builder caches slave modules by name).
The build cache is bounded (``cache_bound``): least recently used FMUs are evicted.
"""
from __future__ import annotations

import collections
import hashlib
import json
import os
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET
import zipfile
from dataclasses import dataclass
from pathlib import Path

import pythonfmu
from pythonfmu.fmi2slave import FMI2_MODEL_OPTIONS

from .common.ports import port_annotations
from .export_binary import PLATFORM as EXPORT_PLATFORM
from .build3 import BINARY_EDIT, PYTHONFMU3_VERSION
from .export_binary import export_binary, library_key, registry_binary, source_sha256

ROOT = Path(__file__).resolve().parents[1]
PYTHONFMU_VERSION = "0.7.0"  # FMUs built with different pythonfmu versions cannot share a process
PACKAGES = ("fmus", "uvmms_physics", "uvmms_control", "uvmms_environment", "uvmms_sensors")

SLAVES = {
    "vehicle": ("fmus.vehicle.slave", "VehicleSlave"),
    "manipulator": ("fmus.manipulator.slave", "ManipulatorSlave"),
    "link": ("fmus.manipulator.slave", "LinkSlave"),
    "payload": ("fmus.payload.slave", "PayloadSlave"),
    "vehicle_controller": ("fmus.controllers.vehicle_controller", "VehicleControllerSlave"),
    "joint_controller": ("fmus.controllers.joint_controller", "JointControllerSlave"),
    "references": ("fmus.controllers.references", "ReferencesSlave"),
    "current": ("fmus.environment.current", "CurrentSlave"),
    "fluid": ("fmus.environment.fluid", "FluidSlave"),
    "thrusters": ("fmus.actuators.thrusters", "ThrustersSlave"),
    "disturbance": ("fmus.environment.disturbance", "DisturbanceSlave"),
    "tether": ("fmus.environment.tether", "TetherSlave"),
    "seabed": ("fmus.environment.seabed", "SeabedSlave"),
    "torque_profile": ("fmus.controllers.torque_profile", "TorqueProfileSlave"),
    "navigation": ("fmus.sensors.navigation", "NavigationSlave"),
}


_CODE_DIGEST: list = []


def code_digest() -> str:
    """Hash of every Python source an FMU carries (the bundled packages)."""
    if not _CODE_DIGEST:
        h = hashlib.sha1()
        for pkg in PACKAGES:
            for f in sorted((ROOT / pkg).rglob("*.py")):
                h.update(str(f.relative_to(ROOT)).encode())
                h.update(f.read_bytes())
        _CODE_DIGEST.append(h.hexdigest())
    return _CODE_DIGEST[0]


# The build data of a unit that is no FMI variable, by kind: part of the FMU's identity.
# A kind listed with ``_NONE`` takes every number as a parameter or an input's start value:
# its adapter's initialize reads numbers from the variable buffer only, and from DEFAULTS
# only what the variable table already fixes (the ports, the thruster count, the joint
# kinds). The joint controller's gravity feed-forward model and the current's kind of
# process are build data. Every kind not listed keeps all its data in its identity (its
# adapter reads numbers from DEFAULTS: the references' signals, the thrusters' curve, the
# payload's body), so it is rebuilt when any of them changes, as before.
def _NONE(d: dict):
    return None


BUILD_DATA = {
    "vehicle": _NONE,
    "manipulator": lambda d: {"height_map": d["seabed"].get("height_map")} if d.get("seabed") is not None else None,
    "link": _NONE,
    "vehicle_controller": _NONE,
    "joint_controller": lambda d: {k: d[k] for k in ("feedforward", "arm_index", "system") if k in d},
    "current": lambda d: {k: v for k, v in d["current"].items() if isinstance(v, str)},  # its type, "initial"
    "tether": _NONE,  # the segment count is in the table (node outputs); every number a parameter
    "seabed": lambda d: {"height_map": d.get("height_map")},  # the contact count is in the table
}

BUILDS: collections.Counter = collections.Counter()  # kind -> FMUs built by this process (build_fmu)


def table_signature(table) -> list:
    """The variable table without its start values: what an FMU's variables are."""
    return [[v.name, v.causality, v.type, v.unit, v.description, None if v.depends_on is None else list(v.depends_on)]
            for v in table.vars]


@dataclass(frozen=True)
class UnitSpec:
    """One FMU to build: which slave, under which unique name, with which data."""

    kind: str
    name: str  # instance-friendly name, e.g. "vehicle", "arm1"
    defaults: dict
    fmi: int = 2  # the FMI version of the build: 2 (pythonfmu) or 3 (pythonfmu3, fmus/build3.py)

    def table(self):
        """The unit's variable table (names, causalities, units, start values); made once."""
        t = self.__dict__.get("_table")
        if t is None:
            t = _slave_class(self.kind).table(self.defaults)
            object.__setattr__(self, "_table", t)
        return t

    def structure(self) -> dict:
        """What the FMU implements, apart from its numbers (see the module docstring)."""
        build = BUILD_DATA.get(self.kind, lambda d: d)(self.defaults)
        return {"kind": self.kind, "name": self.name, "variables": table_signature(self.table()), "build": build}

    def start_values(self) -> dict:
        """Every parameter's and input's start value for this unit's numbers (name -> float
        or int): what the master sets on the FMU of this structure before initialisation."""
        return {v.name: v.start for v in self.table().vars if v.causality in ("parameter", "input")}

    @property
    def digest(self) -> str:
        """Identity hash: the unit's structure, the pythonfmu version, the bundled code and
        the binary (so a cached FMU is rebuilt whenever anything it carries but its start
        values changes). Computed once per spec."""
        d = self.__dict__.get("_digest")
        if d is None:
            ident = {"s": self.structure(), "v": PYTHONFMU_VERSION, "code": code_digest(), "binary": library_key()}
            if self.fmi == 3:  # (a 2.0 build's identity is as before; 3.0 gets its own module name)
                ident.update(fmi=3, v3=PYTHONFMU3_VERSION, binary3=BINARY_EDIT)
            blob = json.dumps(ident, sort_keys=True)
            d = hashlib.sha1(blob.encode()).hexdigest()[:10]
            object.__setattr__(self, "_digest", d)
        return d

    @property
    def module_name(self) -> str:
        return f"uvmms_{self.kind}_{self.name}_{self.digest}"

    @property
    def class_name(self) -> str:
        return "".join(p.capitalize() for p in f"{self.kind}_{self.name}".split("_")) + "_" + self.digest


def _script(u: UnitSpec) -> str:
    # The pythonfmu 0.7.0 binary drops one reference to this module's namespace on every
    # instantiation that it never took (see fmus/common/slave.py, which gives one back from
    # each instance). _NAMESPACE_REF is a reference of the namespace's own, so that the count
    # cannot reach zero before the first instance has given its back. Measured as well:
    # without ``table`` defined here (inheriting it from the package's class) about one run
    # in eight still ended in heap corruption; with it, none in 30. The binary also executes
    # this script once more on every instantiation (into the module's namespace, with a
    # fresh locals dict) before it takes the class: the top level must stay idempotent
    # (fmus/bootstrap.py does its work once per FMU folder and process).
    mod, cls = SLAVES[u.kind]
    return (
        f'"""Generated by fmus/build.py: the {u.kind} unit {u.name!r}. Do not edit; rebuild."""\n'
        "import json\nimport os\nimport sys\n\n\n"
        "def _load(module):\n"
        "    # fmus/bootstrap.py of this FMU, run from its source (no bytecode of it is written or\n"
        "    # read): it puts the bundled packages on sys.path (a verified cached copy, or the\n"
        "    # FMU's own) and imports the slave module, naming what is missing if that fails\n"
        "    here = os.path.dirname(os.path.abspath(__file__))\n"
        "    path = os.path.join(here, 'fmus', 'bootstrap.py')\n"
        "    if not os.path.isfile(path):  # pythonfmu's build imports this script from its own folder\n"
        "        import importlib\n"
        "        return importlib.import_module(module)\n"
        "    key = 'uvmms-bootstrap:' + path\n"
        "    boot = sys.modules.get(key)\n"
        "    if boot is None:\n"
        "        import types\n"
        "        boot = types.ModuleType(key)\n"
        "        boot.__file__ = path\n"
        "        with open(path) as fh:\n"
        "            exec(compile(fh.read(), path, 'exec'), boot.__dict__)\n"
        "        sys.modules[key] = boot\n"
        f"    return boot.start(here, {PACKAGES!r}, module)\n\n\n"
        f"_impl = _load({mod!r})\n\n_NAMESPACE_REF = [globals()]\n\n\n"
        f"class {u.class_name}(_impl.{cls}):\n"
        f"    __doc__ = _impl.{cls}.__doc__\n"
        f"    DEFAULTS = json.loads({json.dumps(json.dumps(u.defaults))})\n"
        "\n"
        "    @classmethod\n"
        "    def table(cls, defaults):\n"
        f"        return _impl.{cls}.table.__func__(cls, defaults)\n"
    )


def _slave_class(kind: str):
    import importlib

    mod, cls = SLAVES[kind]
    return getattr(importlib.import_module(mod), cls)


def slave_type(u: UnitSpec):
    """The class a built FMU of ``u`` instantiates, made in this process: the adapter of
    ``u.kind`` with the unit's data as ``DEFAULTS`` (what the generated module defines)."""
    base = _slave_class(u.kind)
    return type(u.class_name, (base,), {"DEFAULTS": u.defaults, "__doc__": base.__doc__,
                                        "__module__": base.__module__})


# the FMI capabilities the build declares (pythonfmu's --handle-state --serialize-state)
MODEL_OPTIONS = {"canGetAndSetFMUstate": True, "canSerializeFMUstate": True}


def model_description(u: UnitSpec, default_experiment: dict | None = None) -> bytes:
    """The modelDescription.xml that build_fmu writes for ``u``, made in this process without
    building: pythonfmu's builder instantiates the slave as ``dummyInstance`` and takes its
    ``to_xml`` with the build's options; then the same completion as the build's. (The
    mutation run reaches the adapters' variable tables this way; it cannot reach a build.)"""
    from xml.etree.ElementTree import tostring

    cls = slave_type(u)
    xml = tostring(cls(instance_name="dummyInstance").to_xml(MODEL_OPTIONS), "UTF-8")
    return complete_model_description(xml, cls.table(u.defaults), default_experiment)


def build_fmu(u: UnitSpec, out_dir: str | Path, *, default_experiment: dict | None = None) -> Path:
    """Build one FMU into out_dir; returns its path (``<name>.fmu``). ``default_experiment``
    ({"startTime", "stepSize", ...}): written as the DefaultExperiment if given (none by
    default: the communication step is the scenario's, and a cached FMU serves every one)."""
    if u.fmi not in (2, 3):
        raise ValueError(f"unit {u.name!r}: FMI version {u.fmi!r}: expected 2 or 3")
    if u.fmi == 2 and pythonfmu.__version__ != PYTHONFMU_VERSION:
        raise RuntimeError(f"pythonfmu {PYTHONFMU_VERSION} is required (found {pythonfmu.__version__}); FMUs built "
                           "with different pythonfmu versions cannot share one process")
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    table = _slave_class(u.kind).table(u.defaults)
    with tempfile.TemporaryDirectory(prefix="uvmms_build_") as tmp:
        script = Path(tmp) / f"{u.module_name}.py"
        script.write_text(_script(u))
        pkgs = [str(ROOT / p) for p in PACKAGES if (ROOT / p).is_dir()]
        env = dict(os.environ, PYTHONPATH=str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", ""),
                   PYTHONDONTWRITEBYTECODE="1")
        # Under `make mutation` the sources are mutmut's instrumented copies and this variable
        # says which mutant is active; the build only instantiates the slave to write the
        # modelDescription, so it runs the original code (the instrumentation would look for
        # mutmut's configuration in the build's temporary folder and fail).
        env.pop("MUTANT_UNDER_TEST", None)
        if u.fmi == 3:
            from .build3 import build_fmu3

            target = build_fmu3(u, out_dir, table, _script(u), SLAVES[u.kind][1], pkgs, env, default_experiment)
            BUILDS[u.kind] += 1
            return target
        flags = [f"--{o.cli}" for o in FMI2_MODEL_OPTIONS if MODEL_OPTIONS.get(o.name)]  # MODEL_OPTIONS
        cmd = [sys.executable, "-m", "pythonfmu", "build", "-f", str(script), *pkgs, "-d", tmp, *flags]
        res = subprocess.run(cmd, cwd=tmp, env=env, capture_output=True, text=True)
        if res.returncode != 0:
            raise RuntimeError(f"pythonfmu build of {u.kind} {u.name!r} failed:\n{res.stdout}\n{res.stderr}")
        built = Path(tmp) / f"{u.class_name}.fmu"
        target = out_dir / f"{u.name}.fmu"
        _postprocess(built, target, table, default_experiment, start_values=u.start_values())
    BUILDS[u.kind] += 1
    return target


# ---------------------------------------------------------------------------------------
# modelDescription.xml completion
_ORDER = ["ModelExchange", "CoSimulation", "UnitDefinitions", "TypeDefinitions", "LogCategories",
          "DefaultExperiment", "VendorAnnotations", "ModelVariables", "ModelStructure"]


def _insert_ordered(root, elem):
    old = root.find(elem.tag)
    if old is not None:
        root.remove(old)
    rank = _ORDER.index(elem.tag)
    pos = len(root)
    for i, child in enumerate(list(root)):
        if child.tag in _ORDER and _ORDER.index(child.tag) > rank:
            pos = i
            break
    root.insert(pos, elem)


def complete_model_description(xml: bytes, table, default_experiment: dict | None) -> bytes:
    from .common.variables import base_units

    root = ET.fromstring(xml)
    svs = list(root.find("ModelVariables"))
    index = {sv.get("name"): i + 1 for i, sv in enumerate(svs)}
    by_name = {v.name: v for v in table.vars}
    if set(index) != set(by_name):
        raise RuntimeError(f"variable tables disagree: {sorted(set(index) ^ set(by_name))}")
    used = set()
    for sv in svs:
        v = by_name[sv.get("name")]
        if v.type == "Real":
            sv[0].set("unit", v.unit)
            used.add(v.unit)
        if v.causality == "output":
            sv[0].attrib.pop("start", None)  # initial="calculated": no start value allowed
    ud = ET.Element("UnitDefinitions")
    for unit in sorted(used):
        ue = ET.SubElement(ud, "Unit", {"name": unit})
        ET.SubElement(ue, "BaseUnit", {k: str(e) for k, e in base_units(unit).items()})
    _insert_ordered(root, ud)
    if default_experiment:
        _insert_ordered(root, ET.Element("DefaultExperiment", {k: repr(float(x)) for k, x in default_experiment.items()}))
    ms = ET.Element("ModelStructure")
    outs = [sv for sv in svs if sv.get("causality") == "output"]

    def unknown(parent, sv):
        v = by_name[sv.get("name")]
        deps = sorted(index[d] for d in (v.depends_on or ()))
        ET.SubElement(parent, "Unknown", {"index": str(index[sv.get("name")]), "dependencies": " ".join(map(str, deps)),
                                          "dependenciesKind": " ".join(["dependent"] * len(deps))})
        if v.depends_on is None:
            raise RuntimeError(f"output {v.name} declares no dependencies")

    if outs:
        oe = ET.SubElement(ms, "Outputs")
        for sv in outs:
            unknown(oe, sv)
        ie = ET.SubElement(ms, "InitialUnknowns")
        for sv in outs:
            unknown(ie, sv)
    _insert_ordered(root, ms)
    ports = port_annotations(table)  # the variable groups that are ports (fmus/common/ports.py)
    if ports is not None:
        _insert_ordered(root, ports)
    ET.indent(root, "  ")
    return ET.tostring(root, encoding="UTF-8", xml_declaration=True)


def _postprocess(src: Path, dst: Path, table, default_experiment, start_values: dict | None = None):
    """The built FMU completed: modelDescription.xml, and pythonfmu's Linux binary with its
    faulty exit destructor dropped (fmus/export_binary.py; the Windows DLL is left as it is),
    and the unit's start values in ``resources/uvmms_start_values.json``: every instance
    reads its own FMU's numbers, even where pythonfmu shares one class between FMUs of one
    structure in a process (their modules have one name). Written under a unique temporary name next to dst and renamed over it when complete:
    builds running at the same time into one folder never see each other's half-written files."""
    from .cache import temp_name

    binary = export_binary().read_bytes()
    source = source_sha256()
    tmp = temp_name(dst)
    try:
        with open(tmp, "xb") as fh, zipfile.ZipFile(src) as zin, zipfile.ZipFile(fh, "w", zipfile.ZIP_DEFLATED) as zout:
            for item in zin.infolist():
                data = zin.read(item.filename)
                if item.filename == "modelDescription.xml":
                    data = complete_model_description(data, table, default_experiment)
                elif item.filename.startswith(f"binaries/{EXPORT_PLATFORM}/") and item.filename.endswith(".so"):
                    if hashlib.sha256(data).hexdigest() != source:
                        raise RuntimeError(f"{src}: {item.filename} is not pythonfmu's export library "
                                           f"({registry_binary()}); cannot drop its exit destructor")
                    data = binary
                zout.writestr(item, data)
            if start_values is not None:
                from .common.params import START_VALUES_FILE
                zout.writestr(f"resources/{START_VALUES_FILE}", json.dumps(start_values, sort_keys=True))
        os.replace(tmp, dst)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


# ---------------------------------------------------------------------------------------
# the build cache: <cache>/fmu-build/<name>-<digest>/{<name>.fmu, sha256}
_VERIFIED: set = set()  # (path, size, mtime_ns) of cached FMUs whose hash this process checked


def _cache_problem(fmu: Path) -> str | None:
    """Why a build-cache entry cannot be used ("missing", or what is wrong), or None."""
    from .cache import file_sha256

    try:
        st = fmu.stat()
        key = (str(fmu), st.st_size, st.st_mtime_ns)
        if key in _VERIFIED:
            return None
        want = (fmu.parent / "sha256").read_text().strip()
    except FileNotFoundError:
        return "missing" if not fmu.exists() else "its content hash file is missing"
    if file_sha256(fmu) != want:
        return "its content hash does not match: truncated or altered"
    _VERIFIED.add(key)
    return None


def cache_bound() -> int:
    """The build cache's size bound in bytes: ``$UVMMS_FMU_CACHE_MB`` megabytes (default 1024,
    about 250 FMUs of 3-4 MB; with an FMU per structure a user's systems need a handful)."""
    raw = os.environ.get("UVMMS_FMU_CACHE_MB", "1024")
    try:
        mb = float(raw)
    except ValueError:
        raise ValueError(f"UVMMS_FMU_CACHE_MB: expected a size in megabytes, got {raw!r}") from None
    if not mb > 0:
        raise ValueError(f"UVMMS_FMU_CACHE_MB: expected a size in megabytes > 0, got {raw!r}")
    return int(mb * 2 ** 20)


RECENT_S = 600.0  # an entry used this recently (s) is never evicted: another run may be unpacking it


def _entry_size(folder: Path) -> int:
    return sum(f.stat().st_size for f in folder.iterdir() if f.is_file())


def evict(root: Path, bound: int | None = None, keep: Path | None = None) -> list[Path]:
    """Least recently used first, remove build-cache entries until the cache holds at most
    ``bound`` bytes (default ``cache_bound()``); ``keep`` and entries used in the last
    RECENT_S seconds stay (a cache of only those may exceed the bound). Last use is an
    entry folder's modification time, which ``cached_fmu`` sets at every use. Returns the
    entries removed."""
    import time

    from .cache import discard

    bound = cache_bound() if bound is None else bound
    entries = []
    for e in Path(root).iterdir() if Path(root).is_dir() else ():
        if e.is_dir() and not e.name.startswith(".") and ".old-" not in e.name:
            try:
                entries.append((e.stat().st_mtime, _entry_size(e), e))
            except FileNotFoundError:  # removed meanwhile by another process
                continue
    total = sum(size for _, size, _ in entries)
    removed = []
    now = time.time()
    for mtime, size, e in sorted(entries, key=lambda x: x[0]):
        if total <= bound:
            break
        if (keep is not None and e == Path(keep)) or now - mtime < RECENT_S:
            continue
        discard(e)
        total -= size
        removed.append(e)
    return removed


def cached_fmu(u: UnitSpec, cache_dir: str | Path | None = None) -> Path:
    """The FMU of unit ``u``'s structure from the build cache (default
    ``<user cache>/fmu-build``), built once (with ``u``'s numbers as its start values: set
    the numbers of another system with ``u.start_values()``). Safe for processes building
    the same unit at the same time (each builds into its own folder, the first to finish
    publishes it); a damaged entry (its content hash does not match) is built again, with a
    message. Every use marks the entry as used; after a build the least recently used
    entries beyond ``cache_bound()`` are evicted (``evict``)."""
    from .cache import cached_entry, cache_root, file_sha256

    root = Path(cache_dir) if cache_dir else cache_root() / "fmu-build"
    fmu_name = f"{u.name}.fmu"
    built = []

    def fill(folder: Path) -> None:
        (folder / "sha256").write_text(file_sha256(build_fmu(u, folder)) + "\n")
        built.append(folder)

    entry = root / f"{u.name}-{u.digest}"
    got = cached_entry(entry, lambda e: _cache_problem(e / fmu_name), fill, f"cached FMU {entry / fmu_name}",
                       "building it again")
    try:
        os.utime(got)  # last use, for the eviction
    except OSError:
        pass
    if built:
        evict(root, keep=got)
    from .code_seed import seed_code_copy

    seed_code_copy(ROOT, PACKAGES)  # (once per process) the FMUs' code copy gets the kernels compiled here
    return got / fmu_name


def standalone_fmu(u: UnitSpec, fmu: str | Path, out: str | Path) -> Path:
    """A copy of ``fmu`` (the FMU of ``u``'s structure, e.g. from ``cached_fmu``) that carries
    ``u``'s numbers as its own start values, for a host that runs it as it is (SSP packages,
    ``build-fmus``, the variable tables of docs/fmus): its modelDescription's start values
    and ``resources/uvmms_start_values.json`` (read by the slave at instantiation) are ``u``'s;
    everything else is the structure FMU's, byte for byte. No build: a rewrite of the zip
    (tens of milliseconds). Written whole under a temporary name, then renamed to ``out``."""
    from .cache import temp_name
    from .common.params import START_VALUES_FILE

    values = u.start_values()
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = temp_name(out)
    try:
        with open(tmp, "xb") as fh, zipfile.ZipFile(fmu) as zin, zipfile.ZipFile(fh, "w", zipfile.ZIP_DEFLATED) as zout:
            for item in zin.infolist():
                if item.filename == f"resources/{START_VALUES_FILE}":
                    continue
                data = zin.read(item.filename)
                if item.filename == "modelDescription.xml":
                    data = (_with_start_attributes(data, values, f"{fmu}") if u.fmi == 2 else
                            _with_start_attributes3(data, values, f"{fmu}"))
                zout.writestr(item, data)
            zout.writestr(f"resources/{START_VALUES_FILE}", json.dumps(values, sort_keys=True))
        os.replace(tmp, out)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return out


def _with_start_attributes3(xml, values, what):
    from .build3 import with_start_attributes3

    return with_start_attributes3(xml, values, what)


def _with_start_attributes(xml: bytes, values: dict, what: str) -> bytes:
    root = ET.fromstring(xml)
    seen = set()
    for sv in root.find("ModelVariables"):
        name = sv.get("name")
        if name in values:
            # as pythonfmu writes them (16 digits; the slave reads the exact values from the json)
            sv[0].set("start", f"{float(values[name]):.16g}" if sv[0].tag == "Real" else str(int(values[name])))
            seen.add(name)
    if seen != set(values):
        raise RuntimeError(f"{what}: not an FMU of this unit's structure (no variable {sorted(set(values) - seen)[:3]})")
    return ET.tostring(root, encoding="UTF-8", xml_declaration=True)


# ---------------------------------------------------------------------------------------
# units of a system
def plant_units(system, *, n_substeps: int = 1, x0: dict | None = None) -> list[UnitSpec]:
    """The vehicle unit and one manipulator unit per arm of a system: a system file's path,
    or its parsed ``SystemSpec`` (a run parses its system file once, on the master's side).

    x0: optional initial state {"p", "rpy", "nu", "arms": {name: {"q", "qd"}}} (defaults: rest)."""
    from uvmms_physics.system_file import load_system_file, spec_to_dict

    if isinstance(n_substeps, bool) or int(n_substeps) != n_substeps or n_substeps < 1:
        raise ValueError(f"n_substeps: expected a whole number >= 1 (RK4 substeps per macro step), got {n_substeps!r}")
    spec = load_system_file(system) if isinstance(system, (str, Path)) else system
    sd = spec_to_dict(spec)
    x0 = x0 or {}
    units = [UnitSpec("vehicle", "vehicle", {
        "environment": sd["environment"], "vehicle": sd["vehicle"], "n_substeps": n_substeps,
        "ports": [{"name": a["name"], "position": a["attachment"]["position"], "rpy": a["attachment"]["rpy"]}
                  for a in sd["manipulators"]],
        "x0": {"p": list(x0.get("p", [0, 0, 0])), "rpy": list(x0.get("rpy", [0, 0, 0])),
               "nu": list(x0.get("nu", [0] * 6))},
    })]
    for a in sd["manipulators"]:
        L = len(a["joints"])
        ax = (x0.get("arms") or {}).get(a["name"], {})
        units.append(UnitSpec("manipulator", a["name"], {
            "environment": sd["environment"], "arm": a, "n_substeps": n_substeps,
            "x0": {"q": list(ax.get("q", [0.0] * L)), "qd": list(ax.get("qd", [0.0] * L))},
        }))
    return units


def link_name(arm: str, l: int) -> str:
    """The refined approach's unit of link l (1-based) of an arm."""
    return f"{arm}_link{l}"


def refined_units(system, *, n_substeps: int = 1) -> list[UnitSpec]:
    """The refined approach's plant (paper Figure 7): the vehicle unit and one link unit
    per link of every arm; every link but the last has a port at its own frame, from which
    the next link hangs (the next joint's transform is relative to it)."""
    plant = plant_units(system, n_substeps=n_substeps)
    units = [plant[0]]
    for u in plant[1:]:
        a = u.defaults["arm"]
        L = len(a["joints"])
        for l, j in enumerate(a["joints"], 1):
            last = l == L
            arm = {"name": link_name(a["name"], l), "joints": [j],
                   "end_effector": a["end_effector"] if last else [0.0, 0.0, 0.0]}
            ports = [] if last else [{"link": 1, "position": [0.0, 0.0, 0.0], "rpy": [0.0, 0.0, 0.0]}]
            units.append(UnitSpec("link", link_name(a["name"], l), {
                "environment": u.defaults["environment"], "arm": arm, "n_substeps": n_substeps, "ports": ports,
                "x0": {"q": [0.0], "qd": [0.0]}}))
    return units


def build_system_fmus(system_file: str | Path, out_dir: str | Path, *, n_substeps: int = 1,
                      fmi: int = 2) -> dict[str, Path]:
    """The vehicle FMU and the manipulator FMUs of a system file, carrying its numbers as
    their start values (per-system copies of the cached FMUs of its structure: built only
    when the structure is new); returns name -> path. ``fmi``: 2 or 3 (FMI 3.0, build3.py)."""
    import dataclasses

    out = {}
    for u in plant_units(system_file, n_substeps=n_substeps):
        u = dataclasses.replace(u, fmi=fmi) if fmi != 2 else u
        try:
            fmu = cached_fmu(u)
        except OSError:  # no writable cache: a build of its own, straight into out_dir
            out[u.name] = build_fmu(u, out_dir)
            continue
        out[u.name] = standalone_fmu(u, fmu, Path(out_dir) / f"{u.name}.fmu")
    return out


def main(argv=None):
    import argparse

    ap = argparse.ArgumentParser(description="Build the vehicle and manipulator FMUs of a system file")
    ap.add_argument("system")
    ap.add_argument("out_dir")
    ap.add_argument("--substeps", type=int, default=1)
    args = ap.parse_args(argv)
    for name, path in build_system_fmus(args.system, args.out_dir, n_substeps=args.substeps).items():
        print(f"{name}: {path}")


if __name__ == "__main__":
    main()
