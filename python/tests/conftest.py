"""Shared fixtures: the command line to compare with, temporary folders."""

import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


def _cli_path():
    given = os.environ.get("SHOULDERLAB_CLI")
    if given:
        return pathlib.Path(given)
    for profile in ("debug", "release"):
        p = ROOT / "target" / profile / "shoulderlab"
        if p.exists():
            return p
    return None


@pytest.fixture(scope="session")
def cli():
    """A function running the `shoulderlab` command line: (args) -> CompletedProcess.

    The binary is $SHOULDERLAB_CLI, else target/debug or target/release of this checkout. In
    CI (CI set) a missing binary is a failure, elsewhere the comparisons are skipped."""
    path = _cli_path()
    if path is None or not path.exists():
        if os.environ.get("CI"):
            pytest.fail(
                "no shoulderlab binary: set SHOULDERLAB_CLI or run `cargo build` first"
            )
        pytest.skip("no shoulderlab binary (set SHOULDERLAB_CLI or run `cargo build`)")

    def run(args, check=True):
        out = subprocess.run(
            [str(path), *[str(a) for a in args]],
            capture_output=True,
            text=True,
            stdin=subprocess.DEVNULL,
        )
        if check and out.returncode not in (0, 1):
            raise AssertionError(
                f"shoulderlab {' '.join(map(str, args))} failed ({out.returncode}):\n{out.stderr}"
            )
        return out

    return run
