"""The scenario key ``fmi`` and the ``--fmi`` option: which FMI version each unit is built
as (2: pythonfmu, 3: pythonfmu3), read and checked. ``uvmms_cosim/fmi_version.py`` applies
the choice to the units it builds.
"""
from __future__ import annotations

import dataclasses

VERSIONS = (2, 3)


@dataclasses.dataclass(frozen=True)
class FmiChoice:
    """The FMI version of every unit: ``default``, and ``by_unit`` (unit name -> version)."""

    default: int = 2
    by_unit: tuple[tuple[str, int], ...] = ()

    def of(self, unit_name: str) -> int:
        return dict(self.by_unit).get(unit_name, self.default)

    def apply(self, specs: list) -> list:
        """The ``fmus.build.UnitSpec`` list with each unit's FMI version."""
        return [s if self.of(s.name) == s.fmi else dataclasses.replace(s, fmi=self.of(s.name)) for s in specs]

    def unknown_units(self, names) -> list[str]:
        names = set(names)
        return [n for n, _ in self.by_unit if n not in names]


def _version(x, where: str) -> int:
    if isinstance(x, bool) or str(x).strip() not in ("2", "3", "2.0", "3.0"):
        raise ValueError(f"{where}: expected an FMI version 2 or 3, got {x!r}")
    return int(float(str(x)))


def parse_fmi(value, where: str = "fmi") -> FmiChoice:
    """A scenario's ``fmi`` value: 2, 3, or a mapping of unit names (and ``default``) to 2 or 3.
    ValueError naming ``where`` and the bad entry."""
    if value is None:
        return FmiChoice()
    if isinstance(value, dict):
        default = _version(value.get("default", 2), f"{where}.default")
        return FmiChoice(default, tuple((str(k), _version(v, f"{where}.{k}"))
                                        for k, v in value.items() if k != "default"))
    return FmiChoice(_version(value, where))


def parse_fmi_args(args: list[str] | None) -> FmiChoice | None:
    """``--fmi`` options (``3``, ``arm1=3``, repeatable) as an FmiChoice, None if none."""
    if not args:
        return None
    default, by = 2, {}
    for a in args:
        if "=" in a:
            k, v = a.split("=", 1)
            by[k.strip()] = _version(v, f"--fmi {a}")
        else:
            default = _version(a, f"--fmi {a}")
    return FmiChoice(default, tuple(by.items()))
