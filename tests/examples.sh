#!/usr/bin/env bash
# How many of LIGGGHTS' own example decks (Debian package liggghts-doc) run in mcdem, with every
# `run` cut to at most STEPS steps (default 2000) and nothing else changed. Not part of CI (it
# runs 25 decks; minutes of CPU).
#
#   tests/examples.sh [--liggghts] [--steps N] [--out DIR] [--only NAME] [--timeout S]
#
# --liggghts   also runs each cut deck in LIGGGHTS (binary `liggghts`), in its own copy;
# --out DIR    keeps the copies there (DIR/mcdem/NAME, DIR/liggghts/NAME) for comparisons;
# --only NAME  runs only the decks whose path contains NAME.
# The examples are looked for in $LIGGGHTS_EXAMPLES, default the liggghts-doc location.
# Cutting: `run N [upto]` becomes `run min(N, STEPS)` (a following `upto` is dropped, so that
# successive runs stay valid); `run ${v}` goes through an equal-style variable capped the same
# way. The ParScale `pascal/` inputs and in.DEM (included by the ParScale decks) are not decks:
# 25 decks remain.
set -uo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
examples="${LIGGGHTS_EXAMPLES:-/usr/share/doc/liggghts/examples/LIGGGHTS/Tutorials_public}"
steps=2000
out=""
only=""
with_liggghts=0
limit=900
while (($#)); do
  case "$1" in
    --liggghts) with_liggghts=1 ;;
    --steps) steps="$2"; shift ;;
    --out) out="$2"; shift ;;
    --only) only="$2"; shift ;;
    --timeout) limit="$2"; shift ;;
    *) echo "unknown option $1" >&2; exit 2 ;;
  esac
  shift
done
mcdem="${MCDEM:-$here/target/release/mcdem}"
[ -x "$mcdem" ] || { echo "no $mcdem: cargo build --release first" >&2; exit 2; }
[ -d "$examples" ] || { echo "no examples in $examples (apt-get install liggghts-doc)" >&2; exit 2; }
if [ -z "$out" ]; then
  out="$(mktemp -d)"
  trap 'rm -rf "$out"' EXIT
fi

# The deck with its runs cut (stdin → stdout).
cut_runs() {
  awk -v max="$steps" '
    /^[ \t]*run[ \t]/ {
      n = $2; rest = ""
      for (i = 3; i <= NF; i++) if ($i != "upto") rest = rest " " $i
      if (n ~ /^[0-9.eE+]+$/) {
        if (n + 0 > max) n = max
        print "run " n rest
      } else {
        print "variable mcdem_cut equal " n
        print "if \"${mcdem_cut} > " max "\" then \"variable mcdem_cut equal " max "\""
        print "run ${mcdem_cut}" rest
      }
      next
    }
    { print }'
}

decks=()
while IFS= read -r d; do decks+=("$d"); done < <(
  cd "$examples" && find . -name 'in.*' -not -path '*/pascal/*' -not -name in.DEM | sort)

ok=0; lok=0; total=0
declare -A copied
for d in "${decks[@]}"; do
  [ -n "$only" ] && [[ "$d" != *"$only"* ]] && continue
  total=$((total + 1))
  dir="$(dirname "$d")"; file="$(basename "$d")"
  name="${d#./}"; name="${name//\//_}"
  engines=(mcdem)
  ((with_liggghts)) && engines+=(liggghts)
  line=""
  for e in "${engines[@]}"; do
    # The decks of one folder share one copy, run in name order: in.insert_stream writes the
    # restart file in.insert_stream_reset_timestep reads (likewise the ParScale init/run pair).
    w="$out/$e/${dir#./}"
    if [ "${copied[$e/$dir]:-}" != 1 ]; then
      rm -rf "$w"; mkdir -p "$w"
      cp -r "$examples/$dir/." "$w/"
      chmod -R u+w "$w"
      copied[$e/$dir]=1
    fi
    cut_runs < "$examples/$d" > "$w/$file.cut"
    if [ "$e" = mcdem ]; then
      cmd=("$mcdem" run "$file.cut" --progress off -log "log.$file.mcdem")
    else
      cmd=(liggghts -in "$file.cut" -log log.liggghts)
    fi
    (cd "$w" && timeout "$limit" nice -n 10 "${cmd[@]}" >"screen.$file.txt" 2>&1)
    rc=$?
    if [ $rc = 0 ] && ! grep -q '^ERROR' "$w/screen.$file.txt"; then
      [ "$e" = mcdem ] && ok=$((ok + 1)) || lok=$((lok + 1))
      line+=" $e ok |"
    else
      msg="$(grep -m1 -E '^(ERROR|error|Error)|error:' "$w/screen.$file.txt" || tail -n1 "$w/screen.$file.txt")"
      [ $rc = 124 ] && msg="timeout after ${limit}s"
      line+=" $e FAIL: ${msg:0:150} |"
    fi
  done
  echo "$name:$line"
done
echo "mcdem: $ok of $total decks ran to the end (runs cut to <= $steps steps)"
((with_liggghts)) && echo "liggghts: $lok of $total"
exit 0
