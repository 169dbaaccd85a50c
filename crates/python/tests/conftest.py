"""Shared fixtures: the repository root and the `hitch` command line, the
independent Rust reference of the bit-for-bit tests."""

from __future__ import annotations

import json
import os
import pathlib
import subprocess
from typing import Any, List

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[3]


def _binary() -> pathlib.Path:
    env = os.environ.get("HITCH_BIN")
    return pathlib.Path(env) if env else ROOT / "target" / "release" / "hitch"


@pytest.fixture(scope="session")
def root() -> pathlib.Path:
    return ROOT


class Cli:
    """Runs `hitch SUBCOMMAND ... --json` and parses its output."""

    def __init__(self, path: pathlib.Path) -> None:
        self.path = path

    def json(self, *args: str) -> Any:
        out = subprocess.run(
            [str(self.path), *args, "--json"], check=True, capture_output=True, text=True
        )
        return json.loads(out.stdout)


@pytest.fixture(scope="session")
def cli() -> Cli:
    path = _binary()
    if not path.exists():
        if os.environ.get("HITCH_BIN"):
            pytest.fail(f"HITCH_BIN={path} does not exist")
        pytest.skip("build the CLI first: cargo build --release (or set HITCH_BIN)")
    return Cli(path)


def arg(values: List[float]) -> str:
    """A pose argument whose floats parse back to the same doubles."""
    return ",".join(repr(float(v)) for v in values)
