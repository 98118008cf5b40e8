"""Shared fixtures: random feasible states of S and symmetric fixed points found by the tests,
and a map cache of the test session's own (the user's cache is never read or written); the
check that claims quote whole sentences of a paper."""

import re
from pathlib import Path

import numpy as np
import pytest
from scipy.optimize import brentq

import slipgait as sg
from slipgait.section import is_feasible, r_range, vy_limit


def random_states(n, seed, energies=(780.0, 900.0), alphas=(60.0, 90.0)):
    """``n`` random (E, r, vy, alpha) with (r, vy) uniform over the feasible region of S."""
    rng = np.random.default_rng(seed)
    p = sg.SLIPParams()
    states = []
    while len(states) < n:
        E = rng.uniform(*energies)
        low, high = r_range(E, p)
        limit = vy_limit(E, p)
        r, vy = rng.uniform(low, high), rng.uniform(-limit, limit)
        if is_feasible(E, r, vy, p):
            states.append((E, r, vy, rng.uniform(*alphas)))
    return states


def symmetric_angle(E, r, bracket, params=None):
    """Angle [deg] in ``bracket`` where v_y' of P_alpha(r, 0) vanishes, by Brent's method.

    Not every such angle is a fixed point (r' may differ from r); callers check r' = r.
    """
    params = params or sg.SLIPParams()
    return brentq(lambda a: sg.step(E, r, 0.0, a, params).vy, *bracket, xtol=1e-13)


@pytest.fixture(scope="session")
def walking_fixed_point():
    """(E, r, alpha) of a symmetric walking gait at 820 J."""
    return 820.0, 0.97, symmetric_angle(820.0, 0.97, (73.5, 74.0))


@pytest.fixture(scope="session")
def running_fixed_point():
    """(E, r, alpha) of a symmetric running gait at 900 J."""
    return 900.0, 0.9, symmetric_angle(900.0, 0.9, (78.0, 78.5))


@pytest.fixture(autouse=True)
def _session_map_cache(tmp_path_factory, monkeypatch):
    """Every test caches maps in one folder of this test session, not in the user's cache."""
    monkeypatch.setenv("SLIPGAIT_CACHE_DIR", str(tmp_path_factory.getbasetemp() / "map-cache"))


QUOTE = re.compile(r"(?:^|(?<=[\s(]))'(.+?)'(?![A-Za-z])")
"""A quoted passage of a claim's "why": an apostrophe inside a word opens or closes none."""


def quoted_parts(why: str) -> list[str]:
    """The pieces of a row's first quote (the sentence it is judged by), split at its "…" and
    without bracketed insertions."""
    quote = QUOTE.search(why).group(1)
    return [part.strip() for part in re.sub(r" ?\[[^\]]*\]", "", quote).split("…")
            if part.strip()]


def assert_quotes_whole_sentences(whys, sentences: Path) -> None:
    """Each claim's first quote (in ``whys``) is made of whole sentences of the list in
    ``sentences`` (one per line, ``#`` comments): it starts at a sentence's start and ends at
    one's end."""
    lines = [line for line in sentences.read_text(encoding="utf-8").splitlines()
             if line and not line.startswith("#")]
    text = " ".join(lines)
    starts = np.cumsum([0] + [len(line) + 1 for line in lines[:-1]])
    ends = {start + len(line) for start, line in zip(starts, lines)}
    for why in whys:
        parts = quoted_parts(why)
        assert all(part in text for part in parts), why
        first, last = text.index(parts[0]), text.index(parts[-1]) + len(parts[-1])
        assert first in set(starts), f"the quote starts inside a sentence: {why}"
        assert {last, last + 1} & ends, f"the quote ends inside a sentence: {why}"
