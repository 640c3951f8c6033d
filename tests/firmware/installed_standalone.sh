#!/usr/bin/env bash
# An installed gnclab builds and flies firmware images on its own: install to a temporary
# prefix, check that no installed file names the source or the build tree, then, in a private
# mount namespace where both trees are covered by empty folders, build a SITL image and fly it,
# and build and fly a qemu-an386 image under QEMU, with the installed gnclab alone.
# usage: installed_standalone.sh BUILD_DIR SOURCE_DIR   (as root: unshare -m needs it; exit 77
# where no private mount namespace can be had)
set -euo pipefail
build=$(cd "$1" && pwd -P) src=$(cd "$2" && pwd -P)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/prefix" >/dev/null

# No installed file names either tree (a path baked in would break once the tree is gone).
if named=$(grep -rlF -e "$src" -e "$build" "$work/prefix"); then
  echo "installed files that name the source or build tree:"; echo "$named"; exit 1
fi
cp "$src/scenarios/demo/hover_waypoints.toml" "$work/demo.toml"

# With the trees hidden (trees_hidden.sh), anything still reaching into them fails.
cat > "$work/inside.sh" <<'INSIDE'
gnclab="$PWD/prefix/bin/gnclab"
GNC_PLUGIN_PATH= "$gnclab" firmware sitl demo.toml --duration 5 -o sitl
grep -q "\"flown_by\": \"sitl\"" sitl/metrics.json
grep -q "\"outcome\": \"completed\"" sitl/metrics.json
GNC_PLUGIN_PATH= "$gnclab" firmware pil demo.toml --duration 2 -o pil
grep -q "\"outcome\": \"completed\"" pil/metrics.json
INSIDE
bash "$src/tests/firmware/trees_hidden.sh" "$src" "$build" "$work" bash -euo pipefail inside.sh
echo "the installed gnclab built and flew SITL and PIL images with the source and build trees hidden"
