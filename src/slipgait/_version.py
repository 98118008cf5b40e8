"""The installed package version (stored with every computed map)."""

from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("slipgait")
except PackageNotFoundError:  # running from a source tree without installation
    __version__ = "0.0.0+unknown"
