#!/usr/bin/env bash
# The fuzzing campaign of docs/reliability.md: every cargo-fuzz target of fuzz/, each for RUNS
# executions (default 10^6) from a seed corpus made of the real files beside the project
# (../shared/testdata, when present), on the stable toolchain without a sanitizer (-s none).
# Needs cargo-fuzz: cargo install cargo-fuzz --locked.
set -euo pipefail
cd "$(dirname "$0")/../fuzz"
runs="${RUNS:-1000000}"
shared="../../shared/testdata"
seed() { # seed TARGET FILES...
    local dir="corpus/$1"; shift
    mkdir -p "$dir"
    for f in "$@"; do [ -f "$f" ] && cp "$f" "$dir/" || true; done
}
seed cih_header "$shared"/photron/*.cih "$shared"/photron/*.cihx
seed seq_header "$shared"/norpix/*.seq
seed whisk "$shared"/whisk/clip.whiskers "$shared"/whisk/clip.measurements
seed dlc_csv
printf 'scorer,n,n,n\nbodyparts,w1_0,w1_0,w1_0\ncoords,x,y,likelihood\n0,1,2,0.9\n' > corpus/dlc_csv/seed.csv
seed experiment_toml ../examples/*.toml
for t in cih_header seq_header whisk dlc_csv experiment_toml; do
    echo "== $t ($runs runs)"
    cargo fuzz run -s none "$t" "corpus/$t" -- -runs="$runs" -rss_limit_mb=2048 -timeout=10 2>&1 \
        | grep -E "^#[0-9]+ +DONE|cov:|ERROR|panicked|crash" | tail -3
done
