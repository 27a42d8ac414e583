#!/usr/bin/env bash
# Times `mcdem run` against LIGGGHTS + the mcdem plugin on the same dense compaction deck and
# prints ns per particle-step of each and their ratio (mcdem on 1 and on 2 threads, LIGGGHTS
# serial; one core each for the serial runs, the engines run one after the other). mcdem also
# runs with `--lanes off` (one contact at a time instead of eight: same results, for the record).
#
# The deck is tests/compaction/compaction.in (MCC-P, beta = 1.3, tangential history, rolling
# friction cdt, two STL plates in one fix wall/gran, the top one pressing) on a dense packing
# made here with `mcdem pack`: an MCC-P 0.8 mm box grown to solid fraction 0.70 (1463 spheres,
# about 6.5 contacts per sphere). The loading is run in 2 segments: the first warms up, the
# second (STEPS/2 steps) is timed from each engine's "Loop time" line.
#
#   bench/engines.sh                         # STEPS=4000, best of REPEAT=2 per engine
#   STEPS=8000 REPEAT=3 BETA=0 bench/engines.sh
#   MCDEM=/path/to/mcdem LIGGGHTS=/path/to/liggghts-mcdem bench/engines.sh
#
# The machine may be shared: the load average is printed before and after.
set -euo pipefail

here=$(cd "$(dirname "$0")" && pwd)
. "$here/lib.sh"
repeat=${REPEAT:-2}
bench_liggghts
bench_dense engines

# bench LABEL COMMAND...: runs COMMAND REPEAT times in $work/LABEL and prints the fastest
# "Loop time" of the second run (the timed segment), in seconds
bench() {
    local label=$1
    shift
    local dir=$work/$label best= t k
    mkdir -p "$dir"
    for k in $(seq "$repeat"); do
        (cd "$dir" && "$@" > screen.txt 2>&1) || { echo "$label failed: see $dir/screen.txt" >&2; return 1; }
        t=$(bench_loop "$dir/screen.txt")
        [ -n "$t" ] || { echo "$label: no timed run in $dir/screen.txt" >&2; return 1; }
        if [ -z "$best" ] || awk -v a="$t" -v b="$best" 'BEGIN { exit !(a < b) }'; then best=$t; fi
    done
    echo "$best"
}

timed=$((steps / 2))
echo "dense compaction: $atoms MCC-P spheres (solid fraction $fraction, mean coordination $coordination), beta $beta, $timed timed steps, best of $repeat"
echo "load average before: $(bench_load)"
t_lig=$(bench liggghts "$liggghts" -in "$deckdir/compaction.in" -log log.liggghts "${vars[@]}")
t_m0=$(bench mcdem-1-scalar "$mcdem" run "$deckdir/compaction.in" --progress off --threads 1 --lanes off "${vars[@]}")
t_m1=$(bench mcdem-1 "$mcdem" run "$deckdir/compaction.in" --progress off --threads 1 "${vars[@]}")
t_m2=$(bench mcdem-2 "$mcdem" run "$deckdir/compaction.in" --progress off --threads 2 "${vars[@]}")
lanes=$(grep -m1 '^mcdem kernel:' "$work/mcdem-1/screen.txt" | sed 's/.*, pairs //')
awk -v tl="$t_lig" -v t0="$t_m0" -v t1="$t_m1" -v t2="$t_m2" -v n="$atoms" -v s="$timed" -v lanes="$lanes" 'BEGIN {
    ps = n * s
    printf "%-44s %10s %18s %14s\n", "engine", "loop (s)", "ns/particle-step", "LIGGGHTS / it"
    printf "%-44s %10.3f %18.1f %14.2f\n", "LIGGGHTS + plugin, 1 rank", tl, tl / ps * 1e9, 1
    printf "%-44s %10.3f %18.1f %14.2f\n", "mcdem run, 1 thread, one contact at a time", t0, t0 / ps * 1e9, tl / t0
    printf "%-44s %10.3f %18.1f %14.2f\n", "mcdem run, 1 thread", t1, t1 / ps * 1e9, tl / t1
    printf "%-44s %10.3f %18.1f %14.2f\n", "mcdem run, 2 threads (wall time)", t2, t2 / ps * 1e9, tl / t2
    printf "(mcdem pairs: %s)\n", lanes
}'
echo "load average after: $(bench_load)"
