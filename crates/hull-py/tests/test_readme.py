"""The README's Python examples run as written."""

from __future__ import annotations

import os
import pathlib
import re

ROOT = pathlib.Path(__file__).resolve().parents[3]
READMES = [ROOT / "README.md", ROOT / "crates" / "hull-py" / "README.md"]


def test_readme_python_blocks_run() -> None:
    os.environ.setdefault("MPLBACKEND", "Agg")
    for readme in READMES:
        blocks = re.findall(r"```python\n(.*?)```", readme.read_text(encoding="utf-8"), flags=re.S)
        assert len(blocks) >= 2, readme
        for block in blocks:
            exec(compile(block, str(readme), "exec"), {})
