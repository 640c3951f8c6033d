#!/usr/bin/env bash
# browser_check.sh GNCLAB OUT_DIR
# Flies the demo and three small compares, writes their reports and an overlay of two run
# folders, and checks them in Debian's headless chromium, driven by puppeteer-core
# (check_report.mjs says what it checks): every chart drawn with data and no clipped tick
# label, nothing on the console, a row per metric, the x-y view north up, east right, equal
# aspect, on a flight that turns right; the Monte Carlo charts' per-seed traces and percentile
# bands, the CDFs, the runs table and its links; long variant names; each variant's own
# reference; the overlay's groups; the faulty-ESC flight's recovery and shutdown shaded; the
# three trajectory projections (x-y from above, x-z and y-z from the side, equal aspect); the
# faulty-ESC flight with the Kalman filters: its fault's window shaded from the scenario's
# start_s, the estimation errors' +-3 sigma band 3 sqrt(var) of the filters' variance signals.
# Screenshots to look at: OUT_DIR/report.png (the demo), OUT_DIR/compare.png (the filter
# compare) and OUT_DIR/estimates.png (the faulty-ESC flight with the filters).
set -euo pipefail
gnclab=$1 out=$2
fail() { echo "FAIL: $*"; exit 1; }
[ -x /usr/bin/chromium ] || fail "chromium not found: run third_party/setup.sh"
command -v node >/dev/null || fail "node not found: run third_party/setup.sh"
rm -rf "$out" && mkdir -p "$out"
"$gnclab" run scenarios/demo/hover_waypoints.toml -o "$out/run" >"$out/run.txt"
"$gnclab" report "$out/run" -o "$out/report.html" >/dev/null
"$gnclab" log export "$out/run" --csv >/dev/null  # log.csv, the flight-tick table the checks read
# A compare over seeds with a diverging variant (exit 3: some runs did not complete).
"$gnclab" compare scenarios/compare/attitude_filter_gains.toml --seeds 3 -o "$out/compare" >"$out/compare.txt" 2>&1 ||
  [ $? -eq 3 ] || fail "the compare failed: $(tail -3 "$out/compare.txt")"
"$gnclab" compare tests/report/scenarios/long_names.toml -o "$out/long" >"$out/long.txt" 2>&1 ||
  fail "the long-names compare failed: $(tail -3 "$out/long.txt")"
"$gnclab" compare tests/report/scenarios/own_references.toml -o "$out/references" >"$out/references.txt" 2>&1 ||
  fail "the references compare failed: $(tail -3 "$out/references.txt")"
# The faulty-ESC flight: recovery past 15 deg, then shutdown past 20 deg (exit 0: the run
# completes its 30 s with the motors off).
"$gnclab" run scenarios/faults/faulty_esc_free_flight.toml -o "$out/faults" >"$out/faults.txt" 2>&1 ||
  [ $? -eq 3 ] || fail "the faulty-ESC flight failed: $(tail -3 "$out/faults.txt")"
"$gnclab" report "$out/faults" >/dev/null || fail "the faulty-ESC flight's report failed"
"$gnclab" log export "$out/faults" --csv >/dev/null
fault_scenario=scenarios/faults/faulty_esc_free_flight_estimates.toml
"$gnclab" run "$fault_scenario" -o "$out/estimates" >"$out/estimates.txt" 2>&1 ||
  [ $? -eq 3 ] || fail "the faulty-ESC flight with the filters failed: $(tail -3 "$out/estimates.txt")"
"$gnclab" report "$out/estimates" >/dev/null || fail "the faulty-ESC flight with the filters: its report failed"
"$gnclab" log export "$out/estimates" --csv >/dev/null
# Two run folders overlaid: seed 1 of two variants above; both folders are named seed_1, so
# each group is named with its parent folder too.
a="$out/compare/omega_c_0.2/seed_1" b="$out/compare/omega_c_0.5/seed_1"
"$gnclab" report "$a" "$b" -o "$out/overlay.html" >/dev/null || fail "the overlay of two run folders failed"

# Chromium may start slowly on a loaded machine: check_report.mjs allows it 5 minutes.
node "$(dirname "$0")/check_report.mjs" \
  run "$out/report.html" "$out/run/log.csv" "$out/run/metrics.json" --screenshot "$out/report.png" \
  monte-carlo "$out/compare/report.html" "$out/compare/runs.csv" --screenshot "$out/compare.png" \
  long-names "$out/long/report.html" cascaded_pid_with_the_thesis_gains_and_a_long_descriptive_name \
    inner_loop_pid_with_the_thesis_gains_and_a_long_descriptive_name \
  references "$out/references/report.html" \
  modes "$out/faults/report.html" "$out/faults/log.csv" \
  faults "$out/estimates/report.html" "$out/estimates/log.csv" "$fault_scenario" \
  sigma "$out/estimates/report.html" "$out/estimates/log.csv" --screenshot "$out/estimates.png" \
  overlay "$out/overlay.html" omega_c_0.2/seed_1 omega_c_0.5/seed_1 || fail "the reports are drawn wrong (above)"
head -c 8 "$out/report.png" | grep -q PNG || fail "no screenshot $out/report.png"
echo "ok: the demo's report, a Monte Carlo compare's, long names, own references and an overlay as drawn; the projections, a fault window and the +-3 sigma bands; screenshots $out/report.png, $out/compare.png, $out/estimates.png"
