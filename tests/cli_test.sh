#!/usr/bin/env bash
# End-to-end checks of the mpcflow program: help, runs that write a complete run directory,
# and bad input that exits non-zero, names the key, and writes nothing.
set -u
exe=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
check() {  # description, condition...
  local what=$1; shift
  if "$@"; then echo "ok   - $what"; else echo "FAIL - $what"; fail=1; fi
}

"$exe" --help >"$tmp/help" 2>&1
check "--help exits 0 and lists the commands" grep -q "run" "$tmp/help"
check "--help shows mpcflow's help, not Kokkos' option list" bash -c "! grep -q -- --kokkos-threads=INT '$tmp/help'"
"$exe" run --help >"$tmp/runhelp" 2>&1
check "run --help explains --set" grep -q -- "--set" "$tmp/runhelp"

# The default scene (no file): the RBC in the capillary, here with a short relaxation and 10 steps.
"$exe" run --out "$tmp/default" --steps 10 --set run.warmup=0 --set run.sample_every=5 --set run.blocks=2 \
  --set membrane.relax_steps=50 2>"$tmp/default.err"
check "default scene (no file) runs" grep -q '"rbc_capillary_default"' "$tmp/default/summary.json"
check "default scene prints the shape class it found" grep -q "membrane 0: shape class [a-z]" "$tmp/default.err"
check "default scene prints its flow (g = 8 * 150 / (10 * 8^4))" grep -q "flow: solvent.gravity = 0.0292969, .*vm tau/Rcap = 150)" "$tmp/default.err"
check "default scene records the derived gravity" bash -c "grep -q '\"vm_tau_over_Rcap_input\": 150' '$tmp/default/summary.json' && grep -q '# derived by mpcflow: solvent.gravity = 0.029296875' '$tmp/default/scene.toml'"

# The capillary scenes validate with their derived flows (vm tau/Rcap -> g = 8 x kBT / (rho Rcap^4)).
for s in fluid_vesicle_capillary:41:0.00800781 rbc_capillary:52:0.0101563 rbc_slipper:80:0.015625 rbc_parachute:218:0.0425781; do
  IFS=: read -r name x g <<<"$s"
  "$exe" check "$src/configs/$name.toml" >"$tmp/check_$name" 2>&1
  check "$name.toml is valid with gravity $g (vm tau/Rcap = $x)" grep -q "flow: solvent.gravity = $g, .*vm tau/Rcap = $x)" "$tmp/check_$name"
done
check "rbc_parachute.toml warns of its Mach number 0.26" grep -q "warning (mach): Mach number 0.262" "$tmp/check_rbc_parachute"
"$exe" run "$src/configs/rbc_capillary.toml" --set solvent.gravity=0.01 --out "$tmp/bad_both" 2>"$tmp/err_both"
check "gravity and vm_tau_over_rcap together exit 2 naming both" bash -c "test $? -eq 2 && grep -q \"'solvent.gravity' = 0.01 and 'solvent.vm_tau_over_rcap' = 52\" '$tmp/err_both'"
"$exe" check "$src/configs/rbc_capillary.toml" --set wall.type=slit --set wall.width=16 2>"$tmp/err_slit"
check "vm_tau_over_rcap in a slit exits 2 naming the cylinder" bash -c "test $? -eq 2 && grep -q 'vm_tau_over_rcap.*needs wall.type = \"cylinder\"' '$tmp/err_slit'"

"$exe" run "$src/configs/bulk_equilibrium.toml" --out "$tmp/bulk" --steps 100 --set run.warmup=10 -q
check "bulk run exits 0" test $? -eq 0
for key in scene steps wall_time_s particle_steps_per_s temperature; do
  check "bulk summary.json has $key" grep -q "\"$key\"" "$tmp/bulk/summary.json"
done
check "bulk run copies the scene" grep -q "bulk_equilibrium" "$tmp/bulk/scene.toml"
check "bulk run writes timeseries.csv" test -s "$tmp/bulk/timeseries.csv"
check "no partial files left" test -z "$(ls "$tmp/bulk" | grep partial)"

