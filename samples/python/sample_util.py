# This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
"""What the Python samples share: the method list and the --methods option (as samples/sample_util.hpp)."""

from __future__ import annotations

from typing import List

import fisheyetri as ft

# Every method the library offers, in the order the samples print them; a new method is one line.
METHODS = {
    "SDP": ft.METHOD_SDP,
    "LOCAL": ft.METHOD_LOCAL,
    "ALGEBRAIC": ft.METHOD_ALGEBRAIC,
    "AUTO": ft.METHOD_AUTO,
}


def method_code(name: str) -> int:
    """The METHOD_* code of a method name (any case); ValueError naming the known ones."""
    try:
        return METHODS[name.strip().upper()]
    except KeyError:
        raise ValueError(f"unknown method {name.strip()!r} (known: {', '.join(METHODS)}; all = every one)") from None


def parse_methods(arg: str) -> List[str]:
    """--methods: "all" (or empty) is every method; otherwise comma-separated names in any case
    (auto = METHOD_AUTO). Returns the upper-case names; ValueError on an unknown one."""
    if arg.strip().lower() in ("", "all"):
        return list(METHODS)
    names = [n.strip().upper() for n in arg.split(",") if n.strip()]
    for n in names:
        method_code(n)
    return names
