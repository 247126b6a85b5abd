#!/usr/bin/python3
"""CAT021 ADS-B in an ASTERIX recording: ssrbias-sim --adsb
--asterix writes the simulated ADS-B reports as CAT021 beside the CAT048
plots and CAT062 tracks; ssrbias-replay --asterix reads them as ADS-B reports.

1. The recording (raw, pcap) replayed gives the CSV replay with --adsb: the
   same ADS-B counts (reports, used, plots matched) and the summary's adsb
   estimates within 0.1 sigma (the difference is the CAT048 range/azimuth and
   CAT021 time quantisation: 1/256 NM, 360/2^16 deg, 1/128 s); the pairs'
   estimates within 0.25 sigma.
2. flat mode without system.origin: the CAT021 reports cannot be placed; they
   are counted as refused, one message names system.origin, the run succeeds.
3. A recording with its CAT021 blocks damaged (LEN cut, FSPEC of an undefined
   FRN): the run succeeds, the damaged records are counted as malformed in the
   decode counters, the intact ones are still read.
"""
import argparse
import json
import os
import re
import struct
import subprocess
import sys


def fail(msg):
    print("FAIL: " + msg)
    sys.exit(1)


def compare(a, b, label, limit):
    worst = 0.0
    for radar, ea in a["radars"].items():
        eb = b["radars"][radar]
        for term in ("range_bias_m", "range_gain", "azimuth_bias_deg"):
            z = abs(ea[term] - eb[term]) / ea["sigma_" + term]
            worst = max(worst, z)
            print("%s: %s %-17s csv %.6g  asterix %.6g  = %.3f sigma" % (label, radar, term, ea[term], eb[term], z))
            if z > limit:
                fail("%s: %s %s differs by %.3f sigma" % (label, radar, term, z))
    return worst


