#!/usr/bin/env bash
# The browser test of phase-diagram.html as CI runs it (from .ci/run, as root): installs
# Debian's chromium if missing and playwright-core from npm (tests/browser/package.json; it
# downloads no browser), builds peel, writes three pages into target/browser-test/ (a
# refined sweep of the fake classifier's circle, the committed refined example
# results/refine-example and the committed grid results/paper-fig5, both redrawn by this
# build) and runs tests/browser/page.test.mjs on them with node's test runner, headless.
# Screenshots: target/browser-test/screenshots/.
set -euo pipefail
cd "$(dirname "$0")/../.."
start=$SECONDS
if ! dpkg-query -W -f='${Status}' chromium 2>/dev/null | grep -q '^install ok installed$'; then
    if [[ $(id -u) -ne 0 ]]; then
        echo "tests/browser/ci.sh: chromium is missing and installing it needs root" >&2
        exit 1
    fi
    apt-get update
    DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends chromium
fi
(cd tests/browser && npm ci --no-audit --no-fund --ignore-scripts)
installed=$SECONDS
cargo build --profile ci
peel=target/ci/peel
out=target/browser-test
rm -rf "$out"
mkdir -p "$out"
cat > "$out/circle.json" <<'JSON'
{"name": "circle", "axes": {
  "inertia": {"log": {"from": 1e-5, "to": 1e-1, "count": 5}},
  "mass": {"log": {"from": 1e-4, "to": 1, "count": 5}},
  "velocity": [1, 6]},
 "refine": {"axes": ["inertia", "mass"], "levels": 3}}
JSON
"$peel" sweep "$out/circle.json" --out "$out/circle" --quiet --fake-circle=-3.1,-1.9,1.35 > /dev/null
for d in refine-example paper-fig5; do
    cp -r "results/$d" "$out/$d"
    "$peel" diagram "$out/$d" > /dev/null
done
PEEL_PAGE_DIRS="$out/circle:$out/refine-example:$out/paper-fig5" \
    PEEL_PAGE_OUT="$out/screenshots" \
    node --test tests/browser/page.test.mjs
echo "tests/browser/ci.sh: install $((installed - start)) s, build and test $((SECONDS - installed)) s"
