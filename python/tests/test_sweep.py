"""peel.sweep (resumable, with progress), peel.load on the committed results directory,
and points.parquet read back by pyarrow, polars and pandas against points.jsonl."""

import json
import math

import numpy as np
import pandas as pd
import pyarrow.parquet as pq
import polars as pl
import pytest

import peel
from conftest import FIG5, flatten, jsonl

# Three cheap points: two stable fixed points around a periodic one.
QUICK = {
    "name": "py-quick",
    "axes": {"inertia": [1e-2], "mass": [0.1], "velocity": [0.3, 4, 6]},
    "classifier": {"lyap_max_s": 500},
}


@pytest.fixture(scope="module")
def swept(tmp_path_factory):
    out = tmp_path_factory.mktemp("sweep") / "quick"
    seen = []
    summary = peel.sweep(QUICK, out=out, threads=2, progress=seen.append)
    return out, summary, seen


def test_sweep_writes_the_results_directory(swept):
    out, summary, seen = swept
    for f in ("points.jsonl", "points.parquet", "summary.json", "sweep.json",
              "phase-diagram.svg", "phase-diagram.png"):
        assert (out / f).exists(), f
    assert summary["out_dir"] == str(out)
    assert summary["points"] == 3 and summary["computed"] == 3 and summary["threads"] == 2
    assert summary["counts"]["fixed_point"] == 2 and summary["counts"]["periodic"] == 1
    on_disk = json.loads((out / "summary.json").read_text())
    assert on_disk["counts"] == summary["counts"]
    # One call before the first point, then one per point.
    assert [p["done"] for p in seen] == [0, 1, 2, 3]
    assert seen[0]["last"] is None and {p["last"]["class"] for p in seen[1:]} == {
        "fixed_point", "periodic"}
    again = peel.sweep(QUICK, out=out)
    assert (again["computed"], again["resumed"]) == (0, 3)


def test_load_flattens_points(swept):
    out, _, _ = swept
    df = peel.load(out)
    lines = jsonl(out / "points.jsonl")
    assert len(df) == 3
    assert list(df.velocity) == [0.3, 4.0, 6.0]
    assert list(df["class"]) == [r["class"] for r in lines]
    assert df.attrs["sweep"]["definition"]["name"] == "py-quick"
    assert df["settings.lyap_max_s"].tolist() == [500.0] * 3


def test_load_committed_results_generically():
    df = peel.load(FIG5)
    lines = jsonl(FIG5 / "points.jsonl")
    assert len(df) == len(lines) > 0
    # Leading columns, then one column per flattened leaf of the records.
    assert list(df.columns[:4]) == ["inertia", "mass", "velocity", "class"]
    for r, (_, row) in zip(lines, df.iterrows()):
        assert (row.inertia, row.mass, row.velocity, row["class"]) == (
            r["inertia"], r["mass"], r["velocity"], r["class"])
    expected = set()
    for r in lines:
        for k, v in flatten(r).items():
            # A list of numbers (bool is an int to Python, not a number to JSON).
            if isinstance(v, list) and all(type(x) in (int, float) for x in v):
                expected |= {f"{k}.{j + 1}" for j in range(len(v))}
            else:
                expected.add(k)
    # A key that is an object in some lines and null in others appears only as its leaves.
    nulls_of_objects = {k for k in expected if any(c.startswith(k + ".") for c in expected)}
    assert set(df.columns) == expected - nulls_of_objects
    width = max(len(r["exponents"]) for r in lines)
    for j in range(width):
        col = df[f"exponents.{j + 1}"]
        for r, x in zip(lines, col):
            assert (x == r["exponents"][j]) if j < len(r["exponents"]) else math.isnan(x)
    assert df["stats.n_steps"].dtype == np.int64
    assert df["stats.n_steps"].tolist() == [r["stats"]["n_steps"] for r in lines]


def _same(a, b):
    """Equal, with NaN/None as null, lists element-wise, and a column of no single type
    (e.g. the evidence's list of sentences) read back from its JSON text."""
    if b is None:
        return a is None or (isinstance(a, float) and math.isnan(a))
    if isinstance(a, str) and isinstance(b, (list, dict)):
        return json.loads(a) == b
    if isinstance(b, list):
        return list(a) == b
    return a == b


@pytest.mark.parametrize("reader", ["pyarrow", "polars", "pandas"])
def test_parquet_equals_the_jsonl(swept, reader):
    out, _, _ = swept
    path = out / "points.parquet"
    lines = [flatten(r) for r in jsonl(out / "points.jsonl")]
    if reader == "pyarrow":
        cols = pq.read_table(path).to_pydict()
    elif reader == "polars":
        cols = pl.read_parquet(path).to_dict(as_series=False)
    else:
        cols = {k: v.tolist() for k, v in pd.read_parquet(path).items()}
    keys = set().union(*lines)
    objects = {k for k in keys if any(c.startswith(k + ".") for c in keys)}
    assert set(cols) == keys - objects, reader
    for name, values in cols.items():
        assert len(values) == len(lines)
        for row, v in zip(lines, values):
            assert _same(v, row.get(name)), (reader, name, v, row.get(name))


def test_parquet_metadata_holds_the_sweep_and_version(swept):
    out, _, _ = swept
    meta = pq.read_metadata(out / "points.parquet").metadata
    assert meta[b"peel.sweep"].decode() == (out / "sweep.json").read_text()
    assert meta[b"peel.version"].decode() == peel.__version__
    assert json.loads(meta[b"peel.sweep"])["definition"]["name"] == "py-quick"
    schema = pq.read_schema(out / "points.parquet")
    assert str(schema.field("exponents").type) == "list<item: double>"
    assert str(schema.field("stats.n_steps").type) == "int64"


# A continuation line of stable points (V = 6, above the Hopf window: cheap): each point's
# up leg starts from its lower neighbour's final state, and the record says so.
LINE = {
    "name": "py-line",
    "axes": {"inertia": [1e-2], "mass": [1e-3, 1e-2, 0.1], "velocity": [6]},
    "continuation": {"axis": "mass"},
    "classifier": {"lyap_max_s": 200},
}


def test_a_continuation_sweep_carries_the_seeds(tmp_path):
    out = tmp_path / "line"
    peel.sweep(LINE, out=out, threads=2)
    rows = jsonl(out / "points.jsonl")
    assert [r["mass"] for r in rows] == [1e-3, 1e-2, 0.1]
    assert rows[0]["seeds"]["up"] is None
    for below, r in zip(rows, rows[1:]):
        assert r["seeds"]["up"] == below["final_state"]
    assert all(r["seeds"]["down"] is not None for r in rows[:-1])
    assert rows[-1]["seeds"]["down"] is None
