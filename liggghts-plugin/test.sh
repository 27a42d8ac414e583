#!/usr/bin/env bash
# Builds the mcdem LIGGGHTS plugin and runs the decks of tests/liggghts:
#   - serially through the launcher and through LD_PRELOAD into the stock `liggghts`,
#   - on 2 MPI ranks (mpirun --allow-run-as-root -np 2), launcher and LD_PRELOAD,
# then checks that every expected output exists and is non-empty, that the 2-rank outputs
# agree with the serial ones, a few docs/model.md reference values (T8, T9, T11), that `model mcdem`
# in its elastic limit (UnloadingStiffness 1, multicontactPrefactor 0) reproduces `model hertz`,
# and that bad input stops LIGGGHTS with a message naming the culprit.
#
#   liggghts-plugin/test.sh            # outputs in liggghts-plugin/build/test-output
#   MCDEM_TEST_OUT=/tmp/x liggghts-plugin/test.sh
#   MCDEM_STATICLIB=/tmp/stub/libmcdem_stub.a liggghts-plugin/test.sh   # another ABI implementation
#
# Exit status 0 if all checks pass. The numeric comparison against the Rust law itself is
# tests/plugin_*.rs (cargo test), which reads these outputs when MCDEM_PLUGIN_OUTPUT is set.
set -u

here=$(cd "$(dirname "$0")" && pwd)
repo=$(dirname "$here")
decks=$repo/tests/liggghts
out=${MCDEM_TEST_OUT:-$here/build/test-output}
launcher=$here/build/liggghts-mcdem
plugin=$here/build/libmcdem_liggghts.so
mpirun=(mpirun --allow-run-as-root -np 2)

make -C "$here" ${MCDEM_STATICLIB:+MCDEM_STATICLIB=$MCDEM_STATICLIB} || exit 1
rm -rf "$out"
mkdir -p "$out"

failures=0
pass() { printf '  ok    %s\n' "$*"; }
fail() { printf '  FAIL  %s\n' "$*"; failures=$((failures + 1)); }

# run CASE MODE DECK [liggghts -var arguments...]: runs DECK in $out/CASE/MODE
#   MODE: serial | preload | mpi | mpi-preload
run() {
    local case=$1 mode=$2 deck=$3
    shift 3
    local dir=$out/$case/$mode
    mkdir -p "$dir"
    local args=(-in "$decks/$deck.in" -var deckdir "$decks" -log log.liggghts "$@")
    local status
    case $mode in
        serial) (cd "$dir" && "$launcher" "${args[@]}" > screen.txt 2>&1) ;;
        preload) (cd "$dir" && LD_PRELOAD=$plugin liggghts "${args[@]}" > screen.txt 2>&1) ;;
        mpi) (cd "$dir" && "${mpirun[@]}" "$launcher" "${args[@]}" > screen.txt 2>&1) ;;
        mpi-preload) (cd "$dir" && "${mpirun[@]}" -x LD_PRELOAD="$plugin" liggghts "${args[@]}" > screen.txt 2>&1) ;;
    esac
    status=$?
    if [ $status -ne 0 ] || grep -q '^ERROR' "$dir/screen.txt"; then
        fail "$case/$mode: liggghts exited with $status ($(grep -m1 ERROR "$dir/screen.txt"))"
        return 1
    fi
    return 0
}

# exists CASE MODE FILE...: the outputs exist and have data lines
exists() {
    local case=$1 mode=$2
    shift 2
    local f
    for f in "$@"; do
        if [ -s "$out/$case/$mode/$f" ] && [ "$(wc -l < "$out/$case/$mode/$f")" -gt 1 ]; then
            pass "$case/$mode/$f ($(($(wc -l < "$out/$case/$mode/$f") - 1)) rows)"
        else
            fail "$case/$mode/$f missing or empty"
        fi
    done
}

