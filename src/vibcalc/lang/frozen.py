"""Frozen syntax-tree classes without ``dataclass``'s start-up cost (:func:`node`), and lark's
``ast_utils`` markers the transformer reads (:class:`Ast`, :class:`AsList`, :class:`WithMeta`)."""

from __future__ import annotations

import dataclasses
import re
from operator import attrgetter
from typing import Any, TypeVar, dataclass_transform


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
    """``@dataclass(frozen=True)`` for the syntax tree, without its per-class cost.

    ``dataclass`` compiles six methods per class from source (≈ 0.25 ms each: 15–25 ms of every run's start
    for these 43 classes). Here the same methods are shared and read the field names from the class:
    the same constructor (positional or keyword, the same defaults), ``==`` and ``hash`` over the fields
    in order, the same ``repr``, ``FrozenInstanceError`` on assignment, real ``dataclasses.Field``
    objects (``fields``, ``replace`` and ``is_dataclass`` work) and the docstring ``dataclass`` would give
    (tests/test_nodes.py compares every class with the real ``dataclass``).
    """
    fields: dict[str, dataclasses.Field] = {}
    for base in reversed(cls.__mro__[1:]):
        fields.update(base.__dict__.get("__dataclass_fields__", {}))
    for name, annotation in cls.__dict__.get("__annotations__", {}).items():
        if isinstance(annotation, str) and annotation.startswith(("ClassVar", "typing.ClassVar")):
            continue
        default = cls.__dict__.get(name, dataclasses.MISSING)
        f: dataclasses.Field = dataclasses.field(default=default)
        f.name, f.type = name, annotation
        f.kw_only = False  # type: ignore[assignment]  # as dataclass sets it
        f._field_type = dataclasses._FIELD  # type: ignore[attr-defined]  # what dataclasses.fields() selects
        fields[name] = f
    names = tuple(fields)
    cls.__dataclass_fields__ = fields  # type: ignore[attr-defined]
    cls._node_names = names  # type: ignore[attr-defined]
    cls._node_defaults = {  # type: ignore[attr-defined]
        n: f.default for n, f in fields.items() if f.default is not dataclasses.MISSING
    }
    get = attrgetter(*names)
    cls._node_values = get if len(names) > 1 else staticmethod(lambda obj: (get(obj),))  # type: ignore[attr-defined]
    cls.__match_args__ = names  # type: ignore[attr-defined, misc]
    for method in (_init, _repr, _eq, _hash, _setattr, _delattr):
        setattr(cls, method.__name__, method)
    if cls.__dict__.get("__doc__") is None:
        cls.__doc__ = cls.__name__ + _signature(fields)
    return cls


def _signature(fields: dict[str, dataclasses.Field]) -> str:
    """``(span: 'Span', text: 'str')``: the text ``dataclass`` takes from ``inspect.signature``."""
    parts = [
        f"{n}: {f.type!r}" + ("" if f.default is dataclasses.MISSING else f" = {f.default!r}")
        for n, f in fields.items()
    ]
    return "(" + ", ".join(parts) + ")"


def _init(self, *args: Any, **kwargs: Any) -> None:
    names = self._node_names
    setter = object.__setattr__
    if len(args) > len(names):
        raise TypeError(
            f"{type(self).__qualname__}.__init__() takes {len(names) + 1} positional arguments"
            f" but {len(args) + 1} were given"
        )
    for name, value in zip(names, args):
        setter(self, name, value)
    if len(args) == len(names) and not kwargs:
        return
    for name in names[: len(args)]:
        if name in kwargs:
            raise TypeError(f"{type(self).__qualname__}.__init__() got multiple values for argument '{name}'")
    defaults = self._node_defaults
    missing = []
    for name in names[len(args) :]:
        if name in kwargs:
            setter(self, name, kwargs.pop(name))
        elif name in defaults:
            setter(self, name, defaults[name])
        else:
            missing.append(name)
    if kwargs:
        raise TypeError(
            f"{type(self).__qualname__}.__init__() got an unexpected keyword argument '{next(iter(kwargs))}'"
        )
    if missing:
        raise TypeError(
            f"{type(self).__qualname__}.__init__() missing {len(missing)} required argument(s): "
            + ", ".join(f"'{n}'" for n in missing)
        )


_init.__name__ = "__init__"


def _repr(self) -> str:
    inner = ", ".join(f"{n}={getattr(self, n)!r}" for n in self._node_names)
    return f"{type(self).__qualname__}({inner})"


_repr.__name__ = "__repr__"


def _eq(self, other: Any) -> Any:
    if other.__class__ is self.__class__:
        return self._node_values(self) == self._node_values(other)
    return NotImplemented


_eq.__name__ = "__eq__"


def _hash(self) -> int:
    return hash(self._node_values(self))


_hash.__name__ = "__hash__"


def _setattr(self, name: str, value: Any) -> None:
    raise dataclasses.FrozenInstanceError(f"cannot assign to field {name!r}")


_setattr.__name__ = "__setattr__"


def _delattr(self, name: str) -> None:
    raise dataclasses.FrozenInstanceError(f"cannot delete field {name!r}")


_delattr.__name__ = "__delattr__"
