#!/usr/bin/env bash
# free_running_browser.sh GNCLAB IMAGE_DIR OUT
# The station's page for a board that flies on its own: the demo's SITL image behind gnclab
# firmware bridge (TCP, 115200 baud), gnclab station --connect, driven in headless chromium
# (check_free_running.mjs says what it checks). Screenshots: OUT/free_running.png, OUT/link_lost.png.
set -euo pipefail
gnclab=$1 image=$2 out=$3
here=$(cd "$(dirname "$0")" && pwd)
fail() { echo "FAIL: $*"; tail -5 "$out"/*.txt 2>/dev/null; exit 1; }
[ -x /usr/bin/chromium ] || fail "chromium not found: run third_party/setup.sh"
rm -rf "$out" && mkdir -p "$out"
"$gnclab" firmware bridge scenarios/demo/hover_waypoints.toml --image "$image" --tcp 127.0.0.1:0 --rate 2 \
  --baud 115200 --duration 60 -o "$out/bridge" >"$out/bridge.txt" 2>&1 &
bridge=$!
trap 'kill -CONT $bridge 2>/dev/null || true; kill $bridge ${station:-} 2>/dev/null || true' EXIT
where=""
for _ in $(seq 600); do
  where=$(grep -o "link at 127.0.0.1:[0-9]*" "$out/bridge.txt" | cut -d' ' -f3 || true)
  [ -n "$where" ] && break
  sleep 0.1
done
[ -n "$where" ] || fail "the bridge printed no address"
"$gnclab" station --connect "$where" --start-at-tick 0 --lost-after 10 --exit-when-done -o "$out/station" \
  >"$out/station.txt" 2>&1 &
station=$!
url=""
for _ in $(seq 600); do
  url=$(grep -o "http://127.0.0.1:[0-9]*/?token=[0-9a-f]*" "$out/station.txt" || true)
  [ -n "$url" ] && break
  kill -0 $station 2>/dev/null || fail "gnclab station exited before printing its URL"
  sleep 0.1
done
[ -n "$url" ] || fail "no URL printed"
node "$here/check_free_running.mjs" "$url" $bridge "$out" || fail "the page (above)"
wait $station || fail "gnclab station exited with $?"
"$gnclab" report "$out/station" >/dev/null || fail "gnclab report of the station's recording"
grep -q '"losses": [1-9]' "$out/station/station.json" || fail "station.json counts no link loss"
for png in free_running link_lost; do head -c 8 "$out/$png.png" | grep -q PNG || fail "no screenshot $png.png"; done
echo "ok: a free-running board's page: telemetry rate, link lost and back, space stops; report of its recording"
