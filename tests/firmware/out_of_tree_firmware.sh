#!/usr/bin/env bash
# Any plugin into the firmware, as a plugin author lives it: install gnclab to a temporary
# prefix, then, in a private mount namespace where the source and build trees are covered by
# empty folders, build the pure-C controller example and the C++ (Eigen) estimator example
# against the installed package only, drop their libraries, manifests and firmware archives
# into a folder on GNC_PLUGIN_PATH, and fly one scenario selecting both:
#   - in gnclab run and in SITL: the same log.ulg, byte for byte, and the same topic CSVs;
#   - processor-in-the-loop under QEMU: tracking SITL within 5 cm for 10 s;
#   - the controller's cortex-m4f archive deleted: refused as missing; the estimator's source
#     edited and only its library rebuilt: its archive refused as stale.
# usage: out_of_tree_firmware.sh BUILD_DIR SOURCE_DIR   (as root: unshare -m needs it; exit 77
# where no private mount namespace can be had)
set -euo pipefail
build=$(cd "$1" && pwd -P) src=$(cd "$2" && pwd -P)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/prefix" >/dev/null
# What the test needs from the source tree, copied before it is hidden: the authors' projects
# and the scenario, and the checks the built-in plugins' SITL and PIL tests use.
cp -r "$src/plugin_api/examples/hover_pd_c" "$src/plugin_api/examples/height_ab" "$work/"
cp "$src/tests/firmware/scenarios/out_of_tree.toml" "$src/tests/firmware/sitl_equals_host.sh" \
  "$src/tests/firmware/pil_tracks_sitl.py" "$work/"

cat > "$work/inside.sh" <<'INSIDE'
  gnclab="$PWD/prefix/bin/gnclab"
  for example in hover_pd_c height_ab; do
    cmake -S "$example" -B "build-$example" -G Ninja -DCMAKE_PREFIX_PATH="$PWD/prefix" \
      -DCMAKE_BUILD_TYPE=Release >/dev/null
    cmake --build "build-$example" >/dev/null
  done
  mkdir drop
  cp build-*/example_*.so build-*/example_*.manifest.json build-*/example_*.a drop/
  ls drop
  export GNC_PLUGIN_PATH="$PWD/drop"

  sh sitl_equals_host.sh "$gnclab" out_of_tree.toml out
  grep -q "\"outcome\": \"completed\"" out/sitl/metrics.json
  python3 pil_tracks_sitl.py "$gnclab" out_of_tree.toml out 10 0.05

  refused() {  # refused BOARD PATTERN: firmware build for BOARD fails with PATTERN on stderr
    if "$gnclab" firmware build out_of_tree.toml --board "$1" -o "refused-$1" 2>refused.txt; then
      echo "firmware build --board $1 succeeded; expected: $2"; exit 1
    fi
    grep -q "$2" refused.txt || { echo "expected \"$2\", got:"; cat refused.txt; exit 1; }
    cat refused.txt
  }
  rm drop/example_hover_pd_c.cortex-m4f.a
  refused qemu-an386 "controller .example.hover_pd_c.: its cortex-m4f archive .* is missing"
  echo "// edited after the archives were built" >> height_ab/height_ab.cpp
  cmake --build build-height_ab --target example_height_ab >/dev/null
  cp build-height_ab/example_height_ab.so build-height_ab/example_height_ab.manifest.json drop/
  refused sitl "example.height_ab.: its host-sitl archive .*example_height_ab.host-sitl.a is stale"
INSIDE
bash "$src/tests/firmware/trees_hidden.sh" "$src" "$build" "$work" bash -euo pipefail inside.sh
echo "out-of-tree C and C++ plugins built against the installed prefix flew in gnclab run, SITL and PIL"
