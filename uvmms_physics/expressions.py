"""The number grammar of system and scenario files: a YAML number, or a small arithmetic
expression of decimal numbers, ``pi``, ``+ - * /``, unary signs and parentheses ("pi/2",
"-3*pi/4", "(1 + 2) * 1e-3"), evaluated here without running code (no names, no calls,
no ``**``). Shared by the system-file reader, its written-field checks, the URDF export and
the scenario references."""
from __future__ import annotations

import ast
import math
import operator

_OPS = {ast.Add: operator.add, ast.Sub: operator.sub, ast.Mult: operator.mul, ast.Div: operator.truediv}


def eval_expr(text: str) -> float:
    """The value of an expression (module docstring); ValueError/SyntaxError/ZeroDivisionError
    for anything else."""
    def ev(node):
        if isinstance(node, ast.Expression):
            return ev(node.body)
        if isinstance(node, ast.Constant) and isinstance(node.value, (int, float)) and not isinstance(node.value, bool):
            return float(node.value)
        if isinstance(node, ast.Name) and node.id == "pi":
            return math.pi
        if isinstance(node, ast.BinOp) and type(node.op) in _OPS:
            return _OPS[type(node.op)](ev(node.left), ev(node.right))
        if isinstance(node, ast.UnaryOp) and isinstance(node.op, (ast.USub, ast.UAdd)):
            v = ev(node.operand)
            return -v if isinstance(node.op, ast.USub) else v
        raise ValueError
    return ev(ast.parse(text.strip(), mode="eval"))
