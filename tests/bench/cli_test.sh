#!/bin/sh
# gnclab bench fit on the thesis's bench readings, end to end: the [vehicle.esc] it writes
# holds the thesis's profiles, and a scenario with it appended is valid.
#   cli_test.sh GNCLAB OUT_DIR
set -eu
gnclab=$1 out=$2
rm -rf "$out" && mkdir -p "$out"
"$gnclab" bench fit tests/bench/thesis_bench.csv -o "$out/esc.toml" > "$out/stdout.txt"
grep -q '^\[vehicle.esc\]$' "$out/esc.toml"
# +-1 g of scatter on 26 readings per motor: the slope within 0.5 g per command of the thesis's.
python3 - "$out/esc.toml" <<'PY'
import re, sys
text = open(sys.argv[1]).read()
b = [float(x) for x in re.search(r"grams_per_command = \[(.*)\]", text).group(1).split(",")]
a = [float(x) for x in re.search(r"offset_g = \[(.*)\]", text).group(1).split(",")]
weakest = float(re.search(r"weakest_max_g = ([0-9.]+)", text).group(1))
for got, want in zip(b, [398.55, 396.23, 410.05, 432.18]):
    assert abs(got - want) < 0.5, (b, "grams_per_command")
for got, want in zip(a, [0.4455, -1.6841, -0.7114, 3.1727]):
    assert abs(got - want) < 0.5, (a, "offset_g")
assert abs(weakest - 238.68) < 0.5, weakest
PY
cat scenarios/demo/hover_waypoints.toml "$out/esc.toml" > "$out/with_esc.toml"
"$gnclab" check "$out/with_esc.toml" > /dev/null
echo "bench fit: ok"
