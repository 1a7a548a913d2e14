"""microswim: bacteria-driven microswimmers and chemotactic E. coli (Zhuang, Park, Sitti 2017)."""

from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("microswim")
except PackageNotFoundError:  # pragma: no cover - running from a source tree
    __version__ = "0.0.0+unknown"

__all__ = ["__version__"]