# stderr not a terminal (a batch job's log): progress as whole lines every --progress-every seconds
"$exe" run "$src/configs/bulk_equilibrium.toml" --out "$tmp/bulk_log" --steps 1500 --set run.warmup=10 \
    --progress-every 0.01 2> "$tmp/bulk_log.err"
check "a log gets progress lines with the ETA" grep -Eq '^\[mpcflow\] step [0-9]+/1510 \( *[0-9]+%\) .* steps/s  ETA [0-9]+ s$' "$tmp/bulk_log.err"
check "a log's progress lines are whole lines (no carriage return)" bash -c "! grep -q $'\\r' '$tmp/bulk_log.err'"
"$exe" run "$src/configs/bulk_equilibrium.toml" --out "$tmp/bulk_nolog" --steps 1500 --set run.warmup=10 \
    --progress-every 0 2> "$tmp/bulk_nolog.err"
check "--progress-every 0 prints no progress" bash -c "! grep -q 'ETA' '$tmp/bulk_nolog.err'"

"$exe" run "$src/configs/poiseuille_slit.toml" --out "$tmp/slit" --steps 200 --set run.warmup=20 \
  --set box.lz=4 -q
check "slit run exits 0" test $? -eq 0
for key in viscosity mean_velocity slip_velocity theory; do
  check "slit summary.json has $key" grep -q "\"$key\"" "$tmp/slit/summary.json"
done
check "overrides are recorded in the scene copy" grep -q "lz = 4" "$tmp/slit/scene.toml"
check "slit run writes profile.csv" test -s "$tmp/slit/profile.csv"

check "--help lists the exit statuses" grep -q "5  interrupted" "$tmp/help"

"$exe" run "$src/configs/poiseuille_slit.toml" --out "$tmp/bad1" --set solvent.density=-1 2>"$tmp/err1"
check "negative density exits 2" test $? -eq 2
check "error names key and value" grep -q "solvent.density' = -1" "$tmp/err1"
check "bad scene writes no directory" test ! -e "$tmp/bad1"

printf '[solvent]\ndensty = 10\n' >"$tmp/typo.toml"
"$exe" run "$tmp/typo.toml" --out "$tmp/bad2" 2>"$tmp/err2"
check "unknown key exits 2" test $? -eq 2
check "error names the unknown key" grep -q "solvent.densty" "$tmp/err2"
check "unknown key writes no directory" test ! -e "$tmp/bad2"

printf '[box\nlx = 3\n' >"$tmp/broken.toml"
"$exe" run "$tmp/broken.toml" --out "$tmp/bad3" 2>"$tmp/err3"
check "TOML syntax error exits 2 with the line" grep -q "line" "$tmp/err3"

"$exe" run "$src/configs/poiseuille_cylinder.toml" --out "$tmp/bad4" --set wall.radius=12 2>"$tmp/err4"
check "cylinder wider than box exits 2" test $? -eq 2
check "error says what fits" grep -q "wall.radius' = 12" "$tmp/err4"

"$exe" check "$src/configs/poiseuille_cylinder.toml" >"$tmp/check"
check "check prints the SRD viscosity of the default scene (20.1066)" grep -q "eta = 20.1066" "$tmp/check"
# Standalone membrane scene: summary.json's membrane object, snapshots, bad membrane keys.
"$exe" run "$src/configs/vesicle_relax.toml" --out "$tmp/ves" --steps 100 --set run.warmup=50 \
  --set run.sample_every=10 -q
check "vesicle run exits 0" test $? -eq 0
for key in membrane area volume reduced_volume asphericity bending_energy shape_class; do
  check "vesicle summary.json has $key" grep -q "\"$key\"" "$tmp/ves/summary.json"
done
check "vesicle run writes .vtp snapshots" test -s "$tmp/ves/membrane_000000150.vtp"
check "vesicle run writes membrane_timeseries.csv" test -s "$tmp/ves/membrane_timeseries.csv"
"$exe" run "$src/configs/vesicle_relax.toml" --out "$tmp/bad5" --set membrane.kappa=-3 2>"$tmp/err5"
check "negative kappa exits 2" test $? -eq 2
check "error names membrane.kappa" grep -q "membrane.kappa' = -3" "$tmp/err5"
check "bad membrane scene writes no directory" test ! -e "$tmp/bad5"

