"""Wall time of the README's animation, ``slipgait animate -E 820 --r 0.97 --alpha 69 --steps 5
--out walk.gif``, as a user runs it (a fresh interpreter, the numba cache warm).

Run from the repository root:  python benchmarks/bench_animate.py [--repeat 3]

The command runs once to fill the numba cache, then ``--repeat`` times; prints the best and
median wall time [s]. To compare two checkouts, run both at once, one per core, then swap the
cores (this machine varies by ±20 % from minute to minute):

    taskset -c 0 python benchmarks/bench_animate.py &
    PYTHONPATH=/path/to/old/src taskset -c 1 python benchmarks/bench_animate.py
    wait

Issue #41's goal: at most a fifth of the time before the blitted writer. Not a test: timings
depend on the machine.
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import slipgait

ARGUMENTS = ["animate", "-E", "820", "--r", "0.97", "--alpha", "69", "--steps", "5"]


def time_command(out: Path) -> float:
    """Wall time [s] of the README's ``slipgait animate`` writing ``out``, in a fresh process."""
    start = time.perf_counter()
    subprocess.run([sys.executable, "-c", "from slipgait.cli import app; app()", *ARGUMENTS,
                    "--out", str(out)], check=True, capture_output=True)
    return time.perf_counter() - start


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3)
    repeat = parser.parse_args().repeat
    with tempfile.TemporaryDirectory() as folder:
        out = Path(folder) / "walk.gif"
        time_command(out)  # the numba cache filled, if it was not
        times = [time_command(out) for _ in range(repeat)]
    print(f"{Path(slipgait.__file__).parent}: slipgait {' '.join(ARGUMENTS)} best "
          f"{min(times):.2f} s, median {statistics.median(times):.2f} s ({repeat} runs)")


if __name__ == "__main__":
    main()
