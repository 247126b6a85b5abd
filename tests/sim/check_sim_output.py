#!/usr/bin/env python3
"""Integration test of ssrbias-sim on a shipped scenario.

Runs the program, checks its four files against the scenario file (parsed
independently here with PyYAML), its exit codes, that the same seed gives
byte-identical files, --plots-only; with --replay also that ssrbias-replay
accepts config.yaml/plots.csv/tracks.csv, and with --plot-tool that the figures
tool draws the paper's Figs 6-12 from the replay's output.
"""
import argparse
import csv
import filecmp
import json
import math
import os
import shutil
import subprocess
import sys

import yaml

failures = []


def check(cond, what):
    if not cond:
        failures.append(what)
        print("FAIL:", what)


def run(cmd, expect_rc):
    p = subprocess.run(cmd, capture_output=True, text=True)
    check(p.returncode == expect_rc,
          "%s: exit %d, expected %d; stderr: %s" % (" ".join(cmd), p.returncode, expect_rc, p.stderr.strip()))
    return p


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--sim", required=True)
    ap.add_argument("--scenario", required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("--big-scenario", help="a large scenario for --plots-only")
    ap.add_argument("--replay")
    ap.add_argument("--plot-tool")
    a = ap.parse_args()
    shutil.rmtree(a.work, ignore_errors=True)
    os.makedirs(a.work)
    out = os.path.join(a.work, "run")

    # Exit codes and --help.
    p = run([a.sim, "--help"], 0)
    check("--scenario" in p.stdout, "--help prints the usage")
    run([a.sim], 2)
    run([a.sim, "--scenario", a.scenario], 2)
    run([a.sim, "--scenario", a.scenario, "--out", out, "--bogus"], 2)
    run([a.sim, "--scenario", a.scenario, "--out", out, "--seed", "x"], 2)
    run([a.sim, "--scenario", os.path.join(a.work, "missing.yaml"), "--out", out], 2)
    bad = os.path.join(a.work, "bad.yaml")
    with open(bad, "w") as f:
        f.write("radars: [{id: A, position: {x_m: 0, y_m: 0}, scan_period_s: -4}]\n"
                "aircraft: [{start: {x_m: 5e4, y_m: 0}, heading_deg: 0, speed_mps: 200}]\n")
    p = run([a.sim, "--scenario", bad, "--out", out], 2)
    check("radars[0].scan_period_s" in p.stderr and len(p.stderr.strip().splitlines()) == 1,
          "bad scenario: one line naming the key: %r" % p.stderr)

    # The run.
    run([a.sim, "--scenario", a.scenario, "--out", out], 0)
    for name in ("config.yaml", "plots.csv", "tracks.csv", "truth.json"):
        check(os.path.isfile(os.path.join(out, name)), name + " exists")
    if failures:
        return 1

    sc = yaml.safe_load(open(a.scenario))
    truth = json.load(open(os.path.join(out, "truth.json")))
    for r in sc["radars"]:
        t = truth["radars"].get(r["id"])
        check(t is not None, "truth has radar " + r["id"])
        if t is None:
            continue
        b = r.get("bias", {})
        for key in ("range_bias_m", "range_gain", "azimuth_bias_deg"):
            want = float(b.get(key, 0.0))
            check(math.isclose(t[key], want, rel_tol=1e-12, abs_tol=1e-15),
                  "truth %s.%s = %r, scenario says %r" % (r["id"], key, t[key], want))
        for key in ("sigma_range_bias_m", "sigma_range_gain", "sigma_azimuth_bias_deg"):
            check(t[key] == 0, "truth %s.%s = 0" % (r["id"], key))
    for ac in sc.get("aircraft", []):
        ident = "track:" + str(ac["track_id"])
        check(ident in truth["transponders"], "truth has " + ident)
        if ident in truth["transponders"]:
            check(truth["transponders"][ident]["bias_m"] == float(ac.get("transponder_bias_m", 0)),
                  ident + " delay")

    # config.yaml: the radars as configured, never the truth.
    cfg = yaml.safe_load(open(os.path.join(out, "config.yaml")))
    check([r["id"] for r in cfg["radars"]] == [r["id"] for r in sc["radars"]], "config radars")
    def keys(node):
        if isinstance(node, dict):
            for k, v in node.items():
                yield str(k)
                yield from keys(v)
        elif isinstance(node, list):
            for v in node:
                yield from keys(v)
    truth_keys = {"bias", "range_bias_m", "range_gain", "azimuth_bias_deg", "transponder_bias_m"}
    check(not truth_keys & set(keys(cfg)), "config.yaml has no truth")
    check(cfg["estimation"]["block_period_s"] == sc["service"]["estimation"]["block_period_s"], "block period")
    check(cfg["estimation"]["estimator"] == sc["service"]["estimation"]["estimator"], "estimator")

    # plots.csv
    with open(os.path.join(out, "plots.csv")) as f:
        rows = list(csv.DictReader(f))
    check(list(rows[0].keys()) == ["time_s", "radar", "range_m", "azimuth_deg", "track_id", "mode_s",
                                   "mode_3a", "flight_level"], "plots.csv header")
    check(len(rows) == truth["counts"]["plots"], "plot count matches truth.json")
    check(sum(v["plots"] for v in truth["transponders"].values()) == len(rows), "per-aircraft plot counts")
    last = {}
    max_range = {r["id"]: float(r.get("max_range_m", 474000)) for r in sc["radars"]}
    for row in rows:
        az = float(row["azimuth_deg"])
        check(0.0 <= az < 360.0, "azimuth in [0, 360): " + row["azimuth_deg"])
        t = float(row["time_s"])
        check(t >= last.get(row["radar"], -1e300), "radar times non-decreasing")
        last[row["radar"]] = t
        check(0 < float(row["range_m"]) <= max_range[row["radar"]], "range within coverage")
        if failures:
            return 1
    expected = 2 * 10 * sc["duration_s"] / 4
    check(abs(len(rows) - expected) < 0.01 * expected, "≈ %d plots (%d)" % (expected, len(rows)))

    with open(os.path.join(out, "tracks.csv")) as f:
        trows = list(csv.DictReader(f))
    check({"time_s", "track_id", "vx_mps", "vy_mps", "x_m", "y_m"} <= set(trows[0].keys()), "tracks.csv header")
    check(len(trows) == 10 * sc["duration_s"], "one track state per aircraft per second")

    # Same seed → byte-identical files; another seed → other plots.
    out2 = os.path.join(a.work, "run2")
    run([a.sim, "--scenario", a.scenario, "--out", out2], 0)
    for name in ("config.yaml", "plots.csv", "tracks.csv", "truth.json"):
        check(filecmp.cmp(os.path.join(out, name), os.path.join(out2, name), shallow=False),
              name + " identical for the same seed")
    out3 = os.path.join(a.work, "run3")
    run([a.sim, "--scenario", a.scenario, "--out", out3, "--seed", "99"], 0)
    check(not filecmp.cmp(os.path.join(out, "plots.csv"), os.path.join(out3, "plots.csv"), shallow=False),
          "another seed gives other plots")

    # --plots-only N: exactly N plots, no tracks/truth; the run is lengthened
    # when the scenario has fewer, refused when its traffic leaves coverage.
    cases = [(a.scenario, 2500, 0), (a.scenario, 10 ** 6, 2)]
    if a.big_scenario:
        cases.append((a.big_scenario, 1200000, 0))
    for i, (scenario, n_want, rc) in enumerate(cases):
        out4 = os.path.join(a.work, "plots_only%d" % i)
        run([a.sim, "--scenario", scenario, "--out", out4, "--plots-only", str(n_want)], rc)
        if rc != 0:
            continue
        with open(os.path.join(out4, "plots.csv")) as f:
            n = sum(1 for _ in f) - 1
        check(n == n_want, "--plots-only %d wrote %d plots" % (n_want, n))
        check(os.path.isfile(os.path.join(out4, "config.yaml")), "--plots-only writes config.yaml")
        check(not os.path.exists(os.path.join(out4, "tracks.csv")), "--plots-only writes no tracks.csv")
        shutil.rmtree(out4)

    if a.replay:
        est = os.path.join(out, "estimates.csv")
        cor = os.path.join(out, "corrected.csv")
        summ = os.path.join(out, "summary.json")
        run([a.replay, "--config", os.path.join(out, "config.yaml"), "--plots", os.path.join(out, "plots.csv"),
             "--tracks", os.path.join(out, "tracks.csv"), "--summary", summ, "--estimates", est,
             "--corrected", cor], 0)
        if os.path.isfile(summ):
            s = json.load(open(summ))
            check(s["counts"]["plots"] == len(rows), "replay read every plot")
            check(s["counts"].get("rejected", 0) == 0, "replay rejected no plot")
        if a.plot_tool and os.path.isfile(est):
            figs = os.path.join(out, "figures")
            run([sys.executable, a.plot_tool, "--estimates", est, "--truth", os.path.join(out, "truth.json"),
                 "--corrected", cor, "--out", figs], 0)
            for name in ("fig06_range_bias_R1.png", "fig07_range_bias_R2.png", "fig08_azimuth_bias_R1.png",
                         "fig09_azimuth_bias_R2.png", "fig10_range_gain_R1.png", "fig11_range_gain_R2.png",
                         "fig12_transponder.png", "overview.png"):
                path = os.path.join(figs, name)
                check(os.path.isfile(path) and os.path.getsize(path) > 5000, "figure " + name)
            # A real recording has no truth: the same figures, estimates and σ only.
            figs = os.path.join(out, "figures_no_truth")
            p = run([sys.executable, a.plot_tool, "--estimates", est, "--corrected", cor, "--out", figs], 0)
            check("(true None)" in p.stdout, "without --truth no true value is claimed")
            for name in ("fig06_range_bias_R1.png", "fig12_transponder.png", "overview.png"):
                path = os.path.join(figs, name)
                check(os.path.isfile(path) and os.path.getsize(path) > 5000, "figure without truth " + name)

    if a.replay:
        # --adsb: the simulated ADS-B file, and the replay's ADS-B
        # reference in the summary — every radar observable, within 3.5σ of the
        # truth; a bad line and a file without quality are counted, not fatal.
        adsb = os.path.join(out, "adsb.csv")
        simd = os.path.join(out, "with_adsb")
        run([a.sim, "--scenario", a.scenario, "--out", simd, "--adsb", adsb], 0)
        lines = open(adsb).read().splitlines()
        check(lines[0] == "time_s,mode_s,x_m,y_m,nacp", "ADS-B CSV header")
        check(len(lines) > 1000, "ADS-B reports written (%d)" % (len(lines) - 1))
        with open(adsb, "a") as f:
            f.write("not,a,valid,line,9\n")
        summ = os.path.join(out, "summary_adsb.json")
        run([a.replay, "--config", os.path.join(simd, "config.yaml"), "--plots", os.path.join(simd, "plots.csv"),
             "--tracks", os.path.join(simd, "tracks.csv"), "--adsb", adsb, "--summary", summ, "--quiet"], 0)
        s = json.load(open(summ))
        truth = json.load(open(os.path.join(simd, "truth.json")))
        ad = s.get("adsb", {})
        check(ad.get("counts", {}).get("reports_refused") == 1, "the bad ADS-B line counted: %s" % ad.get("counts"))
        check(ad.get("counts", {}).get("plots_matched", 0) > 0.9 * s["counts"]["plots"], "plots matched to ADS-B")
        for rid, t in truth["radars"].items():
            e = ad.get("radars", {}).get(rid, {})
            check(e.get("observable") is True, "ADS-B reference of %s observable" % rid)
            for k in ("range_bias_m", "range_gain", "azimuth_bias_deg"):
                if k in e:
                    z = (e[k] - t[k]) / e["sigma_" + k]
                    check(abs(z) < 3.5, "ADS-B %s %s within 3.5 sigma of truth (z %.2f)" % (rid, k, z))
        plain = json.load(open(os.path.join(out, "summary.json")))
        check("adsb" not in plain, "without --adsb the summary has no adsb section")
        run([a.replay, "--config", os.path.join(simd, "config.yaml"), "--adsb", adsb], 2)  # --adsb needs --plots

    print("%d failure(s)" % len(failures))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
