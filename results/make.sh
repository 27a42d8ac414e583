#!/usr/bin/env bash
# The compaction study (issue 5): runs inputs/decks/compaction.in for every case below in
# mcdem (and, when the plugin is built, the calibration cases in LIGGGHTS), draws the plots and
# writes results/README.md from the measured outputs.
#
#   results/make.sh                 everything (about 13 min of one core for mcdem, plus
#                                   about 2 min for the two LIGGGHTS runs)
#   SKIP_RUNS=1 results/make.sh     only the plots and the page, from results/runs/
#   SKIP_MCDEM=1 results/make.sh    keep the mcdem runs, redo the LIGGGHTS ones (e.g. after a
#                                   plugin rebuild), then the plots and the page
#   LIGGGHTS=none|calibration|all   which cases also run in LIGGGHTS (default: calibration)
#   MCDEM=path/to/mcdem             the mcdem binary (default: cargo build --release)
#   MCDEM_LIGGGHTS=path/to/launcher (default: liggghts-plugin/build/liggghts-mcdem)
#   NLOAD_DIV=30                    a smoke test of this script: every case with 30 times
#                                   fewer loading steps (far from quasi-static)
#   JOBS=2                          run two cases at a time (default 1)
#
# Run outputs go to results/runs/ (not committed): NAME.csv (mcdem --compaction-csv),
# NAME.print.txt (the deck's fix print), NAME.mcdem.log, and for LIGGGHTS NAME.lig.print.txt,
# NAME.lig.log. The PNGs and README.md in results/ are the committed results.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
runs=results/runs
mkdir -p "$runs"
if [ -z "${MCDEM:-}" ]; then
  cargo build --release --quiet
  MCDEM="${CARGO_TARGET_DIR:-$root/target}/release/mcdem"
fi
LIG="${MCDEM_LIGGGHTS:-$root/liggghts-plugin/build/liggghts-mcdem}"
LIGGGHTS="${LIGGGHTS:-calibration}"
deck=inputs/decks/compaction.in

# name material edge beta strain nload dt kind
# kind: cal (calibration strain), high (the paper's verification strain), rve (size series,
# calibration strain, 75 000 loading steps for every edge so that all run at one strain rate),
# slow (the calibration case at twice the steps: the quasi-static check).
cases=(
  "a-cal-b1.3   mcc-a 0.8 1.3 0.57 150000 1.0e-9 cal"
  "a-cal-b0     mcc-a 0.8 0   0.57 150000 1.0e-9 cal"
  "a-high-b1.3  mcc-a 0.8 1.3 0.71 150000 1.0e-9 high"
  "a-high-b0    mcc-a 0.8 0   0.71 150000 1.0e-9 high"
  "a-cal-slow   mcc-a 0.8 1.3 0.57 300000 1.0e-9 slow"
  "a-rve-0.6    mcc-a 0.6 1.3 0.57 75000  1.0e-9 rve"
  "a-rve-0.8    mcc-a 0.8 1.3 0.57 75000  1.0e-9 rve"
  "a-rve-1.0    mcc-a 1.0 1.3 0.57 75000  1.0e-9 rve"
  "a-rve-1.4    mcc-a 1.4 1.3 0.57 75000  1.0e-9 rve"
  "p-cal-b1.5   mcc-p 0.8 1.5 0.53 150000 1.0e-9 cal"
  "p-cal-b0     mcc-p 0.8 0   0.53 150000 1.0e-9 cal"
  "p-high-b1.5  mcc-p 0.8 1.5 0.69 150000 1.0e-9 high"
  "p-high-b0    mcc-p 0.8 0   0.69 150000 1.0e-9 high"
  "p-rve-0.6    mcc-p 0.6 1.5 0.53 75000  1.0e-9 rve"
  "p-rve-0.8    mcc-p 0.8 1.5 0.53 75000  1.0e-9 rve"
  "p-rve-1.0    mcc-p 1.0 1.5 0.53 75000  1.0e-9 rve"
  "p-rve-1.4    mcc-p 1.4 1.5 0.53 75000  1.0e-9 rve"
)

