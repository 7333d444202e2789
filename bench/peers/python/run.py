"""Driver of the peer benchmark. Run by ../run.sh (``just bench-peers``) inside the
venv target/peers-venv. Steps:

1. start states from peel (fixed point with v raised 1%, 20 s transient), dumped to JSON;
2. the bench's Rust model vs peel-model (rhs, Jacobian) on trajectory states;
3. references: peel at rtol 1e-11/1e-12/1e-13 (atol = rtol 1e-2) and SciPy Radau (numba RHS)
   at rtol 1e-12, all to the end of the span;
4. agreement check: every tool at rtol 1e-10 over a short run against peel (fails loudly);
5. work-precision: every (point, rtol, tool) measured REPEATS times, round robin;
6. leading Lyapunov exponent at (1e-2, 0.1, 1), round robin, with one tangent column and
   with two (k = 2: compiled tools only);
7. results JSON (target/peers/results.json) and the Markdown section of BENCHMARKS.md.

Error of a run: max_i |y_i(T) - ref_i(T)| / s_i with s_i = max |y_i| over the reference
trajectory (the component's range), ref = peel at rtol 1e-13.
Environment overrides: PEERS_REPEATS, PEERS_SPAN_CHAOTIC, PEERS_SPAN_STIFF, PEERS_TOLS,
PEERS_LYAP_T, PEERS_LYAP_TT, PEERS_LYAP_SHORT, PEERS_QUICK=1 (smoke run).
"""

import importlib.metadata as md
import json
import math
import os
import platform
import re
import statistics
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
ROOT = os.path.abspath(os.path.join(HERE, "..", "..", ".."))
OUT = os.path.join(ROOT, "target", "peers")
EXE = os.path.join(OUT, "release", "peel-peers")
INIT = os.path.join(OUT, "init.json")

import peers  # noqa: E402

QUICK = os.environ.get("PEERS_QUICK") == "1"
REPEATS = int(os.environ.get("PEERS_REPEATS", "1" if QUICK else "3"))
SPAN = {
    "chaotic": float(os.environ.get("PEERS_SPAN_CHAOTIC", "0.02" if QUICK else "0.5")),
    "stiff": float(os.environ.get("PEERS_SPAN_STIFF", "0.002" if QUICK else "0.2")),
}
CHECK_T = {"chaotic": min(0.1, SPAN["chaotic"]), "stiff": min(0.02, SPAN["stiff"])}
CHECK_RTOL = 1e-10
CHECK_RTOLS = [1e-10, 1e-12, 1e-8]
CHECK_LIMIT = 1e-6
TOLS = [float(x) for x in os.environ.get("PEERS_TOLS", "1e-4,1e-6,1e-8,1e-10").split(",")]
PEEL_TOLS = sorted(set(TOLS) | {10.0 ** -e for e in range(4, 11)}, reverse=True)
# peel's own rows, each measured at every rtol of PEEL_TOLS: the default integrator (the NDF,
# tool `peel`), Rodas4 and Rodas5P. Every other tool's ratios are given against all three.
PEEL_TOOLS = ["peel", "peel-rodas4", "peel-rodas5p"]
BASELINES = {"peel": "", "peel-rodas5p": "_r5p", "peel-rodas4": "_r4"}
RUST_PEERS = ["diffsol-bdf", "diffsol-trbdf2", "diffsol-esdirk34", "diffsol-bdf-peelrhs"]
PY_PEERS = ["scipy-Radau-py", "scipy-BDF-py", "scipy-LSODA-py", "scipy-LSODA-numba", "numbalsoda-lsoda"]
# A (point, tool, rtol) whose first run takes longer than this (wall s) is not repeated.
MAX_REPEAT_WALL = 90.0
LYAP = {
    "tt": float(os.environ.get("PEERS_LYAP_TT", "1" if QUICK else "10")),
    "tm": float(os.environ.get("PEERS_LYAP_T", "4" if QUICK else "100")),
    "short": float(os.environ.get("PEERS_LYAP_SHORT", "2" if QUICK else "4")),
    "tau": 1.0,
    "blocks": 20,
    "rtol": 1e-8,
    "atol": 1e-10,
    "ttol": 1e-6,
}
LYAP_FULL = ["peel", "peel-rodas4", "peel-rodas5p", "diffsol-bdf", "diffsol-esdirk34", "numbalsoda-lsoda"]
LYAP_SHORT = ["scipy-LSODA-py", "scipy-BDF-py"]
# Two tangent columns (λ1 and the flow's zero, both measured): the tools a physicist would
# pick for a spectrum, compiled.
LYAP2 = ["peel", "peel-rodas4", "diffsol-bdf", "numbalsoda-lsoda"]

