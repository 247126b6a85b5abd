#!/usr/bin/python3
"""The track-linking rule on the CSV path (core/track_links.hpp), end to end
through ssrbias-sim and ssrbias-replay.

The scenario's plots are replayed three ways, each with and without the
tracks file (time_s,track_id,mode_s,...: every track has its aircraft's
track number and address):
  number   plots carry track_id (and mode_s)   the reference
  address  plots carry mode_s only             as a CAT048-fed front-end
Checks: `address` with tracks gives `number`'s estimates (every term, every
sigma; to rounding, TOL below); with tracks the served-plot counter of each radar equals
its plot count (both runs), without tracks it is 0; and the tracks change the
`address` estimate (the feed reaches it).

--report prints the table of docs/results/track-linking.md and checks
nothing (so that it also runs an older ssrbias-replay, which lacks the
counter).
"""
import argparse
import csv
import json
import os
import subprocess
import sys

# The two runs are the same run up to the order in which the aircraft are
# interned (the plot reader reads one plot ahead of the merge, so the first
# plot's identity is interned before the tracks' in one run and not in the
# other), which the estimator's sums follow: they agree to rounding (about
# 1e-8 of a σ measured, on the weakly observable Δt; 1e-11 relative on ΔR);
# a plot that misses its track moves a term by 1e-2 σ or more. The ASTERIX
# and DDS tests intern in merge order and are bit-identical.
TOL = 1e-6  # of the term's σ; of a σ, relative
TERMS = ("range_bias_m", "range_gain", "azimuth_bias_deg", "time_bias_s",
         "sigma_range_bias_m", "sigma_range_gain", "sigma_azimuth_bias_deg", "sigma_time_bias_s")


def fail(msg):
    print("FAIL: " + msg)
    sys.exit(1)


def main():
    ap = argparse.ArgumentParser()
    for a in ("--sim", "--replay", "--scenario", "--work"):
        ap.add_argument(a, required=True)
    ap.add_argument("--report", action="store_true")
    o = ap.parse_args()
    os.makedirs(o.work, exist_ok=True)
    w = lambda f: os.path.join(o.work, f)
    subprocess.run([o.sim, "--scenario", o.scenario, "--out", o.work], check=True, stdout=subprocess.DEVNULL)

    with open(w("plots.csv")) as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    ti, ri = header.index("track_id"), header.index("radar")
    plots_per_radar = {}
    for r in body:
        plots_per_radar[r[ri]] = plots_per_radar.get(r[ri], 0) + 1
    with open(w("plots_address.csv"), "w", newline="") as f:
        out = csv.writer(f, lineterminator="\n")
        out.writerow(header)
        for r in body:
            r = list(r)
            r[ti] = ""
            out.writerow(r)
    with open(w("tracks.csv")) as f:
        th = next(csv.reader(f))
    if "mode_s" not in th or "track_id" not in th:
        fail("tracks.csv lacks track_id or mode_s: %s" % th)

    runs = {}
    for name, plots in (("number", "plots.csv"), ("address", "plots_address.csv")):
        for tracks in (True, False):
            tag = name + ("+tracks" if tracks else "")
            cmd = [o.replay, "--config", w("config.yaml"), "--plots", w(plots), "--summary", w(tag + ".json")]
            if tracks:
                cmd += ["--tracks", w("tracks.csv")]
            subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
            runs[tag] = json.load(open(w(tag + ".json")))["radars"]

    radars = sorted(runs["number+tracks"])
    print("%-16s %-6s %12s %12s %12s %12s %8s" % ("run", "radar", "dR_m", "K", "dTheta_deg", "dt_s", "served"))
    for tag in ("number+tracks", "address+tracks", "address", "number"):
        for r in radars:
            e = runs[tag][r]
            print("%-16s %-6s %12.4f %12.6g %12.6f %12.6f %8s" % (
                tag, r, e["range_bias_m"], e["range_gain"], e["azimuth_bias_deg"], e.get("time_bias_s", float("nan")),
                e.get("plots_served_by_track", "-")))
    print("plots per radar: %s" % plots_per_radar)
    if o.report:
        return

    worst = 0.0
    for r in radars:
        a, n = runs["address+tracks"][r], runs["number+tracks"][r]
        for t in TERMS:
            if t not in n:
                continue
            # A term against its σ (Δt is weakly observable: rounding shows
            # most there), a σ against itself.
            scale = n["sigma_" + t] if "sigma_" + t in n else max(abs(n[t]), 1e-300)
            rel = abs(a[t] - n[t]) / scale
            worst = max(worst, rel)
            if rel > TOL:
                fail("%s %s: plots with the address only %r, with the track number %r" % (r, t, a[t], n[t]))
        for tag in ("number+tracks", "address+tracks"):
            if runs[tag][r]["plots_served_by_track"] != plots_per_radar[r]:
                fail("%s %s: %d plots served by a track of %d" % (
                    tag, r, runs[tag][r]["plots_served_by_track"], plots_per_radar[r]))
        for tag in ("number", "address"):
            if runs[tag][r]["plots_served_by_track"] != 0:
                fail("%s %s: plots served without tracks" % (tag, r))
    if all(runs["address"][r]["range_bias_m"] == runs["address+tracks"][r]["range_bias_m"] for r in radars):
        fail("the tracks do not change the estimate of the address-only plots")
    print("OK: address-only plots with numbered tracks = the track-number run (worst difference %.2g sigma); "
          "every plot served" % worst)


if __name__ == "__main__":
    main()
