#!/usr/bin/env bash
# The ABI's compatibility promise, as a plugin author meets it: one C source (the pure-C example,
# plugin_api/examples/hover_pd_c) built out of the tree against the installed package, once
# with the 1.0 header as it was published (tests/abi/plugin_api_1_0) and once with the current
# 1.1 header, each flown by the installed 1.1 host, in the simulator and in a SITL image. Both
# load, both fly the same flight to the bit (and SITL the simulator's, byte for byte); the 1.1
# build sees the host's minor, the 1.0 build behaves as 1.0.
# usage: abi_conformance.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$1 src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

cmake --install "$build" --prefix "$work/prefix" >/dev/null
gnclab="$work/prefix/bin/gnclab"
for minor in 1.0 1.1; do
  flags=""
  # -I is searched before the package's include folder: the published 1.0 header wins.
  [ "$minor" = 1.0 ] && flags="-I$src/tests/abi/plugin_api_1_0"
  cmake -S "$src/plugin_api/examples/hover_pd_c" -B "$work/build-$minor" -G Ninja \
    -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_BUILD_TYPE=Release -DCMAKE_C_FLAGS="$flags" >/dev/null
  cmake --build "$work/build-$minor" >/dev/null
  mkdir "$work/drop-$minor"
  cp "$work/build-$minor"/example_hover_pd_c.{so,manifest.json,host-sitl.a} "$work/drop-$minor/"
  GNC_PLUGIN_PATH="$work/drop-$minor" "$gnclab" plugins --json >"$work/plugins-$minor.json"
  GNC_PLUGIN_PATH="$work/drop-$minor" "$gnclab" run "$src/tests/abi/fly_example_c.toml" \
    -o "$work/out-$minor" >/dev/null
  "$gnclab" log export "$work/out-$minor" --csv >/dev/null  # log.csv: the flight-tick table
  # The same build in a SITL image (its host-sitl archive): the board's registry takes the 1.0
  # plugin as the host does, and the flight is the simulator's, byte for byte.
  GNC_PLUGIN_PATH="$work/drop-$minor" "$gnclab" firmware sitl "$src/tests/abi/fly_example_c.toml" \
    -o "$work/sitl-$minor" >/dev/null
  cmp "$work/out-$minor/log.ulg" "$work/sitl-$minor/log.ulg" ||
    { echo "the $minor build flies differently in SITL than in gnclab run"; exit 1; }
done

python3 - "$work" <<'PY'
import csv, json, sys
work = sys.argv[1]
for minor in ("1.0", "1.1"):
    plugins = json.load(open(f"{work}/plugins-{minor}.json"))["plugins"]
    abi = [p["abi"] for p in plugins if p["id"] == "example.hover_pd_c"]
    assert abi == [minor], f"the {minor} build is listed with ABI {abi}"
logs = {m: list(csv.DictReader(open(f"{work}/out-{m}/log.csv"))) for m in ("1.0", "1.1")}
assert len(logs["1.0"]) == len(logs["1.1"]) > 1000, {m: len(r) for m, r in logs.items()}
signal = "controller.host_abi_minor"
for a, b in zip(logs["1.0"], logs["1.1"]):
    assert a[signal] == "0" and b[signal] == "1", (a[signal], b[signal])
    del a[signal], b[signal]
    assert a == b, f"the flights differ at t = {a['t_s']}"
z = float(logs["1.1"][-1]["z_m"])
assert abs(z + 1.0) < 0.05, f"final z {z}, expected -1 +- 0.05"
print(f"ABI 1.0 and 1.1 builds of one C source flew identical flights ({len(logs['1.1'])} rows, "
      f"final height {-z:.4f} m), in gnclab run and in SITL; host_abi_minor 0 and 1")
PY
