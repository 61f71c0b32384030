#!/usr/bin/env bash
# The fuzzing campaign of docs/reliability.md: every cargo-fuzz target of fuzz/, each for RUNS
# executions (default 10^6) from a seed corpus made of the real files beside the project
# (../shared/testdata, when present), on the stable toolchain without a sanitizer (-s none).
# Needs cargo-fuzz: cargo install cargo-fuzz --locked. TARGETS="mraw tiff" runs only those.
set -euo pipefail
cd "$(dirname "$0")/../fuzz"
runs="${RUNS:-1000000}"
# The targets that read through a file write each input to std::env::temp_dir(): a tmpfs keeps the
# disk out of the loop (on a loaded disk the MRAW target ran at a few hundred executions a second).
if [ -z "${TMPDIR:-}" ] && [ -d /dev/shm ]; then export TMPDIR=/dev/shm; fi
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
seed cihx "$shared"/photron/*.cihx
# The readers of files our own writers make: small ones, written by vibrissa and kept in fuzz/seeds
# (a 24x12 TIFF of 3 frames at 8 and 16 bits, tracked and traced NPZ, CSV tables, whisker TOML, and
# MRAW inputs: 4 bytes choosing width, height, frames and bit depth, then the start of a real
# 12-bit recording).
for t in mraw tiff whisker_toml npz csv_table; do seed "$t" seeds/"$t"/*; done
seed tiff "$shared"/photron/*.tif "$shared"/photron/*.tiff
targets="${TARGETS:-cih_header seq_header whisk dlc_csv experiment_toml cihx mraw tiff whisker_toml npz csv_table}"
for t in $targets; do
    echo "== $t ($runs runs)"
    cargo fuzz run -s none "$t" "corpus/$t" -- -runs="$runs" -rss_limit_mb=2048 -timeout=10 2>&1 \
        | grep -E "^#[0-9]+ +DONE|cov:|ERROR|panicked|crash" | tail -3
done
