#!/bin/sh
# station_equals_sitl.sh GNCLAB IMAGE_DIR OUT
# gnclab station with a scripted start and a fast --rate records the flight gnclab firmware sitl
# records: a start sent during calibration (before tick 0, or tick 300 of the demo's 595
# calibration ticks) arms the board, which flies on the first tick after calibration, as under
# firmware sitl: log.ulg byte for byte. A start after calibration (tick 900) is a later
# take-off: the logs agree up to the end of calibration, then differ, the station's first
# flying tick being 900. (IMAGE_DIR: the demo's SITL image, built by the project's
# firmware_test_images target; built here when it is missing.)
set -u
gnclab=$1 image=$2 out=$3
scenario=scenarios/demo/hover_waypoints.toml
fail() { echo "FAIL: $*"; exit 1; }
rm -rf "$out" && mkdir -p "$out"
with_image=""
[ -x "$image/build-sitl/gnclab_firmware" ] && with_image="--image $image"
"$gnclab" firmware sitl $scenario $with_image -o "$out/sitl" --duration 20 >"$out/sitl.txt" 2>&1 ||
  fail "gnclab firmware sitl: $(tail -3 "$out/sitl.txt")"
[ -n "$with_image" ] || with_image="--image $out/sitl/image"
for tick in 0 300 900; do
  "$gnclab" station --sitl $scenario $with_image -o "$out/station_$tick" --duration 20 --start-at-tick $tick \
    --rate 1000 --exit-when-done >"$out/station_$tick.txt" 2>&1 ||
    fail "gnclab station --start-at-tick $tick: $(tail -3 "$out/station_$tick.txt")"
  grep -q "^  http://127.0.0.1:[0-9]*/?token=[0-9a-f]\{32\}$" "$out/station_$tick.txt" ||
    fail "no URL with a token printed: $(head -5 "$out/station_$tick.txt")"
done
cmp "$out/sitl/log.ulg" "$out/station_0/log.ulg" || fail "start before tick 0: log.ulg differs from firmware sitl's"
cmp "$out/sitl/log.ulg" "$out/station_300/log.ulg" || fail "start before tick 300: log.ulg differs from firmware sitl's"
for run in sitl station_900; do "$gnclab" log export "$out/$run" --csv -o "$out/$run/csv" >/dev/null || fail "export $run"; done
# The command topic's columns: timestamp, t_s, tick, ..., mode last but one (padding dropped).
first_flying() {
  awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) { if ($i == "mode") m = i; if ($i == "tick") t = i } next }
           $m == 1 { print $t; exit }' "$1"
}
sitl_first=$(first_flying "$out/sitl/csv/log_command_0.csv")
station_first=$(first_flying "$out/station_900/csv/log_command_0.csv")
[ "$station_first" = 900 ] || fail "start before tick 900: the first flying tick is '$station_first', not 900"
[ -n "$sitl_first" ] && [ "$sitl_first" -lt 900 ] || fail "firmware sitl's first flying tick: '$sitl_first'"
# Up to the end of calibration (the header and ticks 0 .. sitl_first - 1) the two agree.
lines=$((sitl_first + 1))
for topic in command truth estimate; do
  head -n $lines "$out/sitl/csv/log_${topic}_0.csv" >"$out/a.csv"
  head -n $lines "$out/station_900/csv/log_${topic}_0.csv" >"$out/b.csv"
  cmp -s "$out/a.csv" "$out/b.csv" || fail "the $topic topic differs before tick $sitl_first"
done
cmp -s "$out/sitl/csv/log_command_0.csv" "$out/station_900/csv/log_command_0.csv" &&
  fail "a start at tick 900 recorded the same flight as one in calibration"
grep -q '"start_sent_before_tick": 900' "$out/station_900/station.json" || fail "station.json: $(cat "$out/station_900/station.json")"
echo "ok: start before tick 0 and 300: log.ulg equals firmware sitl's byte for byte; before tick 900: the same calibration (ticks 0-$((sitl_first - 1))), then flying from tick 900 instead of $sitl_first"
