"""The README's example script runs as written (in a scratch directory that sees the
repository's sweeps/, and as results/paper-fig5/ the ten points of it in the fixture)."""

import json
import os
import re

from conftest import FIG5, REPO


def test_the_readme_example_runs(tmp_path, monkeypatch, capsys):
    text = (REPO / "README.md").read_text()
    section = text[text.index("## Python: `import peel`"):]
    blocks = re.findall(r"```python\n(.*?)```", section, re.S)
    assert blocks, "no python block in the README's Python section"
    (tmp_path / "results").mkdir()
    os.symlink(REPO / "sweeps", tmp_path / "sweeps")
    os.symlink(FIG5, tmp_path / "results" / "paper-fig5")
    monkeypatch.chdir(tmp_path)
    scope: dict = {}
    exec(compile(blocks[0], "README.md", "exec"), scope)
    assert scope["r"]["class"] == "periodic"
    assert scope["summary"]["points"] == 6
    assert (tmp_path / "results" / "quick-py" / "points.parquet").exists()
    # Every point of the grid's points.jsonl, as many as its summary counts.
    lines = (FIG5 / "points.jsonl").read_text().splitlines()
    counted = json.loads((FIG5 / "summary.json").read_text())["points"]
    assert len(scope["pts"]) == len(lines) == counted == 10 and not scope["slips"].empty
    assert "/ 6" in capsys.readouterr().out