GROUPS = {
    "SciPy, pure-Python RHS": ["scipy-Radau-py", "scipy-BDF-py", "scipy-LSODA-py"],
    "compiled Python (numba)": ["numbalsoda-lsoda", "scipy-LSODA-numba"],
    "diffsol": ["diffsol-bdf", "diffsol-trbdf2", "diffsol-esdirk34", "diffsol-bdf-peelrhs"],
}
# Target CPU ratios at equal error: peel at least 50× faster than SciPy with a Python RHS, and
# 1.5× faster than every compiled peer.
TARGETS = {"SciPy, pure-Python RHS": 50.0, "compiled Python (numba)": 1.5, "diffsol": 1.5}


def log(*a):
    print("[bench-peers]", *a, file=sys.stderr, flush=True)


def sh(*cmd):
    return subprocess.run(cmd, check=True, capture_output=True, text=True).stdout.strip()


def rust(*args):
    out = subprocess.run([EXE, *map(str, args)], check=True, capture_output=True, text=True).stdout
    return json.loads(out)


def uptime():
    return sh("uptime").split("load average:")[-1].strip()


def environment():
    lscpu = sh("lscpu")
    model = re.search(r"Model name:\s*(.*)", lscpu)
    lock = open(os.path.join(ROOT, "bench", "peers", "Cargo.lock")).read()
    dv = re.search(r'name = "diffsol"\nversion = "([^"]+)"', lock)
    nv = re.search(r'name = "nalgebra"\nversion = "([^"]+)"', lock)
    return {
        "cpu": model.group(1).strip() if model else "?",
        "nproc": int(sh("nproc")),
        "python": platform.python_version(),
        "scipy": md.version("scipy"),
        "numpy": md.version("numpy"),
        "numba": md.version("numba"),
        "numbalsoda": md.version("numbalsoda"),
        "diffsol": dv.group(1) if dv else "?",
        "nalgebra": nv.group(1) if nv else "?",
        "rustc": sh("rustc", "--version"),
        "git_head": sh("git", "-C", ROOT, "rev-parse", "--short", "HEAD"),
        # peel is built from the working tree: record uncommitted changes to its crates.
        "git_dirty_crates": sh("git", "-C", ROOT, "status", "--short", "--", "crates").splitlines(),
        "OPENBLAS_CORETYPE": os.environ.get("OPENBLAS_CORETYPE"),
        "OPENBLAS_L2_SIZE": os.environ.get("OPENBLAS_L2_SIZE"),
    }


def error(y, ref, scale):
    return max(abs(a - b) / s for a, b, s in zip(y, ref, scale))


def one_run(models, point, tool, rtol, span):
    """One measurement of any tool: dict with y, wall, cpu, work."""
    if tool.startswith("peel") or tool.startswith("diffsol"):
        return rust("run", INIT, tool, point["name"], rtol, span)
    r = peers.run_tool(models[point["name"]], tool, point["y0"], point["t0"], point["t0"] + span, rtol, rtol * 1e-2)
    r.update({"tool": tool, "point": point["name"], "rtol": rtol, "atol": rtol * 1e-2})
    return r


