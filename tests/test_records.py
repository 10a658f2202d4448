"""vibcalc.records' classes behave as the dataclasses they stand for.

The twin of every class is made by the real ``dataclasses.dataclass`` (``frozen=True`` for a
``frozen_record``) from the same module's text, so fields, defaults and factories, the constructor, ``==``,
``hash``, ``repr``, the docstring, ``replace`` and frozenness are compared with the standard library's, not
with a copy of the decorator. (The syntax tree's ``node`` classes: tests/test_nodes.py.)
"""

from __future__ import annotations

import dataclasses
import importlib
import sys
import types
from pathlib import Path

import pytest

from vibcalc.records import frozen_record, record

MODULES = [
    "vibcalc.model",
    "vibcalc.document",
    "vibcalc.steps",
    "vibcalc.errors.codes",
    "vibcalc.runtime.deadline",
    "vibcalc.answers",
    "vibcalc.answers.answer",
    "vibcalc.answers.parts",
    "vibcalc.answers.freq",
    "vibcalc.answers.check",
    "vibcalc.cli.running",
    "vibcalc.cli.environment",
    "vibcalc.render.options",
    "vibcalc.mechanics.energies",
    "vibcalc.mechanics.lagrange",
    "vibcalc.mechanics.constraints",
    "vibcalc.mechanics.rigid",
    "vibcalc.working.answer_notes",
    "vibcalc.lang.units",
    "vibcalc.analysis.forms",
    "vibcalc.analysis.periodic",
    "vibcalc.analysis.equilibria.problem",
    "vibcalc.analysis.equilibria.newton",
    "vibcalc.analysis.linear.linearize",
    "vibcalc.analysis.linear.condense",
    "vibcalc.analysis.linear.assembled",
    "vibcalc.analysis.modal.modes",
    "vibcalc.numeric.mode_numbers",
    "vibcalc.analysis.modal.closed_forms",
]


def _real_dataclass_module(name: str) -> types.ModuleType:
    module = importlib.import_module(name)
    text = Path(module.__file__ or "").read_text(encoding="utf-8")
    assert "\n@record\n" in text or "\n@frozen_record\n" in text, name
    text = text.replace("\n@record\n", "\n@__import__('dataclasses').dataclass\n")
    text = text.replace("\n@frozen_record\n", "\n@__import__('dataclasses').dataclass(frozen=True)\n")
    twin = types.ModuleType(name + "_real_dataclasses")
    twin.__dict__["__package__"] = module.__package__
    sys.modules[twin.__name__] = twin  # dataclass looks its module up
    try:
        exec(compile(text, module.__file__ or "", "exec"), twin.__dict__)  # noqa: S102  # the package's own source
    finally:
        del sys.modules[twin.__name__]
    return twin


def _classes() -> list[tuple[str, str]]:
    out = []
    for name in MODULES:
        module = importlib.import_module(name)
        for attr, obj in vars(module).items():
            if isinstance(obj, type) and obj.__module__ == name and "_record_names" in obj.__dict__:
                out.append((name, attr))
    return out


CLASSES = _classes()
TWINS: dict[str, types.ModuleType] = {}


def _twin(module: str) -> types.ModuleType:
    if module not in TWINS:
        TWINS[module] = _real_dataclass_module(module)
    return TWINS[module]


def test_every_record_class_is_compared():
    assert len(CLASSES) >= 75
    names = {attr for _, attr in CLASSES}
    assert {"Problem", "Mass", "Mode", "Equilibrium", "Dimension"} <= names


def _args(cls: type, tag: str) -> list:
    return [f"{tag}{i}" for i, f in enumerate(dataclasses.fields(cls)) if _required(f)]


def _required(f: dataclasses.Field) -> bool:
    return f.default is dataclasses.MISSING and f.default_factory is dataclasses.MISSING


def _made(cls: type, *args, **kwargs):
    """The instance, or the type of what its constructor raised (a ``__post_init__`` may check its values)."""
    try:
        return cls(*args, **kwargs)
    except Exception as exc:  # noqa: BLE001  # compared with the twin's
        return type(exc)


