"""The syntax tree's classes behave as the frozen dataclasses they stand for (lang/nodes.py ``node``).

The twin of every class is made by the real ``dataclasses.dataclass(frozen=True)`` from the same module
text, so fields, defaults, constructor, ``==``, ``hash``, ``repr``, the docstring and frozenness are
compared with the standard library's, not with a copy of the decorator.
"""

from __future__ import annotations

import dataclasses
import sys
import types
from pathlib import Path

import pytest

from vibcalc.lang import nodes


def _real_dataclass_module() -> types.ModuleType:
    text = Path(nodes.__file__).read_text(encoding="utf-8")
    assert text.count("\n@node\n") >= 40
    text = text.replace("\n@node\n", "\n@dataclasses.dataclass(frozen=True)\n")
    module = types.ModuleType("vibcalc.lang._nodes_real_dataclasses")
    sys.modules[module.__name__] = module  # dataclass looks its module up
    try:
        code = compile(text, nodes.__file__, "exec")
        exec(code, module.__dict__)  # noqa: S102  # the package's own source, never user text
    finally:
        del sys.modules[module.__name__]
    return module


REAL = _real_dataclass_module()
CLASSES = [
    name
    for name, obj in vars(nodes).items()
    if isinstance(obj, type) and obj.__module__ == nodes.__name__ and "_record_names" in obj.__dict__
]


def test_every_frozen_class_is_compared():
    assert len(CLASSES) >= 40
    assert "SpringBetween" in CLASSES and "Number" in CLASSES and "About" in CLASSES


def _args(cls: type, tag: str) -> list:
    return [f"{tag}{i}" for i, f in enumerate(dataclasses.fields(cls)) if f.default is dataclasses.MISSING]


@pytest.mark.parametrize("name", CLASSES)
def test_same_as_the_real_frozen_dataclass(name):
    ours, real = getattr(nodes, name), getattr(REAL, name)
    assert dataclasses.is_dataclass(ours)
    assert [(f.name, f.type, f.default, f.init, f.kw_only) for f in dataclasses.fields(ours)] == [
        (f.name, f.type, f.default, f.init, f.kw_only) for f in dataclasses.fields(real)
    ]
    assert ours.__doc__ == real.__doc__
    assert ours.__match_args__ == real.__match_args__
    args = _args(ours, "v")
    a, b = ours(*args), real(*args)
    assert repr(a).replace("vibcalc.lang.nodes", "") == repr(b).replace(REAL.__name__, "")
    assert hash(a) == hash(b)
    assert a == ours(*args) and not (a != ours(*args))
    assert a != ours(*_args(ours, "w"))
    assert (a == b) is False  # another class: never equal, as between two dataclasses
    keywords = {f.name: v for f, v in zip(dataclasses.fields(ours), args)}
    assert ours(**keywords) == a
    first = dataclasses.fields(ours)[0].name
    changed = dataclasses.replace(a, **{first: "other"})
    assert getattr(changed, first) == "other" and changed == ours("other", *args[1:])
    for obj in (a, b):
        with pytest.raises(dataclasses.FrozenInstanceError):
            setattr(obj, first, 1)
        with pytest.raises(dataclasses.FrozenInstanceError):
            delattr(obj, first)
    for bad_args, bad_keywords in (
        (args[:-1], {}),
        ([*args, *["x"] * (len(dataclasses.fields(ours)) + 1 - len(args))], {}),
        (args, {"no_such_field": 1}),
        (args, {first: 1}),
    ):
        for cls in (ours, real):
            with pytest.raises(TypeError):
                cls(*bad_args, **bad_keywords)


def test_defaults_and_keywords_like_a_dataclass():
    s = nodes.SpringBetween("span", "k", "a", "b", along="v")
    r = REAL.SpringBetween("span", "k", "a", "b", along="v")
    assert (s.length, s.along) == (r.length, r.along) == (None, "v")
    assert s == nodes.SpringBetween("span", "k", "a", "b", None, "v")
    assert len({s, nodes.SpringBetween("span", "k", "a", "b", None, "v")}) == 1
