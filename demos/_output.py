"""Where the demos write their files: the folder given as the first argument, else
``demo_output/`` in the current directory (created)."""

from __future__ import annotations

import sys
from pathlib import Path


def output_folder() -> Path:
    """The demos' output folder [created if missing]."""
    folder = Path(sys.argv[1] if len(sys.argv) > 1 else "demo_output")
    folder.mkdir(parents=True, exist_ok=True)
    return folder
