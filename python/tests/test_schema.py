"""`peel schema KIND` validates the real files (shipped definitions, committed and fresh
results, peel.classify's record) and refuses what peel's readers refuse."""

import json

import jsonschema
import pytest

import peel
from conftest import FIG5, REPO, cli, jsonl


def schema(kind):
    out = cli("schema", kind)
    assert out.returncode == 0, out.stderr
    s = json.loads(out.stdout)
    jsonschema.Draft202012Validator.check_schema(s)
    return jsonschema.Draft202012Validator(s)


@pytest.fixture(scope="module")
def fresh(tmp_path_factory):
    out = tmp_path_factory.mktemp("schema") / "r"
    d = {"name": "schema-check", "axes": {"inertia": [1e-2], "mass": [0.1], "velocity": [0.3, 6]}}
    peel.sweep(d, out=out)
    return out


def test_sweep_definitions():
    v = schema("sweep")
    files = sorted((REPO / "sweeps").glob("*.json"))
    assert files
    for f in files:
        v.validate(json.loads(f.read_text()))
    base = json.loads((REPO / "sweeps" / "paper-fig5.json").read_text())
    bad = [
        dict(base, colour="red"),
        dict(base, name=".hidden"),
        dict(base, axes=dict(base["axes"], mass={"log": {"from": 1e-4, "to": 0.1, "count": 0}})),
        dict(base, axes=dict(base["axes"], mass=[])),
        dict(base, axes=dict(base["axes"], mass=[-1.0])),
        dict(base, classifier={"rtol": "small"}),
        {k: v for k, v in base.items() if k != "axes"},
    ]
    for d in bad:
        assert not v.is_valid(d), d
        # What the schema refuses, the reader refuses too.
        with pytest.raises(ValueError):
            peel.sweep(d, out="/nonexistent/never-written")


def test_settings():
    v = schema("settings")
    for s in ({}, {"rtol": 1e-7, "k": 3}, json.loads((FIG5 / "points.jsonl").read_text()
                                                    .splitlines()[0])["settings"]):
        v.validate(s)
    for s in ({"no_such": 1}, {"k": "2"}, {"k": -1}, {"rtol": None}):
        assert not v.is_valid(s), s
        with pytest.raises(ValueError):
            peel.classify(1e-2, 0.1, 6, settings=s)


def test_points_lines(fresh):
    v = schema("point")
    lines = jsonl(FIG5 / "points.jsonl") + jsonl(fresh / "points.jsonl")
    for r in lines:
        v.validate(r)
    v.validate(peel.classify(1e-2, 0.1, 4))
    bad = dict(lines[0], **{"class": "chaos"})
    assert not v.is_valid(bad)
    assert not v.is_valid({k: x for k, x in lines[0].items() if k != "exponents"})


def test_summaries(fresh):
    v = schema("summary")
    for f in (FIG5 / "summary.json", fresh / "summary.json"):
        v.validate(json.loads(f.read_text()))
    s = json.loads((fresh / "summary.json").read_text())
    assert not v.is_valid({k: x for k, x in s.items() if k != "counts"})
    assert not v.is_valid(dict(s, counts=dict(s["counts"], chaos=1)))


def test_unknown_kind_is_a_usage_error():
    out = cli("schema", "nonsense")
    assert out.returncode == 2
