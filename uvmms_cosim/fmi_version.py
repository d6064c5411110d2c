"""Which FMI version each unit of a scenario is built as: the scenario key ``fmi`` and the
``--fmi`` option of ``uvmms run`` / ``export-ssp`` / ``build-fmus``.

``fmi: 2`` (the default) or ``fmi: 3`` builds every unit as FMI 2.0 (pythonfmu) or FMI 3.0
(pythonfmu3, ``fmus/build3.py``); a mapping ``{default: 2, arm1: 3, references: 3}`` (or on
the command line ``--fmi 2 --fmi arm1=3``) mixes them: the master runs both
(``orchestrator/fmi2.py``, ``fmi3.py``), and an FMI 3.0 build of one of our units shows
the master the same scalar variables as its FMI 2.0 build, so the wiring is the same.
"""
from __future__ import annotations

from uvmms_control.fmi_choice import VERSIONS, FmiChoice, parse_fmi, parse_fmi_args  # noqa: F401 (the key's reader)


def choice(scenario, all_specs: list, *groups: list) -> tuple:
    """``groups`` (lists of UnitSpec) with the scenario's FMI versions applied; ValueError
    for a unit name in the scenario's ``fmi`` that no unit has."""
    c = getattr(scenario, "fmi", None)
    if c is None:
        return groups
    bad = c.unknown_units(s.name for s in all_specs)
    if bad:
        raise ValueError(f"fmi: no unit {', '.join(map(repr, bad))}; the units are {', '.join(s.name for s in all_specs)}")
    return tuple(c.apply(g) for g in groups)
