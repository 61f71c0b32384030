"""Shared fixtures: the project's own `vibrissa` program (for byte-for-byte comparisons with the CLI)
and the shared real recordings, both optional: a test that needs an absent one is skipped and says
why."""

import os
import pathlib
import shutil
import sys

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


def _cli():
    env = os.environ.get("VIBRISSA_BIN")
    if env:
        return env
    for profile in ("debug", "release"):
        p = ROOT / "target" / profile / "vibrissa"
        if p.is_file():
            return str(p)
    return shutil.which("vibrissa")


@pytest.fixture(scope="session")
def cli():
    """The `vibrissa` program: $VIBRISSA_BIN, target/{debug,release}/vibrissa, or on PATH."""
    path = _cli()
    if not path:
        msg = "skipped: the vibrissa program is not built (cargo build), nor on PATH"
        print(msg, file=sys.stderr)
        pytest.skip(msg)
    return path


@pytest.fixture(scope="session")
def shared_testdata():
    """../shared/testdata beside the repository (or $VIBRISSA_SHARED_TESTDATA)."""
    p = pathlib.Path(os.environ.get("VIBRISSA_SHARED_TESTDATA", ROOT.parent / "shared" / "testdata"))
    if not p.is_dir():
        msg = f"skipped: the shared recordings are absent ({p})"
        print(msg, file=sys.stderr)
        pytest.skip(msg)
    return p
