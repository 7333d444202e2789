"""CPU time of `peel simulate` for two peel binaries, interleaved (A, B, A, B, ...), at the
two benchmark points: medians and the per-pair ratios B/A. For a change that must not slow
the integrator (or must speed it up), measured under the same machine load.

    python3 bench/ab/simulate.py OLD_PEEL NEW_PEEL [PAIRS]

Build the old binary in a worktree, e.g.
`git worktree add /tmp/old REV && CARGO_TARGET_DIR=/tmp/old-target cargo build --profile ci --bin peel`
(then OLD_PEEL = /tmp/old-target/ci/peel). CPU = user + system time of the child (getrusage).
"""

import resource
import statistics
import subprocess
import sys

POINTS = [
    ["-I", "1e-2", "-m", "0.1", "-V", "1", "--t-end", "20"],
    ["-I", "1e-3", "-m", "1e-4", "-V", "1", "--t-end", "10"],
]


def cpu(binary, args):
    r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    subprocess.run([binary, "simulate", *args, "--json", "-o", "/dev/null"], check=True, capture_output=True)
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    return (r1.ru_utime + r1.ru_stime) - (r0.ru_utime + r0.ru_stime)


def main():
    a, b = sys.argv[1], sys.argv[2]
    pairs = int(sys.argv[3]) if len(sys.argv) > 3 else 9
    for args in POINTS:
        ta, tb = [], []
        for _ in range(pairs):
            ta.append(cpu(a, args))
            tb.append(cpu(b, args))
        ratios = [y / x for x, y in zip(ta, tb)]
        print(f"(I, m) = ({args[1]}, {args[3]}), {args[7]} s: A median {statistics.median(ta):.3f} s, "
              f"B median {statistics.median(tb):.3f} s, B/A per pair: median {statistics.median(ratios):.3f}, "
              f"{', '.join(f'{r:.2f}' for r in ratios)}")


if __name__ == "__main__":
    main()
