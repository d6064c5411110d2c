"""An FMU file as a ``Unit`` (``orchestrator.unit``): the implementation of the FMU's FMI
version, one module per version (``fmi2.py``; FMI 3.0 would be ``fmi3.py``, added to
``_BY_VERSION``). ``FmuInstance``, ``Transfer`` and ``UnitFailure`` are the FMI 2.0
names, kept here for the code that imports them from this module."""
from __future__ import annotations

from .fmi2 import LOG_LINES, FmuInstance, Transfer  # noqa: F401  (the FMI 2.0 unit and its transfer)
from .fmi3 import Fmu3Instance
from .fmu_files import model_description
from .unit import UnitFailure  # noqa: F401

_BY_VERSION = {"2.0": FmuInstance, "3.0": Fmu3Instance}  # fmiVersion -> the Unit class that runs it


def open_fmu(name: str, path: str):
    """The FMU at ``path`` instantiated as unit ``name``, by the implementation of its FMI
    version; another version raises ValueError naming the unit, the file and the versions
    supported."""
    version = model_description(path).fmiVersion
    cls = _BY_VERSION.get(version)
    if cls is None:
        raise ValueError(f"unit {name!r}: {path} is an FMI {version} FMU; the orchestrator runs FMI "
                         f"{', '.join(sorted(_BY_VERSION))}")
    return cls(name, path)
