# Thin layer over cargo. `just --list` shows the recipes.

# Build the release binary.
build:
    cargo build --release

# The quick test command of README (release-speed numerics), then the known classifications
# with the binary that `cargo test` built: `cargo run` would build the workspace again (without
# the dev-dependencies, crates it shares with them get other features). About 800 s of CPU
# from a fresh clone, the build included; times in docs/testing.md. CI runs it, then test-slow.
test:
    cargo test --workspace --profile ci
    target/ci/peel check

# The slow end-to-end tests, `#[ignore]`d in modules `slow` (the filter `slow::`): the
# classifier's chaotic point with its evidence and its spiral at (1e-2, 1e-4, 4), the torus
# certificate, the Rosenbrock λ1 over 1000 s and `peel bifurcation` killed and resumed. About
# 430 s of CPU and 7½ minutes after `just test` (docs/testing.md); CI runs it after that.
test-slow:
    cargo test --workspace --profile ci -- --ignored slow::

# Long runs kept out of CI (#[ignore]d): the Lorenz spectrum and the tape's λ1 against
# published values (crates/lyapunov/tests/long_convergence.rs) and the classifier's full runs
# at (1e-2, 1e-4, 4) (crates/sweep/tests/classify.rs). No cluster needed (the Slurm test is
# not built without its feature). The hour-long horizon check has its own recipe,
# test-horizon, and the `slow::` tests theirs, test-slow (CI runs those).
test-long:
    cargo test --workspace --profile ci -- --ignored --nocapture --skip doubling_the_longest_measurement --skip slow::

# The Slurm test of CI (as root: installs Slurm and munge, starts a throw-away cluster, runs
# tests/slurm.rs with the feature slurm-test).
test-slurm:
    bash tests/slurm/ci.sh

# The browser test of phase-diagram.html (as root the first time: installs Debian's chromium;
# playwright-core from npm), as CI runs it.
test-browser:
    bash tests/browser/ci.sh

# The GNU parallel test of CI (installs Debian's parallel if missing; root for that).
test-parallel:
    bash tests/parallel/ci.sh

# The Python package as CI tests it: venv under target/, pip install ./python, pytest.
test-python:
    bash python/ci.sh

# Format and lint as CI expects.
lint:
    cargo fmt --all -- --check
    cargo clippy --workspace --all-targets -- -D warnings
    cargo clippy --workspace --all-targets --features slurm-test -- -D warnings
    cargo clippy --workspace --all-targets --features parallel-test -- -D warnings
    cd python && cargo fmt -- --check && cargo clippy --all-targets -- -D warnings

# Benchmarks; figures go to BENCHMARKS.md by hand, with the machine.
bench:
    cargo bench -p peel-solver --bench step
    cargo bench -p peel-lyapunov --bench lyapunov
    cargo bench -p peel-sweep --bench sweep

# The embedded quick sweep (README default).
sweep-quick:
    cargo run --release -- sweep

# The paper's Fig. 5 grid (64 points; about an hour on 2 cores).
sweep-paper:
    cargo run --release -- sweep sweeps/paper-fig5.json

# The paper's bifurcation diagrams along m at I = 1e-2, V = 4 and V = 1, both legs
# (results/paper/bifurcation-V4, -V1; REPRODUCTION.md, claim 7). About an hour of CPU each
# on 2 cores, most of it at m < 1e-3; resumable.
paper-bifurcations:
    cargo run --release -- bifurcation -I 1e-2 -m 1e-4:0.1 -V 4 --steps 16 --log --both-ways --transient 100 --first-transient 600 --record 30 --lyapunov 30 -o results/paper/bifurcation-V4
    cargo run --release -- bifurcation -I 1e-2 -m 1e-4:0.1 -V 1 --steps 16 --log --both-ways --transient 100 --first-transient 600 --record 30 --lyapunov 30 -o results/paper/bifurcation-V1

# The paper's figures at full length into results/paper/ (Figs. 1(b)–4 and the return maps;
# Fig. 5 from results/paper-fig5, run `just sweep-paper` first). About 2 minutes on 2 cores
# after the build; results/paper/REPRODUCTION.md says what they reproduce.
paper-figures:
    cargo run --release -- plot paper --out results/paper

# Peel against SciPy, numba/numbalsoda and diffsol: venv + peer crate + all runs;
# writes target/peers/results.json and the "Peers" section of BENCHMARKS.md. About 8 min.
bench-peers:
    bash bench/peers/run.sh

# peel's NDF/BDF against Rodas4, Rodas5P and diffsol's BDF, state only, one run
# (BENCHMARKS.md section 6). About 3 minutes.
bench-bdf:
    bash bench/peers/bdf.sh

# Steps per simulated second over m and I at V = 1 and 4, and the grid's CPU per point by m
# (BENCHMARKS.md section 4, "How the cost grows"). About 2 minutes.
bench-cost:
    cargo build --profile ci
    python3 bench/cost/scan.py target/ci/peel results/paper-fig5

# For the non-periodic points of results/paper-fig5: doubling `lyap_max_s` changes no verdict
# (an hour or more on 2 cores; prints both verdicts of each point).
test-horizon:
    cargo test --profile ci -p peel-sweep --test horizon -- --ignored --nocapture
