#!/usr/bin/python3
"""ASTERIX over DDS and UDP, loopback only.

--part replay: `ssrbias-replay --asterix REC --dds` into a fresh ssrbiasd
    gives the offline `--asterix REC` run's estimates, corrected plots and
    summary to 1e-9 (as dds_loopback_test.py does for --plots).
--part bridge: the paper scenario's recording (ssrbias-sim --asterix) sent as
    UDP datagrams to 127.0.0.1, one data block each, through
    ssrbias-asterix-bridge into ssrbiasd, with malformed datagrams and an A/B
    duplicate mixed in:
      - the bridge counts the malformed datagrams and the duplicate, and
        publishes every plot and track of the recording: one PlotBatch per
        data block and radar (the default), or one Plot sample each with
        --batch 0;
      - a simulated (I048/020 SIM) and a test-target (TST) report, and a
        CAT048 record without position, are not published to the daemon but
        reach the corrected output unchanged (the in-line guarantee: the
        tracker still sees every record, as offline --asterix-out copies them);
      - the corrected CAT048 it sends back over UDP decode, one per plot, and
        are the offline `--asterix-out` records (byte for byte as a rule; a
        live daemon processes in arrival order, so under load a plot may
        overtake a track and the position moves by a fraction of σ: within
        σ/4 of the estimate always);
      - its CAT063 are the offline run's for every block the live daemon fired
        (all but the last, which offline fires at the end of the file), same
        rule;
      - the daemon's current BiasEstimate (a late subscriber) equals the
        offline estimate of that block within σ/4.
DDS: config/dds_profiles_loopback.xml (SHM + UDPv4 on 127.0.0.1), a random
domain in [100, 230]; UDP: 127.0.0.1 only.
"""
import argparse
import csv
import json
import os
import random
import shutil
import signal
import socket
import subprocess
import sys
import threading
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(HERE, "..", "integration"))
import dds_loopback_test as dl  # noqa: E402
import asterix_py as ax  # noqa: E402
from dds_loopback_test import log, fail, run, Daemon, write_config, compare_csv, compare_json, close  # noqa: E402


def free_udp_port():
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    s.bind(("127.0.0.1", 0))
    port = s.getsockname()[1]
    s.close()
    return port


class Collector:
    """Datagrams arriving on a 127.0.0.1 port, on a thread."""

    def __init__(self):
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 4 << 20)
        self.sock.bind(("127.0.0.1", 0))
        self.sock.settimeout(0.1)
        self.port = self.sock.getsockname()[1]
        self.datagrams = []
        self.stop = False
        self.thread = threading.Thread(target=self.loop, daemon=True)
        self.thread.start()

    def loop(self):
        while not self.stop:
            try:
                self.datagrams.append(self.sock.recv(65536))
            except socket.timeout:
                pass

    def records(self, cat, uap):
        return [r for d in list(self.datagrams) for c, p in ax.blocks(d) if c == cat for r in ax.records(p, uap)]

    def close(self):
        self.stop = True
        self.thread.join()
        self.sock.close()


def bridge_line(text):
    for line in text.splitlines():
        if line.startswith("asterix-bridge:"):
            f = line.split()[1:]
            return {f[i]: int(f[i + 1]) for i in range(0, len(f) - 1, 2)}
    fail("no asterix-bridge line in:\n" + text)


def start_bridge(cmd, env, logpath, wait=True):
    """The bridge running (its log line seen when `wait`); (process, log file)."""
    blog = open(logpath, "w")
    log("$ " + " ".join(cmd) + " &")
    bridge = subprocess.Popen(cmd, env=env, stdout=subprocess.PIPE, stderr=blog, text=True)
    dl.PROCS.append(bridge)
    deadline = time.time() + 30
    while wait and "ssrbias-asterix-bridge running" not in open(logpath).read():
        if bridge.poll() is not None or time.time() > deadline:
            fail("the bridge did not start:\n" + open(logpath).read())
        time.sleep(0.05)
    return bridge, blog


