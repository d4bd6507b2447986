"""The long validation runs: the tests marked `validation` (a minute or more each on a
2-core machine), which the timed suite (`./quickstart.sh test`, CI) leaves out to stay
within its ten minutes. They are ordinary pytest tests with stated tolerances; this runs
them (about 20 minutes on a 2-core machine) and prints the slowest:

    python -m benchmarks.validation            # all of them
    python -m benchmarks.validation -k flume   # extra arguments go to pytest

What they are: the dam break's front at a/100 against the committed a/200 history and
the experiment, generated waves one wavelength out (piston and flap), the absorbing
paddle against a reflecting wall, a box floating between Monaghan-Kos walls at dx = 0.01
(a strict xfail), SPHysics's case 2 at its own resolution, its case 6 (three floating
squares in waves on a beach, 7 s) at twice its spacing and its case 7 (the focused group
onto a trapezoid, 12 s) at 1.25 times its spacing."""
from __future__ import annotations

import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def main(argv: list[str] | None = None) -> int:
    import pytest
    args = sys.argv[1:] if argv is None else argv
    if args and args[0] in ("-h", "--help"):
        print(__doc__)
        return 0
    return int(pytest.main(["-q", "--durations=15", "-p", "no:cacheprovider", "-m", "validation",
                            str(ROOT / "tests"), *args]))


if __name__ == "__main__":
    raise SystemExit(main())
