#!/usr/bin/env bash
# The README's GNU parallel recipe on one host: the shards flown by parallel, merged, equal to
# the unsharded compare's runs.csv and summary.csv.
# usage: parallel_recipe.sh GNCLAB OUT
set -euo pipefail
gnclab=$1 out=$2
rm -rf "$out"; mkdir -p "$out"
command -v parallel >/dev/null || { echo "FAIL: GNU parallel not found: run third_party/setup.sh"; exit 1; }
scenario=tests/compare/scenarios/identical.toml
"$gnclab" compare "$scenario" -o "$out/full" >/dev/null 2>&1
parallel --will-cite -j2 "\"$gnclab\" compare $scenario --shard {}/2 -o \"$out/shards/{}\" >/dev/null 2>&1" ::: 1 2
"$gnclab" compare merge "$out/merged" "$out/shards/1" "$out/shards/2" >/dev/null 2>&1
cmp "$out/full/runs.csv" "$out/merged/runs.csv"
cmp "$out/full/summary.csv" "$out/merged/summary.csv"
echo "ok: 2 shards flown by GNU parallel merge into the unsharded compare's tables"
