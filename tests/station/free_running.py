"""free_running.py GNCLAB IMAGE_DIR OUT CASE [OTHER_IMAGE_DIR]: gnclab station against a board that flies on its own.

The board is the demo's SITL image under `gnclab firmware bridge` (the simulator flies it in
lockstep, paced to the wall clock; its link to the station looks like a real board's, at the
nano33ble's 115200 baud). Cases:
  tcp        --connect through a proxy that drops the station's first configure_telemetry (it
             must send it again, or no telemetry would ever come), injects random bytes, loses
             every frame for 1.5 s (link lost, then back) and drops the board's first
             acknowledgement of the stop (the station must send it again); Ctrl-C sends the stop. The recording holds what
             the board flew: each of its records equals the bridge's log at that tick; the
             motor commands are 0 in every frame after the acknowledged stop.
  serial     --serial on the bridge's pseudo-terminal; a second station on the same device is
             refused; start from the terminal's scripted tick, Ctrl-C stops.
  reconnect  the bridge killed mid-flight and started again on the same port: the station
             reconnects, records the restarted board into restart-2/log.ulg, and the first
             recording is complete.
  another    the bridge replaced by one flying another scenario's image (OTHER_IMAGE_DIR, the
             faulty-ESC flight's) on the same port: the station stops with one error line naming
             both images, exit 1, its recording complete.
"""
import csv
import json
import os
import random
import re
import signal
import socket
import subprocess
import sys
import threading
import time

gnclab, image, out, case = sys.argv[1:5]
other_image = sys.argv[5] if len(sys.argv) > 5 else None
scenario = "scenarios/demo/hover_waypoints.toml"
os.makedirs(out, exist_ok=True)
procs = []


def fail(message):
    for p in procs:
        if p.poll() is None:
            p.kill()
    sys.exit(f"FAIL ({case}): {message}")


