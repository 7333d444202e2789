"""The Python peers: SciPy solve_ivp (Radau, BDF, LSODA) with a pure-Python or numba RHS and
analytic Jacobian, and numbalsoda's lsoda (numba cfunc RHS; numbalsoda has no Jacobian
argument, its LSODA differences the RHS). Each ``run_*`` times one integration (wall:
perf_counter, CPU: process_time) from solver construction to the end state."""

import math
import time

import numpy as np
from scipy.integrate import solve_ivp

PY_TOOLS = {
    "scipy-Radau-py": ("Radau", "py"),
    "scipy-BDF-py": ("BDF", "py"),
    "scipy-LSODA-py": ("LSODA", "py"),
    "scipy-LSODA-numba": ("LSODA", "numba"),
    "scipy-Radau-numba": ("Radau", "numba"),
    "numbalsoda-lsoda": ("lsoda", "numbalsoda"),
}

MXSTEP = 2_000_000_000


_NUMBA = None
JIT = {}


def numba_functions():
    """Compile (once per process) and warm up the numba functions; the time goes to JIT."""
    global _NUMBA
    if _NUMBA is None:
        import tape
        from numbalsoda import lsoda

        t0 = time.perf_counter()
        c0 = time.process_time()
        rhs_nb, jac_nb, a4, a8, a12 = tape.make_numba()
        p = tape.params_array(1e-2, 0.1, 1.0, 1000.0, 0.1, 1.0)
        y = np.array([0.0, 10.0, 0.27, 1.0])
        rhs_nb(0.0, y, p)
        jac_nb(0.0, y, p)
        d = tape.numbalsoda_data(p)
        lsoda(a4, y, np.array([0.0, 1e-6]), data=d, rtol=1e-6, atol=1e-8, mxstep=MXSTEP)
        lsoda(a8, np.concatenate([y, np.ones(4) * 0.5]), np.array([0.0, 1e-6]), data=d, rtol=1e-6, atol=1e-8,
              mxstep=MXSTEP)
        lsoda(a12, np.concatenate([y, np.ones(8) * 0.5]), np.array([0.0, 1e-6]), data=d, rtol=1e-6, atol=1e-8,
              mxstep=MXSTEP)
        solve_ivp(rhs_nb, (0.0, 1e-6), y, method="LSODA", jac=jac_nb, args=(p,))
        JIT["wall"] = time.perf_counter() - t0
        JIT["cpu"] = time.process_time() - c0
        _NUMBA = (rhs_nb, jac_nb, a4, a8, a12)
    return _NUMBA


class Models:
    """Every flavour of the model at one parameter point."""

    def __init__(self, point):
        import tape

        args = (point["inertia"], point["mass"], point["velocity"], point["k"], point["r"], point["l"])
        self.py = tape.make_python(*args)
        self.p = tape.params_array(*args)
        self.rhs_nb, self.jac_nb, self.addr4, self.addr8, self.addr12 = numba_functions()

    def data(self):
        import tape

        return tape.numbalsoda_data(self.p)


def run_tool(models, tool, y0, t0, t1, rtol, atol):
    method, kind = PY_TOOLS[tool]
    y0 = np.array(y0, dtype=np.float64)
    if kind == "numbalsoda":
        from numbalsoda import lsoda

        data = models.data()
        c0 = time.process_time()
        w0 = time.perf_counter()
        usol, ok = lsoda(models.addr4, y0, np.array([t0, t1]), data=data, rtol=rtol, atol=atol, mxstep=MXSTEP)
        wall = time.perf_counter() - w0
        cpu = time.process_time() - c0
        if not ok:
            raise RuntimeError(f"numbalsoda failed at rtol {rtol}")
        return {"y": usol[-1].tolist(), "wall": wall, "cpu": cpu,
                "work": {"steps": None, "nfev": int(data[0]), "njev": None, "nlu": None}}
    if kind == "py":
        fun, jac, args = models.py[0], models.py[1], None
    else:
        fun, jac, args = models.rhs_nb, models.jac_nb, (models.p,)
    c0 = time.process_time()
    w0 = time.perf_counter()
    sol = solve_ivp(fun, (t0, t1), y0, method=method, jac=jac, rtol=rtol, atol=atol, args=args)
    wall = time.perf_counter() - w0
    cpu = time.process_time() - c0
    if not sol.success:
        raise RuntimeError(f"{tool} failed at rtol {rtol}: {sol.message}")
    return {"y": sol.y[:, -1].tolist(), "wall": wall, "cpu": cpu,
            "work": {"steps": len(sol.t) - 1, "nfev": int(sol.nfev), "njev": int(sol.njev), "nlu": int(sol.nlu)}}