@pytest.mark.parametrize(("module", "name"), CLASSES)
def test_same_as_the_real_dataclass(module, name):
    ours, real = getattr(importlib.import_module(module), name), getattr(_twin(module), name)
    frozen = real.__dataclass_params__.frozen
    assert ours.__dataclass_params__.frozen is frozen
    assert dataclasses.is_dataclass(ours)
    # a default may be an instance of the module's own class: compared by its repr
    assert [
        (f.name, f.type, repr(f.default), f.default_factory, f.init, f.kw_only) for f in dataclasses.fields(ours)
    ] == [(f.name, f.type, repr(f.default), f.default_factory, f.init, f.kw_only) for f in dataclasses.fields(real)]
    assert ours.__doc__ == real.__doc__
    assert ours.__match_args__ == real.__match_args__
    assert (ours.__hash__ is None) == (real.__hash__ is None)
    args = _args(ours, "v")
    a, b = _made(ours, *args), _made(real, *args)
    if isinstance(b, type):
        assert a is b  # the same exception
        return
    assert repr(a).replace(f"{module}.", "") == repr(b).replace(f"{module}_real_dataclasses.", "")
    assert dataclasses.asdict(a) == dataclasses.asdict(b)
    if not frozen:
        assert ours.__hash__ is None
    else:
        assert _made(hash, a) == _made(hash, b)  # the same number, or both unhashable (a dict field)
    assert a == ours(*args) and not (a != ours(*args))
    other = _made(ours, *_args(ours, "w"))
    if args and not isinstance(other, type):
        assert a != other
    assert (a == b) is False  # another class: never equal, as between two dataclasses
    keywords = {f.name: v for f, v in zip([f for f in dataclasses.fields(ours) if _required(f)], args)}
    assert ours(**keywords) == a
    fields = dataclasses.fields(ours)
    if not fields:
        return
    first = fields[0].name
    changed, changed_real = (
        _made(dataclasses.replace, a, **{first: "other"}),
        _made(dataclasses.replace, b, **{first: "other"}),
    )
    if not isinstance(changed_real, type):
        assert getattr(changed, first) == "other" == getattr(changed_real, first)
    for obj in (a, b):
        if frozen:
            with pytest.raises(dataclasses.FrozenInstanceError):
                setattr(obj, first, 1)
            with pytest.raises(dataclasses.FrozenInstanceError):
                delattr(obj, first)
    if not frozen:
        setattr(a, first, 1)
        setattr(b, first, 1)
        assert getattr(a, first) == getattr(b, first) == 1
    for bad_args, bad_keywords in (
        (args[:-1], {}) if args else (["x"] * (len(fields) + 1), {}),
        ([*args, *["x"] * (len(fields) + 1 - len(args))], {}),
        (args, {"no_such_field": 1}),
        (args, {first: 1}) if args else (["x"], {first: 1}),
    ):
        for cls in (ours, real):
            with pytest.raises(TypeError):
                cls(*bad_args, **bad_keywords)


def test_factories_defaults_and_post_init_like_a_dataclass():
    def both(body: dict, frozen: bool) -> tuple[type, type]:
        annotations = {"a": "int", "b": "list", "c": "float"}
        made = []
        for decorate in (frozen_record if frozen else record, dataclasses.dataclass(frozen=frozen)):
            made.append(decorate(type("C", (), {"__annotations__": dict(annotations), **body})))
        return made[0], made[1]

    seen: list = []
    for frozen in (False, True):
        ours, real = both({"b": dataclasses.field(default_factory=list), "c": 1.5}, frozen)
        x, y = ours(1), real(1)
        assert (x.b, x.c) == (y.b, y.c) == ([], 1.5)
        assert ours(1).b is not ours(1).b  # a fresh list each time, as default_factory gives
        assert ours.__doc__ == real.__doc__ == "C(a: 'int', b: 'list' = <factory>, c: 'float' = 1.5)"
        assert "b" not in ours.__dict__ and "b" not in real.__dict__ and ours.c == real.c == 1.5
        ours, real = both({"__post_init__": lambda self: seen.append(self.a)}, frozen)
        ours(7, [], 0.0)
        real(8, [], 0.0)
    assert seen == [7, 8, 7, 8]


def test_refused_like_a_dataclass():
    for decorate in (record, frozen_record, dataclasses.dataclass):
        with pytest.raises(ValueError, match="mutable default"):
            decorate(type("C", (), {"__annotations__": {"a": "list"}, "a": []}))
        with pytest.raises(TypeError, match="non-default argument"):
            decorate(type("C", (), {"__annotations__": {"a": "int", "b": "int"}, "a": 1}))
    with pytest.raises(TypeError, match="default or a factory alone"):  # what a record does not do: said
        record(type("C", (), {"__annotations__": {"a": "int"}, "a": dataclasses.field(repr=False)}))


def test_a_real_dataclass_may_extend_a_record():
    base = frozen_record(type("Base", (), {"__annotations__": {"a": "int"}}))
    sub = dataclasses.dataclass(frozen=True)(type("Sub", (base,), {"__annotations__": {"b": "int"}, "b": 2}))
    assert [f.name for f in dataclasses.fields(sub)] == ["a", "b"]
    assert sub(1) == sub(1, 2) and repr(sub(1)) == "Sub(a=1, b=2)"


def test_the_fast_path_runs_on_the_suites_python_and_elsewhere_the_real_dataclass(monkeypatch):
    import vibcalc.records as records

    assert records.FAST == (sys.version_info[:2] == (3, 11))
    monkeypatch.setattr(records, "FAST", False)  # another Python: the standard library makes the class

    @records.frozen_record
    class Pair:
        a: int
        b: int = 2

    assert Pair.__init__ is not records._init and Pair.__eq__ is not records._eq
    assert Pair(1) == Pair(1, 2) and hash(Pair(1)) == hash(Pair(1, 2)) and repr(Pair(1)).endswith("Pair(a=1, b=2)")
    with pytest.raises(dataclasses.FrozenInstanceError):
        Pair(1).a = 3  # type: ignore[misc]
