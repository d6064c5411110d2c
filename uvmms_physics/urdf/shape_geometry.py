"""URDF collision geometry -> the system file's ``shape`` of a body (docs/hydrodynamics.md).

Cylinders, boxes and spheres map exactly (a URDF cylinder lies along z of its frame).
A mesh becomes the box that bounds it in its own frame (scaled), with a message: the
shape-derived added mass and drag of a box are a stand-in, and its volume is the box's.
"""
from __future__ import annotations

import contextlib
import contextvars
import math
from pathlib import Path

import numpy as np

from .. import spatial
from .read import UrdfError

_MESH_CTX = contextvars.ContextVar("uvmms_urdf_mesh_ctx", default=(Path("."), (), "<urdf>"))


@contextlib.contextmanager
def mesh_context(base_dir, package_dirs, source):
    tok = _MESH_CTX.set((Path(base_dir), tuple(Path(p) for p in package_dirs), source))
    try:
        yield
    finally:
        _MESH_CTX.reset(tok)


def _vec(v):
    return [0.0 if abs(x) < 1e-15 else float(x) for x in v]


def _resolve(filename: str, element: str) -> Path:
    base, pkgs, source = _MESH_CTX.get()
    if filename.startswith("package://"):
        rest = filename[len("package://"):]
        pkg, _, rel = rest.partition("/")
        for d in pkgs:
            for cand in (d / pkg / rel, d / rel):
                if cand.is_file():
                    return cand
        raise UrdfError(source, element, f"mesh {filename!r} cannot be read: package '{pkg}' not found "
                                         f"(give its folder with --package-dir)")
    if filename.startswith("file://"):
        filename = filename[len("file://"):]
    p = Path(filename)
    p = p if p.is_absolute() else base / p
    if not p.is_file():
        raise UrdfError(source, element, f"mesh {filename!r} cannot be read: no such file {p}")
    return p


def _mesh_box(mesh, element):
    import trimesh
    _, _, source = _MESH_CTX.get()
    path = _resolve(mesh.filename, element)
    try:
        m = trimesh.load(str(path), force="mesh")
        bounds = np.asarray(m.bounds, dtype=float)
    except Exception as exc:  # trimesh raises many kinds for unreadable files
        raise UrdfError(source, element, f"mesh {mesh.filename!r} cannot be read: {type(exc).__name__}: {exc}") from None
    if bounds.shape != (2, 3) or not np.all(np.isfinite(bounds)):
        raise UrdfError(source, element, f"mesh {mesh.filename!r} cannot be read: no vertices")
    scale = np.ones(3) if mesh.scale is None else np.broadcast_to(np.asarray(mesh.scale, dtype=float), (3,))
    lo, hi = bounds[0] * scale, bounds[1] * scale
    lo, hi = np.minimum(lo, hi), np.maximum(lo, hi)
    return hi - lo, 0.5 * (lo + hi), path


def shape_mapping(geom, T, element: str, notes: list) -> dict | None:
    """The shape mapping (with its volume under '_volume') of a yourdfpy Geometry at pose T
    in the body frame; None for a geometry with nothing in it."""
    R, p = T[:3, :3], T[:3, 3]
    if geom is None:
        return None
    if geom.sphere is not None:
        r = float(geom.sphere.radius)
        return {"type": "sphere", "radius": r, "center": _vec(p), "_volume": 4.0 / 3.0 * math.pi * r ** 3}
    if geom.cylinder is not None:
        r, length = float(geom.cylinder.radius), float(geom.cylinder.length)
        out = {"type": "cylinder", "radius": r, "length": length, "center": _vec(p)}
        ax = R[:, 2]
        for name, e in zip("xyz", np.eye(3)):
            if abs(abs(ax @ e) - 1.0) < 1e-12:  # along a body axis: no rotation needed
                out["axis"] = name
                break
        else:
            out["axis"] = "z"
            out["rpy"] = _vec(spatial.rpy_from_rot(R))
        out["_volume"] = math.pi * r * r * length
        return out
    if geom.box is not None:
        size = np.asarray(geom.box.size, dtype=float)
        out = {"type": "box", "size": _vec(size), "center": _vec(p)}
        if np.max(np.abs(R - np.eye(3))) > 1e-15:
            out["rpy"] = _vec(spatial.rpy_from_rot(R))
        out["_volume"] = float(np.prod(size))
        return out
    if geom.mesh is not None:
        size, c, path = _mesh_box(geom.mesh, element)
        if np.any(size <= 0):
            notes.append(f"{element}: mesh {path.name} is flat; left out")
            return None
        out = {"type": "box", "size": _vec(size), "center": _vec(R @ c + p)}
        if np.max(np.abs(R - np.eye(3))) > 1e-15:
            out["rpy"] = _vec(spatial.rpy_from_rot(R))
        notes.append(f"{element}: mesh {path.name}: its bounding box {size[0]:.4g} x {size[1]:.4g} x {size[2]:.4g} m "
                     "stands in for its buoyancy and hydrodynamics")
        out["_volume"] = float(np.prod(size))
        return out
    return None
