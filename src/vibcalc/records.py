"""``@dataclass`` and ``@dataclass(frozen=True)`` without their start-up cost: :func:`record`, :func:`frozen_record`.

``dataclass`` compiles its generated methods from source for every class (``exec`` of six functions for a
frozen class, three for a mutable one: ≈ 0.5–0.9 ms a class, ≈ 80 ms of a 1-DOF run's CPU for the 82
classes it creates, bench/startup.py). Here the same methods are shared by every class and read its
field names from it: the same constructor (positional or keyword, the same defaults and
``default_factory``, ``__post_init__``), ``==`` over the fields in order, ``hash`` (frozen) or none
(mutable), the same ``repr``, ``FrozenInstanceError`` on assignment to a frozen one, real
``dataclasses.Field`` objects (``fields``, ``replace``, ``asdict`` and ``is_dataclass`` work) and the
docstring ``dataclass`` would give. Only what vibcalc's classes use: no ``order``, ``slots``,
``kw_only``, ``InitVar`` or per-field ``init``/``repr``/``compare`` (refused where asked). A method the
class defines itself is kept, as ``dataclass`` keeps it. tests/test_records.py compares every class made
with these with the real ``dataclass`` made from the same module text.

>>> @frozen_record
... class Pair:
...     a: int
...     b: int = 2
>>> Pair(1), Pair(1) == Pair(1, 2), hash(Pair(1)) == hash(Pair(1, 2))
(Pair(a=1, b=2), True, True)
"""

from __future__ import annotations

import dataclasses
import sys
from operator import attrgetter
from reprlib import recursive_repr
from typing import Any, TypeVar, cast, dataclass_transform

_C = TypeVar("_C", bound=type)
_MISSING: Any = dataclasses.MISSING

# The shared methods read what ``dataclass`` does on the Python the suite runs on (3.11: class
# ``__annotations__`` in the namespace, ``_DataclassParams``' fields, ``Field._field_type``); on any other
# Python the real ``dataclass`` makes the classes, so a change there costs start-up time, never behaviour.
FAST = sys.version_info[:2] == (3, 11)


@dataclass_transform(field_specifiers=(dataclasses.field,))
def record(cls: _C) -> _C:
    """``@dataclass`` (mutable: ``==`` over the fields, unhashable) without its per-class compile."""
    return _make(cls, frozen=False) if FAST else cast(_C, dataclasses.dataclass(cls))


@dataclass_transform(frozen_default=True, field_specifiers=(dataclasses.field,))
def frozen_record(cls: _C) -> _C:
    """``@dataclass(frozen=True)`` (``==`` and ``hash`` over the fields) without its per-class compile."""
    return _make(cls, frozen=True) if FAST else cast(_C, dataclasses.dataclass(frozen=True)(cls))


def _params(frozen: bool) -> Any:
    """What ``dataclass`` stores as ``__dataclass_params__`` (a dataclass subclassing one reads it)."""
    params: Any = getattr(dataclasses, "_DataclassParams")  # noqa: B009  # private: not in the stubs
    try:
        return params(True, True, True, False, False, frozen)
    except TypeError:  # another Python's fields (3.12 adds four): a real dataclass's own
        return dataclasses.dataclass(frozen=frozen)(type("_Params", (), {})).__dataclass_params__  # type: ignore[attr-defined]


_PARAMS = {frozen: _params(frozen) for frozen in (False, True)} if FAST else {}


