"""peel: the De & Ananthakrishna stick-slip model of adhesive-tape peeling, from Python.

Each function is the ``peel`` command of the same name, its flags as keyword arguments with
the same defaults (``t_end`` is ``--t-end``), computed by the same Rust code:

- :func:`simulate` -- a trajectory as a pandas DataFrame (``t, alpha, omega, u, v, F``);
- :func:`stability` -- the steady-peeling fixed point, its eigenvalues, whether it is stable;
- :func:`lyapunov` -- the Lyapunov spectrum (QR of the tangent flow) with standard errors;
- :func:`classify` -- one (I, m, V) point classified: the keys of a ``points.jsonl`` line;
- :func:`sweep` -- a sweep definition run into a resumable results directory;
- :func:`load` -- a results directory's points as a DataFrame, nested fields flattened.

A bad parameter raises ``ValueError`` with the message ``peel`` prints for it; a failed
computation raises ``RuntimeError``. The computations run with the GIL released, and Ctrl-C
raises ``KeyboardInterrupt`` within a fraction of a second (a sweep keeps every point it
finished, so calling it again resumes).
"""

from __future__ import annotations

import json
import os
from typing import Any, Callable, Dict, Mapping, Optional, Union

import numpy as np
import pandas as pd

from . import _native

__all__ = ["simulate", "stability", "lyapunov", "classify", "sweep", "load", "__version__"]
__version__: str = _native.__version__

PathLike = Union[str, "os.PathLike[str]"]

#: The columns of :func:`simulate`.
TRAJECTORY_COLUMNS = ("t", "alpha", "omega", "u", "v", "F")


def _floats(raw: bytes) -> np.ndarray:
    return np.frombuffer(raw, dtype=np.float64).copy()


def simulate(
    inertia: float,
    mass: float,
    velocity: float,
    t_end: float = 100.0,
    dt: float = 1e-3,
    *,
    transient: float = 0.0,
    perturb: float = 0.01,
    rtol: float = 1e-8,
    atol: float = 1e-10,
    method: str = "rodas4",
    stiffness: float = 1000.0,
    radius: float = 0.1,
    distance: float = 1.0,
) -> pd.DataFrame:
    """Integrates the model from the fixed point with ``v`` raised by ``perturb`` and samples
    it every ``dt`` from ``transient`` to ``t_end`` (``peel simulate``).

    Returns a DataFrame with columns ``t`` (s), ``alpha``, ``omega`` (1/s), ``u`` (m),
    ``v`` (m/s) and ``F = k u`` (N); ``df.attrs`` holds ``stats`` (the solver's counters),
    ``rows``, ``t_end`` and ``wall_s``. ``method`` is ``"rodas4"`` or ``"rodas5p"``
    (``--method``).
    """
    cols, info = _native.simulate(
        float(inertia), float(mass), float(velocity), float(t_end), float(dt),
        float(transient), float(perturb), float(rtol), float(atol), str(method),
        float(stiffness), float(radius), float(distance),
    )
    df = pd.DataFrame({name: _floats(c) for name, c in zip(TRAJECTORY_COLUMNS, cols)})
    df.attrs.update(json.loads(info))
    return df


def stability(
    inertia: float,
    mass: float,
    velocity: float,
    *,
    stiffness: float = 1000.0,
    radius: float = 0.1,
    distance: float = 1.0,
) -> Dict[str, Any]:
    """The steady-peeling fixed point and its stability (``peel stability --json``):
    ``fixed_point`` (``alpha``, ``omega``, ``u``, ``v``), ``eigenvalues`` (complex, by
    descending real part) and ``stable``."""
    out: Dict[str, Any] = json.loads(
        _native.stability(
            float(inertia), float(mass), float(velocity),
            float(stiffness), float(radius), float(distance),
        )
    )
    out["eigenvalues"] = [complex(e["re"], e["im"]) for e in out["eigenvalues"]]
    return out


def lyapunov(
    inertia: float,
    mass: float,
    velocity: float,
    *,
    t_end: float = 1000.0,
    transient: float = 100.0,
    tangent_transient: float = 10.0,
    k: int = 4,
    tau: float = 0.0,
    blocks: int = 20,
    rtol: float = 1e-8,
    atol: float = 1e-10,
    method: str = "rodas4",
    tangent_tol: float = 1e-6,
    tangent_control: bool = True,
    growth_cap: Optional[float] = 0.5,
    measured_zero: bool = False,
    last_from_trace: bool = False,
    integrator: str = "rosenbrock",
    perturb: float = 0.01,
    history: bool = False,
    history_dt: float = 1.0,
    stiffness: float = 1000.0,
    radius: float = 0.1,
    distance: float = 1.0,
) -> Dict[str, Any]:
    """The ``k`` leading Lyapunov exponents measured over ``t_end`` seconds after the
    transients (``peel lyapunov --json``): ``exponents`` and ``stderr`` (numpy arrays, 1/s),
    ``zero_index`` (where the exact zero of the flow stands, or None with
    ``measured_zero=True``), ``trace_mean``, ``liouville_mismatch``, ``kaplan_yorke``,
    ``flow_tangent_defect``, ``t_measured``, ``stats``, ``wall_s``; with ``history=True``
    also ``history``, a DataFrame of the running estimates every ``history_dt`` s
    (``t, lambda1, ...``). ``growth_cap`` is the CLI's ``--growth-cap`` (None:
    ``--no-growth-cap``); ``last_from_trace=True`` with ``k=4`` is ``--last-from-trace``
    (λ4 from the trace of J, ``from_trace`` its index); ``integrator="ndf"`` is
    ``--integrator ndf`` (the variable-order NDF)."""
    out: Dict[str, Any] = json.loads(
        _native.lyapunov(
            float(inertia), float(mass), float(velocity), float(t_end), float(transient),
            float(tangent_transient), int(k), float(tau), int(blocks), float(rtol),
            float(atol), str(method), float(tangent_tol), bool(tangent_control),
            None if growth_cap is None else float(growth_cap), bool(measured_zero),
            bool(last_from_trace), str(integrator), float(perturb),
            float(history_dt) if history else None,
            float(stiffness), float(radius), float(distance),
        )
    )
    out["exponents"] = np.asarray(out["exponents"], dtype=np.float64)
    out["stderr"] = np.asarray(out["stderr"], dtype=np.float64)
    rows = out.pop("history")
    if history:
        frame = pd.DataFrame(
            [r["exponents"] for r in rows],
            columns=[f"lambda{j + 1}" for j in range(int(k))],
        )
        frame.insert(0, "t", [r["t"] for r in rows])
        out["history"] = frame
    return out