def interp_loglog(xs, ys, x):
    """y at x on the piecewise-linear log-log curve through (xs, ys) (sorted by x); linear
    extrapolation from the end segments. Returns (y, extrapolated)."""
    lx = [math.log(v) for v in xs]
    ly = [math.log(v) for v in ys]
    t = math.log(x)
    if t <= lx[0]:
        i, ext = 0, t < lx[0]
    elif t >= lx[-1]:
        i, ext = len(lx) - 2, t > lx[-1]
    else:
        i = max(j for j in range(len(lx) - 1) if lx[j] <= t)
        ext = False
    f = (t - lx[i]) / (lx[i + 1] - lx[i]) if lx[i + 1] != lx[i] else 0.0
    return math.exp(ly[i] + f * (ly[i + 1] - ly[i])), ext


def derive_ratios(wp):
    """Ratios to each of peel's baselines at equal accuracy: the baseline's (error, time) and
    (error, steps) points, sorted by error, interpolated in log-log at each other row's error.
    Keys carry the baseline's suffix (BASELINES): `ratio_cpu` against `peel` (the NDF, the
    default integrator), `ratio_cpu_r5p` against Rodas5P, `ratio_cpu_r4` against Rodas4.
    peel's other methods' rows get the ratios against the NDF."""
    for name in sorted({r["point"] for r in wp}):
        for base, sfx in BASELINES.items():
            pe = sorted((r for r in wp if r["point"] == name and r["tool"] == base and "err" in r),
                        key=lambda r: r["err"])
            if not pe:
                continue
            errs = [max(r["err"], 1e-300) for r in pe]
            for row in wp:
                if row["point"] != name or "err" not in row or row["tool"] == base:
                    continue
                if sfx and row["tool"] in PEEL_TOOLS:
                    continue
                e = max(row["err"], 1e-300)
                pc, ext = interp_loglog(errs, [r["cpu"] for r in pe], e)
                pw, _ = interp_loglog(errs, [r["wall"] for r in pe], e)
                ps, _ = interp_loglog(errs, [r["work"]["steps"] for r in pe], e)
                row["peel_cpu_at_err" + sfx] = pc
                row["peel_wall_at_err" + sfx] = pw
                row["peel_steps_at_err" + sfx] = ps
                row["ratio_cpu" + sfx] = row["cpu"] / pc
                row["ratio_wall" + sfx] = row["wall"] / pw
                row["ratio_extrapolated" + sfx] = ext
                same = next((r for r in pe if r["rtol"] == row["rtol"]), None)
                if same:
                    row["ratio_cpu_same_rtol" + sfx] = row["cpu"] / same["cpu"]


def report_only():
    """Regenerate the derived numbers and the Markdown from target/peers/results.json."""
    import report

    path = os.path.join(OUT, "results.json")
    res = json.load(open(path))
    derive_ratios(res["work_precision"])
    json.dump(res, open(path, "w"), indent=1)
    md_text = report.markdown(res, GROUPS, TARGETS)
    with open(os.path.join(OUT, "peers.md"), "w") as f:
        f.write(md_text)
    if not res.get("quick"):
        report.write_results(os.path.join(ROOT, "bench", "peers", "RESULTS.md"), md_text)
        report.write_benchmarks(os.path.join(ROOT, "BENCHMARKS.md"),
                                report.summary(res, GROUPS, TARGETS))


