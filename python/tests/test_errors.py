"""Bad parameters raise ValueError with the command line's message."""

import json

import pytest

import peel
from conftest import cli_error

POINT = ["-I", "1e-2", "-m", "0.1", "-V", "1"]


@pytest.mark.parametrize("kwargs,flags", [
    (dict(inertia=-1), ["-I", "-1", "-m", "0.1", "-V", "1"]),
    (dict(mass=0), ["-I", "1e-2", "-m", "0", "-V", "1"]),
    (dict(velocity=float("nan")), ["-I", "1e-2", "-m", "0.1", "-V", "NaN"]),
    (dict(radius=2.0), POINT + ["--radius", "2"]),
    (dict(t_end=-1), POINT + ["--t-end", "-1"]),
    (dict(dt=0), POINT + ["--dt", "0"]),
    (dict(t_end=1, transient=2), POINT + ["--t-end", "1", "--transient", "2"]),
    (dict(perturb=-2), POINT + ["--perturb", "-2"]),
    (dict(rtol=0), POINT + ["--rtol", "0"]),
])
def test_simulate(kwargs, flags):
    args = dict(inertia=1e-2, mass=0.1, velocity=1.0)
    args.update(kwargs)
    with pytest.raises(ValueError) as e:
        peel.simulate(**args)
    assert str(e.value) == cli_error("simulate", *flags)


@pytest.mark.parametrize("kwargs,flags", [
    (dict(k=0), ["-k", "0"]),
    (dict(k=5), ["-k", "5"]),
    (dict(blocks=1), ["--blocks", "1"]),
    (dict(tangent_tol=0), ["--tangent-tol", "0"]),
    (dict(t_end=0), ["--t-end", "0"]),
])
def test_lyapunov(kwargs, flags):
    with pytest.raises(ValueError) as e:
        peel.lyapunov(1e-2, 0.1, 1, **kwargs)
    assert str(e.value) == cli_error("lyapunov", *POINT, *flags, "-q")


def test_stability_and_classify():
    with pytest.raises(ValueError) as e:
        peel.stability(1e-2, -0.1, 1)
    assert str(e.value) == cli_error("stability", "-I", "1e-2", "-m", "-0.1", "-V", "1")
    with pytest.raises(ValueError) as e:
        peel.classify(0, 0.1, 1)
    assert str(e.value) == cli_error("classify", "-I", "0", "-m", "0.1", "-V", "1")


def test_settings_files_and_dicts(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps({"rtol": "small"}))
    with pytest.raises(ValueError) as e:
        peel.classify(1e-2, 0.1, 1, settings=bad)
    assert str(e.value) == cli_error("classify", *POINT, "--settings", str(bad))
    assert "field `rtol`" in str(e.value)
    with pytest.raises(ValueError, match=r"^settings: field `no_such_field`"):
        peel.classify(1e-2, 0.1, 1, settings={"no_such_field": 1})


def test_sweep_definitions(tmp_path):
    d = {"name": "bad", "axes": {"inertia": [1e-2], "mass": [-0.1], "velocity": [1]}}
    f = tmp_path / "bad.json"
    f.write_text(json.dumps(d))
    with pytest.raises(ValueError) as e:
        peel.sweep(f, out=tmp_path / "out")
    assert str(e.value) == cli_error("sweep", str(f), "--out", str(tmp_path / "out"))
    with pytest.raises(ValueError, match=r"^\(dict\): field `axes.mass"):
        peel.sweep(d, out=tmp_path / "out")
    good = dict(d, axes=dict(d["axes"], mass=[0.1]))
    f.write_text(json.dumps(good))
    with pytest.raises(ValueError) as e:
        peel.sweep(good, out=tmp_path / "out", threads=0)
    assert str(e.value) == cli_error("sweep", str(f), "--out", str(tmp_path / "o"), "--threads", "0")
    with pytest.raises(ValueError) as e:
        peel.sweep(good, out=tmp_path / "out", shard="3/2")
    assert str(e.value) == cli_error("sweep", str(f), "--out", str(tmp_path / "o"), "--shard", "3/2")
    with pytest.raises(ValueError, match="not a directory|no such file"):
        peel.load(tmp_path / "missing")
