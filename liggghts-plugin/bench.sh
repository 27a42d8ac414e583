#!/usr/bin/env bash
# Times the mcdem plugin against LIGGGHTS' built-in `model hertz` on the same dense deck
# (tests/liggghts/bench_dense.in: periodic fcc, 4 n^3 spheres, 12 contacts each, tangential
# history, nve/sphere) and prints ns per particle-step for each, from LIGGGHTS' "Loop time" of
# the timed run (a short warm-up run comes first).
#
#   liggghts-plugin/bench.sh                 # n = 10 (4000 spheres), 2000 steps, 1 rank
#   N=12 STEPS=1000 RANKS=2 liggghts-plugin/bench.sh
#
# The machine may be shared: the script also prints the load average, and each case is run
# REPEAT times (default 2), keeping the fastest.
set -u

here=$(cd "$(dirname "$0")" && pwd)
decks=$(dirname "$here")/tests/liggghts
launcher=$here/build/liggghts-mcdem
n=${N:-10}
steps=${STEPS:-2000}
ranks=${RANKS:-1}
repeat=${REPEAT:-2}
work=${BENCH_OUT:-$here/build/bench}

mkdir -p "$work"
make -C "$here" > "$work/build.txt" 2>&1 || { echo "build failed: see $work/build.txt" >&2; exit 1; }

if [ "$ranks" -gt 1 ]; then run=(mpirun --allow-run-as-root -np "$ranks" "$launcher"); else run=("$launcher"); fi

# bench LABEL [-var ...]: prints the fastest loop time of the timed run, in seconds
bench() {
    local label=$1
    shift
    local best= t k
    for k in $(seq "$repeat"); do
        (cd "$work" && "${run[@]}" -in "$decks/bench_dense.in" -var deckdir "$decks" -var n "$n" \
            -var steps "$steps" -log "log.$label" "$@" > "screen.$label" 2>&1) || {
            echo "$label failed: see $work/screen.$label" >&2; return 1; }
        t=$(grep 'Loop time' "$work/log.$label" | tail -1 | awk '{print $4}')
        if [ -z "$best" ] || awk -v a="$t" -v b="$best" 'BEGIN { exit !(a < b) }'; then best=$t; fi
    done
    echo "$best"
}

atoms=$((4 * n * n * n))
echo "bench_dense: $atoms spheres, $steps timed steps, $ranks rank(s), best of $repeat; load average $(cut -d' ' -f1-3 /proc/loadavg)"
t_hertz=$(bench hertz -var model hertz) || exit 1
t_mcdem=$(bench mcdem -var model mcdem -var beta 0) || exit 1
t_mcdem_mc=$(bench mcdem_mc -var model mcdem -var beta 1.3) || exit 1
contacts=$(awk '/^Neighs:/ { v = $2 } END { print v }' "$work/log.mcdem")
awk -v th="$t_hertz" -v tm="$t_mcdem" -v tc="$t_mcdem_mc" -v n="$atoms" -v s="$steps" -v r="$ranks" 'BEGIN {
    ps = n * s
    printf "%-44s %10s %16s %10s\n", "model", "loop (s)", "ns/particle-step", "vs hertz"
    printf "%-44s %10.3f %16.1f %10.2f\n", "hertz (built-in)", th, th / ps * 1e9 * r, 1
    printf "%-44s %10.3f %16.1f %10.2f\n", "mcdem plugin (k2/k1 = 120, beta = 0)", tm, tm / ps * 1e9 * r, tm / th
    printf "%-44s %10.3f %16.1f %10.2f\n", "mcdem plugin (k2/k1 = 120, beta = 1.3)", tc, tc / ps * 1e9 * r, tc / th
    if (r > 1) print "(ns/particle-step counts core time: wall time x ranks)"
}'
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
