"""Paths and the CLI for the Python tests (ctest sets LFGEN_SOURCE_DIR, LFGEN_CLI and
LFGEN_BUILD_DIR; run by hand, they default to this checkout and its build/)."""
import json
import os
import subprocess

import pytest

SRC = os.path.abspath(
    os.environ.get("LFGEN_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
)
BUILD = os.environ.get("LFGEN_BUILD_DIR", os.path.join(SRC, "build"))
CLI = os.environ.get("LFGEN_CLI", os.path.join(BUILD, "lfgen"))
CRAFTER = os.path.join(SRC, "src", "domains", "crafter", "crafter.yaml")
PICK_PLACE = os.path.join(SRC, "src", "domains", "pick_place", "pick_place.yaml")
HANDCRAFTED = os.path.join(SRC, "src", "domains", "crafter", "handcrafted.json")


def run_cli(*args):
    """Runs the lfgen CLI; returns its stdout (fails the test on a non-zero exit)."""
    if not os.path.exists(CLI):
        pytest.skip(f"the lfgen CLI is not built at {CLI}")
    r = subprocess.run([CLI, *map(str, args)], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    return r.stdout


def run_cli_json_lines(*args):
    return [json.loads(line) for line in run_cli(*args).splitlines() if line.strip()]
