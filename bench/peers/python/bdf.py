"""peel's NDF (tool `peel`) against Rodas4, Rodas5P and diffsol's BDF on the tape, state only, all in
one run (`just bench-bdf`): the work-precision points of `peel-peers run` at rtol 1e-5 ...
1e-11 (atol = rtol 1e-2), each timed REPEATS times interleaved (median CPU), errors against
peel's rtol 1e-13 reference scaled per component as in the peer benchmark, and each tool's
CPU over the NDF's at the same end-time error (log-log interpolation of the NDF's curve;
blank outside its range). Needs the peel-peers binary only (no Python packages)."""
import json
import math
import statistics
import subprocess
import sys

BIN, INIT, REFDIR = sys.argv[1], sys.argv[2], sys.argv[3]
TOOLS = ["peel", "peel-rodas4", "peel-rodas5p", "diffsol-bdf"]
RTOLS = [1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11]
POINTS = [("chaotic", "(1e-2, 0.1, 1)", 0.5), ("stiff", "(1e-3, 1e-4, 1)", 0.2)]
REPEATS = 5


def cpu_at(curve, err):
    pts = sorted((c["err"], c["cpu"]) for c in curve)
    for (e0, c0), (e1, c1) in zip(pts, pts[1:]):
        if e0 <= err <= e1:
            f = math.log(err / e0) / math.log(e1 / e0)
            return c0 * (c1 / c0) ** f
    return None


for name, label, span in POINTS:
    ref = json.load(open(f"{REFDIR}/ref_{name}.json"))
    y_ref, scale = ref["runs"][-1]["y"], ref["scale"]
    rows = {t: [] for t in TOOLS}
    for rtol in RTOLS:
        runs = {t: [] for t in TOOLS}
        for _ in range(REPEATS):
            for t in TOOLS:
                out = subprocess.check_output([BIN, "run", INIT, t, name, str(rtol), str(span)])
                runs[t].append(json.loads(out))
        for t in TOOLS:
            o = runs[t][0]
            err = max(abs(a - b) / s for a, b, s in zip(o["y"], y_ref, scale))
            rows[t].append({"rtol": rtol, "err": err, "cpu": statistics.median(r["cpu"] for r in runs[t]),
                            "steps": o["work"]["steps"], "nfev": o["work"]["nfev"], "njev": o["work"]["njev"]})
    print(f"\n(I, m, V) = {label}, span {span} s\n")
    print("| tool | rtol | error | CPU ms (median of 5) | steps | RHS per step | Jacobians | CPU / the NDF's (`peel`) at this error |")
    print("|---|---|---|---|---|---|---|---|")
    for t in TOOLS:
        for c in rows[t]:
            ratio = "" if t == "peel" else cpu_at(rows["peel"], c["err"])
            ratio = "" if ratio in ("", None) else f"{c['cpu'] / ratio:.2f}"
            print(f"| {t} | {c['rtol']:.0e} | {c['err']:.2e} | {c['cpu'] * 1e3:.2f} | {c['steps']} | "
                  f"{c['nfev'] / c['steps']:.2f} | {c['njev']} | {ratio} |")
