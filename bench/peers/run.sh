#!/usr/bin/env bash
# The peer benchmark (`just bench-peers`): venv + PyPI peers, the Rust peer crate,
# then python/run.py (all measurements, target/peers/results.json, BENCHMARKS.md section).
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/../.." && pwd)"
VENV="$ROOT/target/peers-venv"
export CARGO_TARGET_DIR="$ROOT/target/peers"
mkdir -p "$CARGO_TARGET_DIR"

# numbalsoda ships no wheels: pip builds it from source, which needs a Fortran compiler.
if ! command -v gfortran >/dev/null; then
    if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null; then
        apt-get install -y -q gfortran >/dev/null || { apt-get update -q >/dev/null && apt-get install -y -q gfortran >/dev/null; }
    else
        echo "bench-peers: gfortran is needed to build numbalsoda (apt-get install gfortran)" >&2
        exit 1
    fi
fi
[ -x "$VENV/bin/python" ] || python3 -m venv "$VENV"
"$VENV/bin/pip" install -q --upgrade pip
"$VENV/bin/pip" install -q --upgrade scipy numpy numba numbalsoda

cargo build --release --locked --manifest-path "$ROOT/bench/peers/Cargo.toml"

# A cold numba cache, so that the reported JIT time is a real compilation.
export NUMBA_CACHE_DIR="$CARGO_TARGET_DIR/numba-cache"
export PYTHONDONTWRITEBYTECODE=1
rm -rf "$NUMBA_CACHE_DIR"
exec "$VENV/bin/python" "$ROOT/bench/peers/python/run.py" "$@"
