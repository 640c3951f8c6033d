#!/usr/bin/env bash
# browser_check.sh GNCLAB IMAGE_DIR OUT
# gnclab station --sitl on the demo, driven in Debian's headless chromium by puppeteer-core
# (check_station.mjs says what it checks: 403s, the hello's plugins, a live plot, start, a
# read-only second tab, the emergency stop from the keyboard). Then, from the recording: the
# board's motor commands are 0 from the first flight tick after the stop (check_stop.py).
# Screenshot to look at: OUT/station.png (during the flight).
set -euo pipefail
gnclab=$1 image=$2 out=$3
here=$(cd "$(dirname "$0")" && pwd)
fail() { echo "FAIL: $*"; [ -f "$out/station.txt" ] && tail -5 "$out/station.txt"; exit 1; }
[ -x /usr/bin/chromium ] || fail "chromium not found: run third_party/setup.sh"
command -v node >/dev/null || fail "node not found: run third_party/setup.sh"
rm -rf "$out" && mkdir -p "$out"
with_image=()
[ -x "$image/build-sitl/gnclab_firmware" ] && with_image=(--image "$image")
# Twice real time: calibration (5 s) takes 2.5 s of wall time; the page then holds the flight.
"$gnclab" station --sitl scenarios/demo/hover_waypoints.toml "${with_image[@]}" -o "$out/run" --rate 2 \
  --duration 40 --exit-when-done >"$out/station.txt" 2>&1 &
station=$!
# (A script's background job ignores SIGINT: SIGTERM asks the station to stop the same way.)
trap 'kill -TERM $station 2>/dev/null || true' EXIT
url=""
for _ in $(seq 1200); do  # a first image build may take a few minutes
  url=$(grep -o "http://127.0.0.1:[0-9]*/?token=[0-9a-f]*" "$out/station.txt" || true)
  [ -n "$url" ] && break
  kill -0 $station 2>/dev/null || fail "gnclab station exited before printing its URL"
  sleep 0.25
done
[ -n "$url" ] || fail "no URL printed"
node "$here/check_station.mjs" "$url" "$out" || fail "the page (above)"
code=0
wait $station || code=$?
trap - EXIT
# An emergency stop in the air drops the vehicle: the flight ends early (3), or completes on the
# ground when it was low.
[ $code -eq 0 ] || [ $code -eq 3 ] || fail "gnclab station exited with $code"
"$gnclab" log export "$out/run" --csv -o "$out/run/csv" >/dev/null || fail "log export"
python3 "$here/check_stop.py" "$out/run/station.json" "$out/run/csv/log_command_0.csv" "$out/run/csv/log_motors_0.csv" ||
  fail "the stop (above)"
"$gnclab" report "$out/run" >/dev/null || fail "gnclab report of the station's run"
head -c 8 "$out/station.png" | grep -q PNG || fail "no screenshot $out/station.png"
echo "ok: the station's page in headless chromium: 403s, hello, live plot, start, read-only tab, stop; screenshot $out/station.png"