def classify(
    inertia: float,
    mass: float,
    velocity: float,
    *,
    settings: Union[None, Mapping[str, Any], PathLike] = None,
    stiffness: float = 1000.0,
    radius: float = 0.1,
    distance: float = 1.0,
) -> Dict[str, Any]:
    """Classifies one point (``peel classify --json``) and returns the record a sweep
    writes to ``points.jsonl``, as a dict with the same keys. ``settings``: classifier
    settings as a dict or a JSON file (``--settings FILE``); missing fields take their
    defaults."""
    file, text = _file_or_json(settings)
    record: Dict[str, Any] = json.loads(
        _native.classify(
            float(inertia), float(mass), float(velocity), file, text, "settings",
            float(stiffness), float(radius), float(distance),
        )
    )
    return record


def sweep(
    definition: Union[Mapping[str, Any], PathLike],
    *,
    out: Optional[PathLike] = None,
    threads: Optional[int] = None,
    force_new: bool = False,
    shard: Optional[str] = None,
    progress: Optional[Callable[[Dict[str, Any]], Any]] = None,
) -> Dict[str, Any]:
    """Runs a sweep definition (a JSON file, or the same object as a dict) as ``peel sweep``
    does, into ``out`` (default: the definition's ``output``, else ``results/<name>``):
    ``points.jsonl`` appended point by point (calling again resumes), then sorted,
    ``points.parquet``, ``summary.json`` and the phase diagram. ``threads`` (default all
    cores), ``force_new`` (move an old directory aside) and ``shard`` (``"I/N"``) are the
    flags of the same name. ``progress`` is called after each point with ``done``,
    ``total``, ``resumed``, ``counts`` and ``last`` (the point's record).

    Returns the summary (``summary.json``) with ``out_dir``. On Ctrl-C no new point starts
    and ``KeyboardInterrupt`` is raised at once; the points in flight finish in the
    background and are recorded."""
    file, text = _file_or_json(definition)
    callback = None
    if progress is not None:
        user = progress

        def callback(msg: str) -> None:
            user(json.loads(msg))

    summary: Dict[str, Any] = json.loads(
        _native.sweep(
            file, text, "(dict)", None if out is None else os.fspath(out),
            None if threads is None else int(threads), bool(force_new), shard, callback,
        )
    )
    return summary


def load(results_dir: PathLike) -> pd.DataFrame:
    """The points of a results directory (its ``points.jsonl``) as a DataFrame, one row per
    point in the file's order. Nested fields are flattened with dots (``stats.n_steps``,
    ``error.kind``, ``settings.rtol``, the evidence's fields); a list of numbers becomes one
    column per entry, numbered from 1 (``exponents.1``, ``stderr.1``, ...; NaN where a point
    has fewer); other lists stay JSON text. ``df.attrs["sweep"]`` is the directory's
    ``sweep.json`` (definition and fingerprint)."""
    cols, sweep_text = _native.load(os.fspath(results_dir))
    data: Dict[str, Any] = {}
    for name, kind, values in cols:
        if kind == "float":
            data[name] = _floats(values)
        elif kind == "int":
            data[name] = (
                np.asarray(values, dtype=np.int64)
                if None not in values
                else pd.array(values, dtype="Int64")
            )
        elif kind == "bool":
            data[name] = (
                np.asarray(values, dtype=bool)
                if None not in values
                else pd.array(values, dtype="boolean")
            )
        elif kind == "float_list":
            width = max((len(v) for v in values if v is not None), default=0)
            for j in range(width):
                data[f"{name}.{j + 1}"] = np.array(
                    [v[j] if v is not None and j < len(v) else np.nan for v in values],
                    dtype=np.float64,
                )
        elif kind == "null":
            data[name] = [None] * int(values)
        else:  # text, json
            data[name] = values
    df = pd.DataFrame(data)
    if sweep_text is not None:
        df.attrs["sweep"] = json.loads(sweep_text)
    return df


def _file_or_json(x: Union[None, Mapping[str, Any], PathLike]) -> "tuple[Optional[str], Optional[str]]":
    """A path as a file name, a mapping as JSON text (non-finite numbers refused)."""
    if x is None:
        return None, None
    if isinstance(x, Mapping):
        return None, json.dumps(dict(x), allow_nan=False)
    return os.fspath(x), None
