# This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
"""The settings table (fisheyetri.triangulationParamFields()) is the one source of every
TriangulationParams field's range, default and documentation: the hand-written comments of
result.hpp state its ranges and defaults, the Python docstrings state the ranges that
check() enforces (probed at each end), the stubs show the docstrings, doc/settings.md is generated
from it, and the command line's options take their ranges from it."""

import math
import re
import sys
from pathlib import Path

import pytest

import fisheyetri as ft

ROOT = Path(__file__).resolve().parents[2]
HEADER = ROOT / "modules" / "fisheyetri" / "include" / "opencv2" / "fisheyetri" / "result.hpp"
TYPES = HEADER.parent / "types.hpp"  # the enums whose names the choices' comments may name
STUB = ROOT / "python" / "fisheyetri" / "_core.pyi"
INTERVAL = re.compile(r"\b[Ii]n ([\[(])([^,\s]+), ([^\]\)\s]+)([\])])")


def table():
    return ft.triangulationParamFields()


def header_comments():
    """{field: its doc comment, whitespace-normalized}, in the order of the struct."""
    text = HEADER.read_text()
    body = text[text.index("struct CV_EXPORTS TriangulationParams {"):]
    body = body[: body.index("\n};")]
    out = {}
    for comment, name in re.findall(r"/\*\*(.*?)\*/\s*(?:int|double|bool)\s+(\w+)\s*=", body, re.S):
        out[name] = " ".join(re.sub(r"^\s*\*", "", line) for line in comment.splitlines()).split()
        out[name] = " ".join(out[name])
    return out


def interval(row):
    return f"{'(' if row['lowOpen'] else '['}{row['lowText']}, {row['highText']}{')' if row['highOpen'] else ']'}"


def number(text):
    """A range end as the docs write it: 1e-2, 500, pi, pi/2."""
    m = re.fullmatch(r"pi(?:/(\d+))?", text)
    return math.pi / int(m.group(1) or 1) if m else float(text)


def test_every_struct_field_has_one_row_in_the_struct_order():
    assert [r["name"] for r in table()] == list(header_comments())
    assert [r["name"] for r in table()] == re.findall(r"(\w+)=", repr(ft.TriangulationParams()))


def test_header_comments_state_the_tables_ranges_and_defaults():
    comments = header_comments()
    for r in table():
        c = comments[r["name"]]
        assert f"Default {r['defaultText']}" in c, f"{r['name']}: the header does not say 'Default {r['defaultText']}'"
        stated = INTERVAL.findall(c)
        if r["choices"]:
            for name, _, _ in r["choices"]:
                assert name in c or name in HEADER.read_text() + TYPES.read_text(), r["name"]
            assert stated == [], r["name"]
        elif r["type"] == "bool":
            assert stated == [], r["name"]
        else:
            assert ["".join((a, lo, ", ", hi, b)) for a, lo, hi, b in stated] == [interval(r)], \
                f"{r['name']}: the header states {stated}, the table {interval(r)}"


def _takes(name, value):
    try:
        ft.TriangulationParams(**{name: value}).check()
        return True
    except ft.error as e:
        assert name in str(e)
        return False


def test_docstrings_state_the_headers_ranges_and_check_enforces_each_end():
    comments = header_comments()
    probed = 0
    for r in table():
        name = r["name"]
        doc = getattr(ft.TriangulationParams, name).__doc__
        assert doc.startswith(f"{name} -> {r['type']}: ")
        default = getattr(ft.TriangulationParams(), name)
        assert f"(default {r['defaultText'] if r['choices'] else repr(default)}" in doc, (name, doc)
        assert number(r["defaultText"]) == default if not r["choices"] and r["type"] != "bool" else True
        stated = INTERVAL.findall(doc)
        if r["choices"]:
            for cname, value, _ in r["choices"]:
                assert cname in doc and _takes(name, value), (name, cname)
            assert not _takes(name, max(v for _, v, _ in r["choices"]) + 1)
            assert not _takes(name, -1)
            continue
        if r["type"] == "bool":
            assert stated == []
            continue
        assert len(stated) == 1, f"{name}: the docstring states {stated}: {doc}"
        a, lo, hi, b = stated[0]
        # The same range as the hand-written header comment, independently of the table.
        assert f"in {a}{lo}, {hi}{b}" in comments[name].replace("In ", "in "), (name, doc, comments[name])
        low, high = number(lo), number(hi)
        as_type = int if r["type"] == "int" else float
        below = low - 1 if r["type"] == "int" else math.nextafter(low, -math.inf)
        above = high + 1 if r["type"] == "int" else math.nextafter(high, math.inf)
        assert _takes(name, as_type(low)) == (a == "["), (name, lo)
        assert not _takes(name, as_type(below)), (name, "below", lo)
        assert _takes(name, as_type(high)) == (b == "]"), (name, hi)
        assert not _takes(name, as_type(above)), (name, "above", hi)
        if r["type"] == "float":
            assert not _takes(name, math.nan) and not _takes(name, math.inf)
        probed += 1
    assert probed >= 11


def test_the_stub_shows_each_fields_docstring():
    stub = " ".join(STUB.read_text().split())
    for r in table():
        doc = getattr(ft.TriangulationParams, r["name"]).__doc__.split(": ", 1)[1]
        assert " ".join(doc.replace('"', '\\"').split()) in stub, r["name"]


def test_the_settings_page_is_generated_from_the_table():
    sys.path.insert(0, str(ROOT / "scripts"))
    try:
        import generate_settings_doc
    finally:
        sys.path.pop(0)
    page = (ROOT / "doc" / "settings.md").read_text()
    assert page == generate_settings_doc.render(), "doc/settings.md is stale: run python scripts/generate_settings_doc.py"
    for r in table():
        assert f"| `{r['name']}` |" in page


@pytest.mark.parametrize("flag,field", [("--max-angular-error", "maxAngularError"),
                                        ("--min-triangulation-angle", "minTriangulationAngle")])
def test_cli_angle_options_take_the_tables_range_in_degrees(flag, field):
    import argparse

    from fisheyetri import cli, cli_settings
    from fisheyetri.io import InputError

    r = next(x for x in table() if x["name"] == field)
    for command in ("triangulate", "retriangulate"):
        sub = next(a for a in cli.build_parser()._actions if isinstance(a, argparse._SubParsersAction)).choices[command]
        help_text = next(a.help for a in sub._actions if flag in a.option_strings)
        assert cli_settings.degrees_range(field) in help_text, (command, help_text)
    hi = math.degrees(r["high"])
    args = argparse.Namespace(method="auto", max_angular_error=0.0, min_triangulation_angle=0.0,
                              inlier_rule="at-point-msac")
    setattr(args, flag[2:].replace("-", "_"), hi - 1e-9)
    cli_settings.settings_of(args)
    setattr(args, flag[2:].replace("-", "_"), hi)
    with pytest.raises(InputError, match=f"^{flag}: .*{field} = .* is out of range; it must be {re.escape(r['range'])}"):
        cli_settings.settings_of(args)
