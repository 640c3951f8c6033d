#!/bin/sh
# `firmware sitl --image` flies an image built before (by `firmware build -o DIR`) without
# building: the same log as `gnclab run`, a metrics.json saying the board flew it, and a clear
# refusal for an image baked from another scenario or a folder without an image.
# usage: prebuilt_image.sh GNCLAB SCENARIO OTHER_SCENARIO IMAGE_DIR OUT
gnclab=$1 scenario=$2 other=$3 image=$4 out=$5
set -u
rm -rf "$out"; mkdir -p "$out"
fail() { echo "$1"; exit 1; }
"$gnclab" run "$scenario" -o "$out/host" >/dev/null 2>&1
host=$?
"$gnclab" firmware sitl "$scenario" --image "$image" -o "$out/sitl" >"$out/sitl.txt" 2>&1
sitl=$?
[ "$host" = "$sitl" ] || { cat "$out/sitl.txt"; fail "exit codes differ: run $host, sitl --image $sitl"; }
grep -q "building" "$out/sitl.txt" && fail "--image built an image"
[ ! -e "$out/sitl/image" ] || fail "--image made an image folder"
cmp "$out/host/log.ulg" "$out/sitl/log.ulg" || fail "the prebuilt image's log differs from gnclab run's"
python3 - "$out/host/metrics.json" "$out/sitl/metrics.json" <<'PY' || exit 1
import json, sys
host, sitl = (json.load(open(f)) for f in sys.argv[1:])
assert sitl["flown_by"] == "sitl" and host["flown_by"] == "simulator", (host["flown_by"], sitl["flown_by"])
assert sitl["outcome"] == host["outcome"] and sitl["ticks"] == host["ticks"], (host, sitl)
assert sitl["metrics"] == host["metrics"], "the metrics differ"
print(f"prebuilt image: {sitl['outcome']} after {sitl['ticks']} ticks, metrics equal to gnclab run's")
PY
msg=$("$gnclab" firmware sitl "$other" --image "$image" -o "$out/other" 2>&1)
[ $? = 1 ] || fail "an image of another scenario flew: $msg"
echo "$msg" | grep -q "the board runs image [0-9a-f]* but .* generates" || fail "unclear refusal: $msg"
msg=$("$gnclab" firmware sitl "$scenario" --image "$out/no_image" -o "$out/none" 2>&1)
[ $? = 1 ] || fail "a folder without an image was accepted: $msg"
echo "$msg" | grep -q "no sitl image at .*; build one with \`gnclab firmware build" || fail "unclear error: $msg"
echo ok
