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
    if sb is not None:
        out += _link_findings(scenario, sb)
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


def _link_findings(scenario, sb) -> list[tuple[str, str, str]]:
    """The contact on an arm's links is sampled at every integration step h_i and held over
    it (``link_contact``): a link of mass m on one sphere is stable only when the held
    spring-damper decays (``contact.stable_held``: k h_i < 2 c and c h_i < 2 m, about);
    the link's own mass stands for the arm's effective mass at the sphere."""
    from .contact import max_stable_stiffness, stable_held

    h = min(float(scenario.integration_step), float(scenario.step_size))
    k, c = sb.contact.stiffness, sb.contact.damping
    out = []
    for a in scenario.model.spec.arms:
        if a.contacts is None or not len(a.contacts):
            continue
        for l in sorted({int(x) for x in a.contacts.link}):
            m = float(a.joints[l - 1].link.mass)
            if not stable_held(m, k, c, h):
                kmax = max_stable_stiffness(m, c, h)
                out.append(("warning", "seabed.contact.stiffness",
                            f"{k:g} N/m with damping {c:g} N s/m is not stable on arm {a.name}'s link {l} ({m:g} kg) "
                            f"at the integration step {h:g} s (the contact on links is held over it): "
                            + (f"k < {kmax:.4g} N/m" if kmax > 0 else f"no stiffness is: damping c < 2 m / h = "
                                                                      f"{2 * m / h:.4g} N s/m")))
    return out