def main():
    ap = argparse.ArgumentParser()
    for a in ("--sim", "--replay", "--scenario", "--work"):
        ap.add_argument(a, required=True)
    o = ap.parse_args()
    os.makedirs(o.work, exist_ok=True)
    w = lambda f: os.path.join(o.work, f)

    def run(cmd):
        p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        if p.returncode != 0:
            print(p.stdout)
            fail("%s exited %d" % (os.path.basename(cmd[0]), p.returncode))
        return p.stdout

    out = run([o.sim, "--scenario", o.scenario, "--out", w("sim"), "--adsb", w("sim/adsb.csv"),
               "--asterix", w("sim/run.ast")])
    n_csv = sum(1 for _ in open(w("sim/adsb.csv"))) - 1
    m = re.search(r"(\d+) CAT021 ADS-B reports", out)
    if not m or int(m.group(1)) != n_csv:
        fail("ssrbias-sim wrote %s CAT021 records for %d ADS-B reports" % (m and m.group(1), n_csv))
    run([o.sim, "--scenario", o.scenario, "--out", w("simp"), "--adsb", w("simp/adsb.csv"),
         "--asterix", w("simp/run.pcap")])
    cfg = w("sim/config.yaml")
    run([o.replay, "--config", cfg, "--plots", w("sim/plots.csv"), "--tracks", w("sim/tracks.csv"),
         "--adsb", w("sim/adsb.csv"), "--summary", w("csv.json"), "--quiet"])
    a = json.load(open(w("csv.json")))
    # ---- 1.
    for rec in ("sim/run.ast", "simp/run.pcap"):
        log = run([o.replay, "--config", cfg, "--asterix", w(rec), "--summary", w("ast.json")])
        b = json.load(open(w("ast.json")))
        if "adsb" not in b:
            fail("%s: no adsb section in the summary" % rec)
        for k in ("reports", "reports_used", "reports_refused", "plots_matched", "aircraft_excluded"):
            if a["adsb"]["counts"][k] != b["adsb"]["counts"][k]:
                fail("%s: adsb.counts.%s csv %s, asterix %s" % (rec, k, a["adsb"]["counts"][k], b["adsb"]["counts"][k]))
        if b["adsb"]["counts"]["reports"] != n_csv:
            fail("%s: %d ADS-B reports, %d written" % (rec, b["adsb"]["counts"]["reports"], n_csv))
        if ("CAT021 %d" % n_csv) not in log:
            fail("%s: the decode counters do not say CAT021 %d:\n%s" % (rec, n_csv, log))
        worst_adsb = compare(a["adsb"], b["adsb"], rec + " adsb", 0.1)
        worst_pairs = compare(a, b, rec + " pairs", 0.25)
    print("CAT021 replay = CSV --adsb replay: counts equal, adsb within %.3f sigma, pairs within %.3f sigma"
          % (worst_adsb, worst_pairs))

    # ---- 2. flat without system.origin
    text = open(cfg).read()
    no_origin = re.sub(r"(?m)^  origin: .*\n", "", text)
    if no_origin == text:
        fail("config.yaml has no system.origin line to remove")
    open(w("no_origin.yaml"), "w").write(no_origin)
    log = run([o.replay, "--config", w("no_origin.yaml"), "--asterix", w("sim/run.ast"), "--summary", w("no.json")])
    c = json.load(open(w("no.json")))
    if c["adsb"]["counts"]["reports_used"] != 0 or c["adsb"]["counts"]["reports_refused"] != n_csv:
        fail("flat without origin: adsb counts %s" % c["adsb"]["counts"])
    if log.count("system.origin") != 1:
        fail("flat without origin: expected one message naming system.origin:\n" + log)
    print("flat without system.origin: %d CAT021 reports refused, one message" % n_csv)

    # ---- 3. damaged CAT021 blocks (raw recording: CAT, LEN, records)
    data = bytearray(open(w("sim/run.ast"), "rb").read())
    pos, damaged, kept = 0, 0, 0
    out_bytes = bytearray()
    i21 = 0
    while pos + 3 <= len(data):
        cat, ln = data[pos], struct.unpack(">H", data[pos + 1:pos + 3])[0]
        block = bytearray(data[pos:pos + ln])
        pos += ln
        if cat == 21:
            i21 += 1
            if i21 % 10 == 0:      # a record with an FSPEC bit of an undefined FRN (spare FRN 43)
                block[3:3] = bytes([0x01, 0x01, 0x01, 0x01, 0x01, 0x01, 0x20])
                block[1:3] = struct.pack(">H", len(block))
                damaged += 1
            elif i21 % 10 == 5:    # the block's last record cut short (LEN shortened)
                block = block[:-5]
                block[1:3] = struct.pack(">H", len(block))
                damaged += 1
            else:
                kept += 1
        out_bytes += block
    open(w("damaged.ast"), "wb").write(bytes(out_bytes))
    log = run([o.replay, "--config", cfg, "--asterix", w("damaged.ast"), "--summary", w("damaged.json")])
    d = json.load(open(w("damaged.json")))
    m = re.search(r"CAT021 (\d+), CAT034 \d+, CAT063 \d+\), (\d+) malformed", log)
    if not m:
        fail("no decode counters in the log:\n" + log)
    if int(m.group(2)) != damaged:
        fail("%d damaged CAT021 blocks, %s malformed counted" % (damaged, m.group(2)))
    if d["adsb"]["counts"]["reports_used"] <= 0.7 * n_csv:
        fail("damaged recording: only %d ADS-B reports used" % d["adsb"]["counts"]["reports_used"])
    if d["counts"]["plots"] != a["counts"]["plots"]:
        fail("damaged CAT021 cost plots: %d of %d" % (d["counts"]["plots"], a["counts"]["plots"]))
    print("damaged recording: %d CAT021 blocks damaged, %s malformed counted, %d CAT021 records read, "
          "%d ADS-B reports used, every plot read" % (damaged, m.group(2), int(m.group(1)),
                                                      d["adsb"]["counts"]["reports_used"]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
