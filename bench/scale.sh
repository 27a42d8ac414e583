#!/usr/bin/env bash
# The N-scaling table: ns per particle-step of `mcdem run` (1 and 2 threads) and of LIGGGHTS +
# the mcdem plugin (1 and 2 MPI ranks) on bench/engines.sh's deck (tests/compaction/compaction.in,
# MCC-P at solid fraction 0.70, beta 1.3, tangential history, rolling friction cdt, two STL
# plates) on packings of three sizes (box edges 0.8, 1.6 and 2.6 mm: about 1 500, 12 000 and
# 50 000 spheres), and the ratios.
#
# Per size, the four runs alternate (mcdem 1 thread, LIGGGHTS 1 rank, mcdem 2 threads,
# LIGGGHTS 2 ranks, then again) ROUNDS times, so that a change of the machine's load hits all of
# them. Each run is STEPS steps of loading in two segments; the second (STEPS/2 steps) is timed
# from the engine's "Loop time" line (wall time of the steps only, the run's set-up excluded, in
# both engines), and the whole process's CPU time (user + system, both segments, the set-up and
# reading the packing; for 2 ranks the sum over the ranks) is taken too. The table gives best
# and median of each; the ratios are medians of the ratios within each round (pairwise), each
# line saying which time it uses. On a quiet machine read the loop times (the acceptance of
# issue 20); on a loaded one the CPU times for one core against one core. The speed-up of a
# second thread or rank can only be read from wall times, and under load it is a lower bound.
#
# STEPS defaults to 4000, 2000 and 1000 at the three default sizes (2000 at others), so that each
# timed segment is some 10^7 particle-steps or fewer: the default command takes about 6 minutes
# on a quiet 2-core machine of 2026 (ROUNDS=5: about 10).
#
#   bench/scale.sh                                 # ROUNDS=3, all sizes, the four runs
#   ROUNDS=5 EDGES="0.8e-3 1.6e-3" bench/scale.sh   # other sizes
#   MCDEM=/path/to/mcdem LIGGGHTS=/path/to/liggghts-mcdem bench/scale.sh
#   MCDEM_ARGS="--lanes off" bench/scale.sh         # more options to `mcdem run`
#   LABELS="mcdem-1 mcdem-1-once" bench/scale.sh    # other runs (below), in this order
#
# Runs (LABELS): mcdem-1, mcdem-2 (threads), liggghts-1, liggghts-2 (MPI ranks), and mcdem-1-once:
# 1 thread with the particles put in spatial order at the first run only (`atom_modify sort
# 1000000000 0.0`; the others re-sort every 1000 steps, LIGGGHTS' default). The ratio lines
# need the four default runs.
#
# The ranks yield their core while they wait for messages (`--mca mpi_yield_when_idle 1`, as
# tests/regression.rs): busy-polling ranks on a loaded machine took 6x longer (1463 spheres).
# The load average is printed before and after each size.
set -euo pipefail

here=$(cd "$(dirname "$0")" && pwd)
. "$here/lib.sh"
# steps EDGE: the run's steps at box edge EDGE (STEPS if set)
steps_at() {
    if [ -n "${STEPS:-}" ]; then echo "$STEPS"; return; fi
    case $1 in
        0.8e-3) echo 4000 ;;
        2.6e-3) echo 1000 ;;
        *) echo 2000 ;;
    esac
}
rounds=${ROUNDS:-3}
edges=${EDGES:-0.8e-3 1.6e-3 2.6e-3}
read -r -a margs <<< "${MCDEM_ARGS:-}"
work=${BENCH_OUT:-${TMPDIR:-/tmp}/mcdem-bench-scale}
bench_mcdem
bench_liggghts
mkdir -p "$work"
read -r -a labels <<< "${LABELS:-mcdem-1 liggghts-1 mcdem-2 liggghts-2}"
# the deck with the sorting interval of mcdem-1-once
sed 's/^atom_modify map array$/atom_modify map array sort 1000000000 0.0/' "$deckdir/compaction.in" > "$work/once.in"
grep -q '^atom_modify map array sort 1000000000' "$work/once.in" || { echo "no atom_modify line in compaction.in" >&2; exit 1; }

