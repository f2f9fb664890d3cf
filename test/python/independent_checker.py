# This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
"""Runs the independent certificate checker (test/certificate_checker.py: exact rational and
outward-rounded interval arithmetic from the certificate header alone, no library code) on a JSON
Lines file, in a separate process, as a user would."""

import subprocess
import sys
from pathlib import Path

CHECKER = Path(__file__).resolve().parent.parent / "certificate_checker.py"


def checker_lines(path, *options):
    """The checker's output lines for the file at `path`: one per certificate ("accept", "reject:
    reason"; with "--bounds" also the bound it proves)."""
    out = subprocess.run([sys.executable, str(CHECKER), *options, str(path)], capture_output=True, text=True,
                         check=True)
    return out.stdout.splitlines()
