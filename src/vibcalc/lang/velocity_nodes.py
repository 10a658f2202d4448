"""The syntax of the velocity constraints' statements (:mod:`vibcalc.lang.velocity` builds them): rules of
grammar.lark as :mod:`vibcalc.lang.nodes`' classes are, kept apart as nodes.py is at the module bound."""

from __future__ import annotations

from vibcalc.errors import Span
from vibcalc.lang.frozen import node
from vibcalc.lang.nodes import Ident, Node, Statement


@node
class Rolling(Statement):
    """``rolling D axis y radius r [on ground]``: the disc of frame D rolls without slip on the plane z = 0."""

    span: Span
    frame: Ident
    axis: Ident
    radius: Node
    on: Ident | None


@node
class Knife(Statement):
    """``knife at P along F.x``: the point P of a body has no velocity across the blade's direction."""

    span: Span
    at: Node
    along: Node
