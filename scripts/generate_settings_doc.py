#!/usr/bin/env python3
# This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
"""Writes doc/settings.md from the settings table of the built extension
(fisheyetri.triangulationParamFields(), the C++ triangulationParamFields()).

    python scripts/generate_settings_doc.py            # (re)write the page
    python scripts/generate_settings_doc.py --check    # exit 1 with a diff when the committed page differs

test/python/test_settings_table.py runs the check, so the page cannot drift from the table.
"""

import argparse
import difflib
import sys
from pathlib import Path

PAGE = Path(__file__).resolve().parent.parent / "doc" / "settings.md"

INTRO = """# Settings (TriangulationParams)

Every field of `cv::fisheyetri::TriangulationParams` (Python: `fisheyetri.TriangulationParams`, and
the keywords of `triangulate`, `triangulateRays`, `triangulatePoints`, `triangulateObservations`),
with its type, its range, its default and what it does. This page is generated from the settings
table (`modules/fisheyetri/src/params_table.cpp`, read through `triangulationParamFields()`) by
`scripts/generate_settings_doc.py`; `TriangulationParams::check()` and its messages, the Python
docstrings and stubs, and the command line's options read the same table, and
`test/python/test_settings_table.py` checks that this page, the docstrings and the comments of
`result.hpp` say what the table says.

A range `[a, b]` includes both ends, `(a, b]` excludes a, `[a, b)` excludes b; a float must also
be finite. A value out of range raises `cv::Exception` (`StsBadArg`; Python `fisheyetri.error`) at
the entry point, naming the field and its range:
`triangulate: minDistanceRel = 0 is out of range; it must be in [1e-12, 1e-2]`.
"""


def _cell(text):
    return str(text).replace("|", "\\|")


def _allowed(row):
    if row["choices"]:
        return "one of " + ", ".join(f"`{name}` ({value})" for name, value, _ in row["choices"])
    if row["type"] == "bool":
        return "true or false"
    return row["range"].replace("in ", "", 1)


def render():
    import fisheyetri as ft
    from fisheyetri import cli_settings

    rows = ft.triangulationParamFields()
    out = [INTRO, "## The fields", "", "| field | type | allowed values | default | what it does |", "|---|---|---|---|---|"]
    for r in rows:
        doc = r["doc"]
        if r["choices"]:
            doc += ": " + "; ".join(f"`{name}`: {cdoc}" for name, _, cdoc in r["choices"])
        default = f"`{r['defaultText']}`" + (f": {r['defaultDoc']}" if r["defaultDoc"] else "")
        out.append(f"| `{r['name']}` | {r['type']} | {_cell(_allowed(r))} | {_cell(default)} | {_cell(doc)} |")
    out += ["", "## Why the ranges", ""]
    for r in rows:
        if r["rangeDoc"]:
            out.append(f"- `{r['name']}` {_allowed(r)}: {r['rangeDoc']}.")
    out += ["", "## Command line", "",
            "The options of `fisheyetri triangulate` and `fisheyetri retriangulate` that set a field take "
            "their choices and ranges from the same table (angles in degrees on the command line):", "",
            "| option | field | allowed values |", "|---|---|---|"]
    for flag, name in cli_settings.option_fields():
        r = next(x for x in rows if x["name"] == name)
        if flag in cli_settings.ANGLE_OPTIONS:
            allowed = cli_settings.degrees_range(name).replace("in ", "", 1)
        elif name == "method":
            allowed = ", ".join(cli_settings.METHODS)
        else:
            allowed = ", ".join(cli_settings.INLIER_RULES)
        out.append(f"| `{flag}` | `{name}` | {_cell(allowed)} |")
    return "\n".join(out) + "\n"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--check", action="store_true", help="compare with the committed page instead of writing it")
    args = ap.parse_args(argv)
    text = render()
    if args.check:
        old = PAGE.read_text() if PAGE.is_file() else ""
        if old != text:
            sys.stdout.writelines(difflib.unified_diff(old.splitlines(True), text.splitlines(True), str(PAGE), "generated"))
            return 1
        return 0
    PAGE.write_text(text)
    print(f"wrote {PAGE}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