# same A B TOL [LABEL]: two whitespace tables agree column by column, |a-b| <= TOL*max(|a|,|b|,floor)
# (floor = 1e-3 of the column's largest magnitude); prints the largest relative difference
same() {
    local a=$1 b=$2 tol=$3 label=${4:-"$1 vs $2"}
    local result
    result=$(paste -d' ' "$a" "$b" | awk -v tol="$tol" '
        NR == 1 { next }
        {
            n = NF / 2
            if (n != int(n)) { bad = "column count differs"; exit }
            rows++
            for (k = 1; k <= n; k++) {
                x = $k; y = $(k + n)
                ax = x < 0 ? -x : x; ay = y < 0 ? -y : y
                if (ax > big[k]) big[k] = ax
                d = x - y; if (d < 0) d = -d
                diff[NR, k] = d; mag[NR, k] = ax > ay ? ax : ay
            }
        }
        END {
            if (bad != "") { print "ERR " bad; exit }
            worst = 0
            for (r = 2; r <= rows + 1; r++)
                for (k = 1; k <= n; k++) {
                    s = mag[r, k]; f = 1e-3 * big[k]; if (s < f) s = f
                    if (s > 0 && diff[r, k] / s > worst) worst = diff[r, k] / s
                }
            printf "%s %.3g %d\n", (worst <= tol ? "OK" : "ERR"), worst, rows
        }')
    set -- $result
    if [ "$1" = OK ]; then pass "$label: max rel diff $2 over $3 rows (tol $tol)"
    else fail "$label: max rel diff ${2:-?} (tol $tol) ${*:3}"; fi
}

# value FILE STEP COLUMN EXPECTED RTOL LABEL: one table entry against a reference value
value() {
    local file=$1 step=$2 col=$3 expected=$4 rtol=$5 label=$6
    local got
    got=$(awk -v s="$step" -v c="$col" '$1 == s { print $c; exit }' "$file")
    if [ -z "$got" ]; then fail "$label: step $step not in $file"; return; fi
    if awk -v g="$got" -v e="$expected" -v t="$rtol" 'BEGIN { d = g - e; if (d < 0) d = -d; a = e < 0 ? -e : e; exit !(d <= t * a) }'; then
        pass "$label: $got (expected $expected, rtol $rtol)"
    else
        fail "$label: $got, expected $expected (rtol $rtol)"
    fi
}

# ---------------------------------------------------------------------------------------------
echo "== running the decks"
modes=(serial preload mpi mpi-preload)
for mode in "${modes[@]}"; do
    run two_particle "$mode" two_particle_normal -var e 1.0 && exists two_particle "$mode" normal_force.txt
    run sliding "$mode" oblique_sliding && exists sliding "$mode" sliding.txt
    run rolling "$mode" rolling && exists rolling "$mode" rolling.txt
    run wall_plane "$mode" wall_normal -var wall plane && exists wall_plane "$mode" wall_plane.txt
    run wall_mesh "$mode" wall_normal -var wall mesh && exists wall_mesh "$mode" wall_mesh.txt
    run many_particles "$mode" many_particles && exists many_particles "$mode" many_particles.txt many_particles.dump
    run fcc_affine "$mode" fcc_affine && exists fcc_affine "$mode" fcc_affine.txt
done
# references: built-in hertz, and mcdem in its elastic limit
for c in sliding rolling many_particles; do
    deck=$c; [ $c = sliding ] && deck=oblique_sliding
    run $c-hertz serial $deck -var model hertz
    run $c-elastic serial $deck -var k2k1 1 -var beta 0
    run $c-elastic mpi $deck -var k2k1 1 -var beta 0
done
run wall_plane-hertz serial wall_normal -var wall plane -var model hertz
# fix wall/reflect (the launcher's; LD_PRELOAD into the stock liggghts lacks the style)
for mode in serial mpi; do
    run wall_reflect "$mode" wall_reflect && exists wall_reflect "$mode" wall_reflect_1.txt
    run embedded_fine "$mode" embedded_fine && exists embedded_fine "$mode" embedded_fine_1.txt
done
run two_particle-hertz serial two_particle_normal -var model hertz

echo "== 2 MPI ranks and LD_PRELOAD against the serial launcher"
for c in two_particle:normal_force.txt sliding:sliding.txt rolling:rolling.txt wall_plane:wall_plane.txt \
         wall_mesh:wall_mesh.txt fcc_affine:fcc_affine.txt many_particles:many_particles.txt; do
    name=${c%%:*}; file=${c#*:}
    for mode in preload mpi mpi-preload; do
        # many_particles: forces on an atom are summed in a different order on 2 ranks, and the
        # collisions amplify the rounding; built-in hertz differs the same way (checked below)
        tol=1e-9; case $name:$mode in many_particles:mpi*) tol=1e-6 ;; esac
        same "$out/$name/serial/$file" "$out/$name/$mode/$file" $tol "$name $mode = serial"
    done
done
run many_particles-hertz mpi many_particles -var model hertz
same "$out/many_particles-hertz/serial/many_particles.txt" "$out/many_particles-hertz/mpi/many_particles.txt" 1e-6 \
    "(for comparison) many_particles with built-in hertz: mpi = serial"
same "$out/sliding-elastic/serial/sliding.txt" "$out/sliding-elastic/mpi/sliding.txt" 1e-9 "sliding-elastic mpi = serial"
same "$out/wall_reflect/serial/wall_reflect_1.txt" "$out/wall_reflect/mpi/wall_reflect_1.txt" 1e-9 "wall_reflect mpi = serial"
# both fines stay between the plates (columns: step z1 vz1 z2 vz2 ztop ...)
if awk 'NR > 1 && ($2 < 0 || $4 > $6) { bad = 1 } END { exit bad }' "$out/wall_reflect/serial/wall_reflect_1.txt"; then
    pass "wall_reflect: both fines between the plates"
else
    fail "wall_reflect: a fine passed a plate"
fi
same "$out/embedded_fine/serial/embedded_fine_1.txt" "$out/embedded_fine/mpi/embedded_fine_1.txt" 1e-9 "embedded_fine mpi = serial"
# the fine stays above the bottom plate while the large particle swallows it (columns: step
# z_fine z_large ztop ...; overlap R_f + R_b - (z_large - z_fine) beyond 2 R_f at the end)
if awk 'NR > 1 { if ($2 < 0 || $3 > $4) bad = 1; ov = 1.71e-4 - ($3 - $2) } END { exit bad || !(ov > 2.56e-5) }' \
        "$out/embedded_fine/serial/embedded_fine_1.txt"; then
    pass "embedded_fine: the fine stays above the plate, swallowed by the large particle"
else
    fail "embedded_fine: a centre passed a plate, or the fine was not swallowed"
fi

echo "== elastic limit of mcdem = hertz"
same "$out/sliding-hertz/serial/sliding.txt" "$out/sliding-elastic/serial/sliding.txt" 1e-9 "sliding: mcdem(k2/k1 = 1) = hertz"
same "$out/rolling-hertz/serial/rolling.txt" "$out/rolling-elastic/serial/rolling.txt" 1e-9 "rolling: mcdem(k2/k1 = 1) = hertz"
same "$out/many_particles-hertz/serial/many_particles.txt" "$out/many_particles-elastic/serial/many_particles.txt" 1e-6 \
    "many particles: mcdem(k2/k1 = 1, beta = 0) = hertz"
# virgin loading is Hertz whatever k2/k1: the loading segment of the plastic law
head -n 501 "$out/wall_plane-hertz/serial/wall_plane.txt" | cut -d' ' -f1-3 > "$out/wall_plane-hertz/serial/loading.txt"
head -n 501 "$out/wall_plane/serial/wall_plane.txt" | cut -d' ' -f1-3 > "$out/wall_plane/serial/loading.txt"
same "$out/wall_plane-hertz/serial/loading.txt" "$out/wall_plane/serial/loading.txt" 1e-9 "wall, virgin loading: mcdem = hertz"

echo "== docs/model.md reference values"
value "$out/sliding-hertz/serial/sliding.txt" 1000 4 2.473809498e-4 1e-9 "T11 hertz f_y(1000)"
value "$out/sliding-elastic/serial/sliding.txt" 1000 4 2.473809498e-4 1e-9 "T11 mcdem elastic f_y(1000)"
value "$out/sliding-elastic/serial/sliding.txt" 12001 4 2.076103396e-3 1e-9 "T11 mcdem elastic f_y(12001)"
value "$out/sliding-elastic/serial/sliding.txt" 12001 5 2.643524993e-7 1e-9 "T11 mcdem elastic tau_z1(12001)"
value "$out/sliding-elastic/serial/sliding.txt" 12001 6 1.512550531e-7 1e-9 "T11 mcdem elastic tau_z2(12001)"
value "$out/fcc_affine/serial/fcc_affine.txt" 1 4 4.226414e-2 1e-6 "T8 F(0) = F_H"
value "$out/fcc_affine/serial/fcc_affine.txt" 2 4 4.696180e-2 1e-6 "T8 F(1)"
value "$out/fcc_affine/serial/fcc_affine.txt" 4 4 4.754198e-2 1e-6 "T8 F(3)"
value "$out/fcc_affine/serial/fcc_affine.txt" 30 4 4.754924e-2 1e-6 "T8 F_total"
value "$out/fcc_affine/mpi/fcc_affine.txt" 30 2 1.294076e7 1e-6 "T8 T (2 ranks)"
value "$out/two_particle/serial/normal_force.txt" 20000 4 3.780220e-3 1e-6 "T3 F(2 um)"
value "$out/two_particle/serial/normal_force.txt" 50000 4 1.494263e-2 1e-6 "T3 F(5 um)"
value "$out/two_particle/serial/normal_force.txt" 56000 4 -3.204167e-3 1e-6 "T3 F(4.4 um, unloading)"
value "$out/two_particle/serial/normal_force.txt" 58000 4 -5.751962e-3 1e-6 "T3 F(4.2 um, adhesive)"

echo "== bad input stops LIGGGHTS with a message naming it"
bad=$out/bad_input
mkdir -p "$bad"
expect_error() {
    local label=$1 pattern=$2 deck=$3
    (cd "$bad" && "$launcher" -in "$deck" -var deckdir "$decks" -log none > "$label.txt" 2>&1)
    if grep -q "ERROR.*$pattern" "$bad/$label.txt"; then
        pass "$label: $(grep -m1 ERROR "$bad/$label.txt" | cut -c1-150)"
    else
        fail "$label: no ERROR matching '$pattern' (see $bad/$label.txt)"
    fi
}
grep -v 'UnloadingStiffness' "$decks/materials_two_types.in" > "$bad/materials_missing.in"
sed "s|include \${deckdir}/materials_two_types.in|include $bad/materials_missing.in|" "$decks/fcc_affine.in" > "$bad/missing.in"
expect_error missing_property UnloadingStiffness "$bad/missing.in"
sed 's/^variable k2k1  index 120/variable k2k1  index 0.5/' "$decks/materials_two_types.in" > "$bad/materials_bad.in"
sed "s|include \${deckdir}/materials_two_types.in|include $bad/materials_bad.in|" "$decks/fcc_affine.in" > "$bad/bad_value.in"
expect_error bad_value UnloadingStiffness "$bad/bad_value.in"
sed 's/^pair_style gran model ${model} tangential history$/pair_style gran model mcdem tangential history reset sideways/' \
    "$decks/fcc_affine.in" > "$bad/bad_setting.in"
expect_error bad_setting "reset 'sideways'" "$bad/bad_setting.in"
sed 's/^pair_style gran model ${model} tangential history$/pair_style gran model mcdem tangential history cohesion sjkr/' \
    "$decks/fcc_affine.in" > "$bad/bad_combination.in"
expect_error unregistered_combination "Unknown normal model" "$bad/bad_combination.in"
sed 's/^boundary f f f$/boundary f f p/' "$decks/wall_reflect.in" > "$bad/reflect_periodic.in"
expect_error reflect_periodic "face zlo is on a periodic boundary" "$bad/reflect_periodic.in"
sed 's/zhi v_ztop/zhi v_nosuch/' "$decks/wall_reflect.in" > "$bad/reflect_variable.in"
expect_error reflect_variable "no variable 'nosuch'" "$bad/reflect_variable.in"
sed 's/zhi v_ztop/zhi v_ztop average 0/' "$decks/wall_reflect.in" > "$bad/reflect_average.in"
expect_error reflect_average "average '0': expected a number of steps in 1..=1000000" "$bad/reflect_average.in"

echo
if [ $failures -eq 0 ]; then echo "all checks passed (outputs in $out)"; else echo "$failures check(s) FAILED (outputs in $out)"; fi
[ $failures -eq 0 ]