def main():
    t_start = time.time()
    os.makedirs(OUT, exist_ok=True)
    res = {"command": "just bench-peers", "started": time.strftime("%Y-%m-%d %H:%M:%S UTC", time.gmtime()),
           "quick": QUICK, "repeats": REPEATS, "span": SPAN, "check_t": CHECK_T, "tols": TOLS,
           "peel_tols": PEEL_TOLS, "lyap_settings": LYAP}
    res["env"] = environment()
    res["load_before"] = uptime()
    log("environment", res["env"], "load", res["load_before"])

    subprocess.run([EXE, "init", INIT], check=True)
    init = json.load(open(INIT))
    points = {p["name"]: p for p in init["points"]}
    res["init"] = init
    res["modelcheck"] = rust("modelcheck", INIT)
    log("modelcheck", res["modelcheck"])

    models = {name: peers.Models(p) for name, p in points.items()}
    res["jit"] = dict(peers.JIT)
    log("numba JIT + warm-up", res["jit"])

    # References.
    res["reference"] = {}
    for name, p in points.items():
        ref = rust("reference", INIT, name, SPAN[name])
        y13 = ref["runs"][-1]["y"]
        scale = ref["scale"]
        for r in ref["runs"]:
            r["err_vs_1e-13"] = error(r["y"], y13, scale)
        c0, w0 = time.process_time(), time.perf_counter()
        rad = peers.run_tool(models[name], "scipy-Radau-numba", p["y0"], p["t0"], p["t0"] + SPAN[name], 1e-12, 1e-14)
        rad["wall"], rad["cpu"] = time.perf_counter() - w0, time.process_time() - c0
        rad["err_vs_peel_1e-13"] = error(rad["y"], y13, scale)
        ref["radau_numba_1e-12"] = rad
        res["reference"][name] = ref
        log("reference", name, [(r["rtol"], r["err_vs_1e-13"]) for r in ref["runs"]],
            "Radau 1e-12 vs peel 1e-13:", rad["err_vs_peel_1e-13"])

    # Agreement check.
    res["check"] = {}
    res["check_limit"] = CHECK_LIMIT
    ref_check = {}
    failures = []
    for name, p in points.items():
        scale = res["reference"][name]["scale"]
        # Against Rodas4, whose rtol 1e-13 is a reference (the NDF's order is at most 5).
        base = one_run(models, p, "peel-rodas4", CHECK_RTOL, CHECK_T[name])
        ref_check[name] = one_run(models, p, "peel-rodas4", 1e-13, CHECK_T[name])
        rows = {}
        for tool in ["peel", "peel-rodas5p"] + RUST_PEERS + PY_PEERS + ["scipy-Radau-numba"]:
            # The check is about the model: a tool whose method does not reach the limit at rtol
            # 1e-10 (low order, or a step-size failure) is retried at 1e-12, then 1e-8.
            tries = []
            for rtol in CHECK_RTOLS:
                try:
                    r = one_run(models, p, tool, rtol, CHECK_T[name])
                except Exception as ex:
                    tries.append({"rtol": rtol, "failed": str(ex)[:200]})
                    continue
                e = error(r["y"], base["y"], scale)
                eref = error(r["y"], ref_check[name]["y"], scale)
                tries.append({"rtol": rtol, "err_scaled": e, "err_vs_ref": eref, "y": r["y"]})
                if e <= CHECK_LIMIT:
                    break
            good = [t for t in tries if "err_scaled" in t]
            best = min(good, key=lambda t: t["err_scaled"]) if good else None
            ok = best is not None and best["err_scaled"] <= CHECK_LIMIT
            rows[tool] = {"tries": tries, "ok": ok, "rtol": best["rtol"] if best else None,
                          "err_scaled": best["err_scaled"] if best else None,
                          "err_vs_ref": best["err_vs_ref"] if best else None}
            if not ok:
                failures.append(f"{tool} at {name}: {tries}")
        res["check"][name] = {"t": CHECK_T[name], "rtol": CHECK_RTOL, "peel_y": base["y"],
                              "peel_err_vs_ref": error(base["y"], ref_check[name]["y"], scale), "tools": rows}
        log("check", name, {t: (v["rtol"], v["err_scaled"]) for t, v in rows.items()})
    if failures:
        json.dump(res, open(os.path.join(OUT, "results.json"), "w"), indent=1)
        for f in failures:
            log("AGREEMENT CHECK FAILED:", f)
        sys.exit("bench-peers: agreement check failed; no timing is trusted (see target/peers/results.json)")

    # Work-precision, round robin.
    cases = []
    for name in points:
        for rtol in PEEL_TOLS:
            for tool in PEEL_TOOLS:
                cases.append((name, tool, rtol))
        for rtol in TOLS:
            for tool in RUST_PEERS + PY_PEERS:
                cases.append((name, tool, rtol))
    runs = {c: [] for c in cases}
    skip = set()
    for rep in range(REPEATS):
        order = cases[rep % len(cases):] + cases[:rep % len(cases)]
        log(f"work-precision repeat {rep + 1}/{REPEATS}, load {uptime()}")
        for c in order:
            if c in skip:
                continue
            name, tool, rtol = c
            try:
                r = one_run(models, points[name], tool, rtol, SPAN[name])
            except Exception as e:  # a failed run is reported, not fatal
                runs[c].append({"failed": str(e)[:300]})
                skip.add(c)
                log("FAILED", c, str(e)[:200])
                continue
            runs[c].append(r)
            if r["wall"] > MAX_REPEAT_WALL:
                skip.add(c)
        log(f"  done, elapsed {time.time() - t_start:.0f} s")

    wp = []
    for (name, tool, rtol), rs in runs.items():
        ok = [r for r in rs if "failed" not in r]
        row = {"point": name, "tool": tool, "rtol": rtol, "atol": rtol * 1e-2, "n": len(ok)}
        if not ok:
            row["failed"] = rs[0]["failed"] if rs else "not run"
            wp.append(row)
            continue
        ref = res["reference"][name]
        row["err"] = error(ok[0]["y"], ref["runs"][-1]["y"], ref["scale"])
        row["wall"] = statistics.median(r["wall"] for r in ok)
        row["cpu"] = statistics.median(r["cpu"] for r in ok)
        row["wall_all"] = [r["wall"] for r in ok]
        row["cpu_all"] = [r["cpu"] for r in ok]
        row["work"] = ok[0]["work"]
        wp.append(row)
    # numbalsoda reports no step count: take SciPy LSODA's (same LSODA algorithm) and say so.
    for row in wp:
        if row["tool"] == "numbalsoda-lsoda" and "work" in row:
            twin = next((r for r in wp if r["tool"] == "scipy-LSODA-numba" and r["point"] == row["point"]
                         and r["rtol"] == row["rtol"] and "work" in r), None)
            if twin:
                row["steps_from"] = "scipy-LSODA-numba"
                row["steps_est"] = twin["work"]["steps"]
    for row in wp:
        if "work" in row:
            steps = row["work"].get("steps") or row.get("steps_est")
            row["us_per_step_cpu"] = row["cpu"] / steps * 1e6 if steps else None
            row["us_per_step_wall"] = row["wall"] / steps * 1e6 if steps else None
    derive_ratios(wp)
    res["work_precision"] = wp

    # Lyapunov, round robin.
    L = LYAP
    lyap_runs = {t: [] for t in LYAP_FULL + LYAP_SHORT}
    p = points["chaotic"]
    for rep in range(REPEATS):
        log(f"lyapunov repeat {rep + 1}/{REPEATS}, load {uptime()}")
        for tool in LYAP_FULL + LYAP_SHORT:
            short = tool in LYAP_SHORT
            tt = 0.0 if short else L["tt"]
            tm = L["short"] if short else L["tm"]
            try:
                if tool.startswith("peel") or tool.startswith("diffsol"):
                    r = rust("lyap", INIT, tool, tt, tm, L["tau"], L["blocks"])
                else:
                    r = peers.lyap_tool(models["chaotic"], tool, p["y0"], init["w0"], p["t0"], tt, tm, L["tau"],
                                        min(L["blocks"], max(2, int(tm / L["tau"]))), L["rtol"], L["atol"],
                                        L["ttol"])
                r["short"] = short
                lyap_runs[tool].append(r)
            except Exception as e:
                lyap_runs[tool].append({"failed": str(e)[:300]})
                log("FAILED lyap", tool, str(e)[:200])
    lyap = []
    for tool, rs in lyap_runs.items():
        ok = [r for r in rs if "failed" not in r]
        if not ok:
            lyap.append({"tool": tool, "failed": rs[0]["failed"] if rs else "not run"})
            continue
        r0 = ok[0]
        sim = r0["tangent_transient"] + r0["t_measure"]
        row = {"tool": tool, "short": r0["short"], "n": len(ok), "lambda1": r0["lambda1"], "stderr": r0["stderr"],
               "lambda1_all": [r["lambda1"] for r in ok], "steps": r0["steps"], "nfev": r0.get("nfev"),
               "tangent_transient": r0["tangent_transient"], "t_measure": r0["t_measure"], "tau": r0["tau"],
               "wall": statistics.median(r["wall"] for r in ok), "cpu": statistics.median(r["cpu"] for r in ok)}
        row["cpu_per_sim_s"] = row["cpu"] / sim
        row["wall_per_sim_s"] = row["wall"] / sim
        full = L["tt"] + L["tm"]
        row["cpu_full_est"] = row["cpu_per_sim_s"] * full
        row["wall_full_est"] = row["wall_per_sim_s"] * full
        lyap.append(row)
    for base, sfx in BASELINES.items():
        pl = next((r for r in lyap if r["tool"] == base and "cpu" in r), None)
        for row in lyap:
            if pl and "cpu" in row and row["tool"] != base and not (sfx and row["tool"] in PEEL_TOOLS):
                row["ratio_cpu" + sfx] = row["cpu_full_est"] / pl["cpu_full_est"]
                row["ratio_wall" + sfx] = row["wall_full_est"] / pl["wall_full_est"]
    res["lyapunov"] = lyap

    # k = 2, round robin.
    runs2 = {t: [] for t in LYAP2}
    for rep in range(REPEATS):
        log(f"lyapunov k = 2 repeat {rep + 1}/{REPEATS}, load {uptime()}")
        for tool in LYAP2:
            try:
                if tool == "numbalsoda-lsoda":
                    r = peers.lyap2_numbalsoda(models["chaotic"], p["y0"], init["w2"], p["t0"], L["tt"], L["tm"],
                                               L["tau"], L["blocks"], L["rtol"], L["atol"], L["ttol"])
                else:
                    r = rust("lyap", INIT, tool, L["tt"], L["tm"], L["tau"], L["blocks"], 2)
                runs2[tool].append(r)
            except Exception as e:
                runs2[tool].append({"failed": str(e)[:300]})
                log("FAILED lyap k=2", tool, str(e)[:200])
    lyap2 = []
    for tool, rs in runs2.items():
        ok = [r for r in rs if "failed" not in r]
        if not ok:
            lyap2.append({"tool": tool, "failed": rs[0]["failed"] if rs else "not run"})
            continue
        lyap2.append({"tool": tool, "n": len(ok), "exponents": ok[0]["exponents"], "stderrs": ok[0]["stderrs"],
                      "exponents_all": [r["exponents"] for r in ok], "steps": ok[0]["steps"],
                      "wall": statistics.median(r["wall"] for r in ok),
                      "cpu": statistics.median(r["cpu"] for r in ok),
                      "cpu_all": [r["cpu"] for r in ok]})
    for base, sfx in (("peel", ""), ("peel-rodas4", "_r4")):
        pl = next((r for r in lyap2 if r["tool"] == base and "cpu" in r), None)
        for row in lyap2:
            if pl and "cpu" in row and row["tool"] != base and not (sfx and row["tool"] in PEEL_TOOLS):
                row["ratio_cpu" + sfx] = row["cpu"] / pl["cpu"]
                row["ratio_wall" + sfx] = row["wall"] / pl["wall"]
    res["lyapunov2"] = lyap2

    # Where peel's steps go (untimed diagnostics, rtol 1e-8).
    res["diag"] = {name: rust("diag", INIT, name, 1e-8, SPAN[name]) for name in points}

    res["load_after"] = uptime()
    res["elapsed_s"] = time.time() - t_start
    json.dump(res, open(os.path.join(OUT, "results.json"), "w"), indent=1)
    import report

    md_text = report.markdown(res, GROUPS, TARGETS)
    with open(os.path.join(OUT, "peers.md"), "w") as f:
        f.write(md_text)
    if not QUICK:
        report.write_results(os.path.join(ROOT, "bench", "peers", "RESULTS.md"), md_text)
        report.write_benchmarks(os.path.join(ROOT, "BENCHMARKS.md"),
                                report.summary(res, GROUPS, TARGETS))
    log(f"done in {res['elapsed_s']:.0f} s; results in {OUT}/results.json and {OUT}/peers.md")


if __name__ == "__main__":
    if "--report-only" in sys.argv:
        report_only()
    else:
        main()
