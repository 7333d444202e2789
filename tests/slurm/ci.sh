#!/usr/bin/env bash
# The Slurm test as CI runs it (from .ci/run, as root): installs Debian's Slurm and munge if
# they are missing, then builds and runs tests/slurm.rs (only built with the feature
# slurm-test, so plain `cargo test` never sees it), which starts a single-node
# cluster on localhost with tests/slurm/cluster.sh, submits the quick sweep as a 4-task
# array through `peel slurm --submit`, merges, compares with a single-machine run, cancels a
# task and reruns it, and stops the cluster by PID.
set -euo pipefail
cd "$(dirname "$0")/../.."
start=$SECONDS
if [[ $(id -u) -ne 0 ]]; then
    echo "tests/slurm/ci.sh: needs root (installs packages, runs slurmd)" >&2
    exit 1
fi
packages=(slurmctld slurmd slurm-client munge)
missing=()
for p in "${packages[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q '^install ok installed$' ||
        missing+=("$p")
done
if ((${#missing[@]} > 0)); then
    apt-get update
    DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends "${packages[@]}"
else
    echo "tests/slurm/ci.sh: ${packages[*]} already installed"
fi
installed=$SECONDS
cargo test --profile ci --features slurm-test --test slurm -- --nocapture
echo "tests/slurm/ci.sh: install $((installed - start)) s, test $((SECONDS - installed)) s"
