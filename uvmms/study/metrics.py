"""Metrics of one run: a quantity of the run's summary (``uvmms.summary.summarize``) by a
path into its dict, or an expression over the recorded signals, over a time window.

Expressions are read by a small evaluator, never ``eval``: numbers, ``pi``, the recorded
columns by name (``vehicle.p_1``, ``alpha.q_2``, ``time``), + - * / ** and the functions
in FUNCTIONS. ``max(sqrt(vehicle.p_1**2 + vehicle.p_2**2 + vehicle.p_3**2))`` is the peak
distance of the vehicle from the origin."""
from __future__ import annotations

import ast
import math
import operator
from dataclasses import dataclass

import numpy as np

from . import paths


def _rms(x):
    return np.sqrt(np.mean(np.square(x)))


FUNCTIONS = {  # name -> (function, number of arguments or None for any)
    "abs": (np.abs, 1), "sqrt": (np.sqrt, 1), "exp": (np.exp, 1), "log": (np.log, 1),
    "sin": (np.sin, 1), "cos": (np.cos, 1), "degrees": (np.degrees, 1),
    "max": (np.max, 1), "min": (np.min, 1), "mean": (np.mean, 1), "rms": (_rms, 1), "std": (np.std, 1),
    "sum": (np.sum, 1), "ptp": (np.ptp, 1), "first": (lambda x: np.asarray(x)[0], 1),
    "last": (lambda x: np.asarray(x)[-1], 1), "percentile": (np.percentile, 2),
    "norm": (lambda *xs: np.sqrt(sum(np.square(x) for x in xs)), None),
    "maximum": (np.maximum, 2), "minimum": (np.minimum, 2),
}
_BINOPS = {ast.Add: operator.add, ast.Sub: operator.sub, ast.Mult: operator.mul, ast.Div: operator.truediv,
           ast.Pow: operator.pow}
SUMMARY_SECTIONS = ("vehicle_tracking", "joint_tracking", "induced_motion", "passive_excursion", "reactions",
                    "thrust", "allocation", "depth_hold", "time")
MAX_EXPRESSION = 2000  # characters
MAX_DEPTH = 64  # nesting of the expression's tree (the evaluator recurses once a level)


class MetricError(ValueError):
    pass


def _column_name(node) -> str | None:
    """``vehicle.p_1`` (an attribute chain of names) -> "vehicle.p_1"; a bare name -> itself."""
    parts = []
    while isinstance(node, ast.Attribute):
        parts.append(node.attr)
        node = node.value
    if not isinstance(node, ast.Name):
        return None
    return ".".join([node.id, *reversed(parts)])


def parse_expression(text: str) -> ast.Expression:
    """The expression's tree, checked: only the allowed syntax (MetricError says what is not)."""
    if not isinstance(text, str) or not text.strip():
        raise MetricError(f"expected an expression over recorded signals, got {text!r}")
    if len(text) > MAX_EXPRESSION:
        raise MetricError(f"expression longer than {MAX_EXPRESSION} characters")
    try:
        tree = ast.parse(text.strip(), mode="eval")
    except SyntaxError as exc:
        raise MetricError(f"{text!r} is not an expression: {exc.msg}") from None
    if _depth(tree) > MAX_DEPTH:
        raise MetricError(f"expression nested more than {MAX_DEPTH} levels deep")
    for node in ast.walk(tree):
        if isinstance(node, ast.Call):
            if not isinstance(node.func, ast.Name) or node.func.id not in FUNCTIONS:
                raise MetricError(f"{ast.unparse(node.func)!r} is not a known function "
                                  f"(known: {', '.join(FUNCTIONS)})")
            n = FUNCTIONS[node.func.id][1]
            if node.keywords or (n is not None and len(node.args) != n):
                raise MetricError(f"{node.func.id}() takes {n} argument(s)")
        elif not isinstance(node, (ast.Expression, ast.BinOp, ast.UnaryOp, ast.Constant, ast.Name, ast.Attribute,
                                   ast.Load, ast.USub, ast.UAdd, *_BINOPS)):
            raise MetricError(f"{text!r}: {type(node).__name__} is not allowed (numbers, signals, + - * / ** "
                              "and the known functions only)")
        if isinstance(node, ast.Constant) and (isinstance(node.value, bool) or not isinstance(node.value, (int, float))):
            raise MetricError(f"{text!r}: {node.value!r} is not a number")
        if isinstance(node, ast.Attribute) and _column_name(node) is None:
            raise MetricError(f"{text!r}: {ast.unparse(node)!r} is not a signal name")
    return tree


def _depth(tree) -> int:
    """The depth of ``tree`` (iteratively: a deep tree cannot exhaust the stack here)."""
    deepest, todo = 0, [(tree, 1)]
    while todo:
        node, d = todo.pop()
        deepest = max(deepest, d)
        if d <= MAX_DEPTH:
            todo += [(c, d + 1) for c in ast.iter_child_nodes(node)]
    return deepest


def signal_names(tree: ast.Expression) -> set[str]:
    """The recorded columns an expression reads."""
    out = set()

    def walk(node):
        if isinstance(node, (ast.Attribute, ast.Name)):
            name = _column_name(node)
            if name != "pi" and not (isinstance(node, ast.Name) and name in FUNCTIONS):
                out.add(name)
            return
        if isinstance(node, ast.Call):
            for a in node.args:
                walk(a)
            return
        for child in ast.iter_child_nodes(node):
            walk(child)
    walk(tree)
    return out