vars() { # material edge beta strain nload dt
  # Every case with the reflecting faces (reflect 1): no centre leaves the compact, and the
  # faces' load is part of the plate stress (docs/compaction.md "Plate stress").
  echo "-var material $1 -var edge $2 -var beta $3 -var strain $4 -var nload $5 -var dt $6 -var reflect 1"
}

run_case() { # one line of cases: mcdem, then LIGGGHTS when asked
  local name m e b s n dt kind
  read -r name m e b s n dt kind <<<"$1"
  n=$((n / ${NLOAD_DIV:-1}))
  {
    if [ -z "${SKIP_MCDEM:-}" ]; then
      echo "== mcdem $name"
      # shellcheck disable=SC2046
      "$MCDEM" run $deck --progress off --threads 1 --compaction-csv "$runs/$name.csv" \
        $(vars "$m" "$e" "$b" "$s" "$n" "$dt") -var out "$runs/$name" >"$runs/$name.mcdem.log"
      tail -n 1 "$runs/$name.mcdem.log"
    fi
    rm -f "$runs/$name.lig.print.txt" "$runs/$name.lig.log" "$runs/$name.lig.time"
    if [ -x "$LIG" ] && { [ "$LIGGGHTS" = all ] || { [ "$LIGGGHTS" = calibration ] &&
      [ "$kind" = cal ] && [ "$b" != 0 ]; }; }; then
      echo "== LIGGGHTS $name"
      t0=$(date +%s.%N)
      # shellcheck disable=SC2046
      "$LIG" -in $deck $(vars "$m" "$e" "$b" "$s" "$n" "$dt") -var out "$runs/$name.lig" \
        -log "$runs/$name.lig.log" >/dev/null
      t1=$(date +%s.%N)
      awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.1f\n", b - a }' >"$runs/$name.lig.time"
      echo "$(date -u '+%Y-%m-%d %H:%M') UTC with the launcher built $(date -u -r "$LIG" '+%Y-%m-%d %H:%M') UTC" \
        >"$runs/$name.lig.info"
      echo "   wall time $(cat "$runs/$name.lig.time") s"
    fi
  } >"$runs/$name.make.log" 2>&1
  cat "$runs/$name.make.log"
}

if [ -z "${SKIP_RUNS:-}" ]; then
  # JOBS=N runs N cases at a time (default 1); every case is one process at a time.
  jobs_max=${JOBS:-1}
  for c in "${cases[@]}"; do
    while [ "$(jobs -rp | wc -l)" -ge "$jobs_max" ]; do wait -n || exit 1; done
    run_case "$c" &
  done
  while [ "$(jobs -rp | wc -l)" -gt 0 ]; do wait -n || exit 1; done
fi

# ---------------------------------------------------------------------------------- plots
r=$runs
plot() { "$MCDEM" plot --size 900x600 --x-label "strain (H0 - H)/H" "$@"; }
splot() { plot --y-scale 1e-6 --y-label "axial stress on the top plate (MPa)" "$@"; }
at_low=0.02,0.05,0.08,0.1
# beta_plots m M b cal high: material m's calibrated beta b against beta 0, to the calibration
# strain cal % and the high strain high % (linear), and to the high strain alone (log scale)
beta_plots() {
  local m=$1 M=$2 b=$3 cal=$4 high=$5
  splot $r/$m-cal-b$b.csv $r/$m-cal-b0.csv $r/$m-high-b$b.csv $r/$m-high-b0.csv \
    --label "$cal %, beta $b" --label "$cal %, beta 0" --label "$high %, beta $b" --label "$high %, beta 0" \
    --colors 0,0,1,1 --dashed 2,4 --title "$M (0.8 mm): beta = $b against beta = 0" \
    -o results/mcc-$m-beta.png --at $at_low,0.2,0.3,0.4,0.5,0.$cal >$r/check-$m-cal.txt
  splot $r/$m-high-b$b.csv $r/$m-high-b0.csv --label "beta $b" --label "beta 0" --log-y \
    --dashed 2 --title "$M (0.8 mm), $high %: beta = $b against beta = 0 (log scale)" \
    -o results/mcc-$m-beta-log.png --at $at_low,0.2,0.3,0.4,0.5,0.6,0.$high >$r/check-$m-high.txt
}
beta_plots a MCC-A 1.3 57 71
beta_plots p MCC-P 1.5 53 69
for m in a p; do
  M=$([ $m = a ] && echo MCC-A || echo MCC-P)
  splot $r/$m-rve-1.4.csv $r/$m-rve-1.0.csv $r/$m-rve-0.8.csv $r/$m-rve-0.6.csv \
    --label "1.4 mm" --label "1.0 mm" --label "0.8 mm" --label "0.6 mm" \
    --title "$M: RVE size (75 000 loading steps each)" -o results/mcc-$m-rve.png \
    --at 0.05,0.1,0.15,0.2,0.3,0.4,0.5 >$r/check-$m-rve.txt
