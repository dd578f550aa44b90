"""Which optional distributions are installed (tests of optional extras skip without them)."""

from __future__ import annotations

from importlib import metadata

__all__ = ["has_distribution"]


def has_distribution(name: str) -> bool:
    """The distribution ``name`` (a PyPI project name) is installed."""
    try:
        metadata.distribution(name)
    except metadata.PackageNotFoundError:
        return False
    return True