def evaluate(tree: ast.Expression, columns: dict) -> float:
    def ev(node):
        if isinstance(node, ast.Expression):
            return ev(node.body)
        if isinstance(node, ast.Constant):  # a float64: 9**9**9**9 overflows at once, never a huge int
            return np.float64(node.value)
        if isinstance(node, (ast.Name, ast.Attribute)):
            name = _column_name(node)
            return math.pi if name == "pi" else columns[name]
        if isinstance(node, ast.BinOp):
            return _BINOPS[type(node.op)](ev(node.left), ev(node.right))
        if isinstance(node, ast.UnaryOp):
            v = ev(node.operand)
            return -v if isinstance(node.op, ast.USub) else v
        if isinstance(node, ast.Call):
            return FUNCTIONS[node.func.id][0](*[ev(a) for a in node.args])
        raise MetricError(f"cannot evaluate {type(node).__name__}")  # parse_expression let it through: a bug
    try:
        with np.errstate(over="raise", divide="raise", invalid="ignore", under="ignore"):
            v = np.asarray(ev(tree), float)
    except (ArithmeticError, FloatingPointError) as exc:  # OverflowError, ZeroDivisionError, numpy's
        raise MetricError(f"cannot be computed: {exc}") from None
    if v.size != 1:
        raise MetricError(f"gives {v.size} values, not one: reduce it with max(), mean(), rms(), last() ...")
    out = float(v.reshape(()))
    if not math.isfinite(out):
        raise MetricError(f"gives {out} (a value outside a function's domain, such as sqrt or log of a "
                          "negative number, or of no samples)")
    return out


def summary_get(summary: dict, path: str):
    """The value at ``path`` in a summary dict. Paths have the syntax of parameter paths
    without the root (``vehicle_tracking.x.rms``, ``induced_motion[1].dofs.pitch.peak``);
    keys that hold a dot themselves (``joint_tracking.alpha.q1.rms``: the joint's key is
    ``alpha.q1``) are found by joining the parts that follow. PathError when nothing is there."""
    keys = paths.split(f"system.{path}")[1]  # the same syntax as a parameter path
    node, i, shown = summary, 0, ""
    while i < len(keys):
        k = keys[i]
        if isinstance(node, dict) and not isinstance(k, int) and k not in node:
            for j in range(i + 1, len(keys)):
                if isinstance(keys[j], int):
                    break
                joined = ".".join(keys[i:j + 1])
                if joined in node:
                    keys[i:j + 1] = [joined]
                    k = joined
                    break
        node = paths._step(node, k, shown, path)
        shown = f"{shown}[{k}]" if isinstance(k, int) else (f"{shown}.{k}" if shown else str(k))
        i += 1
    return node


@dataclass(frozen=True)
class Metric:
    name: str
    summary: str | None = None  # a path into the summary dict
    expr: str | None = None
    window: tuple[float, float] | None = None  # s, inclusive
    unit: str = ""  # for labels and tables; "" when not given


    def value(self, columns, units, data, scenario, summary_cache: dict) -> float:
        """The metric of one record ``(columns, units, data)``; MetricError when it cannot be computed
        (a window outside the record, a summary section the run does not have)."""
        t = data[:, 0]
        sel = np.ones(len(t), bool) if self.window is None else (t >= self.window[0] - 1e-12) & (t <= self.window[1] + 1e-12)
        if not sel.any():
            raise MetricError(f"metric {self.name!r}: no recorded sample in the window {list(self.window)} s")
        if self.expr is not None:
            cols = {c: data[sel, i] for i, c in enumerate(columns)}
            try:
                return evaluate(parse_expression(self.expr), cols)
            except MetricError as exc:
                raise MetricError(f"metric {self.name!r}: {exc}") from None
        key = None if self.window is None else tuple(self.window)
        if key not in summary_cache:
            from uvmms.summary import summarize

            summary_cache[key] = summarize(columns, units, data, scenario, tracking_window=self.window)
        try:
            v = summary_get(summary_cache[key], self.summary)
        except paths.PathError as exc:
            raise MetricError(f"metric {self.name!r}: summary {exc}") from None
        if v is None or isinstance(v, bool) or not isinstance(v, (int, float)):
            raise MetricError(f"metric {self.name!r}: summary {self.summary!r} is {v!r}, not a number")
        return float(v)


def record_values(metrics, columns, units, data, scenario) -> tuple[dict, dict]:
    """name -> value (float, NaN where it cannot be computed) and name -> message of those."""
    values, problems, cache = {}, {}, {}
    for m in metrics:
        try:
            values[m.name] = m.value(columns, units, data, scenario, cache)
        except (KeyboardInterrupt, SystemExit):
            raise
        except Exception as exc:  # any failure of one metric is NaN in its column, the others stand
            values[m.name] = math.nan
            problems[m.name] = str(exc) if isinstance(exc, MetricError) else f"metric {m.name!r}: " \
                f"{type(exc).__name__}: {exc}"
    return values, problems
