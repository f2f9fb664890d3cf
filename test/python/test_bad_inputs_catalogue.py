# This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
"""doc/bad_inputs.md cannot drift: every row names a test that exists (and its parameter, if
any), and every test of the bad-input suites has a row."""

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
CATALOGUE = ROOT / "doc" / "bad_inputs.md"
COVERED = ["test/test_bad_input.cpp", "test/test_hostile_files.cpp", "test/python/test_hostile_files.py"]


def rows():
    for line in CATALOGUE.read_text().splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) == 3 and cells[0] not in ("bad input", "---"):
            spans = re.findall(r"`([^`]+)`", cells[2])
            yield cells[0], spans


def cpp_defines(text: str, ref: str) -> bool:
    m = re.fullmatch(r"(\w+)\.(\w+)(?:/(\w+))?", ref)
    if not m:
        return False
    suite, name, param = m.groups()
    macro = r"TEST_P" if param else r"TEST(?:_F)?"
    if not re.search(rf"\b{macro}\(\s*{suite}\s*,\s*{name}\s*\)", text):
        return False
    # A parameter is a reader's name in the file's table, or a line of test/fuzz/targets.def.
    return param is None or f'"{param}"' in text or re.search(rf"FISHEYETRI_FUZZ_TARGET\({param},", text) is not None


def py_defines(text: str, ref: str) -> bool:
    m = re.fullmatch(r"(\w+)(?:\[(.+)\])?", ref)
    if not m:
        return False
    name, param = m.groups()
    return re.search(rf"^def {name}\(", text, re.M) is not None and (param is None or f'"{param}"' in text)


def test_every_row_names_an_existing_test():
    table = list(rows())
    assert len(table) > 40
    for what, spans in table:
        assert len(spans) == 2, f"row {what!r}: the test column needs `file` `test`"
        path, ref = spans
        f = ROOT / path
        assert f.is_file(), f"row {what!r}: no file {path}"
        text = f.read_text()
        if (f.parent / "targets.def").is_file():
            text += (f.parent / "targets.def").read_text()
        ok = py_defines(text, ref) if path.endswith(".py") else cpp_defines(text, ref)
        assert ok, f"row {what!r}: {path} defines no test {ref}"


def test_every_bad_input_test_has_a_row():
    named = {(spans[0], re.split(r"[/\[]", spans[1])[0]) for _, spans in rows() if len(spans) == 2}
    for path in COVERED:
        text = (ROOT / path).read_text()
        if path.endswith(".py"):
            tests = re.findall(r"^def (test_\w+)\(", text, re.M)
        else:
            tests = [f"{s}.{n}" for s, n in re.findall(r"^TEST(?:_P|_F)?\(\s*(\w+)\s*,\s*(\w+)\s*\)", text, re.M)]
        missing = [t for t in tests if (path, t) not in named]
        assert missing == [], f"{path}: tests without a row in doc/bad_inputs.md: {missing}"
