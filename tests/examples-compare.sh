#!/usr/bin/env bash
# Run LIGGGHTS' example decks (liggghts-doc) in mcdem and in LIGGGHTS 3.8 with the runs cut
# to N steps, and compare what both print and dump (tests/examples_compare.py): the last thermo
# row, the particles and mass inserted, and from the last common custom/vtk snapshot the count,
# mean height, particle volume and mean temperatures. Not part of CI (minutes of CPU); the
# results are in tests/examples.md.
#
#   tests/examples-compare.sh [--out DIR] [NAME:STEPS ...]
#
# Without arguments, every deck of the table below; NAME is a substring of the deck's path
# (as tests/examples.sh --only), STEPS the cut (0: the deck's own lengths).
set -uo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
out=""
if [ "${1:-}" = --out ]; then out="$2"; shift 2; fi
[ -n "$out" ] || { out="$(mktemp -d)"; trap 'rm -rf "$out"' EXIT; }
command -v liggghts >/dev/null || { echo "no liggghts binary (apt-get install liggghts)" >&2; exit 2; }
list=("$@")
if [ ${#list[@]} = 0 ]; then
  list=(cohesion/in.noCohesion:2000 cohesion/in.cohesion:2000 contactModels/in.newModels:2000
        hysteresis/in.noHysteresis:2000 heatTransfer_1:2000 heatTransfer_2:2000
        packing:2000 meshGran:2000 conveyor:2000 chute_wear:2000 mesh_tet:2000
        insert_stream/in.insert_stream:2000 fluidizedBedTempParScale/in.liggghts_init:2000
        movingMeshGran:2000 hydrogel_default:200)
fi
examples="${LIGGGHTS_EXAMPLES:-/usr/share/doc/liggghts/examples/LIGGGHTS/Tutorials_public}"
for item in "${list[@]}"; do
  name="${item%:*}"; steps="${item##*:}"
  [ "$steps" = 0 ] && steps=1000000000
  d="$out/${name//\//_}"
  bash "$here/tests/examples.sh" --liggghts --steps "$steps" --only "$name" --out "$d" --timeout 3000 \
    | grep -v ' decks ran\|^liggghts:'
  deck="$(cd "$examples" && find . -path "*$name*" -name 'in.*' -not -path '*/pascal/*' | head -1)"
  dir="$(dirname "${deck#./}")"; file="$(basename "$deck")"
  python3 "$here/tests/examples_compare.py" "$d/mcdem/$dir" "$d/liggghts/$dir" "$file"
done
