"""Shared by the lcnp module's tests: where the CLI and the recorded data are (set by ctest)."""
import os
import subprocess
import json

import pytest

CLI = os.environ.get("LCNP_CLI", "")
SHARED = os.environ.get("LCNP_SHARED_DIR", "")


def run_cli(*args):
    """Runs the built `lcnp` executable; returns (exit code, stdout, stderr)."""
    if not CLI:
        pytest.fail("LCNP_CLI is not set (ctest sets it to the built lcnp)")
    p = subprocess.run([CLI, *args], capture_output=True, text=True, timeout=300)
    return p.returncode, p.stdout, p.stderr


def cli_json(*args):
    code, out, err = run_cli(*args, "--json")
    assert code == 0, err
    return json.loads(out)
