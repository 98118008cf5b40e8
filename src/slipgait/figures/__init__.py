"""Figures: one module per figure, pure functions from computed data to matplotlib Figures.

They compute nothing new and never call pyplot, so they work without a display; in a Jupyter
notebook they show inline as the cell's last expression (``show_inline_in_notebooks``).
"""

import sys


def show_inline_in_notebooks(shell=None) -> bool:
    """Let an IPython or Jupyter ``shell`` (default: the one running, if any) display every
    matplotlib figure as a PNG image. Figures made without pyplot are never registered by the
    inline backend, so a notebook showed ``<Figure size 900x600 with 2 Axes>`` for them;
    called when this package is imported. Returns whether there was a shell."""
    if shell is None:
        ipython = sys.modules.get("IPython")  # never imported here: only if a shell runs
        shell = None if ipython is None else ipython.get_ipython()
    if shell is None:
        return False
    from IPython.core.pylabtools import select_figure_formats

    select_figure_formats(shell, {"png"})
    return True


show_inline_in_notebooks()
