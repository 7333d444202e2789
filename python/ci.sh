#!/usr/bin/env bash
# The Python package as CI tests it (from .ci/run): a venv under target/, the README's
# install command (pip fetches maturin, the build backend, from the registry), the
# README's check that (1e-2, 0.1, 4) is periodic, the stubs against the built module
# (mypy's stubtest), then the pytest suite, which compares with target/ci/peel.
set -euo pipefail
cd "$(dirname "$0")/.."
start=$SECONDS
VENV="$PWD/target/py-venv"
[ -x "$VENV/bin/python" ] || python3 -m venv "$VENV"
"$VENV/bin/pip" install -q --upgrade pip
"$VENV/bin/pip" install -q pytest pyarrow polars pandas jsonschema mypy pandas-stubs
deps=$SECONDS
# The CI profile (release speed, no LTO) and the workspace's target dir, so the crates
# already built for `cargo test --profile ci` are reused.
MATURIN_PEP517_ARGS="--profile ci" CARGO_TARGET_DIR="$PWD/target" \
    "$VENV/bin/pip" install ./python
built=$SECONDS
cd target  # away from python/, whose peel/ has no extension module
"$VENV/bin/python" -c "import peel; r = peel.classify(1e-2, 0.1, 4); print(r['class']); assert r['class'] == 'periodic'"
"$VENV/bin/python" -m mypy.stubtest peel._native
"$VENV/bin/python" -m mypy --strict -p peel
cd ..
PEEL_BIN="$PWD/target/ci/peel" "$VENV/bin/python" -m pytest python/tests -v
echo "python/ci.sh: venv and test packages $((deps - start)) s, build and install $((built - deps)) s, checks and tests $((SECONDS - built)) s"
