#!/usr/bin/python3
"""ASTERIX pass-through: every data block the service does not correct leaves
on the corrected output byte-identical, in arrival order, exactly once.

The recording: the paper scenario written by ssrbias-sim --adsb --asterix
(CAT048 plots, CAT062 tracks, CAT021 ADS-B), with blocks built here mixed
in: CAT034 north markers of the first radar (SAC/SIC and the time of the
plot before), CAT001 and CAT008 blocks (categories not decoded here), and
an A/B copy of a CAT034 and of a CAT008 block right after the original.

--part offline (no DDS):
  - ssrbias-replay --asterix REC --asterix-out OUT: every input block that
    is not CAT048 is in OUT once, byte for byte, in input order, with as
    many CAT048 records before it as in the input (the north markers keep
    their place among the plots); the A/B copies are not; every CAT048
    record is there; the pass-through counts per category are logged;
  - the same recording with 7 foreign bytes in front, and with a bad LEN in
    its first block: read (the skipped bytes reported with their offset),
    the same plots (the second: all but the first block's).
--part bridge (DDS on loopback, UDP on 127.0.0.1): the recording sent block
  by block through ssrbias-asterix-bridge into ssrbiasd (first radar's
  CAT048 on one port, the rest on another: one output port for both):
  the blocks that come back on --send-corrected are the offline run's
  passed blocks, in the same order and byte for byte, the CAT048 records as
  many as in the input, the CAT021 reports published to the ADS-B topic,
  the bridge's per-category counters the recording's.
"""
import argparse
import os
import random
import re
import shutil
import socket
import struct
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(HERE, "..", "integration"))
import asterix_py as ax  # noqa: E402
import dds_loopback_test as dl  # noqa: E402
from asterix_bridge_test import Collector, bridge_line, free_udp_port, start_bridge, stop_bridge  # noqa: E402
from dds_loopback_test import log, fail, run, Daemon, write_config  # noqa: E402


def split(data):
    out, i = [], 0
    while i < len(data):
        n = int.from_bytes(data[i + 1:i + 3], "big")
        out.append(data[i:i + n])
        i += n
    return out


def block(cat, payload):
    return bytes([cat]) + (3 + len(payload)).to_bytes(2, "big") + payload


