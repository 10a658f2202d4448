"""The LALR parser for ``grammar.lark``."""

from __future__ import annotations

from functools import lru_cache
from pathlib import Path


def _cache_file(grammar: str) -> str | bool:
    import hashlib
    import os

    import lark

    key = hashlib.sha256((grammar + lark.__version__).encode()).hexdigest()[:16]
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    folder = os.path.join(base, "vibcalc")
    try:
        os.makedirs(folder, exist_ok=True)
    except OSError:
        return True
    return os.path.join(folder, f"grammar-{key}.lark.cache")


@lru_cache(maxsize=1)
def parser():
    """The parser (built once per process)."""
    from lark import Lark

    grammar = (Path(__file__).with_name("grammar.lark")).read_text(encoding="utf-8")
    return Lark(
        grammar,
        parser="lalr",
        lexer="contextual",
        propagate_positions=True,
        maybe_placeholders=True,
        start=["start", "expression"],
        cache=_cache_file(grammar),
    )
