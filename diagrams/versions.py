"""Versions of smclab and Drake, recorded in every result's metadata."""

import functools
from importlib.metadata import PackageNotFoundError, version

__all__ = ["versions"]


@functools.cache
def versions():
    """``{"smclab": ..., "drake": ...}``."""
    out = {}
    for name in ("smclab", "drake"):
        try:
            out[f"{name}_version"] = version(name)
        except PackageNotFoundError:
            out[f"{name}_version"] = "unknown"
    return out
