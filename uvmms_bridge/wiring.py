"""A scenario system's unit served by an external process: ``externalize`` puts an
``ExternalUnitFactory`` in place of the component's FMU (same variables, dependencies,
connections and start values), and binds its endpoint before the run starts."""
from __future__ import annotations

from orchestrator.fmi2 import describe
from orchestrator.fmu_files import model_description

from .unit import BridgeError, ExternalSpec, ExternalUnitFactory


def externalize(system, specs: dict[str, ExternalSpec]) -> dict[str, ExternalUnitFactory]:
    """Each component ``name`` of ``system`` (a SystemStructure) in ``specs`` served by its
    client: returns name -> factory (bound). BridgeError naming the unit otherwise
    (unknown unit, bad option, endpoint in use); nothing is left bound then."""
    comps = {c.name: c for c in system.components}
    bad = [n for n in specs if n not in comps]
    if bad:
        raise BridgeError(f"--external {', '.join(bad)}: no such unit (the units: {', '.join(comps)})")
    endpoints = [s.endpoint for s in specs.values()]
    dup = sorted({e for e in endpoints if endpoints.count(e) > 1})
    if dup:
        raise BridgeError(f"--external: endpoint {dup[0]} given to more than one unit (one client per endpoint)")
    made: dict[str, ExternalUnitFactory] = {}
    try:
        for name, spec in specs.items():
            c = comps[name]
            if c.unit is not None:
                variables, deps = c.unit.variables, getattr(c.unit, "dependencies", {})
            else:
                variables, deps, _ = describe(model_description(c.fmu))
            try:
                f = ExternalUnitFactory(spec, variables, deps)
                f.bind()
            except BridgeError as exc:
                raise BridgeError(f"unit {name!r}: {exc}") from None
            made[name] = f
    except BridgeError:
        for f in made.values():
            f.close()
        raise
    for name, f in made.items():
        comps[name].fmu, comps[name].unit = "", f
    return made
