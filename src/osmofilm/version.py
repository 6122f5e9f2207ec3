"""The osmofilm version (its own module, so that every module can import it without
importing the package)."""

__version__ = "0.3.0"
