"""Bounded literal arithmetic: what Python's ``eval`` gives for answer text such as
``[[64, 48], [320, 2*120]]``, without executing anything and within fixed `Limits`.

A peer that calls ``eval`` on answer text can be made to hang or fill memory by the answer
(``9**9**9``, ``'a'*10**9``, ``[[0]*10**5]*10**5``, ``1<<10**9``). Here every intermediate value
is sized *before* it is computed: integers by their bits, strings / tuples / lists by their
elements (nested containers counted in full, shared items as often as they occur), and the
text, the syntax tree's nodes and depth and the total work are bounded too. Passing any bound
raises `OverLimit` (naming the bound); text that is not literal arithmetic raises `NotLiteral`;
ordinary arithmetic errors (``1/0``, ``1.0e308**2``, ``[1] + (1,)``) raise what ``eval`` would.
The bounds are counts, not a clock: the same text always gets the same verdict.
"""

from __future__ import annotations

import ast
import operator
from typing import NamedTuple


class OverLimit(ValueError):
    """Evaluating the text would pass one of the `Limits` (the message names which)."""


class NotLiteral(ValueError):
    """The text is not literal arithmetic (names, calls, comparisons, string formatting, ...)."""


class Limits(NamedTuple):
    """Bounds of `evaluate`; every one a positive integer."""

    chars: int = 200_000  # length of the text parsed
    nodes: int = 100_000  # syntax-tree nodes evaluated
    depth: int = 100  # syntax-tree nesting
    int_bits: int = 16_384  # magnitude of every integer (10**4096 has 13_607 bits)
    size: int = 1_000_000  # elements of every value (characters of a string, items of nested containers)
    work: int = 10_000_000  # elements and integer words produced, summed over every operation

    def check(self) -> Limits:
        """Itself, or ValueError naming a bound that is not a positive integer."""
        for name, value in self._asdict().items():
            if not isinstance(value, int) or isinstance(value, bool) or value < 1:
                raise ValueError(f"Limits.{name} must be a positive integer, got {value!r}")
        return self


LIMITS = Limits()

_NUMBER = (int, float, complex)  # bool is an int
_SEQUENCE = (str, bytes, list, tuple)
_BINARY = {ast.Add: operator.add, ast.Sub: operator.sub, ast.Mult: operator.mul, ast.Div: operator.truediv,
           ast.FloorDiv: operator.floordiv, ast.Mod: operator.mod, ast.Pow: operator.pow,
           ast.LShift: operator.lshift, ast.RShift: operator.rshift, ast.BitAnd: operator.and_,
           ast.BitOr: operator.or_, ast.BitXor: operator.xor}
_UNARY = {ast.UAdd: operator.pos, ast.USub: operator.neg, ast.Invert: operator.invert}


def _bits(value) -> int:
    return abs(value).bit_length() if isinstance(value, int) else 0


class _Evaluator:
    """One evaluation: the limits and the work and nodes spent so far."""

    def __init__(self, limits: Limits):
        self.limits = limits
        self.work = 0
        self.nodes = 0

    def spend(self, amount: int) -> None:
        self.work += amount
        if self.work > self.limits.work:
            raise OverLimit(f"more than {self.limits.work} elements and integer words produced")

    def sized(self, size: int) -> int:
        if size > self.limits.size:
            raise OverLimit(f"a value of more than {self.limits.size} elements")
        self.spend(size)
        return size

    def integer(self, bits: int) -> None:
        if bits > self.limits.int_bits:
            raise OverLimit(f"an integer of more than {self.limits.int_bits} bits")
        self.spend(bits // 64 + 1)

    def value(self, node, depth: int = 0):
        """``(value, size)`` of `node`."""
        self.nodes += 1
        if self.nodes > self.limits.nodes:
            raise OverLimit(f"more than {self.limits.nodes} syntax nodes")
        if depth > self.limits.depth:
            raise OverLimit(f"nested more than {self.limits.depth} levels")
        if isinstance(node, ast.Constant):
            return self.constant(node.value)
        if isinstance(node, (ast.List, ast.Tuple)):
            pairs = [self.value(e, depth + 1) for e in node.elts]
            items = [v for v, _ in pairs]
            size = self.sized(1 + sum(s for _, s in pairs))
            return (items if isinstance(node, ast.List) else tuple(items)), size
        if isinstance(node, ast.UnaryOp) and type(node.op) in _UNARY:
            operand, size = self.value(node.operand, depth + 1)
            out = _UNARY[type(node.op)](operand)
            self.integer(_bits(out))
            return out, size
        if isinstance(node, ast.BinOp) and type(node.op) in _BINARY:
            left, lsize = self.value(node.left, depth + 1)
            right, rsize = self.value(node.right, depth + 1)
            return self.binary(type(node.op), left, lsize, right, rsize)
        raise NotLiteral(f"not literal arithmetic: {type(node).__name__}")

    def constant(self, value):
        if isinstance(value, (str, bytes)):
            return value, self.sized(max(1, len(value)))
        self.integer(_bits(value))
        return value, 1

    def binary(self, op, left, lsize, right, rsize):
        if isinstance(left, _SEQUENCE) or isinstance(right, _SEQUENCE):
            size = self.sequence_size(op, left, lsize, right, rsize)
            return _BINARY[op](left, right), size
        if isinstance(left, int) and isinstance(right, int):
            self.integer(self.int_result_bits(op, left, right))
        out = _BINARY[op](left, right)
        self.integer(_bits(out))
        return out, 1

    def sequence_size(self, op, left, lsize, right, rsize) -> int:
        """The size of ``left op right`` where one is a sequence, checked before it is built."""
        if op is ast.Mod and isinstance(left, (str, bytes)):
            raise NotLiteral("string formatting is not evaluated")
        if op is ast.Add and type(left) is type(right):
            return self.sized(lsize + rsize - (0 if isinstance(left, (str, bytes)) else 1))
        if op is ast.Mult:
            seq, ssize, times = (left, lsize, right) if isinstance(left, _SEQUENCE) else (right, rsize, left)
            if isinstance(times, int):
                inner = ssize if isinstance(seq, (str, bytes)) else ssize - 1
                return self.sized(1 + inner * max(0, times))
        return 1  # any other combination raises TypeError on evaluation, as eval does

    def int_result_bits(self, op, left: int, right: int) -> int:
        """A lower bound of the bits of ``left op right`` (integers), before it is computed (the
        result, checked after, has at most twice as many)."""
        a, b = _bits(left), _bits(right)
        if op is ast.Pow:
            return 0 if right < 0 or abs(left) <= 1 else (a - 1) * right + 1
        if op is ast.Mult:
            return a + b - 1
        if op is ast.LShift:
            return 0 if left == 0 or right < 0 else a + right
        return 0


def evaluate(text: str, limits: Limits = LIMITS):
    """The value of `text` when it is literals, lists / tuples and unary / binary arithmetic on
    them (``+ - * / // % ** << >> & | ^ ~``), within `limits`; `OverLimit` beyond them,
    `NotLiteral` for anything else, the arithmetic's own errors as ``eval`` raises them."""
    limits.check()
    if len(text) > limits.chars:
        raise OverLimit(f"text of more than {limits.chars} characters")
    tree = ast.parse(text, mode="eval")
    return _Evaluator(limits).value(tree.body)[0]
