"""The ``smclab`` command line's argument types and its one-line usage error.

A bad argument raises :class:`UsageError` (from the parser, :class:`Parser`, or a check of
a value); :func:`~smclab.experiments.cli.main` prints it in one line and exits with status 2.
"""

import argparse
import math

__all__ = ["Parser", "UsageError", "names", "number", "parse_gain_overrides", "resolve_choice"]


class UsageError(Exception):
    """A bad command-line argument: reported in one line, exit status 2."""


class Parser(argparse.ArgumentParser):
    """An ``ArgumentParser`` whose errors are one line and exit status 2."""

    def error(self, message):
        raise UsageError(message)


def number(name, kind=float, minimum=0.0, strict=True):
    """An argparse type: a finite ``kind`` above ``minimum`` (or at least, if not ``strict``)."""
    noun = "an integer" if kind is int else "a number"

    def parse(text):
        try:
            value = kind(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{name} must be {noun}, got {text!r}") from None
        if not math.isfinite(value) or (value <= minimum if strict else value < minimum):
            bound = f"> {minimum:g}" if strict else f">= {minimum:g}"
            raise argparse.ArgumentTypeError(f"{name} must be finite and {bound}, got {text!r}"
                                             if kind is float else
                                             f"{name} must be {bound}, got {text!r}")
        return value
    return parse


def parse_gain_overrides(items):
    """``["ks=20", "beta1=3"]`` -> ``{"ks": 20.0, "beta1": 3.0}``; bad syntax is a UsageError."""
    gains = {}
    for item in items or ():
        name, sep, text = item.partition("=")
        if not sep or not name:
            raise UsageError(f"--gain expects NAME=VALUE, got {item!r}")
        try:
            value = float(text)
        except ValueError:
            raise UsageError(f"--gain {name}: {text!r} is not a number") from None
        gains[name] = value
    return gains


def resolve_choice(kind, value, valid, default):
    """``value``, or ``default`` when it is None; a value not in ``valid`` is a UsageError
    naming ``kind`` and the valid ones."""
    if value is None:
        return default
    if value not in valid:
        raise UsageError(f"unknown {kind} {value!r}; valid: {', '.join(valid)}")
    return value



def names(text, option):
    """``"a,b"`` -> ``["a", "b"]`` (``None`` stays ``None``); an empty name is a UsageError."""
    if text is None:
        return None
    names = [name.strip() for name in text.split(",")]
    if not all(names):
        raise UsageError(f"{option} expects NAME,NAME,..., got {text!r}")
    return names
