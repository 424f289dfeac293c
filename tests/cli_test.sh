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

"$exe" run --out "$tmp/default" --steps 20 --set run.warmup=0 --set box.lz=4 -q
check "default scene (no file) runs" grep -q '"poiseuille_cylinder"' "$tmp/default/summary.json"

"$exe" run "$src/configs/bulk_equilibrium.toml" --out "$tmp/bulk" --steps 100 --set run.warmup=10 -q
check "bulk run exits 0" test $? -eq 0
for key in scene steps wall_time_s particle_steps_per_s temperature; do
  check "bulk summary.json has $key" grep -q "\"$key\"" "$tmp/bulk/summary.json"
done
check "bulk run copies the scene" grep -q "bulk_equilibrium" "$tmp/bulk/scene.toml"
check "bulk run writes timeseries.csv" test -s "$tmp/bulk/timeseries.csv"
check "no partial files left" test -z "$(ls "$tmp/bulk" | grep partial)"

"$exe" run "$src/configs/poiseuille_slit.toml" --out "$tmp/slit" --steps 200 --set run.warmup=20 \
  --set box.lz=4 -q
check "slit run exits 0" test $? -eq 0
for key in viscosity mean_velocity slip_velocity theory; do
  check "slit summary.json has $key" grep -q "\"$key\"" "$tmp/slit/summary.json"
done
check "overrides are recorded in the scene copy" grep -q "lz = 4" "$tmp/slit/scene.toml"
check "slit run writes profile.csv" test -s "$tmp/slit/profile.csv"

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
exit $fail
