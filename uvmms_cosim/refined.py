"""The refined approach's wiring (paper Section 5.3, Figure 7): every arm a chain of link
units, link 1 on the vehicle's port A_k, link l+1 on link l's port C1.

Down each chain: the motion of the parent frame (vC -> vA, aC -> aA, QC -> QA, pC -> pA);
up: the child's articulated inertia and bias (Ma -> MaC_1, b -> bC_1), folded by the
parent into its own. The graph stays acyclic (vC depends on vA only, Ma on MaC only, b
on the motion and on MaC, bC; aC on everything), so one dependency-ordered sweep makes a
communication point consistent, exactly as for the intermediate approach.

Recorded signals keep the intermediate approach's names: ``arm1.q_2`` is link unit
``arm1_link2``'s ``q_1``; the joint wrench through joint l (link l's F_1, what the link
exchanges with its parent) is recorded as ``arm1.F_l_*``.
"""
from __future__ import annotations

from fmus.build import link_name

from orchestrator.ports import PortBoard
from orchestrator.system import Component, Connection
from .wiring import hang, plant_connections


def chain_lengths(model) -> dict[str, int]:
    """Arm name -> number of links."""
    return {a.name: len(a.joints) for a in model.spec.arms}


def link_components(model, paths: dict, q0, qd0, n_sub: int) -> list[Component]:
    """One component per link; q0, qd0: the whole system's initial joint vectors."""
    comps = []
    for k, (arm, L) in enumerate(chain_lengths(model).items()):
        sl = model.arm_slice(k)
        for l in range(1, L + 1):
            j = sl.start + l - 1
            name = link_name(arm, l)
            comps.append(Component(name, str(paths[name]), {"q0_1": float(q0[j]), "qd0_1": float(qd0[j]),
                                                             "n_substeps": n_sub}))
    return comps


def link_connections(board: PortBoard, model, vehicle: str = "vehicle") -> list[Connection]:
    """Vehicle -> first links (as the intermediate approach's arms), then each chain: link
    l+1 hangs at link l's port C1."""
    chains = chain_lengths(model)
    cons = plant_connections(board, vehicle, [link_name(a, 1) for a in chains])
    for arm, L in chains.items():
        for l in range(1, L):
            cons += hang(board, link_name(arm, l), "C1", link_name(arm, l + 1))
    return cons


def plant_names(model) -> list[str]:
    """Every link unit (the units a current feeds besides the vehicle)."""
    return [link_name(a, l) for a, L in chain_lengths(model).items() for l in range(1, L + 1)]


def joint_variable(arm: str, l: int, var: str) -> tuple[str, str]:
    """(component, variable) of joint l's ``var`` (q, qd, tau) in the refined approach."""
    return link_name(arm, l), f"{var}_1"


def aliases(model) -> dict[str, str]:
    """Refined "component.variable" -> the intermediate approach's name for it."""
    out = {}
    for arm, L in chain_lengths(model).items():
        for l in range(1, L + 1):
            c = link_name(arm, l)
            out.update({f"{c}.{v}_1": f"{arm}.{v}_{l}" for v in ("q", "qd", "qdd", "tau")})
            out.update({f"{c}.F_1_{i}": f"{arm}.F_{l}_{i}" for i in range(1, 7)})
        out.update({f"{link_name(arm, 1)}.w_{i}": f"{arm}.w_{i}" for i in range(1, 7)})
        out.update({f"{link_name(arm, L)}.p_ee_{i}": f"{arm}.p_ee_{i}" for i in (1, 2, 3)})
    return out


def refined_signals(model, signals: list[str]) -> tuple[list[str], dict[str, str]]:
    """The intermediate-named signals as the link units' variables, plus every joint
    wrench; and the renaming back (refined name -> recorded name)."""
    back = aliases(model)
    fwd = {v: k for k, v in back.items()}
    sig = [fwd.get(s, s) for s in signals]
    sig += [k for k, v in back.items() if ".F_" in v and k not in sig]
    return sig, back
