#!/usr/bin/python3
"""One recording source for the offline run and the DDS replay, loopback only.

A 2-radar file with faults (config/scenarios/faults_2radar.yaml: reflections,
misassociations, garbled ranges) and ADS-B reports (ssrbias-sim --adsb),
whose plot file this test then gives wild time stamps (plots hours ahead of
and behind the network's time, which the offline run must not let pull the
track file in early), a plot without a usable time and one of an unknown
radar (both leave as measured):

1. the offline run and ssrbias-replay --dds onto a fresh --mode replay daemon
   give equal outputs: the summary (estimates, transponders, every counter,
   the ADS-B block), the estimates CSV, and the corrected CSV row by row,
   statuses included (the as-measured rows too);
2. the same file replayed a second time onto the same daemon gives the
   offline outputs again: each replayed stream starts from the daemon's
   starting state, not from the previous stream's;
3. the wild stamps matter: the run without them gives other estimates (the
   check above could not pass by a file that never exercises the horizon).

Helpers (daemon, configs, comparisons, teardown) from dds_loopback_test.py.
"""
import argparse
import csv
import json
import math
import os
import random
import shutil
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import dds_loopback_test as lt  # noqa: E402

# (fraction of the file, seconds added to the row's time_s): hours ahead and
# behind, beyond estimation.clock_window_s.
WILD = [(0.10, 7200.0), (0.25, -3600.0), (0.40, 36000.0), (0.55, 7200.0), (0.70, -7200.0), (0.85, 3600.0)]


def add_wild_stamps(path):
    """Edits the plot file in place: the WILD rows, one NaN time, one unknown
    radar. Returns the number of rows changed."""
    with open(path) as f:
        rows = list(csv.reader(f))
    head, body = rows[0], rows[1:]
    t, radar = head.index("time_s"), head.index("radar")
    for frac, dt in WILD:
        row = body[int(frac * len(body))]
        row[t] = repr(float(row[t]) + dt)
    body[int(0.33 * len(body))][t] = "nan"
    body[int(0.66 * len(body))][radar] = "R9"
    with open(path, "w", newline="") as f:
        csv.writer(f, lineterminator="\n").writerows([head] + body)
    return len(WILD) + 2


def compare_rows(name, a_path, b_path):
    """Row by row, every text column (status, identities) equal, every number
    within 1e-9 relative (1e-9 absolute near 0; 1e-8 m for a delay): a
    corrected range of 180 km differs by ~1e-9 m through the deg<->rad
    conversions at the interface."""
    with open(a_path) as f:
        A = list(csv.reader(f))
    with open(b_path) as f:
        B = list(csv.reader(f))
    if A[0] != B[0] or len(A) != len(B):
        lt.fail("%s: header or row count differ (%d vs %d rows)" % (name, len(A) - 1, len(B) - 1))
    worst = 0.0
    for i, (x, y) in enumerate(zip(A[1:], B[1:]), start=2):
        for col, u, v in zip(A[0], x, y):
            fu, fv = lt.to_float(u), lt.to_float(v)
            if fu is None or fv is None or col == "status":
                if u != v:
                    lt.fail("%s line %d column %s: %r offline, %r over DDS" % (name, i, col, u, v))
                continue
            if fu == fv or (math.isnan(fu) and math.isnan(fv)):
                continue
            d = abs(fu - fv) / max(lt.DELAY_SCALE_M if col == "transponder_bias_m" else 1.0, abs(fu), abs(fv))
            if not d <= 1e-9:
                lt.fail("%s line %d column %s: %r offline, %r over DDS" % (name, i, col, u, v))
            worst = max(worst, d)
    lt.log("%s: %d rows equal (max relative diff %.3g)" % (name, len(A) - 1, worst))
    return A


def differences(w, off, dds):
    """--measure: how far the DDS outputs are from the offline ones (the
    largest relative difference of an estimate, rows whose status differs)."""
    def rows(path):
        with open(path) as f:
            return list(csv.reader(f))
    A, B = rows(w(off + "_est.csv")), rows(w(dds + "_est.csv"))
    worst = 0.0
    for x, y in zip(A[1:], B[1:]):
        for col, u, v in zip(A[0], x, y):
            fu, fv = lt.to_float(u), lt.to_float(v)
            if col in ("block", "time_s") or fu is None or fv is None or fu == fv:
                continue
            if math.isfinite(fu) and math.isfinite(fv) and max(abs(fu), abs(fv)) > 0:
                worst = max(worst, abs(fu - fv) / max(abs(fu), abs(fv)))
    C, D = rows(w(off + "_cor.csv")), rows(w(dds + "_cor.csv"))
    s = C[0].index("status")
    status = sum(1 for x, y in zip(C[1:], D[1:]) if x[s] != y[s])
    return worst, len(A) - len(B), status, len(C) - len(D)


