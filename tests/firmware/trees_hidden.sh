#!/usr/bin/env bash
# Runs COMMAND... in WORK_DIR with the source and build trees hidden: in a private mount
# namespace where both are covered by empty folders, so anything still reaching into them fails.
# That needs root and a kernel or container that allows it; where it cannot be had, says SKIP
# with the reason and exits 77 (ctest's SKIP_RETURN_CODE), never a silent pass.
# usage: trees_hidden.sh SOURCE_DIR BUILD_DIR WORK_DIR COMMAND...
set -euo pipefail
src=$1 build=$2 work=$3
shift 3
if [ "$(id -u)" != 0 ]; then echo "SKIP: needs root for unshare -m (CI runs as root)"; exit 77; fi
unshare -m sh -c 'mount --make-rprivate / && mount -t tmpfs none /mnt' 2>"$work/unshare.txt" ||
  { echo "SKIP: no private mount namespace here: $(cat "$work/unshare.txt")"; exit 77; }
exec unshare -m bash -euo pipefail -c '
  mount --make-rprivate /
  mount -t tmpfs none "$1"
  [ -d "$2" ] && mount -t tmpfs none "$2" || true
  [ -z "$(ls -A "$1")" ] || { echo "the source tree is still visible"; exit 1; }
  cd "$3"
  shift 3
  exec "$@"
' trees_hidden "$src" "$build" "$work" "$@"
