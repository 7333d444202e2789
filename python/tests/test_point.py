"""simulate, stability, lyapunov and classify against the `peel` command line: the same
numbers, the same keys, the same defaults."""

import inspect
import io
import json

import numpy as np
import pandas as pd
import pytest

import peel
from peel import _native
from conftest import cli, jsonl


def test_periodic_point_as_the_readme_says():
    r = peel.classify(1e-2, 0.1, 4)
    assert r["class"] == "periodic"
    assert r["period"] > 0 and r["error"] is None


def test_simulate_equals_the_cli_sample_for_sample():
    df = peel.simulate(1e-2, 0.1, 1, t_end=2.0, dt=1e-2, transient=0.5)
    assert list(df.columns) == ["t", "alpha", "omega", "u", "v", "F"]
    assert all(df[c].dtype == np.float64 for c in df.columns)
    # Samples every dt from the end of the transient, t_end included.
    assert len(df) == 151 and df.t.iloc[0] == 0.5 and df.t.iloc[-1] == 2.0
    np.testing.assert_allclose(np.diff(df.t), 1e-2, rtol=1e-9)
    np.testing.assert_allclose(df.F, 1000.0 * df.u, rtol=1e-15)
    out = cli("simulate", "-I", "1e-2", "-m", "0.1", "-V", "1", "--t-end", "2",
              "--dt", "1e-2", "--transient", "0.5")
    assert out.returncode == 0, out.stderr
    ref = pd.read_csv(io.StringIO(out.stdout))
    assert list(ref.columns) == list(df.columns)
    # The CLI prints the shortest representation that reads back exactly.
    np.testing.assert_array_equal(ref.to_numpy(), df.to_numpy())
    assert df.attrs["rows"] == 151 and df.attrs["stats"]["n_accepted"] > 0


def test_method_and_last_from_trace_as_the_cli():
    # Rodas5P: the CLI's --method rodas5p sample for sample, in fewer steps than Rodas4.
    kw = dict(t_end=2.0, dt=1e-2, rtol=1e-10, atol=1e-12)
    r5 = peel.simulate(1e-2, 0.1, 4, method="rodas5p", **kw)
    out = cli("simulate", "-I", "1e-2", "-m", "0.1", "-V", "4", "--t-end", "2", "--dt", "1e-2",
              "--rtol", "1e-10", "--atol", "1e-12", "--method", "rodas5p")
    assert out.returncode == 0, out.stderr
    np.testing.assert_array_equal(pd.read_csv(io.StringIO(out.stdout)).to_numpy(), r5.to_numpy())
    r4 = peel.simulate(1e-2, 0.1, 4, **kw)
    assert r5.attrs["stats"]["n_accepted"] < r4.attrs["stats"]["n_accepted"]
    with pytest.raises(ValueError, match="rodas5p"):
        peel.simulate(1e-2, 0.1, 4, t_end=0.1, method="rk4")
    # The whole spectrum from three columns and the trace: λ4 is the one from the trace.
    sp = peel.lyapunov(1e-2, 0.1, 1, t_end=5.0, transient=5.0, tangent_transient=1.0, k=4,
                       blocks=4, last_from_trace=True)
    assert sp["from_trace"] == 3 and sp["liouville_mismatch"] is None
    assert sp["exponents"].shape == (4,) and sp["exponents"][3] < -1e3


def test_stability_has_the_cli_keys_and_the_hopf_window():
    st = peel.stability(1e-2, 0.1, 1)
    ref = json.loads(cli("stability", "-I", "1e-2", "-m", "0.1", "-V", "1", "--json").stdout)
    assert st.keys() == ref.keys()
    assert st["fixed_point"] == ref["fixed_point"]
    assert st["eigenvalues"] == [complex(e["re"], e["im"]) for e in ref["eigenvalues"]]
    assert st["stable"] is False  # V = 1 is inside 0.5789 < V < 4.9817
    assert peel.stability(1e-2, 0.1, 0.3)["stable"] is True
    assert peel.stability(1e-2, 0.1, 6)["stable"] is True
    assert st["fixed_point"]["v"] == 1.0 and st["fixed_point"]["omega"] == pytest.approx(10.0)


def test_lyapunov_equals_the_cli():
    args = dict(t_end=20.0, transient=5.0, k=2, blocks=4)
    r = peel.lyapunov(1e-2, 0.1, 1, history=True, history_dt=2.0, **args)
    out = cli("lyapunov", "-I", "1e-2", "-m", "0.1", "-V", "1", "--t-end", "20",
              "--transient", "5", "-k", "2", "--blocks", "4", "--json", "-q")
    ref = json.loads(out.stdout)
    assert set(r) == set(ref) | {"history"}
    np.testing.assert_array_equal(r["exponents"], ref["exponents"])
    np.testing.assert_array_equal(r["stderr"], ref["stderr"])
    assert r["stats"] == ref["stats"] and r["t_measured"] == ref["t_measured"]
    assert r["exponents"].shape == (2,) and r["exponents"][0] > 1.0  # chaotic, λ1 ≈ 4.4
    h = r["history"]
    assert list(h.columns) == ["t", "lambda1", "lambda2"] and len(h) >= 5
    assert h.lambda1.iloc[-1] == pytest.approx(r["exponents"][0], rel=1e-12)
    assert "history" not in peel.lyapunov(1e-2, 0.1, 1, **args)


def test_classify_returns_a_points_line(tmp_path):
    r = peel.classify(1e-2, 0.1, 6)
    # A line as a sweep writes it (two fixed points: a second's work), not a committed one,
    # which keeps the keys of the code that computed it.
    d = {"name": "line", "axes": {"inertia": [1e-2], "mass": [0.1], "velocity": [0.3, 6]}}
    peel.sweep(d, out=tmp_path / "r")
    assert r.keys() == jsonl(tmp_path / "r" / "points.jsonl")[0].keys()
    ref = json.loads(cli("classify", "-I", "1e-2", "-m", "0.1", "-V", "6", "--json").stdout)
    for k in ("wall_s",):
        r.pop(k), ref.pop(k)
    assert r == ref
    assert r["class"] == "fixed_point"
    mine = peel.classify(1e-2, 0.1, 6, settings={"fixed_point_tol": 1e-4, "rtol": 1e-7})
    assert mine["settings"]["fixed_point_tol"] == 1e-4 and mine["settings"]["rtol"] == 1e-7


@pytest.mark.parametrize("fn,command,skip", [
    (peel.simulate, "simulate", {"out", "format"}),
    (peel.lyapunov, "lyapunov", set()),
    (peel.stability, "stability", set()),
    (peel.classify, "classify", set()),
])
def test_defaults_are_the_cli_defaults(fn, command, skip):
    cli_defaults = _native.cli_defaults(command)
    params = inspect.signature(fn).parameters
    checked = 0
    for name, default in cli_defaults.items():
        if name in skip:
            continue
        assert name in params, f"{command}: --{name} has no Python argument"
        mine = params[name].default
        if isinstance(mine, str):  # a name such as --method's
            assert mine == default, name
        else:
            assert float(mine) == float(default), name
        checked += 1
    assert checked >= 3
