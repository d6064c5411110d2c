"""The paper's three approaches (Section 5.3) to splitting a UVMMS into simulation units, as
one type: every choice between them compares ``Approach`` members, and the user-facing
strings (``--approach coarse``, a scenario's ``approach:``, metadata, study files) are the
members' values."""
from __future__ import annotations

import enum


class Approach(enum.StrEnum):
    """How the system is split into units (a ``str``: ``Approach.COARSE == "coarse"``)."""

    INTERMEDIATE = "intermediate"  # one unit for the vehicle, one per arm (Figure 8)
    REFINED = "refined"  # one unit per link (Figure 7)
    COARSE = "coarse"  # the whole system as one unit: the monolithic reference (Figure 9)

    @property
    def cosim(self) -> bool:
        """Run through FMUs (refined, intermediate), not the monolithic simulator."""
        return self is not Approach.COARSE

    @classmethod
    def parse(cls, value, where: str = "approach", allowed: tuple[Approach, ...] | None = None) -> Approach:
        """``value`` (a member or its string) as a member; ValueError naming ``where`` and the
        allowed values otherwise."""
        allowed = tuple(cls) if allowed is None else allowed
        try:
            a = cls(value)
        except ValueError:
            a = None
        if a not in allowed:
            raise ValueError(f"{where}: expected one of {', '.join(allowed)}, got {value!r}")
        return a


APPROACHES = tuple(a.value for a in Approach)  # "intermediate", "refined", "coarse" (CLI order)
COSIM_APPROACHES = (Approach.INTERMEDIATE, Approach.REFINED)  # through the FMUs
