"""vibcalc: a command-line calculator for mechanical vibrations."""

__version__ = "0.1.0"
