#!/usr/bin/env bash
# Time to solution at equal error, mcdem against LIGGGHTS + the mcdem plugin (issue 16): the
# same compaction deck and settings in both engines, the engines alternating, best of REPEAT
# CPU times (user + system, /usr/bin/time) per engine and setting, and each run's curve
# compared with a reference curve (`mcdem compare`: R² loading, largest differences).
#
#   results/speed-error/engines.sh REFERENCE.csv "DT NLOAD" ["DT NLOAD" ...]
#   REPEAT=2 CASEVARS="-var material mcc-a -var edge 0.8 -var beta 1.3 -var strain 0.57 -var reflect 1" \
#     OUT=results/speed-error/engines results/speed-error/engines.sh ref.csv "1e-9 150000" "4e-9 37500"
#
# ENGINES="liggghts" runs one engine only (default "mcdem liggghts"); ESCALES="1 1.000000000001 ..."
# makes repeat k an ensemble member with -var escale (the k-th value; REPEAT is then their count),
# as the study's [ensemble] does, so REFERENCE.csv may be a study's reference-mean.csv.
# (from the repository root). Writes OUT/engines.csv (engine, setting, repeat, wall_s, cpu_s,
# peak_Pa, r2_loading, compare's output line) and keeps each run's curve in OUT/runs/. One
# thread / one rank each; run it at nice 10 on a shared machine and compare CPU times.
set -euo pipefail
ref=$1
shift
repeat=${REPEAT:-2}
engines=${ENGINES:-mcdem liggghts}
read -r -a escales <<< "${ESCALES:-}"
[ ${#escales[@]} -gt 0 ] && repeat=${#escales[@]}
out=${OUT:-results/speed-error/engines}
casevars=${CASEVARS:--var material mcc-a -var edge 0.8 -var beta 1.3 -var strain 0.57 -var reflect 1}
mcdem=${MCDEM:-target/release/mcdem}
liggghts=${LIGGGHTS:-liggghts-plugin/build/liggghts-mcdem}
[ -x "$liggghts" ] || { echo "no LIGGGHTS launcher at $liggghts (make -C liggghts-plugin)" >&2; exit 1; }
mkdir -p "$out/runs"
csv=$out/engines.csv
[ -f "$csv" ] || echo "engine,dt,nload,repeat,wall_s,cpu_s,load1,peak_Pa,end_strain,r2_loading,compare" > "$csv"

# peak of the sigma_top_Pa column of a CSV (comma) or print file (spaces)
peak() { awk -F'[ ,]+' 'NR==1 { for (i = 1; i <= NF; i++) if ($i == "sigma_top_Pa") c = i; next }
         c && $c + 0 > m { m = $c + 0 } END { printf "%.6e", m }' "$1"; }
lastx() { awk -F'[ ,]+' 'NR==1 { for (i = 1; i <= NF; i++) if ($i == "strain") c = i; next }
         c { x = $c } END { printf "%.6f", x }' "$1"; }

one() { # engine dt nload k
    local engine=$1 dt=$2 nload=$3 k=$4 name=$1-dt$2-n$3-r$4 t curve
    local base=$out/runs/$name
    local load1 vars=$casevars
    [ ${#escales[@]} -gt 0 ] && vars="$casevars -var escale ${escales[$((k - 1))]}"
    load1=$(cut -d' ' -f1 /proc/loadavg)
    # shellcheck disable=SC2086
    if [ -s "$base.time" ] && { [ -s "$base.csv" ] || [ -s "$base.print.txt" ]; }; then
        : # finished earlier (rerun after a stop): reuse its time and curve
    elif [ "$engine" = mcdem ]; then
        /usr/bin/time -f "%e %U %S" -o "$base.time" "$mcdem" run inputs/decks/compaction.in \
            --progress off --threads 1 --compaction-csv "$base.csv" $vars \
            -var dt "$dt" -var nload "$nload" -var out "$base" > "$base.log" 2>&1
    else
        /usr/bin/time -f "%e %U %S" -o "$base.time" "$liggghts" -in inputs/decks/compaction.in \
            -log none $vars \
            -var dt "$dt" -var nload "$nload" -var out "$base" > "$base.log" 2>&1
    fi
    if [ "$engine" = mcdem ]; then curve=$base.csv; else curve=$base.print.txt; fi
    read -r wall user sys < "$base.time"
    cmp=$("$mcdem" compare "$ref" "$curve" --x strain --y sigma_top_Pa 2>&1 | grep -E '^(un)?loading' | tr '\n' ' ' | tr ',' ';' || true)
    r2=$(echo "$cmp" | sed -n 's/^loading *R2 = \([^ ]*\).*/\1/p')
    echo "$engine,$dt,$nload,$k,$wall,$(awk -v u="$user" -v s="$sys" 'BEGIN { printf "%.2f", u + s }'),$load1,$(peak "$curve"),$(lastx "$curve"),${r2:-nan},$cmp" >> "$csv"
    echo "$engine dt $dt nload $nload #$k: wall $wall s, CPU $(awk -v u="$user" -v s="$sys" 'BEGIN { printf "%.2f", u + s }') s (load $load1)"
}

echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg)"
for k in $(seq "$repeat"); do
    for s in "$@"; do
        read -r dt nload <<< "$s"
        # alternate which engine goes first
        if [ $((k % 2)) -eq 1 ]; then order=$engines; else order=$(echo "$engines" | tr ' ' '\n' | tac | tr '\n' ' '); fi
        for e in $order; do one "$e" "$dt" "$nload" "$k"; done
    done
done
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
