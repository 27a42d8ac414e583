#!/usr/bin/env bash
# The compaction study's packings (issue 5): RVE edges 0.6, 0.8, 1.0 and 1.4 mm for MCC-A and
# MCC-P at solid fraction 0.59, written here as NAME.data (LIGGGHTS data file, atom types
# 1 = particles, 2 = plates), NAME-bottom.stl / NAME-top.stl (plates that cover the periodic box
# exactly) and NAME.summary.txt, with NAME = <material>-<edge in mm>.
#
#   inputs/packings/generate.sh [path/to/mcdem]     (from anywhere; default: cargo run --release)
#
# Truncation of the two-piece log-normal PSD (docs/model.md §13.1), one per material:
# * MCC-A: upper cut 0.36 mm, because the engine's periodic box must exceed twice the neighbour
#   cut-off 2*R_max + skin per periodic dimension (minimum image; 0.8 mm > 2*(0.36 + 0.02) mm);
#   the lower cut is the one at which the PSD gives the paper's 698 particles in (0.8 mm)^3
#   (--match-count 698: 19.85 um, inside the 14-22 um of docs/model.md §13.1). The 0.6 mm box cannot
#   hold 0.36 mm particles under that rule (0.6 mm < 2*(0.36 + 0.02) mm): its upper cut is
#   0.26 mm, with the same lower cut. This is the one exception to "same truncation per
#   material", and the reason the 0.6 mm MCC-A RVE is not the same powder.
# * MCC-P: upper cut 0.25 mm (the same rule for the 0.6 mm box; it removes 2.6 % of the volume),
#   lower cut matched to the paper's 1193 particles in (0.8 mm)^3 (about 44 um, above x10 =
#   28.3 um as docs/model.md §13.1 explains).
# The data files' box extends --z-margin beyond the plates (MCC-A 0.2 mm, MCC-P 0.14 mm, a
# little more than the largest radius): a fine squeezed through a plate at high stress stays in
# the box behind it, where the deck's backstop walls at the box faces catch it (a centre that
# crosses a plate plane is pushed on through it, in LIGGGHTS as in mcdem), instead of stopping
# the run; --compaction-csv counts such particles (column behind_plates).
# Seeds are fixed (seed 1 for every packing); the same seed and binary give byte-identical files
# (tests/pack_study.rs checks the 0.8 mm ones against the committed files).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
if [ $# -ge 1 ]; then
  mcdem=("$1")
else
  cargo build --release --quiet --manifest-path "$root/Cargo.toml"
  mcdem=("${CARGO_TARGET_DIR:-$root/target}/release/mcdem")
fi
mat="$root/inputs/materials"
seed=1

pack() { # material edge_mm extra-args...
  local m=$1 e=$2
  shift 2
  "${mcdem[@]}" pack --material "$mat/$m.toml" --edge "${e}e-3" --seed $seed \
    --out-dir "$here" --name "$m-$e" "$@" >/dev/null
  printf '%-10s %s particles, solid fraction %s\n' "$m-$e" \
    "$(sed -n 's/^particles = //p' "$here/$m-$e.summary.txt")" \
    "$(sed -n 's/^solid_fraction = //p' "$here/$m-$e.summary.txt")"
}
lower_of() { sed -n 's/^lower_truncation_m = //p' "$here/$1.summary.txt"; }

# MCC-A
a=(--z-margin 0.2e-3)
pack mcc-a 0.8 "${a[@]}" --upper 0.36e-3 --match-count 698
a_lower=$(lower_of mcc-a-0.8)
for e in 1.0 1.4; do pack mcc-a $e "${a[@]}" --upper 0.36e-3 --lower "$a_lower"; done
pack mcc-a 0.6 "${a[@]}" --upper 0.26e-3 --lower "$a_lower"

# MCC-P
p=(--z-margin 0.14e-3)
pack mcc-p 0.8 "${p[@]}" --upper 0.25e-3 --match-count 1193
p_lower=$(lower_of mcc-p-0.8)
for e in 0.6 1.0 1.4; do pack mcc-p $e "${p[@]}" --upper 0.25e-3 --lower "$p_lower"; done
