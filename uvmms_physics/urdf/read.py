"""Reading a URDF (or xacro) file with a well-kept library (yourdfpy; xacro for macros),
every failure as one line that names the file and the element."""
from __future__ import annotations

import io
from pathlib import Path


class UrdfError(ValueError):
    """A URDF that cannot become an arm: ``file: element: what is wrong``."""

    def __init__(self, source: str, element: str, message: str):
        self.source, self.element = source, element
        super().__init__(f"{source}: {element}: {message}" if element else f"{source}: {message}")


def _libs():
    try:
        import yourdfpy  # noqa: F401
    except ImportError as exc:  # pragma: no cover - the extra is part of the test install
        raise UrdfError("urdf", "", f"reading URDF needs the 'urdf' extra (pip install '.[urdf]'): {exc}") from None
    return yourdfpy


def expand_xacro(path: Path, args: dict | None = None) -> str:
    """The URDF text of a xacro file, with ``args`` as xacro arguments (name -> value)."""
    try:
        import xacro
    except ImportError as exc:  # pragma: no cover
        raise UrdfError(str(path), "", f"expanding xacro needs the 'urdf' extra (pip install '.[urdf]'): {exc}") from None
    mappings = {str(k): str(v) for k, v in (args or {}).items()}
    try:
        doc = xacro.process_file(str(path), mappings=mappings)
    except xacro.XacroException as exc:
        msg = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
        hint = " (give it with --xacro-arg NAME=VALUE, or urdf.args in the system file)" if "arg" in msg.lower() else ""
        raise UrdfError(str(path), "xacro", f"{msg}{hint}") from None
    except Exception as exc:  # xacro raises plain exceptions for unreadable XML and missing includes
        raise UrdfError(str(path), "xacro", f"{type(exc).__name__}: {str(exc).strip().splitlines()[0] if str(exc).strip() else ''}") from None
    return doc.toprettyxml(indent="  ")


def load_robot(path, args: dict | None = None):
    """(yourdfpy's Robot, the URDF text) of a .urdf or .urdf.xacro / .xacro file (no meshes
    loaded; xacro expanded once)."""
    path = Path(path)
    if not path.is_file():
        raise UrdfError(str(path), "", "no such file")
    if path.suffix == ".xacro":
        text = expand_xacro(path, args)
    else:
        if args:
            raise UrdfError(str(path), "", "xacro arguments given for a file that is not .xacro")
        try:
            text = path.read_text(encoding="utf-8")
        except (OSError, UnicodeDecodeError) as exc:
            raise UrdfError(str(path), "", f"cannot read the file: {exc}") from None
    return parse_robot(text, str(path)), text


def parse_robot(text: str, source: str):
    yourdfpy = _libs()
    from lxml import etree
    try:
        root = etree.fromstring(text.encode("utf-8"), parser=etree.XMLParser(remove_comments=True, resolve_entities=False,
                                                                              no_network=True))
    except etree.XMLSyntaxError as exc:
        raise UrdfError(source, f"line {exc.lineno}" if getattr(exc, "lineno", None) else "", f"not XML: {exc.msg}") from None
    if root.tag != "robot":
        raise UrdfError(source, f"<{root.tag}>", "expected a <robot> root element")
    for el in root.iter("joint"):
        if el.get("type") is None and el.getparent() is root:
            raise UrdfError(source, f"joint '{el.get('name')}'", "has no type attribute")
    try:
        urdf = yourdfpy.URDF.load(io.BytesIO(text.encode("utf-8")), build_scene_graph=False, load_meshes=False,
                                  build_collision_scene_graph=False, load_collision_meshes=False)
    except (ValueError, TypeError, KeyError, AttributeError) as exc:
        raise UrdfError(source, "", f"malformed URDF: {exc}") from None
    return urdf.robot


NO_LIMIT = 1e9  # in an exported URDF, stands for "no limit" where URDF requires a number (velocity, effort, stops)
EXT_NS = "urn:uvmms:urdf:1"  # uvmms's own data in an exported URDF (fluid data, joint hardware)


def raw_extras(text: str, source: str) -> dict:
    """{("link"|"joint", name): {"body"|"joint": data}} from <uvmms:body>/<uvmms:joint>
    elements (JSON) that ``uvmms export-urdf`` writes; URDF readers ignore them."""
    import json

    from lxml import etree
    root = etree.fromstring(text.encode("utf-8"),
                            parser=etree.XMLParser(resolve_entities=False, no_network=True))
    out: dict = {}
    for kind in ("link", "joint"):
        for el in root.findall(kind):
            for tag in ("body", "joint"):
                ext = el.find(f"{{{EXT_NS}}}{tag}")
                if ext is not None and ext.text:
                    try:
                        out.setdefault((kind, el.get("name")), {})[tag] = json.loads(ext.text)
                    except ValueError as exc:
                        raise UrdfError(source, f"{kind} '{el.get('name')}' <uvmms:{tag}>", f"not JSON: {exc}") from None
    return out