def lyap_tool(models, tool, y0, w0, t0, t_transient, t_measure, tau, n_blocks, rtol, atol, ttol):
    """lambda1 by renormalising the tangent every tau (Benettin et al. 1980): one solver call per
    interval, as a SciPy user would write it. numbalsoda's atol is a scalar, so its tangent is
    carried at norm ttol/atol (the variational equation is linear), which makes its scalar atol
    act as ``ttol`` on a unit tangent."""
    method, kind = PY_TOOLS[tool]
    n_tr = round(t_transient / tau)
    n_meas = round(t_measure / tau)
    x = np.array(y0, dtype=np.float64)
    w = np.array(w0, dtype=np.float64)
    logs = []
    steps = 0
    nfev = 0
    c0 = time.process_time()
    wall0 = time.perf_counter()
    if kind == "numbalsoda":
        from numbalsoda import lsoda

        data = models.data()
        s = ttol / atol
        z = np.concatenate([x, w * s])
        for kk in range(1, n_tr + n_meas + 1):
            ta, tb = t0 + (kk - 1) * tau, t0 + kk * tau
            usol, ok = lsoda(models.addr8, z, np.array([ta, tb]), data=data, rtol=rtol, atol=atol, mxstep=MXSTEP)
            if not ok:
                raise RuntimeError("numbalsoda failed")
            z = usol[-1].copy()
            norm = math.sqrt(float(np.dot(z[4:], z[4:]))) / s
            if kk > n_tr:
                logs.append(math.log(norm))
            z[4:] /= norm
        nfev = int(data[0])
        steps = None
    else:
        fun8, jac8 = models.py[2], models.py[3]
        atols = np.array([atol] * 4 + [ttol] * 4)
        z = np.concatenate([x, w])
        for kk in range(1, n_tr + n_meas + 1):
            ta, tb = t0 + (kk - 1) * tau, t0 + kk * tau
            sol = solve_ivp(fun8, (ta, tb), z, method=method, jac=jac8, rtol=rtol, atol=atols)
            if not sol.success:
                raise RuntimeError(f"{tool} failed: {sol.message}")
            steps += len(sol.t) - 1
            nfev += sol.nfev
            z = sol.y[:, -1].copy()
            norm = math.sqrt(float(np.dot(z[4:], z[4:])))
            if kk > n_tr:
                logs.append(math.log(norm))
            z[4:] /= norm
    wall = time.perf_counter() - wall0
    cpu = time.process_time() - c0
    t_meas = n_meas * tau
    lam = sum(logs) / t_meas
    per = max(1, n_meas // n_blocks)
    blocks = [sum(logs[i:i + per]) / (len(logs[i:i + per]) * tau) for i in range(0, len(logs), per)]
    nb = len(blocks)
    mean = sum(blocks) / nb
    stderr = math.sqrt(sum((b - mean) ** 2 for b in blocks) / (nb - 1) / nb) if nb > 1 else float("nan")
    return {"tool": tool, "lambda1": lam, "stderr": stderr, "wall": wall, "cpu": cpu, "steps": steps,
            "nfev": nfev, "tangent_transient": t_transient, "t_measure": t_measure, "tau": tau,
            "n_blocks": n_blocks, "rtol": rtol, "atol": atol, "tangent_tol": ttol}


def lyap2_numbalsoda(models, y0, w2, t0, t_transient, t_measure, tau, n_blocks, rtol, atol, ttol):
    """lambda1 and lambda2 from two tangent columns under numbalsoda's lsoda, re-orthonormalised
    every tau by Gram-Schmidt (Benettin et al. 1980); the columns are carried at norm ttol/atol
    as in ``lyap_tool``."""
    from numbalsoda import lsoda

    n_tr = round(t_transient / tau)
    n_meas = round(t_measure / tau)
    data = models.data()
    s = ttol / atol
    z = np.concatenate([np.array(y0, dtype=np.float64)] + [np.array(w, dtype=np.float64) * s for w in w2])
    logs = [[], []]
    c0 = time.process_time()
    wall0 = time.perf_counter()
    for kk in range(1, n_tr + n_meas + 1):
        ta, tb = t0 + (kk - 1) * tau, t0 + kk * tau
        usol, ok = lsoda(models.addr12, z, np.array([ta, tb]), data=data, rtol=rtol, atol=atol, mxstep=MXSTEP)
        if not ok:
            raise RuntimeError("numbalsoda failed")
        z = usol[-1].copy()
        a, b = z[4:8] / s, z[8:12] / s
        na = math.sqrt(float(np.dot(a, a)))
        a = a / na
        b = b - float(np.dot(a, b)) * a
        nb_ = math.sqrt(float(np.dot(b, b)))
        b = b / nb_
        if kk > n_tr:
            logs[0].append(math.log(na))
            logs[1].append(math.log(nb_))
        z[4:8], z[8:12] = a * s, b * s
    wall = time.perf_counter() - wall0
    cpu = time.process_time() - c0
    lams, errs = [], []
    per = max(1, n_meas // n_blocks)
    for lg in logs:
        lams.append(sum(lg) / (n_meas * tau))
        blocks = [sum(lg[i:i + per]) / (len(lg[i:i + per]) * tau) for i in range(0, len(lg), per)]
        nb = len(blocks)
        mean = sum(blocks) / nb
        errs.append(math.sqrt(sum((x - mean) ** 2 for x in blocks) / (nb - 1) / nb))
    return {"tool": "numbalsoda-lsoda", "k": 2, "lambda1": lams[0], "stderr": errs[0], "exponents": lams,
            "stderrs": errs, "wall": wall, "cpu": cpu, "steps": None, "nfev": int(data[0]),
            "tangent_transient": t_transient, "t_measure": t_measure, "tau": tau, "n_blocks": n_blocks,
            "rtol": rtol, "atol": atol, "tangent_tol": ttol}
