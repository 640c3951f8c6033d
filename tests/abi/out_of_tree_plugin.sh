#!/usr/bin/env bash
# ABI conformance end to end, as a plugin author lives it: install gnclab, build the example
# plugin out of the tree against the *installed* package only, drop its .so and the manifest
# the build wrote beside it into a fresh folder, find it through GNC_PLUGIN_PATH, select it in a
# scenario and fly it with the installed gnclab.
# usage: out_of_tree_plugin.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$1 src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

cmake --install "$build" --prefix "$work/prefix" >/dev/null
cmake -S "$src/plugin_api/examples/hover_pd" -B "$work/plugin" -G Ninja \
  -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$work/plugin" >/dev/null
mkdir "$work/drop"
# The installed gnclab indexed the build (gnc_add_plugin's post-build step).
cp "$work/plugin/example_hover_pd.so" "$work/plugin/example_hover_pd.manifest.json" "$work/drop/"

export GNC_PLUGIN_PATH="$work/drop"
gnclab="$work/prefix/bin/gnclab"
# (Captured first: `grep -q` closing the pipe early would fail the pipeline under pipefail.)
listing=$("$gnclab" plugins 2>"$work/warnings")
# The installed built-ins were indexed after install rewrote them: nothing is skipped.
[ ! -s "$work/warnings" ] || { echo "warnings from the installed gnclab:"; cat "$work/warnings"; exit 1; }
grep -q "^example.hover_pd " <<<"$listing" || { echo "example.hover_pd not listed"; exit 1; }
grep -q "^gnclab.waypoint " <<<"$listing" || { echo "installed built-ins not listed"; exit 1; }
"$gnclab" run "$src/tests/abi/fly_example.toml" -o "$work/out"
"$gnclab" log export "$work/out" --csv >/dev/null  # log.csv: the flight-tick table

# Flown to the end, and held 1 m up: the last logged height within 5 cm of the set point.
grep -q '"status": "completed"' "$work/out/metrics.json"
python3 - "$work/out/log.csv" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
z = float(rows[-1]["z_m"])
assert abs(z + 1.0) < 0.05, f"final z {z}, expected -1 +- 0.05"
print(f"final height {-z:.4f} m after {rows[-1]['t_s']} s")
PY
