#!/usr/bin/env bash
# Times `mcdem run` with `model hertz` against `model mcdem` (the MC-DEM law) on the deck of
# bench/engines.sh (tests/compaction/compaction.in on a dense MCC-P packing, solid fraction 0.70,
# tangential history, rolling friction cdt, beta 1.3 for the MC-DEM law), one thread. The runs
# alternate (mcdem, hertz, hertz one contact at a time, then again) ROUNDS times, so that a
# change of the machine's load hits all of them; it prints the best and the median of each,
# as the timed segment's loop time (wall) and the process's CPU time (user + system), and the
# ratios hertz / mcdem. The kernel line of each model says which path its pair table took.
#
#   bench/models.sh                      # STEPS=4000 (2000 timed), ROUNDS=5
#   ROUNDS=9 STEPS=8000 bench/models.sh
#   MCDEM=/path/to/mcdem bench/models.sh
#
# The machine may be shared: the load average is printed before and after.
set -euo pipefail

here=$(cd "$(dirname "$0")" && pwd)
. "$here/lib.sh"
rounds=${ROUNDS:-5}
bench_dense models

# one LABEL MODEL LANES: one run in $work/LABEL; appends "loop cpu" to $work/LABEL.times
one() {
    local label=$1 model=$2 lanes=$3 dir=$work/$1 t
    mkdir -p "$dir"
    (cd "$dir" && /usr/bin/time -f '%U %S' -o time.txt "$mcdem" run "$deckdir/compaction.in" \
        --progress off --threads 1 --lanes "$lanes" -var model "$model" "${vars[@]}" \
        > screen.txt 2>&1) || { echo "$label failed: see $dir/screen.txt" >&2; exit 1; }
    t=$(bench_loop "$dir/screen.txt")
    [ -n "$t" ] || { echo "$label: no timed run in $dir/screen.txt" >&2; exit 1; }
    echo "$t $(awk '{print $1 + $2}' "$dir/time.txt")" >> "$work/$label.times"
}

labels=(mcdem hertz hertz-scalar)
for l in "${labels[@]}"; do rm -f "$work/$l.times"; done
timed=$((steps / 2))
echo "bench deck: $atoms MCC-P spheres (solid fraction $fraction), beta $beta for model mcdem, $timed timed steps of $steps, 1 thread, $rounds alternating rounds"
echo "load average before: $(bench_load)"
for r in $(seq "$rounds"); do
    one mcdem mcdem auto
    one hertz hertz auto
    one hertz-scalar hertz off
done
echo "load average after: $(bench_load)"
for l in "${labels[@]}"; do
    echo "$l: $(grep -m1 '^mcdem kernel:' "$work/$l/screen.txt" | sed 's/.*, pairs //')"
done

read -r lm_b lm_m < <(bench_stats "$work/mcdem.times" 1)
read -r cm_b cm_m < <(bench_stats "$work/mcdem.times" 2)
printf "%-34s %9s %9s %10s %10s %9s %9s\n" "run" "loop best" "median" "ns/p-step" "CPU best" "median" "ratio"
for l in "${labels[@]}"; do
    read -r lb lm < <(bench_stats "$work/$l.times" 1)
    read -r cb cm < <(bench_stats "$work/$l.times" 2)
    awk -v l="$l" -v lb="$lb" -v lm="$lm" -v cb="$cb" -v cm="$cm" -v n="$atoms" -v s="$timed" \
        -v rb="$lm_b" -v rm="$lm_m" -v qb="$cm_b" -v qm="$cm_m" 'BEGIN {
        printf "%-34s %9.3f %9.3f %10.1f %10.2f %9.2f %4.2f/%4.2f\n", l, lb, lm, lm / (n * s) * 1e9, cb, cm, lm / rm, cm / qm }'
done
echo "(ratio: median loop time / that of model mcdem, median CPU time / that of model mcdem)"
