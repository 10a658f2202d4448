"""Frozen syntax-tree classes without ``dataclass``'s start-up cost (:func:`node`), and lark's
``ast_utils`` markers the transformer reads (:class:`Ast`, :class:`AsList`, :class:`WithMeta`)."""

from __future__ import annotations

import re
from typing import TypeVar, dataclass_transform

from vibcalc.records import frozen_record


# lark's ast_utils markers (that module imports the whole lark package): a statement class is an Ast,
# built from one list (AsList) or from its children, with the tree's positions (WithMeta)
class Ast:
    """A class :func:`vibcalc.lang.syntax.transformer` makes a rule of (lark's ``ast_utils.Ast``)."""


class AsList:
    """Built from the rule's children as one list (lark's ``ast_utils.AsList``)."""


class WithMeta:
    """Built with the tree's positions (lark's ``ast_utils.WithMeta``)."""


def camel_to_snake(name: str) -> str:
    """``SpringBetween`` → ``spring_between`` (lark's ``ast_utils.camel_to_snake``)."""
    return re.sub(r"(?<!^)(?=[A-Z])", "_", name).lower()


_C = TypeVar("_C", bound=type)


@dataclass_transform(frozen_default=True)
def node(cls: _C) -> _C:
    """``@dataclass(frozen=True)`` for the syntax tree, without its per-class cost
    (:func:`vibcalc.records.frozen_record`; tests/test_nodes.py compares every class with the real
    ``dataclass``)."""
    return frozen_record(cls)
