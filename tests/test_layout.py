"""The layout of the source: no module over ~400 lines without the reason stated at its top (issue 12)."""

from __future__ import annotations

import ast
from pathlib import Path

import vibcalc

LIMIT = 420  # "~400": a few lines of slack before a module must say why it is long
SOURCE = Path(vibcalc.__file__).parent
GENERATED = {"lang/_grammar_tables.py", "lang/_lark_standalone.py"}


def test_long_modules_state_their_reason():
    unexplained = []
    for path in sorted(SOURCE.rglob("*.py")):
        name = path.relative_to(SOURCE).as_posix()
        text = path.read_text(encoding="utf-8")
        if name in GENERATED or text.count("\n") <= LIMIT:
            continue
        docstring = ast.get_docstring(ast.parse(text)) or ""
        if "Why it is over 400 lines:" not in docstring:
            unexplained.append(f"{name} ({text.count(chr(10))} lines)")
    assert not unexplained, "split these or state the reason at the top: " + ", ".join(unexplained)


# ---- imports: no private name across modules, no circle (issue 20) --------------------------------------------
GENERATED_MODULES = {"vibcalc.lang._grammar_tables", "vibcalc.lang._lark_standalone"}


def _modules() -> dict[str, Path]:
    """Every module of the package by its dotted name (a package by its ``__init__``)."""
    out = {}
    for path in sorted(SOURCE.rglob("*.py")):
        parts = ("vibcalc", *path.relative_to(SOURCE).with_suffix("").parts)
        out[".".join(parts[:-1] if parts[-1] == "__init__" else parts)] = path
    return out


def _imports(name: str, path: Path, modules: dict[str, Path]):
    """(imported module, imported name or None) for every import of a vibcalc module in ``path``: at the top,
    inside functions and under ``if TYPE_CHECKING`` alike (a circle for the type checker is a circle)."""
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            for alias in node.names:
                if alias.name.startswith("vibcalc"):
                    yield alias.name, None
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                parent = package.split(".")[: len(package.split(".")) - node.level + 1]
                base = ".".join(parent + ([base] if base else []))
            if base.split(".")[0] != "vibcalc":
                continue
            for alias in node.names:
                sub = f"{base}.{alias.name}"
                yield (sub, None) if sub in modules else (base, alias.name)


def _private(name: str) -> bool:
    return name.startswith("_") and not name.startswith("__")


def test_no_module_imports_a_private_name_of_another():
    """What another module needs is public there (with a docstring); the generated parser modules are lang's own."""
    modules = _modules()
    found = []
    for name, path in modules.items():
        if name in GENERATED_MODULES:
            continue
        for module, imported in _imports(name, path, modules):
            if module in GENERATED_MODULES and name.startswith("vibcalc.lang."):
                continue
            leaf = module.rpartition(".")[2] if imported is None else imported
            if _private(leaf) and module != name:
                found.append(f"{name} imports {leaf} from {module if imported else module.rpartition('.')[0]}")
    assert not found, "make these public where they are defined: " + "; ".join(found)


def test_no_private_name_in_all():
    found = []
    for name, path in _modules().items():
        for node in ast.parse(path.read_text(encoding="utf-8")).body:
            if isinstance(node, ast.Assign) and any(getattr(t, "id", None) == "__all__" for t in node.targets):
                found += [
                    f"{name}: {e.value}" for e in node.value.elts if isinstance(e, ast.Constant) and _private(e.value)
                ]
    assert not found, ", ".join(found)


def test_no_import_circle_among_vibcalc_modules():
    modules = _modules()
    graph = {
        name: {m for m, _ in _imports(name, path, modules) if m in modules and m != name}
        for name, path in modules.items()
        if name not in GENERATED_MODULES
    }
    circles = []
    # Tarjan's strongly connected components, iteratively
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    for root in graph:
        if root in index:
            continue
        work = [(root, iter(sorted(graph[root])))]
        index[root] = low[root] = len(index)
        stack.append(root)
        on_stack.add(root)
        while work:
            node, children = work[-1]
            child = next(children, None)
            if child is not None:
                if child not in index:
                    index[child] = low[child] = len(index)
                    stack.append(child)
                    on_stack.add(child)
                    work.append((child, iter(sorted(graph.get(child, ())))))
                elif child in on_stack:
                    low[node] = min(low[node], index[child])
                continue
            work.pop()
            if work:
                low[work[-1][0]] = min(low[work[-1][0]], low[node])
            if low[node] == index[node]:
                component = []
                while True:
                    member = stack.pop()
                    on_stack.discard(member)
                    component.append(member)
                    if member == node:
                        break
                if len(component) > 1:
                    circles.append(" ↔ ".join(sorted(component)))
    assert not circles, "import circles: " + "; ".join(circles)


def test_no_class_over_300_lines_and_no_module_over_500():
    """Issue 20's bound, for the stages whose shape it set (lang, mechanics, analysis, runtime)."""
    found = []
    for name, path in _modules().items():
        if name in GENERATED_MODULES or not name.startswith(OWNED):
            continue
        text = path.read_text(encoding="utf-8")
        if text.count("\n") > 500:
            found.append(f"{name} ({text.count(chr(10))} lines)")
        for node in ast.walk(ast.parse(text)):
            if isinstance(node, ast.ClassDef) and node.end_lineno - node.lineno + 1 > 300:
                found.append(f"{name}.{node.name} ({node.end_lineno - node.lineno + 1} lines)")
    assert not found, ", ".join(found)


OWNED = ("vibcalc.lang", "vibcalc.mechanics", "vibcalc.analysis", "vibcalc.runtime")
