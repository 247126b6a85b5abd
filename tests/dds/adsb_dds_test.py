#!/usr/bin/python3
"""ADS-B over DDS: the ssr/adsb topic, loopback only.

The daemon and the replay use config/dds_profiles_loopback.xml on a random
test domain; teardown stops every process started here and runs
`fastdds shm clean` (helpers of dds_loopback_test.py).

1. ssrbias-replay --dds --adsb A.csv publishes every ADS-B report of the
   file (flat scenario: x_m,y_m put back on WGS-84 through system.origin),
   and the daemon takes them all and refuses none (its status line: adsb N
   (refused 0)); the run's estimates equal the offline run's with the same
   --adsb file to 1e-9 (the replay sequences the reports as the offline run
   feeds Pipeline::OnAdsb: those up to a plot's time + adsb.max_gap_s before it).
   The summary's "adsb" block (the judge's matches, the filter's members,
   probation and exclusion counts, the ADS-B reference estimates) is the
   offline one too: the daemon's ServiceStatus carries it.
2. ssrbias-replay --dds --asterix REC (CAT048 + CAT062 + CAT021, written by
   ssrbias-sim --adsb --asterix): every CAT021 report is published too, in
   the offline --asterix run's order (plots and tracks behind the reports by
   adsb.max_gap_s, io/asterix_delay.hpp): estimates, transponders and the
   "adsb" block equal the offline --asterix run's.
3. A daemon whose config is flat without system.origin refuses every report
   as adsb_not_placed: counted (refused N), one log line per period, the
   plots are served as before.
4. estimation.time_bias (time_bias_4radar, beside --scenario): the DDS
   CorrectedPlot's time_corrected_s reaches the replay's corrected CSV equal
   to the offline one, row by row, and differs from time_s (t_m - dt).
"""
import argparse
import json
import os
import random
import re
import shutil
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import dds_loopback_test as lt  # noqa: E402


def status_counts(text):
    """The counters of the daemon's last status line ("name value" pairs of
    the counter tables, zeros left out), or None before the first line."""
    lines = [l for l in text.splitlines() if "status: plots in" in l]
    if not lines:
        return None
    return {k: int(v) for k, v in re.findall(r"\b([a-z_]+) (\d+)\b", lines[-1])}


def daemon_adsb(text):
    counts = status_counts(text)
    if counts is None:
        lt.fail("no status line in the daemon's log:\n" + text[-2000:])
    return counts.get("adsb_in", 0), counts.get("adsb_invalid", 0)


def replay_field(stdout, key):
    m = re.search(r"\b%s (\d+)" % key, stdout)
    if not m:
        lt.fail("no %s in the replay's line:\n%s" % (key, stdout))
    return int(m.group(1))


def wait_for_status(d, n, timeout=10.0):
    deadline = time.time() + timeout
    while time.time() < deadline:
        # Taken by the listeners (adsb_in) and handled by the processing
        # thread (refused at the edge or given to the pipeline).
        got = status_counts(d.text())
        if got is not None and got.get("adsb_in", 0) >= n and \
                got.get("adsb_invalid", 0) + got.get("adsb_accepted", 0) >= n:
            return
        time.sleep(0.2)


