#!/usr/bin/env bash
# browser_check.sh GNCLAB OUT_DIR
# Flies the demo, writes its report, opens the report in headless Chromium and checks what a
# person would see: every chart drawn (page.js marks <body data-charts-rendered="N">), a row
# for every metric, nothing on the console (an uncaught error or console.error shows there),
# the charts' axes and the x-y view (check_charts.py), and a screenshot, OUT_DIR/report.png,
# to look at.
set -euo pipefail
gnclab=$1 out=$2
chromium=$(command -v chromium) || { echo "FAIL: chromium not found: run third_party/setup.sh"; exit 1; }
rm -rf "$out" && mkdir -p "$out"
"$gnclab" run scenarios/demo/hover_waypoints.toml -o "$out/run" >"$out/run.txt"
"$gnclab" report "$out/run" -o "$out/report.html"
"$gnclab" log export "$out/run" --csv >/dev/null  # log.csv, the flight-tick table, for check_charts.py

# The flags known to work as root on a machine without network or D-Bus, and a new profile
# for every start.
browser() {  # browser URL CHROMIUM_ARGS...
  local url=$1
  shift
  timeout 300 "$chromium" --headless --no-sandbox --disable-gpu --disable-quic --no-first-run \
    --disable-background-networking --disable-component-update --disable-sync \
    --user-data-dir="$(mktemp -d "$out/profile.XXXX")" --enable-logging=stderr --v=0 \
    "$@" "$url"
}
browser "file://$out/report.html" --dump-dom >"$out/dom.html" 2>"$out/console.log"
browser "file://$out/report.html" --hide-scrollbars --window-size=1400,2400 --screenshot="$out/report.png" >/dev/null 2>"$out/screenshot.log"

fail() { echo "FAIL: $*"; exit 1; }
charts=$(grep -c '<div class="chart' "$out/report.html")
[ "$charts" -ge 20 ] || fail "only $charts chart elements in the report"
grep -q "data-charts-rendered=\"$charts\"" "$out/dom.html" ||
  fail "page.js did not draw all $charts charts: $(grep -o '<body[^>]*>' "$out/dom.html")"
for id in position_x position_y position_height trajectory_xy velocity_vx velocity_vy velocity_climb \
          attitude_roll attitude_pitch attitude_yaw rate_p rate_q rate_r control_thrust \
          control_tau_psi motor_1 motor_4 debug_guidance_waypoint_index; do
  grep -qE "id=\"chart-$id\"[^>]*><div class=\"uplot" "$out/dom.html" || fail "chart $id not drawn"
done
if grep -E ':CONSOLE|Uncaught' "$out/console.log"; then fail "the page wrote to the console (above)"; fi
metrics=$(python3 -c 'import json, sys; print(" ".join(json.load(open(sys.argv[1]))["metrics"]))' "$out/run/metrics.json")
[ -n "$metrics" ] || fail "no metrics in $out/run/metrics.json"
for m in $metrics; do
  grep -q "<tr data-metric=\"$m\">" "$out/dom.html" || fail "no table row for metric $m"
done
head -c 8 "$out/report.png" | grep -q PNG || fail "no screenshot: $(tail -3 "$out/screenshot.log")"
# What the canvas shows, from the data-* attributes page.js records: no tick label wider than
# its axis leaves room for, data on every chart, and the x-y view seen from above with z down:
# north up, east right, a metre as long across as up, and the demo's square (north, then east)
# drawn turning right where the log says the vehicle was.
python3 "$(dirname "$0")/check_charts.py" "$out/dom.html" "$out/run/log.csv" || fail "the charts are drawn wrong (above)"

# A Monte Carlo compare with a diverging variant: the same axis checks, and every time chart
# holds the per-seed traces and the percentile bands.
"$gnclab" compare scenarios/compare/attitude_filter_gains.toml --seeds 3 -o "$out/compare" >"$out/compare.txt" 2>&1 ||
  [ $? -eq 3 ] || fail "the compare failed: $(tail -3 "$out/compare.txt")"
browser "file://$out/compare/report.html" --dump-dom >"$out/compare_dom.html" 2>"$out/compare_console.log"
python3 "$(dirname "$0")/check_charts.py" "$out/compare_dom.html" --monte-carlo || fail "the compare's charts are drawn wrong (above)"
if grep -E ':CONSOLE|Uncaught' "$out/compare_console.log"; then fail "the compare's page wrote to the console (above)"; fi
# Long variant names: V1, V2 on the charts and the full names once, in the legend table.
"$gnclab" compare tests/report/scenarios/long_names.toml -o "$out/long" >"$out/long.txt" 2>&1 ||
  fail "the long-names compare failed: $(tail -3 "$out/long.txt")"
browser "file://$out/long/report.html" --dump-dom >"$out/long_dom.html" 2>/dev/null
grep -q '<table class="legend" id="variant-legend">' "$out/long_dom.html" || fail "no variant legend table for long names"
for name in cascaded_pid_with_the_thesis_gains_and_a_long_descriptive_name inner_loop_pid_with_the_thesis_gains_and_a_long_descriptive_name; do
  [ "$(grep -o "<td>$name</td>" "$out/long_dom.html" | wc -l)" -eq 1 ] || fail "the legend table does not name $name once"
done
grep -q 'u-label">V2 truth<' "$out/long_dom.html" ||
  fail "the charts' legends do not use the short labels"

echo "ok: $charts charts drawn, $(wc -w <<<"$metrics") metric rows, no console output, axes and x-y view as drawn; the compare's Monte Carlo charts too; screenshot $out/report.png"
