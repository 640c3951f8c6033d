#!/bin/sh
# The image links exactly the plugin libraries EXPECTED (space-separated names): each one's
# descriptor section gnc_plugins_<library>, in flash (read-only), and no other library's.
# usage: image_plugins.sh ELF EXPECTED
elf=$1 expected=$2
command -v arm-none-eabi-nm > /dev/null ||
  { echo "arm-none-eabi-nm not found: install gcc-arm-none-eabi (third_party/setup.sh)"; exit 1; }
[ -f "$elf" ] || { echo "no image at $elf: build the project with the Arm toolchain installed"; exit 1; }
symbols=$(arm-none-eabi-nm "$elf")
found=$(echo "$symbols" | sed -n 's/.* [RT] __start_gnc_plugins_\([A-Za-z0-9_]*\)$/\1/p' | sort | tr '\n' ' ')
want=$(echo "$expected" | tr ' ' '\n' | sort | tr '\n' ' ')
echo "image: $found"
[ "$found" = "$want" ] || { echo "expected: $want"; echo "$symbols" | grep gnc_plugins; exit 1; }
for library in $expected; do
  echo "$symbols" | grep -q " [RT] gnclab_plugin_entry_$library$" ||
    { echo "no entry gnclab_plugin_entry_$library in flash"; exit 1; }
done