def stop_bridge(bridge, blog, logpath):
    """SIGTERM, exit 0 checked; its stdout (the counters line)."""
    bridge.send_signal(signal.SIGTERM)
    out, _ = bridge.communicate(timeout=20)
    blog.close()
    if bridge.returncode != 0:
        fail("bridge exit %d:\n%s" % (bridge.returncode, open(logpath).read()))
    return out


def part_replay(a, env, cfg, rec, w):
    d = Daemon(a.daemon, cfg, env, os.path.join(w, "daemon_replay.log"))
    p = run([a.replay, "--config", cfg, "--asterix", rec, "--summary", os.path.join(w, "dds_summary.json"),
             "--estimates", os.path.join(w, "dds_estimates.csv"), "--corrected", os.path.join(w, "dds_corrected.csv"),
             "--dds", "--speed", "0"], env, timeout=120)
    line = dl.replay_line(p.stdout)
    if line["complete"] != "1":
        fail("replay --asterix --dds incomplete: %s" % line)
    compare_csv("estimates (--asterix --dds)", os.path.join(w, "offline_estimates.csv"),
                os.path.join(w, "dds_estimates.csv"), key_columns={"block", "radar", "status"})
    compare_csv("corrected (--asterix --dds)", os.path.join(w, "offline_corrected.csv"),
                os.path.join(w, "dds_corrected.csv"))
    compare_json("summary (--asterix --dds)", json.load(open(os.path.join(w, "offline_summary.json"))),
                 json.load(open(os.path.join(w, "dds_summary.json"))))
    log("replay --asterix --dds: %s plots and %s tracks published; outputs equal the offline run's"
        % (line["plots_published"], line["tracks_published"]))
    d.stop()


MALFORMED = [
    b"",                                       # empty datagram
    b"\x30\x00",                               # shorter than a block header
    b"\x30\x00\x40\x80\x19",                   # LEN 64 past the end of the datagram
    b"\x30\x00\x05\xff\xff",                   # FSPEC runs past the block
    b"\x30\x00\x08\x10\x01\x02",               # I048/040 cut short (LEN 8 > 6 bytes)
    b"\x30\x00\x03",                           # a block with no record
    bytes([0x30, 0x00, 0x04, 0x01]),           # FX set, FSPEC cut
]


