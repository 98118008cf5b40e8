"""Every script of ``demos/`` runs as a user runs it (``python demos/<name>.py <folder>``, in a
fresh process) and writes the files its docstring promises. Kept with the docs' examples:
CI runs them after the README's test command (``python -m pytest -m docs_examples``)."""

import os
import subprocess
import sys
from pathlib import Path

import pytest

DEMOS = Path(__file__).resolve().parents[2] / "demos"
WRITES = {
    "step_and_trajectory": ("trajectory.png", "walk.gif", "walk.nc"),
    "maps_and_regions": ("regions.png",),
    "symmetric_gaits": ("symmetric_gaits.csv", "fastest_symmetric_gait.png"),
    "transition": ("walk_to_run.png",),
    "monte_carlo": ("survival.png",),
    "recording": ("phase.png",),
    "seyfarth_apex": ("seyfarth_path.png",),
}
"""What each demo writes into its output folder."""


def test_every_demo_is_listed_here_and_in_its_readme():
    scripts = {path.stem for path in DEMOS.glob("*.py") if not path.name.startswith("_")}
    assert scripts == set(WRITES)
    listing = (DEMOS / "README.md").read_text(encoding="utf-8")
    assert all(f"`{name}.py`" in listing for name in scripts)


@pytest.mark.docs_examples
@pytest.mark.parametrize("demo", sorted(WRITES))
def test_a_demo_runs_and_writes_what_it_says(demo, tmp_path):
    done = subprocess.run([sys.executable, str(DEMOS / f"{demo}.py"), str(tmp_path)],
                          capture_output=True, text=True, timeout=1800,
                          env={**os.environ, "CI": "true"})
    assert done.returncode == 0, done.stderr[-3000:]
    assert done.stdout.strip(), "a demo says what it found"
    for name in WRITES[demo]:
        assert (tmp_path / name).stat().st_size > 1000, name
