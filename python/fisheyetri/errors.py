# This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
"""One-line error text: the one way the command line and the COLMAP model reader turn an exception
(a fisheyetri.error, an InputError, an OSError's text) into the line they print or re-raise."""

from __future__ import annotations

__all__ = ["one_line"]


def one_line(error: object) -> str:
    """The text of an error on one line: ``str(error)`` (for fisheyetri.error the clean C++ message,
    already stripped), with carriage returns and newlines escaped as ``\\r`` and ``\\n`` (a file name
    may hold them; escaping twice changes nothing, as the escaped text holds neither)."""
    return str(error).replace("\r", "\\r").replace("\n", "\\n")