def _make(cls: Any, frozen: bool) -> Any:
    fields: dict[str, dataclasses.Field] = {}
    for base in reversed(cls.__mro__[1:]):
        base_fields = base.__dict__.get("__dataclass_fields__")
        if base_fields is not None:
            if base.__dict__["__dataclass_params__"].frozen != frozen:
                raise TypeError(f"{cls.__qualname__}: a frozen and a mutable record cannot inherit from each other")
            fields.update(base_fields)
    for name, annotation in cls.__dict__.get("__annotations__", {}).items():
        if isinstance(annotation, str) and annotation.startswith(("ClassVar", "typing.ClassVar", "InitVar")):
            if annotation.startswith("InitVar"):
                raise TypeError(f"{cls.__qualname__}.{name}: a record takes no InitVar (use dataclass)")
            continue
        default = cls.__dict__.get(name, _MISSING)
        if isinstance(default, dataclasses.Field):
            f = default
            if not (f.init and f.repr and f.compare and f.hash is None and f.kw_only is _MISSING):
                raise TypeError(f"{cls.__qualname__}.{name}: a record's field takes a default or a factory alone")
            if f.default is _MISSING:
                delattr(cls, name)
            else:
                setattr(cls, name, f.default)
        else:
            if isinstance(default, (list, dict, set)):
                raise ValueError(
                    f"mutable default {type(default)} for field {name} is not allowed: use default_factory"
                )
            f = dataclasses.field(default=default)
        f.name, f.type = name, annotation
        f.kw_only = False  # type: ignore[assignment]  # as dataclass sets it
        f._field_type = dataclasses._FIELD  # type: ignore[attr-defined]  # what dataclasses.fields() selects
        fields[name] = f
    names = tuple(fields)
    defaulted = False
    for n, f in fields.items():
        has_default = f.default is not _MISSING or f.default_factory is not _MISSING
        if defaulted and not has_default:
            raise TypeError(f"non-default argument {n!r} follows default argument")
        defaulted = defaulted or has_default
    cls.__dataclass_fields__ = fields
    cls.__dataclass_params__ = _PARAMS[frozen]
    cls._record_names = names
    cls._record_defaults = {n: f.default for n, f in fields.items() if f.default is not _MISSING}
    cls._record_factories = {n: f.default_factory for n, f in fields.items() if f.default_factory is not _MISSING}
    if len(names) > 1:
        cls._record_values = attrgetter(*names)  # not a function: not bound to the instance
    else:
        get = attrgetter(*names) if names else None
        cls._record_values = staticmethod(lambda obj: (get(obj),) if get is not None else ())
    cls._record_post_init = hasattr(cls, "__post_init__")
    cls._record_set = object.__setattr__ if frozen else setattr  # as dataclass's own __init__ assigns
    if "__match_args__" not in cls.__dict__:
        setattr(cls, "__match_args__", names)  # noqa: B010  # as dataclass sets it
    methods: tuple = (_init, _repr, _eq)
    if frozen:
        methods += (_hash, _setattr, _delattr)
        for own in ("__setattr__", "__delattr__"):
            if own in cls.__dict__:
                raise TypeError(f"Cannot overwrite attribute {own} in class {cls.__name__}")
    for method in methods:
        if method.__name__ not in cls.__dict__ or (method is _hash and cls.__dict__["__hash__"] is None):
            setattr(cls, method.__name__, method)
    if not frozen and "__hash__" not in cls.__dict__:
        cls.__hash__ = None  # as dataclass leaves a mutable class with == unhashable
    if cls.__dict__.get("__doc__") is None:
        cls.__doc__ = cls.__name__ + _signature(fields)
    return cls


def _signature(fields: dict[str, dataclasses.Field]) -> str:
    """``(span: 'Span', text: 'str')``: the text ``dataclass`` takes from ``inspect.signature``."""
    parts = []
    for n, f in fields.items():
        if f.default is not _MISSING:
            parts.append(f"{n}: {f.type!r} = {f.default!r}")
        elif f.default_factory is not _MISSING:
            parts.append(f"{n}: {f.type!r} = <factory>")
        else:
            parts.append(f"{n}: {f.type!r}")
    return "(" + ", ".join(parts) + ")"


def _init(self, *args: Any, **kwargs: Any) -> None:
    cls = type(self)
    names = cls._record_names
    setter = cls._record_set
    if len(args) > len(names):
        raise TypeError(
            f"{cls.__qualname__}.__init__() takes {len(names) + 1} positional arguments but {len(args) + 1} were given"
        )
    for name, value in zip(names, args):
        setter(self, name, value)
    if len(args) < len(names) or kwargs:
        for name in names[: len(args)]:
            if name in kwargs:
                raise TypeError(f"{cls.__qualname__}.__init__() got multiple values for argument '{name}'")
        defaults, factories = cls._record_defaults, cls._record_factories
        missing = []
        for name in names[len(args) :]:
            if name in kwargs:
                setter(self, name, kwargs.pop(name))
            elif name in defaults:
                setter(self, name, defaults[name])
            elif name in factories:
                setter(self, name, factories[name]())
            else:
                missing.append(name)
        if kwargs:
            raise TypeError(f"{cls.__qualname__}.__init__() got an unexpected keyword argument '{next(iter(kwargs))}'")
        if missing:
            raise TypeError(
                f"{cls.__qualname__}.__init__() missing {len(missing)} required argument(s): "
                + ", ".join(f"'{n}'" for n in missing)
            )
    if cls._record_post_init:
        self.__post_init__()


_init.__name__ = "__init__"


@recursive_repr()
def _repr(self) -> str:
    inner = ", ".join(f"{n}={getattr(self, n)!r}" for n in self._record_names)
    return f"{type(self).__qualname__}({inner})"


_repr.__name__ = "__repr__"


def _eq(self, other: Any) -> Any:
    if other.__class__ is self.__class__:
        return self._record_values(self) == self._record_values(other)
    return NotImplemented


_eq.__name__ = "__eq__"


def _hash(self) -> int:
    return hash(self._record_values(self))


_hash.__name__ = "__hash__"


def _setattr(self, name: str, value: Any) -> None:
    raise dataclasses.FrozenInstanceError(f"cannot assign to field {name!r}")


_setattr.__name__ = "__setattr__"


def _delattr(self, name: str) -> None:
    raise dataclasses.FrozenInstanceError(f"cannot delete field {name!r}")


_delattr.__name__ = "__delattr__"
