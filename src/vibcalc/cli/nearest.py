"""An unknown option's hint: the nearest real option of the command it was given to.

click's own hint lists every long option within difflib's default cutoff, sorted by name (``--quite`` got
"Possible options: --quiet, --unit"); these command classes replace it with the one nearest option, or none.
"""

from __future__ import annotations

import difflib
import sys

import typer
import typer.core


def nearest_option(given: str, names: list[str]) -> str | None:
    """The option of ``names`` nearest to ``given`` (difflib's ratio on the names without their dashes, at
    least 0.6), or None.

    >>> nearest_option("--quite", ["--quiet", "--unit", "--set"])
    '--quiet'
    """
    bare = {name.lstrip("-"): name for name in names if name.startswith("--")}
    match = difflib.get_close_matches(given.split("=", 1)[0].lstrip("-"), list(bare), n=1, cutoff=0.6)
    return bare[match[0]] if match else None


def _option_names(command, ctx) -> list[str]:
    return sorted({name for param in command.get_params(ctx) for name in (*param.opts, *param.secondary_opts)})


class _Nearest:
    """Rewrites click's NoSuchOption with the nearest real option as its only possibility."""

    def parse_args(self, ctx, args):
        # click's exceptions module, wherever this typer takes click from (its own copy since 0.26)
        no_such_option = sys.modules[typer.BadParameter.__module__].NoSuchOption
        try:
            return super().parse_args(ctx, args)  # type: ignore[misc]
        except no_such_option as exc:
            near = nearest_option(exc.option_name, _option_names(self, ctx))
            exc.possibilities = None
            if near is not None:
                exc.message = f"{exc.message}. Did you mean {near}?"
            raise


class Command(_Nearest, typer.core.TyperCommand):
    """A command whose unknown option is answered with the nearest real one ("Did you mean --quiet?")."""


class Group(_Nearest, typer.core.TyperGroup):
    """The command group, with the same hint for its own options (``vibcalc --verison``)."""
