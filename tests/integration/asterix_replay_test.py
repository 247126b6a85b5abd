#!/usr/bin/python3
"""ssrbias-replay --asterix against the CSV replay of the same plots (issue 11).

The paper scenario is simulated, its plots written as a CAT048 recording
(asterix_from_csv: range 1/256 NM, azimuth 360/2^16 deg, time 1/128 s), and
both files replayed without a track feed. The estimates must agree within
what the quantisation moves them: every term within 0.25 sigma, and every
plot comes out in the corrected CSV.
"""
import argparse
import csv
import json
import os
import subprocess
import sys


def main():
    ap = argparse.ArgumentParser()
    for a in ("--sim", "--replay", "--convert", "--scenario", "--work"):
        ap.add_argument(a, required=True)
    o = ap.parse_args()
    os.makedirs(o.work, exist_ok=True)
    w = lambda f: os.path.join(o.work, f)
    subprocess.run([o.sim, "--scenario", o.scenario, "--out", w("sim")], check=True, stdout=subprocess.DEVNULL)
    subprocess.run([o.convert, "--config", w("sim/config.yaml"), "--plots", w("sim/plots.csv"),
                    "--out-config", w("config_ast.yaml"), "--out", w("plots.ast")], check=True)
    subprocess.run([o.replay, "--config", w("sim/config.yaml"), "--plots", w("sim/plots.csv"),
                    "--summary", w("csv.json"), "--corrected", w("csv_corrected.csv"), "--quiet"], check=True)
    subprocess.run([o.replay, "--config", w("config_ast.yaml"), "--asterix", w("plots.ast"),
                    "--summary", w("ast.json"), "--corrected", w("ast_corrected.csv"), "--quiet"], check=True)
    a, b = json.load(open(w("csv.json"))), json.load(open(w("ast.json")))
    worst = 0.0
    for radar, ea in a["radars"].items():
        eb = b["radars"][radar]
        for term in ("range_bias_m", "range_gain", "azimuth_bias_deg"):
            z = abs(ea[term] - eb[term]) / ea["sigma_" + term]
            worst = max(worst, z)
            print("%s %-17s csv %.6g  asterix %.6g  |diff|/sigma %.3f" % (radar, term, ea[term], eb[term], z))
            if z > 0.25:
                print("FAIL: %s %s differs by %.3f sigma" % (radar, term, z))
                return 1
    rows_csv = sum(1 for _ in open(w("csv_corrected.csv"))) - 1
    rows = list(csv.DictReader(open(w("ast_corrected.csv"))))
    if len(rows) != rows_csv:
        print("FAIL: %d corrected rows from the recording, %d from the CSV" % (len(rows), rows_csv))
        return 1
    if any(r["status"] != "corrected" for r in rows):
        print("FAIL: a plot of the recording was not corrected")
        return 1
    print("asterix replay = csv replay within %.3f sigma; %d plots" % (worst, len(rows)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
