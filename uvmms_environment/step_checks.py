"""What ``uvmms validate`` warns about in a scenario's tether and seabed: a contact
stiffness the step cannot hold (a held contact force gains energy unless k h < 2 c), an
undamped contact, and a tether whose starting shape reaches below the seabed (it has no
contact with the bottom). Read from the specs ``scenario_keys`` made, with the start shape
the units use (``attached``)."""
from __future__ import annotations

import numpy as np

from .attached import start_shape, steady_flow
from .scenario_keys import attachment_start, start_flow
from .tether import static_shape


def step_findings(scenario) -> list[tuple[str, str, str]]:
    """(severity, field, message) of the environment at the scenario's step: a held contact
    force on a body is stable only when k h < 2 c (``contact.max_stable_stiffness``)."""
    out = []
    sb = getattr(scenario, "seabed", None)
    if sb is not None:
        h = scenario.step_size
        k, c = sb.contact.stiffness, sb.contact.damping
        if c <= 0:
            out.append(("warning", "seabed.contact.damping", f"0: an undamped contact force held over the step "
                                                             f"({h:g} s) gains energy at every bounce; give a damping "
                                                             f">= k h / 2 = {k * h / 2:.4g} N s/m"))
        elif k * h >= 2 * c:
            out.append(("warning", "seabed.contact.stiffness", f"{k:g} N/m exceeds what the step {h:g} s allows with "
                                                               f"damping {c:g} N s/m: k < 2 c / h = "
                                                               f"{2 * c / h:.4g} N/m (a held contact force)"))
    te = getattr(scenario, "tether", None)
    if te is not None and sb is not None:  # the tether has no contact with the bottom: say so when it reaches it
        try:
            if getattr(scenario, "flow", None) is not None:  # the start shape the units use (attached.TetherRun)
                x = start_shape(te.model, te.anchor, attachment_start(scenario),
                                steady_flow(scenario.flow, scenario.start_time))
            else:
                x = static_shape(te.model, te.anchor, attachment_start(scenario), start_flow(scenario))
        except ValueError:
            x = None
        if x is not None:
            h, _ = sb.seabed.height_and_normal(x)
            if np.min(h) < 0:
                out.append(("warning", "tether.length", f"the tether's starting shape reaches {-np.min(h):.3g} m below "
                                                        "the seabed: the tether has no contact with the bottom "
                                                        "(a shorter tether, or more buoyancy)"))
    return out
