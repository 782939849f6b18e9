"""Client for the settler service (see python/README.md)."""

from .client import Client, SettlerError

__all__ = ["Client", "SettlerError"]
__version__ = "0.1.0"
