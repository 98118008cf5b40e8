"""Start-up time of the command line: ``slipgait --help`` and ``slipgait simulate --help``.

Run from the repository root:  python benchmarks/bench_cli_help.py [--repeat 5]

Each command runs ``--repeat`` times in a fresh interpreter; prints the best and median wall
time [s]. The package re-exports its API lazily so that help needs neither numba nor xarray;
the goal is under 0.5 s. Not a test: timings depend on the machine.
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import time

COMMANDS = (["--help"], ["simulate", "--help"])


def time_command(arguments: list[str], repeat: int) -> list[float]:
    """Wall times [s] of ``python -m slipgait.cli <arguments>`` in fresh processes."""
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        subprocess.run([sys.executable, "-c", "from slipgait.cli import app; app()", *arguments],
                       check=True, capture_output=True)
        times.append(time.perf_counter() - start)
    return times


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5)
    repeat = parser.parse_args().repeat
    for arguments in COMMANDS:
        times = time_command(arguments, repeat)
        print(f"slipgait {' '.join(arguments):<18} best {min(times):.3f} s, "
              f"median {statistics.median(times):.3f} s ({repeat} runs)")


if __name__ == "__main__":
    main()