def compare_outputs(tag, w, off, dds):
    a, b = json.load(open(w(off + ".json"))), json.load(open(w(dds + ".json")))
    lt.compare_json("summary (%s)" % tag, a, b)
    if "adsb" not in a:
        lt.fail("%s: the offline summary has no adsb block: the file exercises no ADS-B" % tag)
    lt.compare_csv("estimates (%s)" % tag, w(off + "_est.csv"), w(dds + "_est.csv"))
    A = compare_rows("corrected (%s)" % tag, w(off + "_cor.csv"), w(dds + "_cor.csv"))
    statuses = {}
    s = A[0].index("status")
    for row in A[1:]:
        statuses[row[s]] = statuses.get(row[s], 0) + 1
    return a, statuses


def main():
    ap = argparse.ArgumentParser()
    for a in ("--daemon", "--replay", "--sim", "--scenario", "--profiles", "--work"):
        ap.add_argument(a, required=True)
    ap.add_argument("--domain", type=int, default=0)
    ap.add_argument("--measure", action="store_true",
                    help="print how far the DDS runs are from offline instead of checking (e.g. older binaries)")
    args = ap.parse_args()
    args.profiles = os.path.realpath(args.profiles)
    domain = args.domain or random.SystemRandom().randint(100, 230)
    lt.log("DDS domain %d" % domain)
    shutil.rmtree(args.work, ignore_errors=True)
    os.makedirs(args.work)
    w = lambda f: os.path.join(args.work, f)
    env = dict(os.environ)
    env["FASTRTPS_DEFAULT_PROFILES_FILE"] = args.profiles
    try:
        lt.run([args.sim, "--scenario", args.scenario, "--out", w("data"), "--adsb", w("data/adsb.csv")], env)
        shutil.copy(w("data/plots.csv"), w("data/plots_clean.csv"))
        changed = add_wild_stamps(w("data/plots.csv"))
        cfg = w("config.yaml")
        lt.write_config(w("data/config.yaml"), cfg, domain, args.profiles)
        inputs = ["--config", cfg, "--tracks", w("data/tracks.csv"), "--adsb", w("data/adsb.csv")]
        outputs = lambda tag: ["--summary", w(tag + ".json"), "--estimates", w(tag + "_est.csv"),
                               "--corrected", w(tag + "_cor.csv")]
        lt.run([args.replay] + inputs + ["--plots", w("data/plots.csv")] + outputs("off"), env)
        lt.run([args.replay] + inputs + ["--plots", w("data/plots_clean.csv"), "--summary", w("clean.json")], env)

        d = lt.Daemon(args.daemon, cfg, env, w("daemon.log"))
        for run in ("dds1", "dds2"):
            lt.run([args.replay] + inputs + ["--plots", w("data/plots.csv"), "--dds", "--speed", "0"] + outputs(run),
                   env, timeout=300)
        text = d.stop()
        if "abandoned" in text:
            lt.fail("the daemon abandoned a stream:\n" + text[-2000:])

        if args.measure:
            for run in ("dds1", "dds2"):
                worst, est_rows, status, cor_rows = differences(w, "off", run)
                lt.log("MEASURE %s vs offline: estimates max relative difference %.3g (%d rows fewer), corrected rows "
                       "%d fewer, %d with another status" % (run, worst, est_rows, cor_rows, status))
            return 0

        # 1. offline = DDS on the first stream; 2. and on the second.
        off, statuses = compare_outputs("first stream", w, "off", "dds1")
        compare_outputs("second stream on the same daemon", w, "off", "dds2")
        needed = {"clock_outlier", "not_finite", "unknown_radar"}
        if not needed <= set(statuses):
            lt.fail("corrected statuses %s: the file should exercise %s" % (statuses, sorted(needed)))

        # 3. the wild stamps change the run (so the equality above tests the horizon).
        clean = json.load(open(w("clean.json")))
        moved = max(abs(clean["radars"][r]["range_bias_m"] - off["radars"][r]["range_bias_m"]) for r in off["radars"])
        if moved == 0.0:
            lt.fail("the wild stamps changed no estimate: the file does not exercise the track horizon")
        lt.log("%d plot rows edited (6 wild stamps, a NaN time, an unknown radar); offline = DDS on two streams in a "
               "row onto one daemon: summary, estimates, corrected rows with statuses %s; the wild stamps move the "
               "range bias by up to %.3f m against the clean file" % (changed, statuses, moved))
        lt.log("PASS")
        return 0
    finally:
        lt.stop_all(domain)


if __name__ == "__main__":
    sys.exit(main())