# Exit statuses of bad input: 2, a message naming the argument, value and what is allowed.
"$exe" run "$tmp/missing.toml" --out "$tmp/bad6" 2>"$tmp/err6"
check "missing scene file exits 2" test $? -eq 2
check "error names the missing file" grep -q "missing.toml" "$tmp/err6"
"$exe" run --bogus 2>"$tmp/err7"
check "unknown option exits 2" test $? -eq 2
"$exe" run --steps -5 --out "$tmp/bad8" 2>"$tmp/err8"
check "--steps -5 exits 2" test $? -eq 2
check "--steps -5 names run.steps and the range, briefly" bash -c "grep -q \"run.steps' = -5: allowed is an integer in \[1, \" '$tmp/err8' && test \$(wc -c <'$tmp/err8') -lt 200"
"$exe" run --set wall.radius=0.5 --out "$tmp/bad9" 2>"$tmp/err9"
check "wall.radius=0.5 exits 2 (was an uncaught exception, 134)" test $? -eq 2
check "error names wall.radius" grep -q "wall.radius' = 0.5" "$tmp/err9"
check "bad input writes no directory" test ! -e "$tmp/bad9"
"$exe" run "$src/configs/poiseuille_cylinder.toml" --set box.lx=1000 --set box.ly=1000 --set box.lz=2000 --set solvent.density=1 --set wall.type=none --out "$tmp/bad10" 2>"$tmp/err10"
check "a scene larger than the memory exits 2 with the estimate" bash -c "test $? -eq 2 && grep -q 'needs about .* GiB' '$tmp/err10'"

# Run directories: an existing non-empty --out is refused unless --overwrite; a file is refused;
# an unwritable one fails before the first step.
tiny=(--set run.warmup=2 --set run.sample_every=2 --set run.blocks=2 --set box.lx=10 --set box.ly=10
      --set box.lz=4 --set wall.radius=3 --set solvent.density=5)
"$exe" run "$src/configs/poiseuille_cylinder.toml" "${tiny[@]}" --steps 4 --out "$tmp/bulk" -q 2>"$tmp/err11"
check "non-empty --out exits 2" test $? -eq 2
check "non-empty --out message suggests --overwrite" grep -q -- "--overwrite" "$tmp/err11"
check "the earlier run is untouched" grep -q "bulk_equilibrium" "$tmp/bulk/scene.toml"
"$exe" run "$src/configs/poiseuille_cylinder.toml" "${tiny[@]}" --steps 4 --out "$tmp/bulk" --overwrite -q
check "--overwrite replaces it" grep -q "poiseuille_cylinder" "$tmp/bulk/scene.toml"
"$exe" run "$src/configs/poiseuille_cylinder.toml" "${tiny[@]}" --steps 4 --out "$tmp/help" -q 2>/dev/null
check "--out naming a file exits 2" test $? -eq 2
SECONDS=0
"$exe" run "$src/configs/poiseuille_cylinder.toml" --steps 40000 --out /proc/mpcflow-test/run -q 2>"$tmp/err12"
check "uncreatable --out exits 4 before running" bash -c "test $? -eq 4 && test $SECONDS -lt 10"
mkdir "$tmp/ro" && chmod 555 "$tmp/ro"
if [ -w "$tmp/ro" ]; then echo "skip - read-only directory (running as root)"; else
  "$exe" run "$src/configs/poiseuille_cylinder.toml" --steps 40000 --out "$tmp/ro" -q 2>"$tmp/err12"
  check "unwritable --out exits 4 before running" bash -c "test $? -eq 4 && test $SECONDS -lt 10"
fi

# Warnings: printed and in summary.json.
"$exe" run "$src/configs/poiseuille_cylinder.toml" "${tiny[@]}" --set solvent.gravity=1 --steps 4 --out "$tmp/warn" 2>"$tmp/err13"
check "warning printed" grep -q "warning (mach): Mach number" "$tmp/err13"
check "warning in summary.json" grep -q '"id": "mach"' "$tmp/warn/summary.json"

# Checkpoints: SIGINT ends the run with status 5, a checkpoint and the outputs so far; --resume
# ends with the same files as the run never interrupted.
# (8,000 particles; the signal is sent once the first periodic checkpoint exists: 4000 steps,
# ~0.8 s on 2 cores, so that the run is still going when the 0.1 s poll sees the checkpoint)
long=("$src/configs/poiseuille_cylinder.toml" --set box.lz=4 --set run.warmup=50 --set run.sample_every=5
      --set run.checkpoint_every=20 -q)
