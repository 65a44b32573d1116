"""The README's Python examples run as written (scripts/readme-python runs them)."""

from __future__ import annotations

import importlib.machinery
import importlib.util
import pathlib

ROOT = pathlib.Path(__file__).resolve().parents[3]
READMES = [ROOT / "README.md", ROOT / "crates" / "hull-py" / "README.md"]


def _readme_python():  # type: ignore[no-untyped-def]
    path = ROOT / "scripts" / "readme-python"
    loader = importlib.machinery.SourceFileLoader("readme_python", str(path))
    spec = importlib.util.spec_from_loader("readme_python", loader)
    assert spec is not None
    module = importlib.util.module_from_spec(spec)
    loader.exec_module(module)
    return module


def test_readme_python_blocks_run() -> None:
    readme_python = _readme_python()
    for readme in READMES:
        assert readme_python.run(readme) >= 2, readme
