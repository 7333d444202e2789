#!/usr/bin/env bash
# `just bench-bdf`: peel's NDF/BDF against Rodas4, Rodas5P and diffsol's BDF on the tape's two
# benchmark points (state only, one run; BENCHMARKS.md section 6). Needs cargo and python3.
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/../.." && pwd)"
export CARGO_TARGET_DIR="$ROOT/target/peers"
cargo build --release --locked --manifest-path "$ROOT/bench/peers/Cargo.toml"
BIN="$CARGO_TARGET_DIR/release/peel-peers"
WORK="$CARGO_TARGET_DIR/bdf"
mkdir -p "$WORK"
"$BIN" init "$WORK/init.json"
"$BIN" reference "$WORK/init.json" chaotic 0.5 > "$WORK/ref_chaotic.json"
"$BIN" reference "$WORK/init.json" stiff 0.2 > "$WORK/ref_stiff.json"
python3 "$ROOT/bench/peers/python/bdf.py" "$BIN" "$WORK/init.json" "$WORK"
