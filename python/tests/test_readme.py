"""The README's example script runs as written (in a scratch directory that sees the
repository's sweeps/ and results/paper-fig5/)."""

import json
import os
import re

from conftest import REPO


def test_the_readme_example_runs(tmp_path, monkeypatch, capsys):
    text = (REPO / "README.md").read_text()
    section = text[text.index("## Python: `import peel`"):]
    blocks = re.findall(r"```python\n(.*?)```", section, re.S)
    assert blocks, "no python block in the README's Python section"
    (tmp_path / "results").mkdir()
    os.symlink(REPO / "sweeps", tmp_path / "sweeps")
    os.symlink(REPO / "results" / "paper-fig5", tmp_path / "results" / "paper-fig5")
    monkeypatch.chdir(tmp_path)
    scope: dict = {}
    exec(compile(blocks[0], "README.md", "exec"), scope)
    assert scope["r"]["class"] == "periodic"
    assert scope["summary"]["points"] == 6
    assert (tmp_path / "results" / "quick-py" / "points.parquet").exists()
    # Every point of the committed grid's points.jsonl, as many as its summary counts.
    grid = REPO / "results" / "paper-fig5"
    lines = (grid / "points.jsonl").read_text().splitlines()
    counted = json.loads((grid / "summary.json").read_text())["points"]
    assert len(scope["pts"]) == len(lines) == counted >= 60 and not scope["slips"].empty
    assert "/ 6" in capsys.readouterr().out
