#!/usr/bin/env bash
# Every shipped scenario's log.ulg, read by Foxglove's @foxglove/ulog (foxglove_reads_ulog.mjs):
# each plain scenario flown with `gnclab run`, each compare scenario with `gnclab compare`
# (seed 1, every variant), each log exported with `gnclab log export --csv` for the values.
# Usage: foxglove_reads_every_scenario.sh GNCLAB OUT_DIR NODE_MODULES_PARENT (from the source tree)
set -euo pipefail
gnclab="$1" out="$2" modules="$3"
[ -d "$modules/node_modules/@foxglove/ulog" ] || { echo "no @foxglove/ulog in $modules: run third_party/setup.sh"; exit 1; }
rm -rf "$out" && mkdir -p "$out"
runs=()
for scenario in scenarios/*/*.toml; do
  name="$(basename "$(dirname "$scenario")")_$(basename "$scenario" .toml)"
  if grep -q '^\[\[variant\]\]' "$scenario"; then
    "$gnclab" compare "$scenario" -o "$out/$name" --seed-list 1 -j 2 > /dev/null 2>&1 || true
    for run in "$out/$name"/*/seed_1; do runs+=("$run"); done
  else
    "$gnclab" run "$scenario" -o "$out/$name" > /dev/null || true  # a crash still writes its log
    runs+=("$out/$name")
  fi
done
for run in "${runs[@]}"; do
  [ -f "$run/log.ulg" ] || { echo "FAIL: no $run/log.ulg"; exit 1; }
  "$gnclab" log export "$run" --csv -o "$run/csv" > /dev/null
done
exec node "$(dirname "$0")/foxglove_reads_ulog.mjs" "$modules" "$gnclab" "${runs[@]}"
