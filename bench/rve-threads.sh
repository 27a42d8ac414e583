#!/usr/bin/env bash
# Two threads against one on the paper's RVE end to end: `mcdem run inputs/decks/compaction.in`
# with its defaults (MCC-A, 0.8 mm, 698 spheres, the two STL plates, loading in 150 000 steps
# then unloading until the top plate's stress is back to zero), `--threads 1` and `--threads 2`
# alternating ROUNDS times. Prints each run's wall and CPU time (user + system) of the whole
# process, best and median of each, and the median of the pairwise speed-ups (one thread's wall
# over two threads' wall in the same round). Under load the speed-up is a lower bound.
#
#   bench/rve-threads.sh                          # ROUNDS=3, the paper's run
#   ROUNDS=5 ARGS="-var nload 20000" bench/rve-threads.sh   # a shorter run (faster plate)
#   MCDEM=/path/to/mcdem bench/rve-threads.sh
set -euo pipefail

here=$(cd "$(dirname "$0")" && pwd)
. "$here/lib.sh"
rounds=${ROUNDS:-3}
read -r -a extra <<< "${ARGS:-}"
work=${BENCH_OUT:-${TMPDIR:-/tmp}/mcdem-bench-rve-threads}
bench_mcdem
mkdir -p "$work"
: > "$work/times.txt"
echo "bench/rve-threads.sh: $rounds rounds, mcdem $(basename "$mcdem") ${ARGS:-}; load average before: $(bench_load)"
for r in $(seq "$rounds"); do
    for t in 1 2; do
        dir=$work/threads-$t
        mkdir -p "$dir"
        (cd "$repo" && /usr/bin/time -f '%e %U %S' -o "$dir/time.txt" "$mcdem" run inputs/decks/compaction.in \
            --progress off --threads "$t" -var out "$dir/run" "${extra[@]}" > "$dir/screen.txt" 2>&1) ||
            { echo "threads $t failed: see $dir/screen.txt" >&2; exit 1; }
        read -r wall user sys < "$dir/time.txt"
        echo "$r $t $wall $(awk -v u="$user" -v s="$sys" 'BEGIN { print u + s }')" | tee -a "$work/times.txt"
    done
done
echo "load average after: $(bench_load)"
printf "%-10s %9s %9s %9s %9s\n" "threads" "wall best" "median" "CPU best" "median"
for t in 1 2; do
    awk -v t="$t" '$2 == t' "$work/times.txt" > "$work/t$t.times"
    read -r wb wm < <(bench_stats "$work/t$t.times" 3)
    read -r cb cm < <(bench_stats "$work/t$t.times" 4)
    printf "%-10s %9.2f %9.2f %9.2f %9.2f\n" "$t" "$wb" "$wm" "$cb" "$cm"
done
awk '{ w[$1, $2] = $3; if ($1 > n) n = $1 }
    END { for (r = 1; r <= n; r++) a[r] = w[r, 1] / w[r, 2]
        for (i = 1; i <= n; i++) for (j = i + 1; j <= n; j++) if (a[j] < a[i]) { x = a[i]; a[i] = a[j]; a[j] = x }
        m = (n % 2) ? a[(n + 1) / 2] : (a[n / 2] + a[n / 2 + 1]) / 2
        printf "two threads / one (wall, median of the rounds): %.2fx\n", m }' "$work/times.txt"