"$exe" run "${long[@]}" --steps 4000 --out "$tmp/whole"
check "uninterrupted run writes a checkpoint" test -s "$tmp/whole/checkpoint"
"$exe" run "${long[@]}" --steps 4000 --out "$tmp/int" & pid=$!
for i in $(seq 600); do [ -e "$tmp/int/checkpoint" ] && break; sleep 0.1; done
kill -INT $pid; wait $pid; st=$?
check "SIGINT exits 5" test $st -eq 5
check "interrupted run leaves a checkpoint" test -s "$tmp/int/checkpoint"
check "interrupted run writes summary.json, marked incomplete" grep -q '"completed": false' "$tmp/int/summary.json"
cp "$tmp/int/checkpoint" "$tmp/saved_checkpoint"
"$exe" run --resume "$tmp/int" -q
check "--resume exits 0" test $? -eq 0
for f in timeseries.csv profile.csv checkpoint; do
  check "resumed $f is byte-identical" cmp -s "$tmp/whole/$f" "$tmp/int/$f"
done
same_summary() {  # identical but for the timing keys
  python3 - "$1" "$2" <<'PY'
import json, sys
a, b = (json.load(open(f)) for f in sys.argv[1:])
for j in (a, b):
    for k in ("wall_time_s", "particle_steps_per_s", "stage_time_s"):
        j.pop(k)
sys.exit(a != b)
PY
}
check "resumed summary.json is identical but for timing" same_summary "$tmp/whole/summary.json" "$tmp/int/summary.json"
"$exe" run --resume "$tmp/int" --set solvent.gravity=1 2>"$tmp/err14"
check "--resume with --set exits 2" test $? -eq 2
head -c 1000 "$tmp/saved_checkpoint" >"$tmp/int/checkpoint"; rm -f "$tmp/int/checkpoint.prev"
"$exe" run --resume "$tmp/int" 2>"$tmp/err15"
check "truncated checkpoint exits 2 with a message" bash -c "test $? -eq 2 && grep -q truncated '$tmp/err15'"
cp "$tmp/saved_checkpoint" "$tmp/int/checkpoint"
printf '\x01' | dd of="$tmp/int/checkpoint" bs=1 seek=5000 conv=notrunc status=none
"$exe" run --resume "$tmp/int" 2>"$tmp/err16"
check "bit-flipped checkpoint exits 2 with a message" bash -c "test $? -eq 2 && grep -q checksum '$tmp/err16'"

# An instability keeps the last good checkpoint; resuming from it meets the same instability.
"$exe" run "$src/configs/vesicle_relax.toml" --set membrane.volume=100 --set membrane.volume_ramp_steps=20 \
  --set run.warmup=0 --set run.checkpoint_every=5 --steps 200 --out "$tmp/unstable" -q 2>"$tmp/err18"
check "membrane crushed by its volume ramp exits 3" test $? -eq 3
check "the message points at the last good checkpoint" grep -q "the last good state, step [0-9]*, is in .*checkpoint" "$tmp/err18"
"$exe" run --resume "$tmp/unstable" -q 2>"$tmp/err19"
check "resuming it meets the same instability" bash -c "test $? -eq 3 && diff <(grep unstable '$tmp/err18') <(grep unstable '$tmp/err19')"

# --from: a new run from another's final state with a changed flow; size changes refused.
"$exe" run "${long[@]}" --from "$tmp/whole" --set solvent.gravity=0.002 --set run.warmup=0 --steps 20 --out "$tmp/up"
check "--from with a changed gravity exits 0" test $? -eq 0
check "--from continues the step count" grep -q '^4050,' "$tmp/up/timeseries.csv"
"$exe" run "${long[@]}" --from "$tmp/whole" --set box.lz=40 --out "$tmp/up2" 2>"$tmp/err17"
check "--from with a changed box exits 2 naming the key" bash -c "test $? -eq 2 && grep -q \"box.lz' = 40\" '$tmp/err17'"
exit $fail