def encode048(items):
    """A CAT048 record from {frn: item bytes} (FSPEC rebuilt)."""
    last = max(items)
    octets = [0] * ((last + 6) // 7)
    for f in items:
        octets[(f - 1) // 7] |= 0x80 >> ((f - 1) % 7)
    for k in range(len(octets) - 1):
        octets[k] |= 1
    return bytes(octets) + b"".join(items[f] for f in sorted(items))


def block048(record):
    return bytes([48]) + (3 + len(record)).to_bytes(2, "big") + record


def unusable_records(in048):
    """Three records the daemon must not see but the tracker must: copies of
    a plot of the recording marked SIM, marked TST, and without I048/040."""
    _, items = in048[len(in048) // 3]
    out = []
    sim = dict(items)
    sim[3] = bytes([items[3][0] | 0x10]) + items[3][1:]  # I048/020 bit 5: SIM
    out.append(encode048(sim))
    tst = dict(items)
    first = items[3][0] | 0x01  # FX: a first extension with TST (bit 8)
    ext = bytes([items[3][1] | 0x80]) + items[3][2:] if items[3][0] & 1 else bytes([0x80])
    tst[3] = bytes([first]) + ext
    out.append(encode048(tst))
    nopos = {f: v for f, v in items.items() if f != 4}
    out.append(encode048(nopos))
    for r in out:  # the test helper reads them back as built
        if ax.records(r, ax.CAT048)[0][0] != r:
            fail("test set-up: crafted record does not read back")
    return out


def part_bridge(a, env, cfg, rec, w):
    data = open(rec, "rb").read()
    blocks = []
    i = 0
    while i < len(data):
        n = int.from_bytes(data[i + 1:i + 3], "big")
        blocks.append(data[i:i + n])
        i += n
    off_out = open(os.path.join(w, "offline_out.ast"), "rb").read()
    off048 = ax.all_records(off_out, 48, ax.CAT048)
    off063 = ax.all_records(off_out, 63, ax.CAT063)
    in048 = ax.all_records(data, 48, ax.CAT048)
    unusable = unusable_records(in048)

    d = Daemon(a.daemon, cfg, env, os.path.join(w, "daemon_bridge.log"))
    corrected, status = Collector(), Collector()
    # Two endpoints: the first radar's plots on one port, the rest (the other
    # radar, the tracks) on another — per-radar ports and a shared one at once.
    port, port2 = free_udp_port(), free_udp_port()
    first_source = next(tuple(ax.records(b[3:], ax.CAT048)[0][1][1]) for b in blocks if b[0] == 48)
    cmd = [a.bridge, "--config", cfg, "--listen", "127.0.0.1:%d" % port, "--listen", "127.0.0.1:%d" % port2,
           "--send-corrected", "127.0.0.1:%d" % corrected.port, "--send-status", "127.0.0.1:%d" % status.port,
           "--source", "7/9", "--wait-for-daemon", "15", "--stats-period", "0", "--batch", str(a.batch)]
    bridge, blog = start_bridge(cmd, env, os.path.join(w, "bridge.log"))

    tx = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    sent = malformed = 0
    duplicate_records = 0
    rng = random.Random(11)
    spots = sorted(rng.sample(range(5, len(blocks) - 5), len(MALFORMED)))
    dup_at = len(blocks) // 2
    t0 = time.time()
    on_first = 0
    for k, b in enumerate(blocks):
        mine = b[0] == 48 and tuple(ax.records(b[3:], ax.CAT048)[0][1][1]) == first_source
        to = ("127.0.0.1", port if mine else port2)
        on_first += mine
        tx.sendto(b, to)
        sent += 1
        if k == dup_at:  # the A/B copy of the same block
            tx.sendto(b, to)
            sent += 1
            duplicate_records = len(ax.records(b[3:], ax.CAT048)) if b[0] == 48 else -1
        if k == dup_at + 7:  # SIM, TST, no position: to the tracker, not to the daemon
            for r in unusable:
                tx.sendto(block048(r), to)
                sent += 1
        if k in spots:
            tx.sendto(MALFORMED[spots.index(k)], ("127.0.0.1", port))
            sent += 1
            malformed += 1
        time.sleep(0.0015)
    log("sent %d datagrams (%d data blocks, %d of them to the second port; %d malformed, 1 duplicate) in %.2f s"
        % (sent, len(blocks), len(blocks) - on_first, malformed, time.time() - t0))
    if on_first == 0 or on_first == len(blocks):
        fail("test set-up: both ports should carry data")
    if duplicate_records < 0:
        fail("test set-up: the duplicated block is not CAT048")

    want063 = len(off063) - len(set(it[4] for _, it in off063))  # every block but the last
    deadline = time.time() + 60
    while time.time() < deadline:
        if len(corrected.records(48, ax.CAT048)) >= len(off048) + len(unusable) and len(status.records(63, ax.CAT063)) >= want063:
            break
        time.sleep(0.1)
    time.sleep(0.5)  # nothing more should come
    out = stop_bridge(bridge, blog, os.path.join(w, "bridge.log"))
    log(out.strip())
    s = bridge_line(out)
    got048 = corrected.records(48, ax.CAT048)
    got063 = status.records(63, ax.CAT063)
    corrected.close()
    status.close()

    # Counters.
    if s["datagrams"] != sent:
        fail("bridge counted %d datagrams, %d sent" % (s["datagrams"], sent))
    if s["malformed"] != malformed:
        fail("bridge counted %d malformed datagrams, %d sent" % (s["malformed"], malformed))
    if s["duplicates"] != duplicate_records:
        fail("bridge dropped %d duplicates, the copied block held %d records" % (s["duplicates"], duplicate_records))
    if s["plots_published"] != len(in048):
        fail("bridge published %d plots, the recording holds %d" % (s["plots_published"], len(in048)))
    if s["forwarded"] != len(unusable):
        fail("bridge forwarded %d records unchanged, %d SIM/TST/no-position sent" % (s["forwarded"], len(unusable)))
    # One batch per CAT048 data block and radar (the duplicated block is
    # dropped record by record: no batch), none with --batch 0.
    want_batches = 0
    if a.batch > 0:
        for b in blocks:
            if b[0] == 48:
                per_radar = {}
                for _, items in ax.records(b[3:], ax.CAT048):
                    per_radar[tuple(items[1])] = per_radar.get(tuple(items[1]), 0) + 1
                want_batches += sum((n + a.batch - 1) // a.batch for n in per_radar.values())
    if s["batches_published"] != want_batches:
        fail("bridge published %d batches, expected %d (one per CAT048 block and radar, at most %d plots each)"
             % (s["batches_published"], want_batches, a.batch))
    log("bridge: %d plots in %d PlotBatch samples (--batch %d)" % (s["plots_published"], s["batches_published"],
                                                                     a.batch))
    for k in ("publish_failures", "send_failures", "corrected_without_input", "unencodable"):
        if s[k] != 0:
            fail("bridge %s = %d" % (k, s[k]))
    log("bridge: %d datagrams, %d malformed (%d decode errors) skipped, %d duplicate records dropped, "
        "%d plots and %d tracks published" % (s["datagrams"], s["malformed"], s["decode_errors"], s["duplicates"],
                                             s["plots_published"], s["tracks_published"]))

    # The SIM, TST and no-position records: each once, unchanged, then out of
    # the comparison with offline (whose recording does not hold them).
    for r in unusable:
        n = sum(1 for b, _ in got048 if b == r)
        if n != 1:
            fail("a SIM/TST/no-position record reached the corrected output %d times, expected once unchanged" % n)
    got048 = [(b, it) for b, it in got048 if b not in unusable]
    log("SIM, TST and no-position CAT048: not published to the daemon, each forwarded unchanged to the tracker")

    # Live, the daemon processes in arrival order (three topics: two radars'
    # plots and the tracks), so under load a plot can overtake a track or the
    # other radar's plot and the estimate moves by a fraction of its σ: each
    # output matches offline's record for record, exactly as a rule, and
    # within a quarter of the offline σ always.
    rows = list(csv.DictReader(open(os.path.join(w, "offline_estimates.csv"))))
    tol = {}  # radar -> quarter of its smallest offline σ per term
    for r in rows:
        if r["status"] != "valid":
            continue
        t = tol.setdefault(r["radar"], {})
        for k in ("range_bias_m", "range_gain", "azimuth_bias_deg"):
            t[k] = min(t.get(k, float("inf")), 0.25 * float(r["sigma_" + k]))
    rb = max(t["range_bias_m"] for t in tol.values())
    az = max(t["azimuth_bias_deg"] for t in tol.values())
    rg = max(t["range_gain"] for t in tol.values())
    range_tol = rb + rg * 474e3 + 2 * ax.RHO_LSB  # what a ΔR, K error moves a plot at 256 NM, plus rounding
    az_tol = az + 2 * ax.ANGLE_LSB

    # Corrected CAT048 over UDP = the offline --asterix-out records.
    if len(got048) != len(off048):
        fail("%d corrected CAT048 over UDP, %d offline" % (len(got048), len(off048)))

    def without_position(items):
        return tuple(sorted((f, v) for f, v in items.items() if f != 4))

    off_by = {}
    for b, it in off048:
        off_by.setdefault(without_position(it), []).append(it)
    exact = 0
    worst_r = worst_t = 0.0
    off_bytes = set(b for b, _ in off048)
    for b, it in got048:
        cands = off_by.get(without_position(it))
        if not cands:
            fail("a corrected CAT048 over UDP matches no offline record (other than in position): " + b.hex())
        rho, th = ax.i048_position(it)
        best = min(cands, key=lambda c: abs(ax.i048_position(c)[0] - rho))
        r0, t0 = ax.i048_position(best)
        cands.remove(best)
        dt = abs((th - t0 + 180.0) % 360.0 - 180.0)
        worst_r, worst_t = max(worst_r, abs(rho - r0)), max(worst_t, dt)
        exact += b in off_bytes
    if worst_r > range_tol or worst_t > az_tol:
        fail("corrected CAT048 over UDP differ from offline by up to %.1f m / %.4f deg (tolerance %.1f m / %.4f deg)"
             % (worst_r, worst_t, range_tol, az_tol))
    same_order = [b for b, _ in got048] == [b for b, _ in off048]
    log("corrected CAT048 over UDP: %d records, one per offline record, %d byte for byte the offline "
        "--asterix-out's, the rest within %.1f m / %.4f deg (%s order)"
        % (len(got048), exact, worst_r, worst_t, "same" if same_order else "another"))

    # CAT063: the offline run's, for every block the daemon fired.
    if len(got063) != want063:
        fail("%d CAT063 over UDP, %d expected (offline %d minus the last block's)" % (len(got063), want063, len(off063)))
    if any(items[1] != bytes([7, 9]) for _, items in got063):
        fail("I063/010 is not --source 7/9")
    offv = {}
    for _, it in off063[:want063]:
        v = ax.i063(it)
        offv[(v["sensor"], v["tod"])] = v
    exact063 = len(set(b for b, _ in got063) & set(b for b, _ in off063[:want063]))
    for _, it in got063:
        v = ax.i063(it)
        o = offv.get((v["sensor"], v["tod"]))
        if o is None:
            fail("a CAT063 over UDP (sensor %s, time %.3f) is no offline block's" % (v["sensor"], v["tod"]))
        for k, lim in (("range_bias_m", rb + 1852.0 / 128.0), ("range_gain", rg + 1e-5), ("azimuth_bias_deg", az + ax.ANGLE_LSB)):
            if (k in v) != (k in o) or (k in v and abs(v[k] - o[k]) > lim):
                fail("CAT063 %s at %.3f: %s %r over UDP, %r offline (tolerance %g)" % (v["sensor"], v["tod"], k,
                                                                                      v.get(k), o.get(k), lim))
    log("CAT063 over UDP: %d records = the offline run's first %d (%d byte for byte, the rest within σ/4)"
        % (len(got063), want063, exact063))

    # The daemon's current estimate = offline's, same block, within σ/4.
    p = run([a.probe, "--config", cfg, "late-bias", "--timeout", "5"], env, timeout=30)
    for g in (json.loads(l) for l in p.stdout.splitlines() if l.startswith("{")):
        if not g["received"]:
            fail("no BiasEstimate of %s" % g["radar"])
        row = [r for r in rows if r["radar"] == g["radar"] and int(r["block"]) == g["block"]]
        if not row:
            fail("offline has no block %d of %s" % (g["block"], g["radar"]))
        worst = 0.0
        for k in ("range_bias_m", "range_gain", "azimuth_bias_deg"):
            v, sig = float(row[0][k]), float(row[0]["sigma_" + k])
            worst = max(worst, abs(g[k] - v) / sig)
            if abs(g[k] - v) > 0.25 * sig:
                fail("%s block %d %s: daemon %r, offline %r (σ %g)" % (g["radar"], g["block"], k, g[k], v, sig))
        log("daemon estimate of %s at block %d = offline within %.2g σ" % (g["radar"], g["block"], worst))
    d.stop()
    garbage(a, env, cfg, blocks, w)


def garbage(a, env, cfg, blocks, w):
    """A bridge fed 4,000 random and bit-flipped datagrams keeps running,
    counts every datagram and stops cleanly (no daemon: nothing to disturb)."""
    port = free_udp_port()
    logpath = os.path.join(w, "bridge_garbage.log")
    blog = open(logpath, "w")
    cmd = [a.bridge, "--config", cfg, "--listen", "127.0.0.1:%d" % port, "--stats-period", "0", "--log-level", "error"]
    log("$ " + " ".join(cmd) + " &")
    bridge = subprocess.Popen(cmd, env=env, stdout=subprocess.PIPE, stderr=blog, text=True)
    dl.PROCS.append(bridge)
    time.sleep(1.0)
    rng = random.Random(48)
    tx = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    n = 0
    for i in range(4000):
        if i % 2:
            b = bytearray(rng.choice(blocks))
            for _ in range(rng.randint(1, 8)):
                b[rng.randrange(len(b))] ^= 1 << rng.randrange(8)
            if rng.random() < 0.3:
                b = b[:rng.randrange(len(b))]
        else:
            b = bytes([rng.choice([48, 62, 34, 21, 63, rng.randrange(256)])]) + rng.randbytes(rng.randrange(1, 600))
        tx.sendto(bytes(b), ("127.0.0.1", port))
        n += 1
        if i % 50 == 0:
            time.sleep(0.005)
    time.sleep(1.0)
    if bridge.poll() is not None:
        fail("the bridge died on garbage (exit %d):\n%s" % (bridge.returncode, open(logpath).read()))
    bridge.send_signal(signal.SIGTERM)
    out, _ = bridge.communicate(timeout=20)
    blog.close()
    if bridge.returncode != 0:
        fail("bridge exit %d after garbage" % bridge.returncode)
    s = bridge_line(out)
    if s["datagrams"] != n:
        fail("bridge counted %d of %d garbage datagrams" % (s["datagrams"], n))
    if s["malformed"] == 0 or s["malformed"] > n:
        fail("bridge counted %d malformed of %d garbage datagrams" % (s["malformed"], n))
    log("garbage: %d datagrams, %d malformed (%d decode errors), %d records, %d plots published; "
        "the bridge ran on and stopped cleanly" % (n, s["malformed"], s["decode_errors"], s["records"],
                                                   s["plots_published"]))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    for k in ("--daemon", "--replay", "--sim", "--probe", "--scenario", "--profiles", "--work"):
        ap.add_argument(k, required=True)
    ap.add_argument("--bridge")
    ap.add_argument("--part", choices=("replay", "bridge"), required=True)
    ap.add_argument("--domain", type=int, default=0)
    ap.add_argument("--batch", type=int, default=256, help="the bridge's --batch (0 = single plots)")
    a = ap.parse_args()
    a.profiles = os.path.realpath(a.profiles)
    if a.domain == 0:
        a.domain = random.SystemRandom().randint(100, 230)
    log("DDS domain %d, profiles %s" % (a.domain, a.profiles))
    shutil.rmtree(a.work, ignore_errors=True)
    os.makedirs(a.work)
    env = dict(os.environ)
    env["FASTRTPS_DEFAULT_PROFILES_FILE"] = a.profiles
    w = a.work
    try:
        data = os.path.join(w, "data")
        rec = os.path.join(data, "run.ast")
        run([a.sim, "--scenario", a.scenario, "--out", data, "--asterix", rec], env)
        cfg = os.path.join(w, "config.yaml")
        # The bridge carries live traffic: a live daemon (dds.mode live); the replay needs replay mode.
        write_config(os.path.join(data, "config.yaml"), cfg, a.domain, a.profiles,
                     mode="live" if a.part == "bridge" else "replay")
        run([a.replay, "--config", cfg, "--asterix", rec, "--summary", os.path.join(w, "offline_summary.json"),
             "--estimates", os.path.join(w, "offline_estimates.csv"),
             "--corrected", os.path.join(w, "offline_corrected.csv"),
             "--asterix-out", os.path.join(w, "offline_out.ast"), "--asterix-source", "7/9"], env)
        if a.part == "replay":
            part_replay(a, env, cfg, rec, w)
        else:
            if not a.bridge:
                fail("--part bridge needs --bridge")
            part_bridge(a, env, cfg, rec, w)
        log("PASS")
        return 0
    finally:
        for proc in dl.PROCS:
            if proc.poll() is None:
                proc.kill()
                proc.wait()
        dl.shm_clean(a.domain)


if __name__ == "__main__":
    try:
        sys.exit(main())
    except AssertionError as e:
        print("FAIL: %s" % e, flush=True)
        sys.exit(1)
