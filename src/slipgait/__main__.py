"""``python -m slipgait``: the same command line as ``slipgait``."""

from .cli import app

app(prog_name="slipgait")
