"""Checks that a figure function composes with the user's own figure: drawn into a subfigure
(``figure=``) or, for a single panel, into the user's axes (``ax=``), it draws exactly what it
draws alone and leaves the user's panels as they were."""

import io

import matplotlib.figure
import matplotlib.text
import numpy as np


def _artist_data(artist) -> tuple:
    """What an artist shows, as bytes where it is an array (NaN compares equal to itself)."""
    data = []
    for getter in ("get_xydata", "get_offsets", "get_array"):
        if hasattr(artist, getter):
            value = getattr(artist, getter)()
            if value is not None:
                data.append(np.asarray(value, dtype=float).tobytes())
    if isinstance(artist, matplotlib.text.Text):
        data.append(artist.get_text())
    return (type(artist).__name__, *data)


def axes_content(ax) -> tuple:
    """Titles, labels, limits and the data of every line, collection, patch and text (the
    limits of an axes of fixed aspect follow its size, so they are left out there)."""
    limits = (tuple(np.round(ax.get_xlim() + ax.get_ylim(), 9)) if ax.get_aspect() == "auto"
              else ())  # rounded: autoscaling in another size differs in the last bit
    return (ax.get_title(), ax.get_xlabel(), ax.get_ylabel(), limits,
            tuple(_artist_data(a) for a in (*ax.lines, *ax.collections, *ax.patches,
                                            *ax.texts)))


def figure_content(fig) -> tuple:
    """Every axes' content, the figure legends' entries and the suptitle."""
    legends = tuple(tuple(t.get_text() for t in legend.get_texts()) for legend in fig.legends)
    return (tuple(axes_content(ax) for ax in fig.axes), legends, fig.get_suptitle())


def assert_same_content(drawn: tuple, alone: tuple, where: str = "figure") -> None:
    """The two contents are equal; else, the first place where they differ is named."""
    if isinstance(drawn, tuple) and isinstance(alone, tuple) and len(drawn) == len(alone):
        for index, (a, b) in enumerate(zip(drawn, alone)):
            assert_same_content(a, b, f"{where}[{index}]")
    else:
        assert drawn == alone, f"{where}: {drawn!r:.300} drawn, {alone!r:.300} alone"


def _own_panel(fig):
    """One axes of the user's, with a line of their data."""
    ax = fig.subplots()
    ax.plot([0.0, 1.0], [1.0, 0.0], label="mine")
    ax.set_title("my panel")
    return ax


def assert_composes(draw) -> None:
    """``draw(**where)`` — a figure function with its data bound — drawn into one of two
    subfigures of the user's figure returns that subfigure holding what it draws alone, and
    the user's panel in the other keeps its one line; a subfigure already holding axes is
    refused."""
    alone = draw()
    host = matplotlib.figure.Figure(figsize=(16.0, 6.0), layout="constrained")
    mine, theirs = host.subfigures(1, 2)
    own = _own_panel(mine)
    before = axes_content(own)
    drawn = draw(figure=theirs)
    assert drawn is theirs
    assert_same_content(figure_content(drawn), figure_content(alone))
    assert mine.axes == [own] and axes_content(own) == before
    host.savefig(io.BytesIO(), format="png")  # the composed figure draws
    try:
        draw(figure=mine)
    except ValueError as error:
        assert "already holds 1 axes" in str(error)
    else:
        raise AssertionError("a subfigure holding axes was drawn over")


def assert_draws_into_axes(draw) -> None:
    """``draw(ax=...)`` of a single-panel figure draws into the user's axes what it draws
    alone in its one panel, beside the user's own panel, and returns the user's figure."""
    alone = draw()
    host = matplotlib.figure.Figure(figsize=(12.0, 4.5), layout="constrained")
    left, right = host.subplots(1, 2)
    left.plot([0.0, 1.0], [1.0, 0.0])
    before = axes_content(left)
    assert draw(ax=right) is host
    assert_same_content(axes_content(right), axes_content(alone.axes[0]))
    assert axes_content(left) == before
    assert len(host.axes) == len(alone.axes) + 1  # a colour bar comes along, nothing else
