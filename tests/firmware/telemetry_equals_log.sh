#!/bin/sh
# The board's telemetry, recorded as a host that does not fly it in lockstep receives it
# (gnclab firmware sitl --telemetry), holds the simulator's topics: every tick's telemetry
# (--telemetry 1) gives estimate, reference, command, flight_mode and the debug topics equal,
# line for line, to the same flight's log.ulg (the last tick's frame, sent after the flight's
# end, excepted); within the nano33ble UART's budget (--telemetry-budget), every N-th tick's,
# none missed.
# usage: telemetry_equals_log.sh GNCLAB SCENARIO OUT
gnclab=$1 scenario=$2 out=$3
set -e
rm -rf "$out/every" "$out/budget"
mkdir -p "$out"
"$gnclab" firmware sitl "$scenario" -o "$out/every" --telemetry 1 > "$out/every.txt"
"$gnclab" firmware sitl "$scenario" -o "$out/budget" --telemetry-budget --image "$out/every/image" > "$out/budget.txt"
cat "$out/every.txt" "$out/budget.txt" | grep "^telemetry:"
for run in every budget; do
  "$gnclab" log export "$out/$run/telemetry.ulg" --csv -o "$out/$run/telemetry" > /dev/null
  "$gnclab" log export "$out/$run" --csv -o "$out/$run/log" > /dev/null
done
python3 - "$out" <<'PY'
import csv, glob, os, sys
out = sys.argv[1]
def rows(path):
    with open(path, newline="") as f:
        return list(csv.reader(f))
topics = sorted(os.path.basename(p)[len("telemetry_"):-len("_0.csv")]
                for p in glob.glob(f"{out}/every/telemetry/telemetry_*_0.csv"))
assert {"estimate", "reference", "command", "flight_mode"} <= set(topics), topics
for topic in topics:
    sent = rows(f"{out}/every/telemetry/telemetry_{topic}_0.csv")
    logged = rows(f"{out}/every/log/log_{topic}_0.csv")
    assert len(logged) - 1 <= len(sent) <= len(logged), (topic, len(sent), len(logged))
    assert sent == logged[:len(sent)], f"{topic}: the telemetry differs from the log"
every = int(open(f"{out}/budget.txt").read().split("telemetry: every ")[1].split()[0])
assert every > 1, every
sent = rows(f"{out}/budget/telemetry/telemetry_estimate_0.csv")
logged = rows(f"{out}/budget/log/log_estimate_0.csv")
command = rows(f"{out}/budget/telemetry/telemetry_command_0.csv")
ticks = [int(r[command[0].index("tick")]) for r in command[1:]]
assert ticks == list(range(every - 1, ticks[-1] + 1, every)), ticks[:5]
assert sent[1:] == [logged[1 + t] for t in ticks], "the budget's telemetry is not every N-th tick of the log"
assert "0 missed, 0 rejected" in open(f"{out}/budget.txt").read()
print(f"telemetry equals the log on {len(topics)} topics at every tick, and every {every} ticks within the budget")
PY
