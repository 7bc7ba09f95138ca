"""The installed version of rotorrub (stamped on every file it writes)."""

from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("rotorrub")
except PackageNotFoundError:  # running from a source tree
    __version__ = "0.0.0+unknown"
