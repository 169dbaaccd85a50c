"""The type stubs, checked with mypy (strict): the examples pass, a misuse fails."""

from __future__ import annotations

import pathlib
import subprocess
import sys

import pytest

HERE = pathlib.Path(__file__).resolve().parent
CONFIG = HERE.parent / "pyproject.toml"


def mypy(*args: str) -> subprocess.CompletedProcess:
    pytest.importorskip("mypy")
    return subprocess.run(
        [sys.executable, "-m", "mypy", "--config-file", str(CONFIG), "--no-incremental", *args],
        capture_output=True,
        text=True,
    )


def test_examples_type_check() -> None:
    r = mypy(str(HERE.parent / "examples"))
    assert r.returncode == 0, r.stdout + r.stderr


def test_misuse_is_caught(tmp_path) -> None:
    bad = tmp_path / "bad.py"
    bad.write_text(
        "import hitch\n"
        "p = hitch.reeds_shepp((0, 0, 0), (1, 1, 0), radius='1')\n"
        "n: str = p.length\n"
        "hitch.trailer.park((0, 0, 0, 0), (1, 0, 0, 0), lr=1.0)\n"
    )
    r = mypy(str(bad))
    assert r.returncode == 1
    assert r.stdout.count("error:") == 3, r.stdout
