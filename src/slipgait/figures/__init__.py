"""Figures: one module per figure, pure functions from computed data to matplotlib Figures.

They compute nothing new and never call pyplot, so they work without a display; in a Jupyter
notebook they show inline as the cell's last expression (``show_inline_in_notebooks``), and
``fig.show()`` shows them there or, elsewhere, hands them to pyplot (``Figure.show``).
Each draws into a new figure or, given ``figure=``, into the caller's figure or subfigure
(``canvas``); one with a single panel also into the caller's axes, ``ax=`` (``canvas_axes``).
"""

import sys

import matplotlib.axes
import matplotlib.figure


def running_shell():
    """The IPython or Jupyter shell this process runs in, or None (IPython is never imported
    here: only a running shell has imported it)."""
    ipython = sys.modules.get("IPython")
    return None if ipython is None else ipython.get_ipython()


def show_inline_in_notebooks(shell=None) -> bool:
    """Let an IPython or Jupyter ``shell`` (default: the one running, if any) display every
    matplotlib figure as a PNG image. Figures made without pyplot are never registered by the
    inline backend, so a notebook showed ``<Figure size 900x600 with 2 Axes>`` for them;
    called when this package is imported. Returns whether there was a shell."""
    shell = running_shell() if shell is None else shell
    if shell is None:
        return False
    from IPython.core.pylabtools import select_figure_formats

    select_figure_formats(shell, {"png"})
    return True


class Figure(matplotlib.figure.Figure):
    """The matplotlib figure every ``sg.plot`` function returns: made without pyplot, and
    shown by ``show`` wherever the user is."""

    def show(self, warn: bool = True) -> None:
        """Show the figure: as an image in a Jupyter notebook; elsewhere in a window of
        pyplot's backend, the figure handed to pyplot first (matplotlib's own ``show`` works
        only for figures pyplot made). As matplotlib's, it does not run the window's event
        loop: a script then calls ``matplotlib.pyplot.show()``, which shows it too.

        Raises
        ------
        RuntimeError
            Outside a notebook with a matplotlib older than 3.10, which cannot hand a figure
            to pyplot.
        """
        shell = running_shell()
        if shell is not None and getattr(shell, "kernel", None) is not None:
            from IPython.display import display

            display(self)
            return
        import matplotlib.pyplot as plt

        try:
            plt.figure(self)
        except ValueError as error:  # matplotlib < 3.10: pyplot adopts no figure
            raise RuntimeError("Showing a figure outside a notebook needs matplotlib >= 3.10;"
                               " save it instead: fig.savefig('figure.png').") from error
        super().show(warn)


def canvas(figure: matplotlib.figure.FigureBase | None,
           figsize: tuple[float, float]) -> matplotlib.figure.FigureBase:
    """The figure a plot lays its panels out in: the caller's ``figure`` — a matplotlib
    ``Figure`` or ``SubFigure`` with no axes yet, such as one of ``fig.subfigures(1, 2)``, to
    compose slipgait's panels with one's own — or, without one, a new ``Figure`` of
    ``figsize`` [inches] with constrained layout.

    Raises
    ------
    TypeError
        ``figure`` is not a matplotlib figure or subfigure.
    ValueError
        ``figure`` already holds axes, which the panels would cover.
    """
    if figure is None:
        return Figure(figsize=figsize, layout="constrained")
    if not isinstance(figure, matplotlib.figure.FigureBase):
        raise TypeError("figure= takes a matplotlib Figure or SubFigure (one of "
                        f"fig.subfigures(1, 2), say), not {type(figure).__name__}.")
    if figure.axes:
        raise ValueError(f"figure= already holds {len(figure.axes)} axes, which the panels "
                         "would cover: give an empty subfigure (fig.subfigures(1, 2)[1]).")
    return figure


def canvas_axes(ax: matplotlib.axes.Axes | None, figure: matplotlib.figure.FigureBase | None,
                figsize: tuple[float, float]):
    """The (figure, axes) a single-panel plot draws in: the caller's ``ax`` and the figure or
    subfigure holding it, or one new axes on ``canvas(figure, figsize)``.

    Raises
    ------
    TypeError
        ``ax`` is not a matplotlib Axes, or ``figure`` is not a figure.
    ValueError
        Both ``ax`` and ``figure`` are given, or ``figure`` already holds axes.
    """
    if ax is None:
        fig = canvas(figure, figsize)
        return fig, fig.subplots()
    if figure is not None:
        raise ValueError("Give ax= or figure=, not both: the plot draws into one of them.")
    if not isinstance(ax, matplotlib.axes.Axes):
        raise TypeError(f"ax= takes a matplotlib Axes, not {type(ax).__name__}.")
    return ax.get_figure(root=False), ax


show_inline_in_notebooks()