done
splot $r/a-cal-slow.csv $r/a-cal-b1.3.csv $r/a-rve-0.8.csv \
  --label "300 000 loading steps" --label "150 000" --label "75 000" \
  --title "MCC-A (0.8 mm, beta 1.3): loading speed" -o results/speed.png \
  --at 0.02,0.05,0.1,0.2,0.3,0.4,0.5,0.57 >$r/check-speed.txt
plot $r/a-high-b1.3.csv $r/a-high-b1.3.csv $r/p-high-b1.5.csv $r/p-high-b1.5.csv \
  --y gain_max --y gain_mean --y gain_max --y gain_mean \
  --label "MCC-A 71 %, beta 1.3: max" --label "MCC-A: mean" \
  --label "MCC-P 69 %, beta 1.5: max" --label "MCC-P: mean" --colors 0,0,1,1 --dashed 2,4 \
  --y-label "multi-contact gain g (docs/model.md Eq. 37)" \
  --title "Multi-contact gain in the high-strain runs" -o results/gain.png >/dev/null
plot $r/a-high-b1.3.csv $r/a-high-b1.3.csv $r/p-high-b1.5.csv $r/p-high-b1.5.csv \
  --y D_nom --y D_corr --y D_nom --y D_corr \
  --label "MCC-A 71 %: D_nom" --label "MCC-A: D_corr" \
  --label "MCC-P 69 %: D_nom" --label "MCC-P: D_corr" --colors 0,0,1,1 --dashed 2,4 \
  --y-label "relative density" --title "Nominal and overlap-corrected relative density" \
  -o results/density.png >/dev/null
plot $r/a-cal-b1.3.csv $r/a-cal-b1.3.csv $r/a-cal-b1.3.csv \
  --y sigma_top_Pa --y sigma_xx_Pa --y sigma_yy_Pa --y-scale 1e-6 \
  --label "axial (top plate)" --label "lateral xx (Love-Weber)" --label "lateral yy" \
  --y-label "stress (MPa)" --title "MCC-A (0.8 mm, beta 1.3): axial and lateral stress" \
  -o results/lateral.png >/dev/null
# The MCC-P calibration run read as the field reads a compaction (results/mcc-p-analysis.md).
"$MCDEM" analyze $r/p-cal-b1.5.csv --out-dir results/analysis --name mcc-p-cal >/dev/null
engines=()
labels=()
for n in a-cal-b1.3 p-cal-b1.5 a-cal-b0 p-cal-b0 a-high-b1.3 p-high-b1.5 a-high-b0 p-high-b0; do
  if [ -f $r/$n.lig.print.txt ]; then
    engines+=("$r/$n.csv" "$r/$n.lig.print.txt")
    labels+=(--label "$n mcdem" --label "$n LIGGGHTS")
  fi
