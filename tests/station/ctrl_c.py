"""ctrl_c.py GNCLAB IMAGE_DIR OUT: Ctrl-C in gnclab station sends the emergency stop before it exits.

The station flies the demo at --rate 1000 with no scripted start, so after calibration it holds,
waiting for start from a page; then it gets SIGINT, as from Ctrl-C on its terminal (whose SIGINT
also reaches the SITL board: the board must ignore it and live to receive the stop). Passes when
the station exits with 130, its station.json records the stop as sent by Ctrl-C and acknowledged
by the board, the recording is complete (metrics.json, log.ulg with the stop's message) and the
motors never ran.
"""
import json
import os
import signal
import subprocess
import sys

gnclab, image, out = sys.argv[1:4]
args = [gnclab, "station", "--sitl", "scenarios/demo/hover_waypoints.toml", "-o", out, "--rate", "1000",
        "--duration", "20"]
if os.access(os.path.join(image, "build-sitl", "gnclab_firmware"), os.X_OK):
    args += ["--image", image]
# SIGINT at its default in the child, as on a terminal (a test runner may have it ignored).
station = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                           preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
printed = []
for line in station.stdout:
    printed.append(line)
    if "holding for start on the page" in line:
        held_at = int(line.split("(tick ")[1].split(")")[0])
        break
else:
    sys.exit("FAIL: the station ended before holding for start:\n" + "".join(printed))
# The page is up and the flight holds after calibration.
station.send_signal(signal.SIGINT)
rest, _ = station.communicate(timeout=120)
printed.append(rest)
if station.returncode != 130:
    sys.exit(f"FAIL: exit code {station.returncode}, expected 130:\n" + "".join(printed))
events = json.load(open(os.path.join(out, "station.json")))
stop = events["stop"]
if (stop["source"] != "Ctrl-C" or not stop["acknowledged"] or events["start_sent_before_tick"] is not None
        or stop["sent_before_tick"] != held_at):
    sys.exit(f"FAIL: station.json: {events}")
metrics = json.load(open(os.path.join(out, "metrics.json")))
info = subprocess.run([gnclab, "log", "info", out], capture_output=True, text=True, check=True).stdout
if "emergency stop (Ctrl-C) sent before flight tick" not in info:
    sys.exit("FAIL: the stop is not among log.ulg's messages:\n" + info)
subprocess.run([gnclab, "log", "export", out, "--csv", "-o", os.path.join(out, "csv")], check=True,
               capture_output=True)
with open(os.path.join(out, "csv", "log_command_0.csv")) as f:
    header = f.readline().strip().split(",")
    motors = [header.index(f"motor{i}_cmd_N") for i in range(1, 5)]
    spinning = [line for line in f if any(float(line.split(",")[m]) != 0 for m in motors)]
if spinning:
    sys.exit(f"FAIL: motors on in {len(spinning)} ticks: {spinning[0]}")
print(f"ok: held for start at tick {held_at}; Ctrl-C sent the stop before that tick (acknowledged), exit 130; "
      f"the recording complete ({metrics['status']}, {metrics['ticks']} ticks), motors never on")
