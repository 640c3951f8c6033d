#!/bin/sh
# The image holds the descriptors of exactly the plugins EXPECTED (space-separated class names),
# each reached through its own symbol: no library's entry or descriptor section is linked, so
# the linker dropped the other plugins of the same libraries.
# usage: image_plugins.sh ELF EXPECTED
elf=$1 expected=$2
command -v arm-none-eabi-nm > /dev/null ||
  { echo "arm-none-eabi-nm not found: install gcc-arm-none-eabi (third_party/setup.sh)"; exit 1; }
[ -f "$elf" ] || { echo "no image at $elf: build the project with the Arm toolchain installed"; exit 1; }
symbols=$(arm-none-eabi-nm "$elf")
found=$(echo "$symbols" | sed -n 's/.* \(_ZL[0-9]*\)\{0,1\}gnc_plugin_descriptor_\([A-Za-z0-9_]*\)$/\2/p' | sort | tr '\n' ' ')
want=$(echo "$expected" | tr ' ' '\n' | sort | tr '\n' ' ')
echo "image: $found"
[ "$found" = "$want" ] || { echo "expected: $want"; exit 1; }
if echo "$symbols" | grep -E "gnc_plugins_|gnclab_plugin_entry_"; then
  echo "a library's entry or descriptor section is linked (above)"; exit 1
fi