# one DIR LABEL ROUND: one run in DIR/LABEL; appends "ROUND LABEL loop cpu" to DIR/times.txt
one() {
    local dir=$1/$2 t cmd
    case $2 in
        mcdem-1-once) cmd=("$mcdem" run "$work/once.in" --progress off --threads 1 "${margs[@]}") ;;
        mcdem-*) cmd=("$mcdem" run "$deckdir/compaction.in" --progress off --threads "${2#mcdem-}" "${margs[@]}") ;;
        liggghts-1) cmd=("$liggghts" -in "$deckdir/compaction.in" -log log.liggghts) ;;
        liggghts-2) cmd=(mpirun --allow-run-as-root --mca mpi_yield_when_idle 1 -np 2 "$liggghts" -in "$deckdir/compaction.in" -log log.liggghts) ;;
    esac
    mkdir -p "$dir"
    (cd "$dir" && /usr/bin/time -f '%U %S' -o time.txt "${cmd[@]}" "${vars[@]}" > screen.txt 2>&1) ||
        { echo "$2 failed: see $dir/screen.txt" >&2; exit 1; }
    t=$(bench_loop "$dir/screen.txt")
    [ -n "$t" ] || { echo "$2: no timed run in $dir/screen.txt" >&2; exit 1; }
    echo "$3 $2 $t $(awk '{print $1 + $2}' "$dir/time.txt")" >> "$1/times.txt"
}

