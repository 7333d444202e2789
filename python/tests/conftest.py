"""Shared helpers: the repository, the `peel` binary the Python results are compared with,
and the flattening of a points.jsonl line written independently of peel's."""

import json
import os
import subprocess
from pathlib import Path
from typing import Any, Dict, List

import pytest

REPO = Path(__file__).resolve().parents[2]
#: Ten points of the committed results/paper-fig5 (whose regeneration takes an hour), cut
#: from it with its definition and summarised by `peel diagram`; see
#: tests/fixtures/README.md for the commands.
FIG5 = REPO / "tests" / "fixtures" / "paper-fig5"


def peel_bin() -> Path:
    """The command line to compare with: $PEEL_BIN, else the CI profile's build."""
    p = Path(os.environ.get("PEEL_BIN", REPO / "target" / "ci" / "peel"))
    if not p.exists():
        pytest.fail(f"no peel binary at {p}: build it (cargo build --profile ci) or set PEEL_BIN")
    return p


def cli(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [str(peel_bin()), *args], capture_output=True, text=True, timeout=600
    )


def cli_error(*args: str) -> str:
    """The one-line message `peel` prints for a bad invocation, without `peel: `."""
    out = cli(*args)
    assert out.returncode == 2, (args, out.returncode, out.stderr)
    line = out.stderr.strip()
    assert line.startswith("peel: ") and "\n" not in line, line
    return line[len("peel: "):]


def flatten(obj: Dict[str, Any], prefix: str = "") -> Dict[str, Any]:
    """Nested objects by dotted keys; lists and scalars as they are."""
    out: Dict[str, Any] = {}
    for k, v in obj.items():
        key = f"{prefix}{k}"
        if isinstance(v, dict):
            out.update(flatten(v, key + "."))
        else:
            out[key] = v
    return out


def jsonl(path: Path) -> List[Dict[str, Any]]:
    return [json.loads(line) for line in path.read_text().splitlines() if line.strip()]
