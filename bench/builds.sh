#!/usr/bin/env bash
# Times two or more builds of mcdem against each other (a change to the kernel against the
# binary before it) on the deck of bench/engines.sh (tests/compaction/compaction.in on a dense
# MCC-P packing, solid fraction 0.70, beta 1.3, tangential history, rolling friction cdt, two STL
# plates), one thread, at the box edges EDGES (0.8, 1.6, 2.6 mm: about 1 500, 12 000 and
# 50 000 spheres; the packings are bench/scale.sh's, made with the first binary when missing).
# Per size the binaries alternate (A, B, ..., then again) ROUNDS times, so that a change of the
# machine's load hits all of them; it prints the best and the median of the timed segment's
# loop time (wall) and of each process's CPU time (user + system, the whole run), and the
# median over the rounds of each binary's ratio to the first one within the round (pairwise).
# On a loaded machine read the CPU column.
#
#   bench/builds.sh OLD NEW                          # EDGES=0.8e-3, STEPS=4000, ROUNDS=5
#   EDGES="0.8e-3 2.6e-3" STEPS=1000 ROUNDS=7 bench/builds.sh OLD NEW
#
# STEPS is the whole run (two segments, the second timed). The load average is printed before
# and after each size.
set -euo pipefail

here=$(cd "$(dirname "$0")" && pwd)
. "$here/lib.sh"
[ $# -ge 2 ] || { echo "usage: bench/builds.sh OLD NEW [MORE...] (mcdem binaries)" >&2; exit 2; }
bins=("$@")
for b in "${bins[@]}"; do [ -x "$b" ] || { echo "not an executable: $b" >&2; exit 2; }; done
steps=${STEPS:-4000}
rounds=${ROUNDS:-5}
edges=${EDGES:-0.8e-3}
work=${BENCH_OUT:-${TMPDIR:-/tmp}/mcdem-bench-builds}
packs=${BENCH_PACKS:-${TMPDIR:-/tmp}/mcdem-bench-scale}
mcdem=${bins[0]}
timed=$((steps / 2))
echo "bench/builds.sh: ${#bins[@]} builds, $timed timed steps of $steps, 1 thread, $rounds alternating rounds"
for k in "${!bins[@]}"; do echo "  build $k: ${bins[$k]}"; done
for edge in $edges; do
    bench_pack "$packs/edge-$edge" "$edge"
    bench_vars "$packs/edge-$edge/dense" "$steps"
    dir=$work/edge-$edge
    mkdir -p "$dir"
    : > "$dir/times.txt"
    echo
    echo "== $atoms spheres (box edge $edge m), load average before: $(bench_load)"
    for r in $(seq "$rounds"); do
        for k in "${!bins[@]}"; do
            mkdir -p "$dir/$k"
            (cd "$dir/$k" && /usr/bin/time -f '%U %S' -o time.txt "${bins[$k]}" run "$deckdir/compaction.in" \
                --progress off --threads 1 "${vars[@]}" > screen.txt 2>&1) ||
                { echo "build $k failed: see $dir/$k/screen.txt" >&2; exit 1; }
            t=$(bench_loop "$dir/$k/screen.txt")
            [ -n "$t" ] || { echo "build $k: no timed run in $dir/$k/screen.txt" >&2; exit 1; }
            echo "$r $k $t $(awk '{print $1 + $2}' "$dir/$k/time.txt")" >> "$dir/times.txt"
        done
    done
    echo "load average after: $(bench_load)"
    printf "%-7s %9s %9s %10s %9s %9s %14s %13s\n" "build" "loop best" "median" "ns/p-step" "CPU best" "median" "loop / build 0" "CPU / build 0"
    awk -v n="$atoms" -v s="$timed" -v builds="${#bins[@]}" '
        { loop[$1, $2] = $3; cpu[$1, $2] = $4; if ($1 > rounds) rounds = $1 }
        function median(a, k,   i, j, t) {
            for (i = 1; i <= k; i++) for (j = i + 1; j <= k; j++) if (a[j] < a[i]) { t = a[i]; a[i] = a[j]; a[j] = t }
            return (k % 2) ? a[(k + 1) / 2] : (a[k / 2] + a[k / 2 + 1]) / 2
        }
        END {
            for (b = 0; b < builds; b++) {
                for (r = 1; r <= rounds; r++) {
                    l[r] = loop[r, b]; c[r] = cpu[r, b]
                    ql[r] = loop[r, b] / loop[r, 0]; qc[r] = cpu[r, b] / cpu[r, 0]
                }
                lm = median(l, rounds); cm = median(c, rounds)
                lb = l[1]; cb = c[1]
                printf "%-7d %9.3f %9.3f %10.1f %9.2f %9.2f %14.3f %13.3f\n", b, lb, lm, lm / (n * s) * 1e9, cb, cm, median(ql, rounds), median(qc, rounds)
            }
        }' "$dir/times.txt"
done