summary=$work/summary.txt
: > "$summary"
echo "bench/scale.sh: $rounds alternating rounds of ${labels[*]}; mcdem $mcdem ${MCDEM_ARGS:-}"
start=$SECONDS
for edge in $edges; do
    dir=$work/edge-$edge
    bench_pack "$dir" "$edge"
    steps=$(steps_at "$edge")
    timed=$((steps / 2))
    bench_vars "$dir/dense" "$steps"
    rm -f "$dir/times.txt"
    echo
    echo "== $atoms spheres (box edge $edge m, solid fraction $fraction, mean coordination $coordination), $timed timed steps of $steps, load average before: $(bench_load)"
    for r in $(seq "$rounds"); do
        for l in "${labels[@]}"; do one "$dir" "$l" "$r"; done
    done
    echo "load average after: $(bench_load); mcdem $(grep -m1 '^mcdem kernel:' "$dir/mcdem-1/screen.txt" | sed 's/.*, pairs //')"
    printf "%-22s %9s %9s %10s %9s %9s\n" "run" "loop best" "median" "ns/p-step" "CPU best" "median"
    for l in "${labels[@]}"; do
        grep " $l " "$dir/times.txt" > "$dir/$l.times"
        read -r lb lm < <(bench_stats "$dir/$l.times" 3)
        read -r cb cm < <(bench_stats "$dir/$l.times" 4)
        awk -v l="$l" -v lb="$lb" -v lm="$lm" -v cb="$cb" -v cm="$cm" -v n="$atoms" -v s="$timed" 'BEGIN {
            printf "%-22s %9.3f %9.3f %10.1f %9.2f %9.2f\n", l, lb, lm, lm / (n * s) * 1e9, cb, cm }'
    done
    if grep -q ' mcdem-1-once ' "$dir/times.txt" && grep -q ' mcdem-1 ' "$dir/times.txt"; then
        awk '{ loop[$1, $2] = $3; cpu[$1, $2] = $4; if ($1 > n) n = $1 }
            function median(a, k,   i, j, t) {
                for (i = 1; i <= k; i++) for (j = i + 1; j <= k; j++) if (a[j] < a[i]) { t = a[i]; a[i] = a[j]; a[j] = t }
                return (k % 2) ? a[(k + 1) / 2] : (a[k / 2] + a[k / 2 + 1]) / 2
            }
            END { for (r = 1; r <= n; r++) { a[r] = loop[r, "mcdem-1-once"] / loop[r, "mcdem-1"]; b[r] = cpu[r, "mcdem-1-once"] / cpu[r, "mcdem-1"] }
                printf "sorted once / re-sorted every 1000 steps (median of the rounds): %.3f (loop), %.3f (CPU)\n", median(a, n), median(b, n) }' "$dir/times.txt"
    fi
    # pairwise ratios per round, then their median
    # (with LABELS without LIGGGHTS, its columns print as -)
    grep -q ' mcdem-1 ' "$dir/times.txt" || continue
    awk -v n="$atoms" -v s="$timed" '
        { loop[$1, $2] = $3; cpu[$1, $2] = $4; if ($1 > rounds) rounds = $1 }
        function median(a, k,   i, j, t) {
            for (i = 1; i <= k; i++) for (j = i + 1; j <= k; j++) if (a[j] < a[i]) { t = a[i]; a[i] = a[j]; a[j] = t }
            return (k % 2) ? a[(k + 1) / 2] : (a[k / 2] + a[k / 2 + 1]) / 2
        }
        function q(a, b) { return (a == "" || b == "" || b == 0) ? 0 : a / b }
        function show(x) { return x > 0 ? sprintf("%.2f", x) : "-" }
        END {
            for (r = 1; r <= rounds; r++) {
                a[r] = q(loop[r, "liggghts-1"], loop[r, "mcdem-1"])
                b[r] = q(cpu[r, "liggghts-1"], cpu[r, "mcdem-1"])
                c[r] = q(loop[r, "mcdem-1"], loop[r, "mcdem-2"])
                d[r] = q(loop[r, "liggghts-1"], loop[r, "liggghts-2"])
                e[r] = q(loop[r, "liggghts-2"], loop[r, "mcdem-2"])
                m1[r] = loop[r, "mcdem-1"] / (n * s) * 1e9
                l1[r] = loop[r, "liggghts-1"] / (n * s) * 1e9
            }
            A = median(a, rounds); B = median(b, rounds); C = median(c, rounds)
            D = median(d, rounds); E = median(e, rounds)
            printf "LIGGGHTS 1 rank / mcdem 1 thread: %s (loop time, set-up excluded), %s (CPU time of the whole process)\n", show(A), show(B)
            printf "LIGGGHTS 2 ranks / mcdem 2 threads: %s (loop time)\n", show(E)
            printf "speed-up of the second core (loop time; a lower bound under load): mcdem %s, LIGGGHTS %s\n", show(C), show(D)
            printf "%s %.1f %.1f %.3f %.3f %.3f %.3f %.3f\n", n, median(m1, rounds), median(l1, rounds), A, B, C, D, E > "/dev/stderr"
        }' "$dir/times.txt" 2>> "$summary"
done

echo
echo "== summary (medians of $rounds rounds; ns per particle-step and ratios from the loop time, set-up excluded, except the CPU column)"
printf "%8s %10s %10s %11s %10s %10s %10s %10s\n" "spheres" "mcdem 1t" "LIG 1r" "LIG/mcdem" "(CPU)" "mcdem 2/1" "LIG 2/1" "2r/2t"
[ -s "$summary" ] || { echo "($((SECONDS - start)) s)"; exit 0; }
awk 'function f(x, w) { return x > 0 ? sprintf("%" w ".2f", x) : sprintf("%" w "s", "-") }
    function g(x, w) { return x > 0 ? sprintf("%" w ".1f", x) : sprintf("%" w "s", "-") }
    { printf "%8d %s %s %s %s %s %s %s\n", $1, g($2, 10), g($3, 10), f($4, 11), f($5, 10), f($6, 10), f($7, 10), f($8, 10) }' "$summary"
awk 'NR == 1 { a = $4; b = $5; f = $1 } NR > 1 && a > 0 && b > 0 { printf "LIGGGHTS/mcdem at %d spheres over that at %d: %.2f (loop time), %.2f (CPU time); the goal is >= 0.90\n", $1, f, $4 / a, $5 / b }' "$summary"
echo "(bench/scale.sh took $((SECONDS - start)) s)"
