#!/usr/bin/env bash
# The GNU parallel test as CI runs it (from .ci/run, as root): installs Debian's GNU
# parallel if it is missing, then builds and runs tests/parallel.rs (only built with the
# feature parallel-test), which runs a sweep's shards under `parallel` on the local cores
# and on the sshlogin `:` (this machine, through parallel's host machinery without ssh),
# merges them and compares with a single-machine run.
set -euo pipefail
cd "$(dirname "$0")/../.."
start=$SECONDS
if ! command -v parallel >/dev/null || ! parallel --version 2>/dev/null | grep -q 'GNU parallel'; then
    if [[ $(id -u) -ne 0 ]]; then
        echo "tests/parallel/ci.sh: GNU parallel is missing and installing it needs root" >&2
        exit 1
    fi
    apt-get update
    DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends parallel
fi
installed=$SECONDS
cargo test --profile ci --features parallel-test --test parallel -- --nocapture
echo "tests/parallel/ci.sh: install $((installed - start)) s, test $((SECONDS - installed)) s"