def main():
    ap = argparse.ArgumentParser()
    for a in ("--daemon", "--replay", "--sim", "--scenario", "--profiles", "--work"):
        ap.add_argument(a, required=True)
    ap.add_argument("--domain", type=int, default=0)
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
        lt.run([args.sim, "--scenario", args.scenario, "--out", w("data"), "--adsb", w("data/adsb.csv"),
                "--asterix", w("data/run.ast")], env)
        n_adsb = sum(1 for _ in open(w("data/adsb.csv"))) - 1
        cfg = w("config.yaml")
        lt.write_config(w("data/config.yaml"), cfg, domain, args.profiles)
        inputs = ["--config", cfg, "--plots", w("data/plots.csv"), "--tracks", w("data/tracks.csv")]
        lt.run([args.replay] + inputs + ["--summary", w("offline.json")], env)
        lt.run([args.replay] + inputs + ["--adsb", w("data/adsb.csv"), "--summary", w("offline_adsb.json")], env)

        # 1. --dds --adsb
        d = lt.Daemon(args.daemon, cfg, env, w("daemon1.log"))
        p = lt.run([args.replay] + inputs + ["--adsb", w("data/adsb.csv"), "--dds", "--speed", "0",
                                             "--summary", w("dds.json")], env)
        if replay_field(p.stdout, "adsb_published") != n_adsb:
            lt.fail("published %d of %d ADS-B reports" % (replay_field(p.stdout, "adsb_published"), n_adsb))
        wait_for_status(d, n_adsb)
        text = d.stop()
        got, refused = daemon_adsb(text)
        if (got, refused) != (n_adsb, 0):
            lt.fail("daemon: adsb %d (refused %d), expected %d (refused 0)" % (got, refused, n_adsb))
        off, dds = json.load(open(w("offline.json"))), json.load(open(w("dds.json")))
        off_adsb = json.load(open(w("offline_adsb.json")))
        lt.compare_json("summary radars (ADS-B)", off_adsb["radars"], dds["radars"])
        lt.compare_json("summary (ADS-B)", off_adsb["transponders"], dds["transponders"], ".transponders")
        if "adsb" not in dds:
            lt.fail("--dds --adsb: the summary has no adsb block")
        lt.compare_json("adsb block (--adsb)", off_adsb["adsb"], dds["adsb"])
        f = off_adsb["adsb"]
        lt.log("--dds --adsb: adsb block = offline: %d plots matched, %d filter members, %d probation, %d excluded"
               % (f["counts"]["plots_matched"], f["in_filter"]["members"], f["in_filter"]["probation"],
                  f["in_filter"]["excluded"]))
        moved = max(abs(off_adsb["radars"][r]["range_bias_m"] - off["radars"][r]["range_bias_m"]) for r in off["radars"])
        lt.log("--dds --adsb: %d reports published, the daemon took %d, refused 0; estimates = offline --adsb "
               "(which differ from the run without ADS-B by up to %.2f m in range bias)" % (n_adsb, got, moved))

        # 2. --dds --asterix with CAT021
        d = lt.Daemon(args.daemon, cfg, env, w("daemon2.log"))
        p = lt.run([args.replay, "--config", cfg, "--asterix", w("data/run.ast"), "--dds", "--speed", "0",
                    "--summary", w("dds_ast.json")], env)
        if replay_field(p.stdout, "adsb_published") != n_adsb:
            lt.fail("--asterix: published %d of %d CAT021 reports" % (replay_field(p.stdout, "adsb_published"), n_adsb))
        wait_for_status(d, n_adsb)
        got, refused = daemon_adsb(d.stop())
        if (got, refused) != (n_adsb, 0):
            lt.fail("daemon (CAT021): adsb %d (refused %d), expected %d (refused 0)" % (got, refused, n_adsb))
        lt.run([args.replay, "--config", cfg, "--asterix", w("data/run.ast"), "--summary", w("offline_ast.json")], env)
        off_ast, dds_ast = json.load(open(w("offline_ast.json"))), json.load(open(w("dds_ast.json")))
        if "adsb" not in off_ast or "adsb" not in dds_ast:
            lt.fail("--asterix: an adsb block is missing (offline %s, DDS %s)" % ("adsb" in off_ast, "adsb" in dds_ast))
        lt.compare_json("summary radars (CAT021)", off_ast["radars"], dds_ast["radars"])
        lt.compare_json("summary (CAT021)", off_ast["transponders"], dds_ast["transponders"], ".transponders")
        lt.compare_json("adsb block (CAT021)", off_ast["adsb"], dds_ast["adsb"])
        f = off_ast["adsb"]
        lt.log("--dds --asterix: %d CAT021 reports published and taken; estimates and adsb block = offline --asterix "
               "(%d plots matched, %d filter members)" % (got, f["counts"]["plots_matched"], f["in_filter"]["members"]))

        # 3. flat without system.origin: every report refused, counted, logged
        text = re.sub(r"(?m)^  origin: .*\n", "", open(cfg).read())
        cfg_no = w("no_origin.yaml")
        open(cfg_no, "w").write(text)
        d = lt.Daemon(args.daemon, cfg_no, env, w("daemon3.log"))
        p = lt.run([args.replay] + inputs + ["--adsb", w("data/adsb.csv"), "--dds", "--speed", "0",
                                             "--summary", w("dds_no.json")], env)
        wait_for_status(d, n_adsb)
        text = d.stop()
        got, refused = daemon_adsb(text)
        if (got, refused) != (n_adsb, n_adsb):
            lt.fail("flat without origin: adsb %d (refused %d), expected all %d refused" % (got, refused, n_adsb))
        if "adsb_not_placed" not in text or "system.origin" not in text:
            lt.fail("flat without origin: no log line naming adsb_not_placed and system.origin")
        lines = text.count("ADS-B report refused")
        if not 1 <= lines <= 5:
            lt.fail("flat without origin: %d refusal lines (rate limit)" % lines)
        lt.compare_json("summary radars (no origin)", off["radars"], json.load(open(w("dds_no.json")))["radars"])
        lt.log("flat without system.origin: %d of %d refused, %d log line(s); plots served as before"
               % (refused, n_adsb, lines))

        # 4. the corrected time over DDS
        tb_scen = os.path.join(os.path.dirname(args.scenario), "time_bias_4radar.yaml")
        lt.run([args.sim, "--scenario", tb_scen, "--out", w("tb")], env)
        cfg_tb = w("tb_config.yaml")
        lt.write_config(w("tb/config.yaml"), cfg_tb, domain, args.profiles)
        tb_in = ["--config", cfg_tb, "--plots", w("tb/plots.csv"), "--tracks", w("tb/tracks.csv")]
        lt.run([args.replay] + tb_in + ["--corrected", w("tb_off.csv")], env)
        d = lt.Daemon(args.daemon, cfg_tb, env, w("daemon4.log"))
        lt.run([args.replay] + tb_in + ["--dds", "--speed", "0", "--corrected", w("tb_dds.csv")], env)
        d.stop()
        a, b = open(w("tb_off.csv")).read().splitlines(), open(w("tb_dds.csv")).read().splitlines()
        if not a[0].endswith(",status,time_corrected_s") or a[0] != b[0]:
            lt.fail("time_bias: corrected headers %r / %r" % (a[0][-40:], b[0][-40:]))
        if len(a) != len(b):
            lt.fail("time_bias: %d corrected rows offline, %d over DDS" % (len(a), len(b)))
        shifted = 0
        for i, (x, y) in enumerate(zip(a[1:], b[1:])):
            tx, ty = x.split(",")[-1], y.split(",")[-1]
            if float(tx) != float(ty):
                lt.fail("time_bias: row %d time_corrected_s %s offline, %s over DDS" % (i + 1, tx, ty))
            shifted += float(tx) != float(x.split(",")[0])
        if shifted < (len(a) - 1) // 2:
            lt.fail("time_bias: only %d of %d rows carry a corrected time" % (shifted, len(a) - 1))
        lt.log("time_bias over DDS: %d corrected rows, time_corrected_s = offline in every one, %d shifted by the "
               "radar's dt" % (len(a) - 1, shifted))
        lt.log("PASS")
        return 0
    finally:
        lt.stop_all(domain)


if __name__ == "__main__":
    sys.exit(main())
