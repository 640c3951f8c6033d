#!/bin/sh
# gnclab report shows the scenario the run recorded beside its outputs, and never a file its
# metrics.json names: a metrics.json pointing at /etc/passwd must not put it in the report.
# usage: scenario_text.sh GNCLAB OUT
gnclab=$1 out=$2
set -eu
rm -rf "$out"; mkdir -p "$out"
fail() { echo "FAIL: $1"; exit 1; }
"$gnclab" run scenarios/verification/motors_1_2.toml -o "$out/run" >/dev/null
cmp scenarios/verification/motors_1_2.toml "$out/run/scenario.toml" || fail "scenario.toml is not the scenario flown"
"$gnclab" report "$out/run" >/dev/null
grep -q "$(grep -m1 '^\[vehicle\]' scenarios/verification/motors_1_2.toml)" "$out/run/report.html" || fail "the report lacks the scenario text"
# The same run, its metrics.json now naming a secret, and no scenario.toml.
sed 's|"scenario": "[^"]*"|"scenario": "/etc/passwd"|' "$out/run/metrics.json" >"$out/m" && mv "$out/m" "$out/run/metrics.json"
rm "$out/run/scenario.toml"
"$gnclab" report "$out/run" >/dev/null
if grep -q "root:" "$out/run/report.html"; then fail "the report embedded the file metrics.json names"; fi
# A compare's run: the compare's copy of the scenario file.
"$gnclab" compare tests/compare/scenarios/identical.toml --seeds 1 -o "$out/compare" >/dev/null 2>&1
cmp tests/compare/scenarios/identical.toml "$out/compare/scenarios/identical.toml" || fail "compare did not copy its scenario"
"$gnclab" report "$out/compare/a/seed_1" -o "$out/a.html" >/dev/null
grep -q "Two variants that differ only in name" "$out/a.html" || fail "a compare run's report lacks its scenario text"
echo ok