def mixed_recording(clean):
    """The clean recording's blocks with CAT034, CAT001, CAT008 blocks and two
    A/B copies mixed in; (blocks, indices of the copies)."""
    blocks = split(clean)
    first = next(b for b in blocks if b[0] == 48)
    _, items = ax.records(first[3:], ax.CAT048)[0]
    sac_sic = bytes(items[1])
    out, copies, tod, k = [], [], b"\x00\x00\x00", 0
    for b in blocks:
        out.append(b)
        if b[0] == 48:
            tod = bytes(ax.records(b[3:], ax.CAT048)[-1][1][2])  # I048/140 of the block's last plot
        k += 1
        if k % 9 == 0:  # north marker: I034/010, /000 = 1, /030
            out.append(block(34, bytes([0xE0]) + sac_sic + b"\x01" + tod))
        if k % 13 == 0:  # CAT001: bytes this build does not decode, unique per block
            out.append(block(1, bytes([0xF4]) + sac_sic + bytes([0x20, k & 0xFF, k >> 8, 0x11, 0x22, 0x33])))
        if k % 17 == 0:  # CAT008 (weather), not decoded here
            out.append(block(8, bytes([0xC0]) + sac_sic + bytes([k & 0xFF, k >> 8, 7])))
    for cat in (34, 8):  # A/B copies, right after their original
        i = next(j for j in range(len(out) // 2, len(out)) if out[j][0] == cat)
        out.insert(i + 1, out[i])
        copies.append(i + 1)
    return out, copies


def expected(blocks, copies, group=None):
    """[(CAT048 records before it, block)] of the blocks that must pass; CAT048 record count.
    group(block or SAC/SIC) → the group (UDP port) it travels in: only the CAT048
    records of the block's group are counted before it (None: one group)."""
    return passed_of([b for i, b in enumerate(blocks) if i not in copies], group)


def passed_of(stream_blocks, group=None):
    """The same of an output stream (our own CAT063 aside: the input has none)."""
    group = group or (lambda x: 0)
    passed, n048, before = [], 0, {}
    for b in stream_blocks:
        if b[0] == 48:
            for _, items in ax.records(b[3:], ax.CAT048):
                g = group(bytes(items[1]))
                before[g] = before.get(g, 0) + 1
                n048 += 1
        elif b[0] != 63:
            passed.append((before.get(group(b), 0), b))
    return passed, n048


def check_passed(label, got, want, n048_got, n048_want, group=None):
    """Byte for byte, in order (per port: group), each at its place among the plots."""
    if n048_got != n048_want:
        fail("%s: %d CAT048 records out, %d in" % (label, n048_got, n048_want))
    if group:  # a stable sort by port: each port's order kept, the ports' interleaving not compared
        got = sorted(got, key=lambda x: group(x[1]))
        want = sorted(want, key=lambda x: group(x[1]))
    if [b for _, b in got] != [b for _, b in want]:
        fail("%s: %d blocks passed through, %d expected (%+d), or not byte for byte in order"
             % (label, len(got), len(want), len(got) - len(want)))
    moved = [(i, g[0], w[0], g[1][0]) for i, (g, w) in enumerate(zip(got, want)) if g[0] != w[0]]
    if moved:
        fail("%s: %d passed blocks not at their place among the CAT048 records; the first (index, CAT048 records "
             "before it out, in, category): %s" % (label, len(moved), moved[:8]))
    by_cat = {}
    for _, b in want:
        by_cat[b[0]] = by_cat.get(b[0], 0) + 1
    log("%s: %d blocks passed through byte for byte in input order, each after as many CAT048 records (of its "
        "port) as in the input (by category %s), the 2 A/B copies dropped; %d CAT048 records" %
        (label, len(got), " ".join("%d:%d" % kv for kv in sorted(by_cat.items())), n048_got))
    return by_cat


def pcap(blocks, path, port=8600):
    """One UDP datagram per block (Ethernet, IPv4, 127.0.0.1 → port), for tshark."""
    out = [struct.pack("<IHHiIII", 0xA1B2C3D4, 2, 4, 0, 0, 65535, 1)]
    for i, b in enumerate(blocks):
        udp = struct.pack(">HHHH", 40000, port, 8 + len(b), 0) + b
        ip = struct.pack(">BBHHHBBH4s4s", 0x45, 0, 20 + len(udp), i & 0xFFFF, 0, 64, 17, 0, b"\x7f\0\0\1",
                         b"\x7f\0\0\1")
        frame = b"\0" * 12 + b"\x08\x00" + ip + udp
        out.append(struct.pack("<IIII", 1000 + i, 0, len(frame), len(frame)) + frame)
    open(path, "wb").write(b"".join(out))


def tshark_categories(blocks, path):
    """{category: blocks} as Wireshark's ASTERIX dissector reads them; None without tshark."""
    exe = shutil.which("tshark")
    if not exe:
        return None
    pcap(blocks, path)
    p = subprocess.run([exe, "-r", path, "-d", "udp.port==8600,asterix", "-T", "fields", "-e", "asterix.category"],
                       stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True, check=True)
    counts = {}
    for line in p.stdout.split():
        for c in line.split(","):
            counts[int(c)] = counts.get(int(c), 0) + 1
    return counts


def replay(a, cfg, rec, out, w, name):
    p = run([a.replay, "--config", cfg, "--asterix", rec, "--summary", os.path.join(w, name + "_summary.json"),
             "--asterix-out", out, "--asterix-source", "7/9"], dict(os.environ))
    return p.stdout + p.stderr


def part_offline(a, cfg, clean, blocks, copies, w):
    rec = os.path.join(w, "mixed.ast")
    open(rec, "wb").write(b"".join(blocks))
    want, n048 = expected(blocks, copies)
    text = replay(a, cfg, rec, os.path.join(w, "offline_out.ast"), w, "mixed")
    got, got048 = passed_of(split(open(os.path.join(w, "offline_out.ast"), "rb").read()))
    by_cat = check_passed("offline --asterix-out", got, want, got048, n048)
    m = re.search(r"(\d+) input data blocks passed through unchanged \(by category ([^)]*)\)", text)
    if not m or int(m.group(1)) != len(want):
        fail("the replay log does not count %d passed blocks:\n%s" % (len(want), text))
    logged = dict(tuple(int(x) for x in kv.split(":")) for kv in m.group(2).split())
    if logged != by_cat:
        fail("the replay logs the passed blocks by category as %s, the recording has %s" % (logged, by_cat))
    ts = tshark_categories(split(open(os.path.join(w, "offline_out.ast"), "rb").read()), os.path.join(w, "out.pcap"))
    if ts is not None:
        ts_passed = {c: n for c, n in ts.items() if c not in (48, 63)}
        if ts_passed != by_cat:
            fail("tshark reads the passed blocks of --asterix-out by category as %s, expected %s" % (ts_passed, by_cat))
        log("tshark (Wireshark's dissector) reads --asterix-out: %s" % " ".join("%d:%d" % kv for kv in sorted(ts.items())))
    plots = dl.json.load(open(os.path.join(w, "mixed_summary.json")))["counts"]["plots"]
    m = re.search(r"CAT021: (\d+) ADS-B reports", text)
    n021 = int(m.group(1)) if m else 0

    # A damaged start: 7 foreign bytes in front; a bad LEN in the first block.
    first_records = len(ax.records(blocks[0][3:], ax.CAT048)) if blocks[0][0] == 48 else 0
    bad = bytearray(b"".join(blocks))
    bad[1:3] = (0xFFF0).to_bytes(2, "big")
    for name, data, skipped, want_plots in (("foreign7", b"\x12\x34\x56\x00\x07\xAB\xCD" + b"".join(blocks), 7, plots),
                                            ("badlen", bytes(bad), len(blocks[0]), plots - first_records)):
        path = os.path.join(w, name + ".ast")
        open(path, "wb").write(data)
        text = replay(a, cfg, path, os.path.join(w, name + "_out.ast"), w, name)
        if not re.search(r"byte 0: %d byte\(s\) before the first run of data blocks \(byte %d\) skipped"
                         % (skipped, skipped), text):
            fail("%s: no message of %d bytes skipped at byte 0:\n%s" % (name, skipped, text))
        n = dl.json.load(open(os.path.join(w, name + "_summary.json")))["counts"]["plots"]
        if n != want_plots:
            fail("%s: %d plots read, %d expected" % (name, n, want_plots))
        log("%s: read from byte %d (%d bytes skipped, reported at byte 0), %d plots" % (name, skipped, skipped, n))
    return want, n048, n021


def part_bridge(a, env, cfg, blocks, copies, want, n048, n021, w):
    d = Daemon(a.daemon, cfg, env, os.path.join(w, "daemon.log"))
    corrected = Collector()
    port, port2 = free_udp_port(), free_udp_port()
    cmd = [a.bridge, "--config", cfg, "--listen", "127.0.0.1:%d" % port, "--listen", "127.0.0.1:%d" % port2,
           "--send-corrected", "127.0.0.1:%d" % corrected.port, "--wait-for-daemon", "15", "--stats-period", "0"]
    bridge, blog = start_bridge(cmd, env, os.path.join(w, "bridge.log"))
    # Port 1: the first radar's CAT048 and its north markers (CAT034); port 2:
    # the rest. The order across two ports is the receiver's; within one, the
    # datagrams'. So a passed block's place is checked among its port's plots.
    first = bytes(ax.records(next(b for b in blocks if b[0] == 48)[3:], ax.CAT048)[0][1][1])

    def group(x):  # a block, or the SAC/SIC of a CAT048 record
        if isinstance(x, bytes) and len(x) == 2:
            return 1 if x == first else 2
        if x[0] == 48:
            return group(bytes(ax.records(x[3:], ax.CAT048)[0][1][1]))
        return 1 if x[0] == 34 else 2

    want, _ = expected(blocks, copies, group)
    tx = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    for b in blocks:
        tx.sendto(b, ("127.0.0.1", port if group(b) == 1 else port2))
        time.sleep(0.0015)
    deadline = time.time() + 60
    while time.time() < deadline:
        got, got048 = passed_of([b for dg in list(corrected.datagrams) for b in split(dg)])
        if got048 >= n048 and len(got) >= len(want):
            break
        time.sleep(0.1)
    time.sleep(1.5)  # nothing more should come (the hold is 1 s)
    out = stop_bridge(bridge, blog, os.path.join(w, "bridge.log"))
    log(out.strip())
    s = bridge_line(out)
    stream = [b for dg in list(corrected.datagrams) for b in split(dg)]
    open(os.path.join(w, "bridge_out.ast"), "wb").write(b"".join(stream))
    got, got048 = passed_of(stream, group)
    corrected.close()
    by_cat = check_passed("bridge (UDP out)", got, want, got048, n048, group)
    if s["held_timeouts"] != 0:
        fail("bridge: %d passed blocks released by the hold's timeout, not by their plots" % s["held_timeouts"])
    if s["passed"] != len(want) or s["duplicate_blocks"] != len(copies):
        fail("bridge counted %d passed, %d duplicate blocks; %d and %d sent" % (s["passed"], s["duplicate_blocks"],
                                                                                len(want), len(copies)))
    for cat, n in by_cat.items():
        if s.get("passed_cat%03d" % cat) != n:
            fail("bridge passed_cat%03d = %s, %d sent" % (cat, s.get("passed_cat%03d" % cat), n))
    if n021 == 0 or s["adsb_published"] != n021:
        fail("bridge published %d ADS-B reports, the offline run read %d" % (s["adsb_published"], n021))
    log("bridge: the offline run's passed blocks, same order, byte for byte; its %d CAT021 reports also "
        "published to the ADS-B stage" % n021)
    d.stop()
    without_daemon(a, env, cfg, blocks[:300], w)


def without_daemon(a, env, cfg, blocks, w):
    """No daemon: no corrected plot comes back, yet every passed block and
    no CAT048 leaves once, in order, after the hold (--pass-hold 0.2)."""
    corrected = Collector()
    port = free_udp_port()
    cmd = [a.bridge, "--config", cfg, "--listen", "127.0.0.1:%d" % port, "--send-corrected",
           "127.0.0.1:%d" % corrected.port, "--pass-hold", "0.2", "--stats-period", "0"]
    bridge, blog = start_bridge(cmd, env, os.path.join(w, "bridge_alone.log"))
    tx = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    for b in blocks:
        tx.sendto(b, ("127.0.0.1", port))
        time.sleep(0.0015)
    time.sleep(1.0)
    s = bridge_line(stop_bridge(bridge, blog, os.path.join(w, "bridge_alone.log")))
    got = [b for dg in list(corrected.datagrams) for b in split(dg)]
    corrected.close()
    want = [b for b in blocks if b[0] != 48]
    if got != want:
        fail("without a daemon: %d blocks out, %d passed blocks sent (or not in order)" % (len(got), len(want)))
    if s["held_timeouts"] == 0:
        fail("without a daemon: no block released by the hold's timeout")
    log("without a daemon: %d passed blocks out once, in order, after the hold (held_timeouts %d); no CAT048"
        % (len(got), s["held_timeouts"]))  # the plots wait for a daemon to correct them


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    for k in ("--replay", "--sim", "--scenario", "--work"):
        ap.add_argument(k, required=True)
    for k in ("--daemon", "--bridge", "--profiles"):
        ap.add_argument(k)
    ap.add_argument("--part", choices=("offline", "bridge"), required=True)
    a = ap.parse_args()
    shutil.rmtree(a.work, ignore_errors=True)
    os.makedirs(a.work)
    w = a.work
    data = os.path.join(w, "data")
    rec = os.path.join(data, "run.ast")
    run([a.sim, "--scenario", a.scenario, "--out", data, "--adsb", os.path.join(data, "adsb.csv"), "--asterix", rec],
        dict(os.environ))
    clean = open(rec, "rb").read()
    blocks, copies = mixed_recording(clean)
    domain = random.SystemRandom().randint(100, 230)
    env = dict(os.environ)
    try:
        cfg = os.path.join(w, "config.yaml")
        if a.part == "offline":
            shutil.copy(os.path.join(data, "config.yaml"), cfg)
            part_offline(a, cfg, clean, blocks, copies, w)
        else:
            a.profiles = os.path.realpath(a.profiles)
            env["FASTRTPS_DEFAULT_PROFILES_FILE"] = a.profiles
            write_config(os.path.join(data, "config.yaml"), cfg, domain, a.profiles, mode="live")
            want, n048, n021 = part_offline(a, cfg, clean, blocks, copies, w)
            part_bridge(a, env, cfg, blocks, copies, want, n048, n021, w)
        log("PASS")
        return 0
    finally:
        dl.stop_all(domain)


if __name__ == "__main__":
    try:
        sys.exit(main())
    except AssertionError as e:
        print("FAIL: %s" % e, flush=True)
        sys.exit(1)
