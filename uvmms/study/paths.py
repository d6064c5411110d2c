"""Parameter paths: ``system.<keys>`` or ``scenario.<keys>``, keys separated by dots, list
items by ``[i]`` (``scenario.vehicle_controller.kp[0]``,
``system.vehicle.body.hydrodynamics.added_mass.X_udot``). A path names a value the base
file already has: a typo is an error, never a new key that no reader looks at."""
from __future__ import annotations

import re
from typing import Any

ROOTS = ("system", "scenario")
_ITEM = re.compile(r"^([^\[\]]*)((?:\[\d+\])*)$")


class PathError(ValueError):
    """A path that is malformed or names nothing in its file (the message says which part)."""


def split(path: str) -> tuple[str, list]:
    """``"scenario.arms.alpha.gains.kp[0]"`` -> ``("scenario", ["arms", "alpha", "gains", "kp", 0])``."""
    if not isinstance(path, str) or not path.strip():
        raise PathError(f"expected a path like 'scenario.vehicle_controller.kp[0]', got {path!r}")
    parts = path.strip().split(".")
    if parts[0] not in ROOTS:
        raise PathError(f"{path!r}: must start with {' or '.join(r + '.' for r in ROOTS)} (the file it changes)")
    keys: list = []
    for part in parts[1:]:
        m = _ITEM.match(part)
        if not m or (not m.group(1) and not keys):
            raise PathError(f"{path!r}: cannot read {part!r} (keys are separated by '.', list items are [i])")
        if m.group(1):
            keys.append(m.group(1))
        keys += [int(i) for i in re.findall(r"\[(\d+)\]", m.group(2))]
    if not keys:
        raise PathError(f"{path!r}: names the whole {parts[0]} file; expected a value inside it")
    return parts[0], keys


def _step(node: Any, key, shown: str, path: str):
    if isinstance(key, int):
        if not isinstance(node, list):
            raise PathError(f"{path!r}: {shown} is not a list")
        if key >= len(node):
            raise PathError(f"{path!r}: {shown} has {len(node)} items, no [{key}]")
        return node[key]
    if not isinstance(node, dict):
        raise PathError(f"{path!r}: {shown or 'the file'} is not a mapping, so it has no key {key!r}")
    if key not in node:
        have = ", ".join(map(str, list(node)[:12])) + (", ..." if len(node) > 12 else "")
        raise PathError(f"{path!r}: {shown or 'the file'} has no key {key!r} (it has: {have})")
    return node[key]


def _shown(keys: list) -> str:
    out = ""
    for k in keys:
        out += f"[{k}]" if isinstance(k, int) else (f".{k}" if out else str(k))
    return out


def get(doc: dict, keys: list, path: str) -> Any:
    node = doc
    for i, k in enumerate(keys):
        node = _step(node, k, _shown(keys[:i]), path)
    return node


def put(doc: dict, keys: list, value: Any, path: str) -> None:
    """Set the value at ``keys`` (which must exist) in ``doc``, in place."""
    parent = get(doc, keys[:-1], path) if len(keys) > 1 else doc
    _step(parent, keys[-1], _shown(keys[:-1]), path)  # exists
    parent[keys[-1]] = value
