"""How the integration cost grows with m and I: steps per simulated second of the state
(`peel simulate`, rtol 1e-8, atol 1e-10, after a transient) over a grid of m and I at V = 1
and 4, and a least-squares fit log10(steps/s) = a + b log10 m + c log10 I. Prints a Markdown
table and the fit; with a results directory also the CPU per classified point from its
points.jsonl against m.

    python3 bench/cost/scan.py PEEL [RESULTS_DIR]

PEEL is the peel binary (e.g. target/release/peel).
"""

import json
import math
import subprocess
import sys

MASSES = [1e-5, 1e-4, 1e-3, 1e-2, 0.1, 0.3]
INERTIAS = [1e-5, 1e-3, 1e-1]
VELOCITIES = [1.0, 4.0]
TRANSIENT = 20.0


def steps_per_s(peel, i, m, v):
    # Simulated time sized to keep each run near 1e6 steps at most.
    span = max(0.2, min(20.0, 2e-2 / m))
    out = subprocess.run(
        [peel, "simulate", "-I", repr(i), "-m", repr(m), "-V", repr(v), "--transient", repr(TRANSIENT),
         "--t-end", repr(TRANSIENT + span), "--dt", repr(span / 10), "--json", "-o", "/dev/null"],
        check=True, capture_output=True, text=True).stdout
    d = json.loads(out)
    return d["stats"]["n_accepted"] / (TRANSIENT + span), d["ns_per_step"]


def fit(rows):
    """Least squares y = a + b x1 + c x2 on (x1, x2, y) by the normal equations."""
    n = len(rows)
    sx1 = sum(r[0] for r in rows); sx2 = sum(r[1] for r in rows); sy = sum(r[2] for r in rows)
    m = [[n, sx1, sx2], [sx1, sum(r[0] ** 2 for r in rows), sum(r[0] * r[1] for r in rows)],
         [sx2, sum(r[0] * r[1] for r in rows), sum(r[1] ** 2 for r in rows)]]
    v = [sy, sum(r[0] * r[2] for r in rows), sum(r[1] * r[2] for r in rows)]
    for c in range(3):  # Gaussian elimination, no pivoting needed for this SPD system
        for r in range(c + 1, 3):
            f = m[r][c] / m[c][c]
            for k in range(c, 3):
                m[r][k] -= f * m[c][k]
            v[r] -= f * v[c]
    x = [0.0] * 3
    for r in (2, 1, 0):
        x[r] = (v[r] - sum(m[r][k] * x[k] for k in range(r + 1, 3))) / m[r][r]
    res = [r[2] - (x[0] + x[1] * r[0] + x[2] * r[1]) for r in rows]
    return x, math.sqrt(sum(e * e for e in res) / max(1, n - 3))


def main():
    peel = sys.argv[1]
    for v in VELOCITIES:
        print(f"\nV = {v:g} m/s: accepted steps per simulated second (ns per step)\n")
        print("| m (kg) | " + " | ".join(f"I = {i:g}" for i in INERTIAS) + " |")
        print("|---|" + "---|" * len(INERTIAS))
        rows = []
        for m in MASSES:
            cells = []
            for i in INERTIAS:
                s, ns = steps_per_s(peel, i, m, v)
                rows.append((math.log10(m), math.log10(i), math.log10(s)))
                cells.append(f"{s:,.0f} ({ns:.0f})".replace(",", " "))
            print(f"| {m:g} | " + " | ".join(cells) + " |")
        (a, b, c), sd = fit(rows)
        print(f"\nfit: steps/s = {10 ** a:.3g} · m^{b:.2f} · I^{c:.2f} (rms residual {sd:.2f} decades)")
    if len(sys.argv) > 2:
        pts = [json.loads(l) for l in open(f"{sys.argv[2]}/points.jsonl")]
        print(f"\nCPU per classified point in {sys.argv[2]} (wall_s of the point's thread), by m:\n")
        print("| m (kg) | points | median s | max s | median steps |")
        print("|---|---|---|---|---|")
        for m in sorted({p["mass"] for p in pts}):
            ps = sorted(p["wall_s"] for p in pts if p["mass"] == m)
            st = sorted(p["stats"]["n_steps"] for p in pts if p["mass"] == m)
            print(f"| {m:g} | {len(ps)} | {ps[len(ps) // 2]:.0f} | {ps[-1]:.0f} | {st[len(st) // 2]:.3g} |")


if __name__ == "__main__":
    main()
