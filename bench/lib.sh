# Shared by the bench scripts (source it; not a script of its own): where things are, the
# dense MCC-P compaction deck of bench/engines.sh, and the statistics of repeated runs.
#
#   here=$(cd "$(dirname "$0")" && pwd); . "$here/lib.sh"
#
# Sets `repo` and `deckdir`; the functions below set the variables their comments name.
# Environment: MCDEM (a binary instead of `cargo build --release`), LIGGGHTS (a launcher
# instead of liggghts-plugin/build/liggghts-mcdem), FRACTION (solid fraction, 0.70), BETA (1.3).

repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
deckdir=$repo/tests/compaction
fraction=${FRACTION:-0.70}
beta=${BETA:-1.3}

# bench_mcdem: sets `mcdem` to $MCDEM, else builds the release binary and takes it
bench_mcdem() {
    if [ -n "${MCDEM:-}" ]; then
        mcdem=$MCDEM
    else
        cargo build --release --quiet --manifest-path "$repo/Cargo.toml"
        mcdem=${CARGO_TARGET_DIR:-$repo/target}/release/mcdem
    fi
}

# bench_liggghts: sets `liggghts` to the LIGGGHTS launcher with the plugin (fails without one)
bench_liggghts() {
    liggghts=${LIGGGHTS:-$repo/liggghts-plugin/build/liggghts-mcdem}
    [ -x "$liggghts" ] || { echo "no LIGGGHTS launcher at $liggghts (make -C liggghts-plugin)" >&2; return 1; }
}

# bench_pack DIR [EDGE]: the dense packing DIR/dense (MCC-P box of edge EDGE m, 0.8e-3 by
# default: 1463 spheres; 1.6e-3: about 11 700; 2.6e-3: about 50 000) grown to solid fraction
# $fraction with `mcdem pack` (needs `mcdem`; kept when DIR already holds it for these
# settings); sets `atoms` and `coordination`
bench_pack() {
    local dir=$1 edge=${2:-0.8e-3}
    local key="edge $edge fraction $fraction seed 1"
    mkdir -p "$dir"
    if [ "$(cat "$dir/dense.key" 2>/dev/null)" != "$key" ] || [ ! -f "$dir/dense.summary.txt" ]; then
        "$mcdem" pack --material "$repo/inputs/materials/mcc-p.toml" --edge "$edge" --lower 4.4386e-5 \
            --upper 0.25e-3 --fraction "$fraction" --seed 1 --out-dir "$dir" --name dense > "$dir/pack.txt"
        echo "$key" > "$dir/dense.key"
    fi
    atoms=$(sed -n 's/^particles = //p' "$dir/dense.summary.txt")
    coordination=$(sed -n 's/^mean_coordination = //p' "$dir/dense.summary.txt")
}

# bench_dense NAME: the set-up of the dense deck's benches (bench/engines.sh, bench/models.sh):
# sets `work` (the scratch folder: $BENCH_OUT, else $TMPDIR or /tmp, /mcdem-bench-NAME), `steps`
# ($STEPS, 4000), `mcdem`, the packing $work/dense with `atoms`, `coordination`, and `vars`
bench_dense() {
    work=${BENCH_OUT:-${TMPDIR:-/tmp}/mcdem-bench-$1}
    steps=${STEPS:-4000}
    bench_mcdem
    bench_pack "$work"
    bench_vars "$work/dense" "$steps"
}

# bench_vars PACKING STEPS: sets `vars`, the deck variables of tests/compaction/compaction.in on
# the packing PACKING (path without .data): STEPS steps of loading to a small strain (0.01, so
# that the packing stays dense and moving) in 2 segments, the second to be timed
bench_vars() {
    vars=(-var deckdir "$deckdir" -var packing "$1" -var beta "$beta" -var strain 0.01
          -var nload "$2" -var nunload 0 -var segments 2 -var every 1000)
}

# bench_loop FILE: the loop time (s) of the second run (the timed segment) in an engine's
# screen output FILE (mcdem and LIGGGHTS both print "Loop time of T ...")
bench_loop() {
    grep '^Loop time' "$1" | sed -n 2p | awk '{print $4}'
}

# bench_load: the load average (1, 5, 15 min)
bench_load() {
    cut -d' ' -f1-3 /proc/loadavg
}

# bench_stats FILE COLUMN: "best median" of the numbers in column COLUMN of FILE
bench_stats() {
    sort -g -k"$2","$2" "$1" | awk -v c="$2" '{ v[NR] = $c } END {
        m = (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2
        printf "%s %s\n", v[1], m }'
}