def start(args, name):
    log = open(os.path.join(out, name + ".txt"), "w+")
    p = subprocess.Popen([gnclab] + args, stdout=log, stderr=subprocess.STDOUT, text=True,
                         preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    p.log = log
    procs.append(p)
    return p


def output(p):
    p.log.flush()
    return open(p.log.name).read()


def wait_for(p, pattern, timeout=60):
    deadline = time.time() + timeout
    while time.time() < deadline:
        m = re.search(pattern, output(p))
        if m:
            return m
        if p.poll() is not None:
            break
        time.sleep(0.05)
    fail(f"no '{pattern}' from {p.args[1:3]}:\n{output(p)}")


def bridge(name, where, duration=40, port_flag="--tcp", flies=(scenario, image)):
    p = start(["firmware", "bridge", flies[0], "--image", flies[1], port_flag, where, "--rate", "2", "--baud", "115200",
               "--duration", str(duration), "-o", os.path.join(out, name)], name)
    return p, wait_for(p, r"link at (\S+)").group(1)


def station(name, link_args, *extra):
    return start(["station", *link_args, "-o", os.path.join(out, name), "--start-at-tick", "0", *extra], name)


def finish(p, expect, timeout=60):
    try:
        p.wait(timeout=timeout)
    except subprocess.TimeoutExpired:
        fail(f"{p.args[1:3]} did not end:\n{output(p)}")
    if p.returncode != expect:
        fail(f"{p.args[1:3]} exit code {p.returncode}, expected {expect}:\n{output(p)}")


def csv_rows(path):
    with open(path, newline="") as f:
        return list(csv.reader(f))


def export(log, folder):
    subprocess.run([gnclab, "log", "export", log, "--csv", "-o", folder], check=True, stdout=subprocess.DEVNULL)


def check_recording_is_the_flight(station_log, bridge_dir, stop_tick, every):
    """Each station record equals the bridge's log record of the same tick; the motors are 0 in
    every frame after the stop. The station sent it after the latest frame it had (tick
    stop_tick - 1); the board, flying on, may have been up to a telemetry period further on."""
    export(station_log, os.path.join(out, "st_csv"))
    export(os.path.join(bridge_dir, "log.ulg"), os.path.join(out, "br_csv"))
    stem = os.path.splitext(os.path.basename(station_log))[0]
    total = 0
    for topic in ["estimate", "reference", "command"]:
        sent = csv_rows(os.path.join(out, "st_csv", f"{stem}_{topic}_0.csv"))
        logged = csv_rows(os.path.join(out, "br_csv", f"log_{topic}_0.csv"))
        if sent[0] != logged[0]:
            fail(f"{topic}: columns differ")
        t = sent[0].index("t_s")
        by_time = {r[t]: r for r in logged[1:]}
        for r in sent[1:]:
            if by_time.get(r[t]) != r:
                fail(f"{topic} at t = {r[t]} s: the station recorded {r}, the board flew {by_time.get(r[t])}")
        total += len(sent) - 1
    command = csv_rows(os.path.join(out, "st_csv", f"{stem}_command_0.csv"))
    h = command[0]
    after = [r for r in command[1:] if int(r[h.index("tick")]) >= stop_tick + every]
    if not after or any(float(r[h.index(f"motor{i}_cmd_N")]) != 0 for r in after for i in range(1, 5)):
        fail(f"motor commands not 0 in the {len(after)} frames after the stop (sent before tick {stop_tick})")
    before = [r for r in command[1:] if int(r[h.index("tick")]) < stop_tick]
    if not before or min(float(before[-1][h.index(f"motor{i}_cmd_N")]) for i in range(1, 5)) <= 0:
        fail("the board was not flying before the stop")
    return total, len(after)


# ---- a link that misbehaves: between the station and the bridge ----
def cobs_decode(data):
    out_, i = bytearray(), 0
    while i < len(data):
        code = data[i]
        if code == 0 or i + code > len(data) + (1 if code == 1 else 0):
            return None
        out_ += data[i + 1:i + code]
        i += code
        if code < 255 and i < len(data):
            out_.append(0)
    return bytes(out_)


class FlakyLink:
    def __init__(self, target):
        host, port = target.rsplit(":", 1)
        self.target = (host, int(port))
        self.server = socket.create_server(("127.0.0.1", 0))
        self.port = self.server.getsockname()[1]
        self.first_telemetry = None
        self.dropped_stop_acks = self.dropped_configures = self.lost_frames = self.garbage_bytes = 0
        threading.Thread(target=self.serve, daemon=True).start()

    def serve(self):
        ground, _ = self.server.accept()
        board = socket.create_connection(self.target)
        threading.Thread(target=self.pump_up, args=(ground, board), daemon=True).start()
        pending, rng = b"", random.Random(7)
        garbage_sent = False
        while True:
            data = self.receive(board)
            if not data:
                ground.close()
                return
            pending += data
            *frames, pending = pending.split(b"\0")
            for f in frames:
                raw = cobs_decode(f)
                kind = raw[1] if raw and len(raw) >= 4 else None
                now = time.time()
                if kind == 0x85 and self.first_telemetry is None:
                    self.first_telemetry = now
                since = now - self.first_telemetry if self.first_telemetry else -1
                if since > 1.0 and not garbage_sent:  # noise on the line
                    junk = bytes(rng.randrange(256) for _ in range(400))
                    ground.sendall(junk)
                    self.garbage_bytes, garbage_sent = len(junk), True
                if 3.0 < since < 4.5:  # the radio fades: everything lost
                    self.lost_frames += 1
                    continue
                if kind == 0x87 and raw[2] == 0x02 and not self.dropped_stop_acks:  # the stop's first ack
                    self.dropped_stop_acks += 1
                    continue
                try:
                    ground.sendall(f + b"\0")
                except OSError:  # the station ended
                    return

    @staticmethod
    def receive(sock):
        """What came, b"" when the other side is gone (or this pump's partner closed it)."""
        try:
            return sock.recv(4096)
        except OSError:
            return b""

    def pump_up(self, ground, board):
        pending = b""
        while True:
            data = self.receive(ground)
            if not data:
                board.close()
                return
            pending += data
            *frames, pending = pending.split(b"\0")
            for f in frames:
                raw = cobs_decode(f)
                if raw and len(raw) >= 4 and raw[1] == 0x04 and not self.dropped_configures:  # the first configure
                    self.dropped_configures += 1
                    continue
                board.sendall(f + b"\0")


def board_then_gone(after_s):
    """A bridge on a fixed free port, a station connected to it; the bridge killed after
    `after_s` (the board vanishes mid-flight: its SITL program ends with its link)."""
    s = socket.socket()
    s.bind(("127.0.0.1", 0))
    port = s.getsockname()[1]
    s.close()
    br, _ = bridge("bridge1", f"127.0.0.1:{port}")
    st = station("station", ["--connect", f"127.0.0.1:{port}"])
    wait_for(st, r"on the sitl board over")
    time.sleep(after_s)
    br.kill()
    br.wait()
    return st, port


if case == "tcp":
    br, where = bridge("bridge", "127.0.0.1:0")
    link = FlakyLink(where)
    st = station("station", ["--connect", f"127.0.0.1:{link.port}"], "--lost-after", "10")
    wait_for(st, r"on the sitl board over")
    deadline = time.time() + 30
    while (link.first_telemetry is None or time.time() - link.first_telemetry < 6.5) and time.time() < deadline:
        time.sleep(0.05)
    st.send_signal(signal.SIGINT)
    finish(st, 130)
    finish(br, 3)  # the stop in the air: the vehicle falls, as it would
    events = json.load(open(os.path.join(out, "station", "station.json")))
    stop, lk = events["stop"], events["link"]
    if link.dropped_configures != 1:
        fail("the proxy dropped no configure_telemetry")
    if not stop["acknowledged"] or stop["sends"] < 2 or link.dropped_stop_acks != 1:
        fail(f"the stop was not sent again after its lost ack: {stop}, {link.dropped_stop_acks} acks dropped")
    if lk["losses"] < 1 or lk["rejected"] < 1 or lk["telemetry_missed"] < 10:
        fail(f"the link's faults are not all seen: {lk} ({link.lost_frames} frames lost, "
             f"{link.garbage_bytes} garbage bytes)")
    if "link lost: no frame for 10 telemetry periods" not in output(st) and lk["losses"] < 1:
        fail("no link-lost message")
    records, after = check_recording_is_the_flight(os.path.join(out, "station", "log.ulg"), os.path.join(out, "bridge"),
                                                   stop["sent_before_tick"], lk["telemetry_every_ticks"])
    print(f"tcp: the first configure_telemetry lost and sent again; {records} records equal to the board's flight; link lost {lk['losses']}x ({link.lost_frames} frames "
          f"lost, {lk['telemetry_missed']} telemetry frames missed), {lk['rejected']} frames rejected after "
          f"{link.garbage_bytes} bytes of noise; stop sent {stop['sends']}x (first ack lost), acknowledged; "
          f"motors 0 in all {after} frames after it")
elif case == "serial":
    device = os.path.join(out, "board-tty")
    br, where = bridge("bridge", device, port_flag="--pty")
    st = station("station", ["--serial", device, "--baud", "115200"])
    wait_for(st, r"on the sitl board over the serial")
    second = start(["station", "--serial", device, "-o", os.path.join(out, "second")], "second")
    finish(second, 1)
    refused = output(second).strip()
    if "is in use by another program" not in refused or refused.count("\n"):
        fail(f"the second station's error: {refused}")
    wait_for(st, r"on the sitl board")
    time.sleep(8)  # calibration (5 s at rate 2), start, flight
    st.send_signal(signal.SIGINT)
    finish(st, 130)
    events = json.load(open(os.path.join(out, "station", "station.json")))
    if not events["stop"]["acknowledged"] or events["start_sent_before_tick"] is None:
        fail(f"station.json: {events}")
    br.kill()
    print(f"serial: flew over the pseudo-terminal (started before tick {events['start_sent_before_tick']}, stop "
          f"acknowledged); a second station was refused: {refused}")
elif case == "reconnect":
    st, port = board_then_gone(3)
    time.sleep(1.5)
    br2, _ = bridge("bridge2", f"127.0.0.1:{port}")
    deadline = time.time() + 30
    while not os.path.exists(os.path.join(out, "station", "restart-2", "log.ulg.partial")) and time.time() < deadline:
        time.sleep(0.1)
    time.sleep(2)
    st.send_signal(signal.SIGINT)
    finish(st, 130)
    br2.kill()
    events = json.load(open(os.path.join(out, "station", "station.json")))
    text = output(st)
    if events["link"]["reconnects"] < 1 or "link closed" not in text:
        fail(f"no reconnection: {events['link']}\n{text}")
    for log in ["log.ulg", "restart-2/log.ulg"]:
        info = subprocess.run([gnclab, "log", "info", os.path.join(out, "station", log)], capture_output=True, text=True)
        frames = re.search(r"telemetry/frames = (\d+)", info.stdout)
        if info.returncode or not frames or int(frames.group(1)) < 20:
            fail(f"{log} is not a complete recording:\n{info.stdout}{info.stderr}")
        print(f"reconnect: {log}: {frames.group(1)} frames")
    print(f"reconnect: the station reconnected {events['link']['reconnects']}x to the restarted board")
elif case == "another":
    st, port = board_then_gone(2)
    br2, _ = bridge("bridge2", f"127.0.0.1:{port}", flies=("scenarios/faults/faulty_esc_free_flight.toml", other_image))
    finish(st, 1)
    br2.kill()
    error = [l for l in output(st).splitlines() if l.startswith("gnclab: error:")]
    if len(error) != 1 or "another board answered" not in error[0] or "Faulty ESC" not in error[0]:
        fail(f"the error: {error}")
    info = subprocess.run([gnclab, "log", "info", os.path.join(out, "station", "log.ulg")], capture_output=True, text=True)
    if info.returncode or "telemetry/frames" not in info.stdout:
        fail(f"the recording is not complete:\n{info.stdout}{info.stderr}")
    print(f"another: {error[0]}; the recording before it complete")
else:
    fail("unknown case")
