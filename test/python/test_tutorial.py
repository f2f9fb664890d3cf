# This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
"""The tutorial's runnable Python blocks marked `<!-- tested: NAME -->` run as written (from the
repository root), so the tutorial cannot drift from the API."""

import os
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
TUTORIAL = ROOT / "doc" / "tutorial.md"


def _tutorial_blocks():
    text = TUTORIAL.read_text()
    return dict(re.findall(r"<!-- tested: ([\w-]+) -->\n```python\n(.*?)```", text, re.S))


def test_tutorial_has_the_kalibr_ds_rig_block():
    assert "kalibr-ds-rig" in _tutorial_blocks()


@pytest.mark.parametrize("name", sorted(_tutorial_blocks()))
def test_tutorial_block_runs_as_written(name, capsys, monkeypatch):
    monkeypatch.chdir(ROOT)
    exec(compile(_tutorial_blocks()[name], f"{TUTORIAL}:{name}", "exec"), {"__name__": "tutorial"})
    assert capsys.readouterr().out  # it printed its results