done
rm -f results/engines.png $r/check-engines.txt
if ((${#engines[@]})); then
  k=0
  colors=()
  dashed=()
  for ((i = 0; i < ${#engines[@]}; i += 2)); do
    colors+=($k $k)
    dashed+=($((i + 2)))
    k=$((k + 1))
  done
  splot "${engines[@]}" "${labels[@]}" --colors "$(IFS=,; echo "${colors[*]}")" \
    --dashed "$(IFS=,; echo "${dashed[*]}")" \
    --title "Two engines (solid: mcdem, dashed: LIGGGHTS with the plugin)" \
    -o results/engines.png >/dev/null
  for ((i = 0; i < ${#engines[@]}; i += 2)); do
    echo "## ${engines[i]} against ${engines[i + 1]}"
    "$MCDEM" compare "${engines[i]}" "${engines[i + 1]}" --x strain --y sigma_top_Pa
  done >$r/check-engines.txt
fi
for m in a p; do
  for e in 0.6 0.8 1.0; do
    echo "## $m-rve-1.4 against $m-rve-$e"
    "$MCDEM" compare $r/$m-rve-1.4.csv $r/$m-rve-$e.csv --x strain --y sigma_top_Pa
  done
done >$r/check-rve-r2.txt

# ---------------------------------------------------------------------------------- tables
# One line per case from its CSV (and logs): key=value pairs.
summary() { # name
  local n=$1
  awk -F, -v name="$n" '
    NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
    {
      k = NR - 1
      for (i = 1; i <= NF; i++) v[k, i] = $i
      if (k == 1 || $c["strain"] + 0 > v[pk, c["strain"]] + 0) pk = k
      if (k == 1 || $c["sigma_top_Pa"] + 0 > v[ps, c["sigma_top_Pa"]] + 0) ps = k
      last = k
    }
    END {
      imax = 0; kmax = 0; cl = 0; cu = 0; ov = 0
      for (k = 1; k <= last; k++) {
        if (v[k, c["max_overlap_ratio"]] + 0 > ov) ov = v[k, c["max_overlap_ratio"]] + 0
        if (k <= pk) {
          if (v[k, c["dt_over_2_omega"]] + 0 > cl) cl = v[k, c["dt_over_2_omega"]] + 0
          if (v[k, c["strain"]] >= 0.1) {
            if (v[k, c["inertial_number"]] + 0 > imax) imax = v[k, c["inertial_number"]] + 0
            if (v[k, c["ke_ratio"]] + 0 > kmax) kmax = v[k, c["ke_ratio"]] + 0
          }
        } else if (v[k, c["dt_over_2_omega"]] + 0 > cu) cu = v[k, c["dt_over_2_omega"]] + 0
      }
      printf "peak_MPa=%.2f peak_strain=%.3f max_strain=%.3f eng=%.3f true=%.3f H0_mm=%.3f", \
        v[ps, c["sigma_top_Pa"]] / 1e6, v[ps, c["strain"]], v[pk, c["strain"]], \
        v[pk, c["eng_strain"]], v[pk, c["true_strain"]], v[1, c["H0_m"]] * 1e3
      printf " dnom_peak=%.3f dcorr_peak=%.3f z_peak=%.2f overlap=%.2f", \
        v[pk, c["D_nom"]], v[pk, c["D_corr"]], v[pk, c["coordination"]], ov
      printf " gmax=%.3f gmean=%.3f i_peak=%.1e ke_peak=%.1e i_max=%.1e ke_max=%.1e", \
        v[pk, c["gain_max"]], v[pk, c["gain_mean"]], v[pk, c["inertial_number"]], \
        v[pk, c["ke_ratio"]], imax, kmax
      printf " c_load=%.3f c_unload=%.3f behind=%d", cl, cu, v[last, c["behind_plates"]]
      printf " final_dnom=%.3f residual=%.3f final_MPa=%.3f", v[last, c["D_nom"]], \
        v[last, c["strain"]], v[last, c["sigma_top_Pa"]] / 1e6
      printf " sxx_peak_MPa=%.2f syy_peak_MPa=%.2f p_peak_MPa=%.2f\n", \
        v[pk, c["sigma_xx_Pa"]] / 1e6, v[pk, c["sigma_yy_Pa"]] / 1e6, \
        v[pk, c["mean_pressure_Pa"]] / 1e6
    }' "$r/$n.csv"
  sed -n 's/^mcdem run: .* \([0-9]*\) steps, \([0-9]*\) particles, wall time \([0-9.]*\) s.*, \([0-9.]*\) ns per particle-step.*/steps=\1 n=\2 wall=\3 nsps=\4/p' \
    "$r/$n.mcdem.log"
  if [ -f "$r/$n.lig.time" ]; then
    echo "lig_wall=$(cat "$r/$n.lig.time")"
    awk '/^Loop time/ { s += $4 } END { printf "lig_loop=%.1f\n", s }' "$r/$n.lig.log"
  else
    echo "lig_wall=- lig_loop=-"
  fi
}
get() { # "key=value ..." key
  tr ' ' '\n' <<<"$1" | sed -n "s/^$2=//p" | head -n 1
}

# Relative differences "(+d %)" of curve 2 against curve 1 at the --at strains: "x:d x:d ...".
pair() { # reference other strains
  plot "$r/$1.csv" "$r/$2.csv" --at "$3" -o "$r/pair.png" |
    sed -n 's/^at strain = \([0-9.]*\):.*(\([-+0-9.]*\) %).*/\1:\2/p' | tr '\n' ' '
}
# max |d| over the pairs of a "x:d ..." list with lo <= x <= hi
maxabs() { tr ' ' '\n' <<<"$1" | awk -F: -v lo="$2" -v hi="$3" \
  'NF == 2 && $1 >= lo && $1 <= hi { a = $2 < 0 ? -$2 : $2; if (a > m) m = a } END { printf "%.1f", m }'; }
minval() { tr ' ' '\n' <<<"$1" | awk -F: -v lo="$2" -v hi="$3" \
  'NF == 2 && $1 >= lo && $1 <= hi { if (n++ == 0 || $2 < m) m = $2 } END { printf "%+.1f", m }'; }
fmt_pairs() { tr ' ' '\n' <<<"$1" | awk -F: 'NF == 2 { printf "%s%s: %+.1f %%", (n++ ? ", " : ""), $1, $2 }'; }

declare -A S
for c in "${cases[@]}"; do
  read -r name _ <<<"$c"
  S[$name]="$(summary "$name" | tr '\n' ' ')"
done

# ---------------------------------------------------------------------------------- page
page=results/README.md
commit=$(git rev-parse --short HEAD 2>/dev/null || echo unknown)
# (this script's own outputs under results/ do not count as changes to the code that made them)
dirty=$(git status --porcelain 2>/dev/null | grep -v ' results/' | grep -q . && echo ", with uncommitted changes" || true)
{
  cat <<PAGE
# The compaction study: MCC-A and MCC-P (issue 5)

Generated by \`results/make.sh\` on $(date -u +%Y-%m-%d) from commit $commit$dirty
($("$MCDEM" --version)). Every number on this page is read from the run outputs in
\`results/runs/\` (not committed); regenerate with \`results/make.sh\` (all runs) or
\`SKIP_RUNS=1 results/make.sh\` (page and plots only, from existing runs).

## What is run

* **Packings** (\`inputs/packings/generate.sh\`, \`mcdem pack\`, seed 1): random insertion and
  growth to solid fraction 0.59 between two plates, periodic in x and y. Two-piece log-normal
  PSD through the paper's x10/x50/x90, truncated as in the table below (docs/model.md §13.1; the
  reasons are in the script's header).
* **Deck** \`inputs/decks/compaction.in\`, plain LIGGGHTS that runs unchanged in mcdem and in
  LIGGGHTS with the plugin: \`read_data\` of the packing; both plates in one
  \`fix wall/gran ... mesh n_meshes 2 meshes bottom top\`; \`fix mesh/surface/stress\` for the
  plate forces; bottom plate fixed; top plate moving down at constant speed
  (\`fix move/mesh linear\`) to the target strain, then up at a quarter of that speed, checked
  every 500 steps, until the first output with σ_top ≤ 0. Contact law:
  \`pair_style gran model mcdem tangential history rolling_friction cdt\` with the project
  defaults (docs/model.md: trace pressure, explicit lagged stress, no multi-contact term on plate
  contacts) and the paper's Tables 2–3 (\`inputs/decks/mcc-a.in\`, \`mcc-p.in\`).
* **Strain**: ε = (H0 − H)/H, the current-height definition of docs/model.md §14 (b). It is the only
  DEM-internal reading of the paper's 53–71 % that starts from 59 % and stays near D = 1:
  D_nom = 0.59·(1 + ε). H0 is the plate distance when compression starts (the RVE edge); the
  second table gives the engineering strain 1 − H/H0 and the true strain ln(H0/H) at the
  largest compression. 71 % *engineering* strain from 59 % is impossible (it would need
  D_nom = 2.03, docs/model.md §14).
* **Densities**: D_nom = ΣV_p/(Lx·Ly·H) over the particles between the plates; D_corr also
  subtracts every touching pair's lens volume and the sphere caps beyond the plates
  (docs/model.md §14). Flags: **D>1** when D_nom > 1; **lens** when D_nom − D_corr > 0.05.
* **Stresses**: σ_top, σ_bottom = plate force / (Lx·Ly), compression positive; σxx, σyy: the
  Love–Weber sum Σ d⊗F / V over all contacts (\`mcdem run --compaction-csv\`).
* **Time step**: Δt = 1e-9 s while loading, Δt/2 while unloading, for both materials. C is
  Δt/(2/ω_max), ω_max from the current contacts, each at its *unloading* stiffness
  k2*(δ_max) plus the multi-contact pressure stiffness and amplified by 1/(1 − g) (docs/model.md §12,
  \`Simulation::contact_timestep\`). docs/model.md §12 asks for C ≈ 0.1–0.2; §11.2 limits
  ω·Δt = 2C to about 0.28–0.4 on stiff unloading branches at g ≈ 0.2–0.25 (explicit lagged
  stress), hence the halved step while unloading.
* **Quasi-static measures** (maxima over the loading rows with ε ≥ 0.1, and at the largest
  compression): inertial number I = (v/H)·d̄·√(ρ/p) with the plate speed v, the number-mean
  diameter d̄ and the mean pressure p; KE/E_el = kinetic energy over the energy the pair contacts
  would return when unloaded. The speed check below runs the MCC-A calibration case at 75 000,
  150 000 and 300 000 loading steps.

### Packings

| packing | particles | paper | lower cut (µm) | upper cut (µm) | d_min–d_max (µm) | solid fraction | Z |
|---|---|---|---|---|---|---|---|
PAGE
  for f in inputs/packings/*.summary.txt; do
    n=$(basename "$f" .summary.txt)
    val() { sed -n "s/^$1 = //p" "$f"; }
    paper=-
    [ "$n" = mcc-a-0.8 ] && paper=698
    [ "$n" = mcc-p-0.8 ] && paper=1193
    awk -v n="$n" -v N="$(val particles)" -v p="$paper" -v lo="$(val lower_truncation_m)" \
      -v up="$(val upper_truncation_m)" -v dmin="$(val smallest_diameter_m)" \
      -v dmax="$(val largest_diameter_m)" -v phi="$(val solid_fraction)" \
      -v z="$(val mean_coordination)" \
      'BEGIN { printf "| %s | %d | %s | %.2f | %.0f | %.1f–%.1f | %.4f | %.2f |\n", n, N, p, lo * 1e6, up * 1e6, dmin * 1e6, dmax * 1e6, phi, z }'
  done
  cat <<PAGE

The 0.8 mm counts equal the paper's (the lower cut is chosen to give them). MCC-A's 0.6 mm
packing has a smaller upper cut (260 µm instead of 360 µm): the engine needs the periodic box to
exceed 2·(2R_max + skin) (minimum image), which a 0.6 mm box cannot with 0.36 mm particles. It
is therefore a different powder (400 particles instead of the 294 that the other MCC-A
packings' number density gives).

## Runs

Wall times: one thread, on a 2-core machine shared with other jobs (mcdem: the whole deck;
LIGGGHTS: the launcher's wall time and, in brackets, the sum of its "Loop time" lines).
Peak = largest σ_top. Final D_nom and residual ε: at the end of unloading (the first output
with σ_top ≤ 0).

| case | material | edge (mm) | β | target ε | particles | steps | mcdem wall (s) | ns/particle-step | LIGGGHTS wall (s) | peak σ_top (MPa) | final D_nom | residual ε |
|---|---|---|---|---|---|---|---|---|---|---|---|---|
PAGE
  total=0
  for c in "${cases[@]}"; do
    read -r name m e b s n dt kind <<<"$c"
    x=${S[$name]}
    lw=$(get "$x" lig_wall)
    [ "$lw" != - ] && lw="$lw ($(get "$x" lig_loop))"
    echo "| $name | $m | $e | $b | $s | $(get "$x" n) | $(get "$x" steps) | $(get "$x" wall) | $(get "$x" nsps) | $lw | $(get "$x" peak_MPa) | $(get "$x" final_dnom) | $(get "$x" residual) |"
    total=$(awk -v a="$total" -v b="$(get "$x" wall)" 'BEGIN { print a + b }')
  done
  cat <<PAGE

Total mcdem wall time: $(awk -v t="$total" 'BEGIN { printf "%.0f s", t }').

State at the largest compression, and the numerical margins:

| case | ε / eng. / true | D_nom | D_corr | flags | Z | max δ/R | g max / mean | σxx, σyy (MPa) | I (peak / max) | KE/E_el (peak / max) | C load / unload | behind plates |
|---|---|---|---|---|---|---|---|---|---|---|---|---|
PAGE
  for c in "${cases[@]}"; do
    read -r name _ <<<"$c"
    x=${S[$name]}
    flags=$(awk -v d="$(get "$x" dnom_peak)" -v c="$(get "$x" dcorr_peak)" \
      'BEGIN { f = ""; if (d > 1) f = "**D>1**"; if (d - c > 0.05) f = f (f == "" ? "" : " ") "lens"; print (f == "" ? "–" : f) }')
    echo "| $name | $(get "$x" max_strain) / $(get "$x" eng) / $(get "$x" true) | $(get "$x" dnom_peak) | $(get "$x" dcorr_peak) | $flags | $(get "$x" z_peak) | $(get "$x" overlap) | $(get "$x" gmax) / $(get "$x" gmean) | $(get "$x" sxx_peak_MPa), $(get "$x" syy_peak_MPa) | $(get "$x" i_peak) / $(get "$x" i_max) | $(get "$x" ke_peak) / $(get "$x" ke_max) | $(get "$x" c_load) / $(get "$x" c_unload) | $(get "$x" behind) |"
  done

  # ------------------------------------------------------------------ checks
  low=0.02,0.05,0.08,0.1
  a_cal=$(pair a-cal-b0 a-cal-b1.3 $low,0.2,0.3,0.4,0.5,0.57)
  a_high=$(pair a-high-b0 a-high-b1.3 $low,0.2,0.3,0.4,0.5,0.6,0.71)
  p_cal=$(pair p-cal-b0 p-cal-b1.5 $low,0.2,0.3,0.4,0.5,0.53)
  p_high=$(pair p-high-b0 p-high-b1.5 $low,0.2,0.3,0.4,0.5,0.6,0.69)
  cat <<PAGE

## Plots

Stress–strain loops (loading and unloading) of the top plate; β against β = 0 (dashed):

![MCC-A beta](mcc-a-beta.png)
![MCC-P beta](mcc-p-beta.png)

The same on a log scale (the low-strain part of the acceptance check):

![MCC-A beta, log](mcc-a-beta-log.png)
![MCC-P beta, log](mcc-p-beta-log.png)

RVE sizes at the calibration strain (all at 75 000 loading steps, i.e. the same strain rate):

![MCC-A RVE](mcc-a-rve.png)
![MCC-P RVE](mcc-p-rve.png)

Loading speed (quasi-static check), multi-contact gain, densities, lateral stresses:

![speed](speed.png)
![gain](gain.png)
![density](density.png)
![lateral](lateral.png)
PAGE
  if [ -f results/engines.png ]; then
    printf '\nThe two engines on the same decks:\n\n![engines](engines.png)\n'
  fi
  cat <<PAGE

## Acceptance checks (measured)

### β against β = 0

Relative difference (σ_β − σ_0)/σ_0 of the loading branches at the given strains:

| case | ε ≤ 0.1 | ε ≥ 0.2 | max \|Δ\| for ε ≤ 0.1 | min Δ for ε ≥ 0.2 |
|---|---|---|---|---|
| MCC-A 57 % | $(fmt_pairs "$(tr ' ' '\n' <<<"$a_cal" | awk -F: '$1 <= 0.1' | tr '\n' ' ')") | $(fmt_pairs "$(tr ' ' '\n' <<<"$a_cal" | awk -F: '$1 >= 0.2' | tr '\n' ' ')") | $(maxabs "$a_cal" 0 0.1) % | $(minval "$a_cal" 0.2 1) % |
| MCC-A 71 % | $(fmt_pairs "$(tr ' ' '\n' <<<"$a_high" | awk -F: '$1 <= 0.1' | tr '\n' ' ')") | $(fmt_pairs "$(tr ' ' '\n' <<<"$a_high" | awk -F: '$1 >= 0.2' | tr '\n' ' ')") | $(maxabs "$a_high" 0 0.1) % | $(minval "$a_high" 0.2 1) % |
| MCC-P 53 % | $(fmt_pairs "$(tr ' ' '\n' <<<"$p_cal" | awk -F: '$1 <= 0.1' | tr '\n' ' ')") | $(fmt_pairs "$(tr ' ' '\n' <<<"$p_cal" | awk -F: '$1 >= 0.2' | tr '\n' ' ')") | $(maxabs "$p_cal" 0 0.1) % | $(minval "$p_cal" 0.2 1) % |
| MCC-P 69 % | $(fmt_pairs "$(tr ' ' '\n' <<<"$p_high" | awk -F: '$1 <= 0.1' | tr '\n' ' ')") | $(fmt_pairs "$(tr ' ' '\n' <<<"$p_high" | awk -F: '$1 >= 0.2' | tr '\n' ' ')") | $(maxabs "$p_high" 0 0.1) % | $(minval "$p_high" 0.2 1) % |
PAGE
  a14=$r/a-rve-1.4
  cat <<PAGE

### RVE size

Loading-branch σ_top of each edge relative to the 1.4 mm RVE (\`mcdem plot --at\`):

| case | differences at ε = 0.05 … 0.5 | max \|Δ\| for 0.2 ≤ ε ≤ 0.5 | max \|Δσ\| / peak σ of 1.4 mm (loading) | R² loading |
|---|---|---|---|---|
PAGE
  for m in a p; do
    peak=$(get "${S[$m-rve-1.4]}" peak_MPa)
    for e in 1.0 0.8 0.6; do
      d=$(pair $m-rve-1.4 $m-rve-$e 0.05,0.1,0.15,0.2,0.3,0.4,0.5)
      line=$(awk -v e="## $m-rve-1.4 against $m-rve-$e" '$0 == e { f = 1; next } f && /^loading/ { print; exit }' $r/check-rve-r2.txt)
      r2=$(sed -n 's/.*R2 = \([-0-9.]*\).*/\1/p' <<<"$line")
      dmax=$(sed -n 's/.*max |diff| = \([-0-9.e+]*\).*/\1/p' <<<"$line")
      norm=$(awk -v d="$dmax" -v p="$peak" 'BEGIN { printf "%.1f %%", 100 * d / (p * 1e6) }')
      echo "| $m-rve-$e | $(fmt_pairs "$d") | $(maxabs "$d" 0.2 0.5) % | $norm | $r2 |"
    done
  done
  printf '\n`mcdem compare` against the 1.4 mm RVE (R² of paper Eq. 15, RMSE and largest differences in Pa):\n\n```\n'
  grep -E "^##|R2" $r/check-rve-r2.txt
  printf '```\n'
  speed=$(pair a-cal-slow a-cal-b1.3 0.02,0.05,0.1,0.2,0.3,0.4,0.5,0.57)
  speed2=$(pair a-cal-slow a-rve-0.8 0.02,0.05,0.1,0.2,0.3,0.4,0.5,0.57)
  cat <<PAGE

### Quasi-static

MCC-A 0.8 mm, β = 1.3: σ_top relative to the run with 300 000 loading steps:

* 150 000 steps (the study's calibration and high-strain runs): $(fmt_pairs "$speed")
* 75 000 steps (the RVE series): $(fmt_pairs "$speed2")

PAGE
  if [ -f $r/check-engines.txt ]; then
    printf '### Two engines\n\n'
    for f in $r/*.lig.info; do
      [ -f "$f" ] && echo "* $(basename "$f" .lig.info): LIGGGHTS run $(cat "$f")"
    done
    printf '\n```\n'
    grep -E "^##|R2" $r/check-engines.txt
    printf '```\n'
  fi
  if [ -f results/NOTES.md ]; then
    printf '\n'
    cat results/NOTES.md
  fi
} >"$page.partial"
mv "$page.partial" "$page"
rm -f "$r/pair.png"
echo "wrote $page"
