#!/usr/bin/python3
"""The metrics endpoint of a running ssrbiasd, over loopback only.

The daemon listens for HTTP on 127.0.0.1 (a free port) and for DDS on the
loopback profile (tests/dds/dds_loopback_test.py's set-up, whose helpers this
reuses). What it shows:
  1. before any input /health answers 503 and the counters are zero;
  2. during a replay /health answers 200 ("inputs_live": true);
  3. after a replay of a file with known counts, /metrics has, per radar, the
     file's plots received, in and corrected out; the offline run's pairs,
     blocks and rejections; the last block's estimates and sigma equal to the
     offline estimates (1e-9); the latency histograms count every corrected
     plot, cumulatively;
  4. bad live samples show under their radar and reason;
  5. when the inputs stop /health turns 503 with "inputs_live": false
     within ops.health_input_timeout_s (2 s here), the loop still alive;
  6. a port already in use is refused at start-up: one line naming
     ops.metrics_listen, exit 2.
"""
import argparse
import csv
import json
import os
import random
import shutil
import socket
import subprocess
import sys
import time
import urllib.error
import urllib.request

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import dds_loopback_test as t  # noqa: E402
from dds_loopback_test import fail, log, run  # noqa: E402

HEALTH_TIMEOUT_S = 2.0


def free_port():
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def get(port, path):
    """(status, body) of GET http://127.0.0.1:port/path."""
    try:
        with urllib.request.urlopen("http://127.0.0.1:%d%s" % (port, path), timeout=5) as r:
            return r.status, r.read().decode()
    except urllib.error.HTTPError as e:
        return e.code, e.read().decode()


def scrape(port):
    status, text = get(port, "/metrics")
    if status != 200:
        fail("/metrics answered %d" % status)
    samples, types = {}, {}
    for line in text.splitlines():
        if line.startswith("# TYPE "):
            _, _, name, typ = line.split(" ", 3)
            types[name] = typ
        elif line and not line.startswith("#"):
            key, value = line.rsplit(" ", 1)
            samples[key] = float(value)
    return samples, types


def radar_counts(plots_csv):
    counts = {}
    with open(plots_csv) as f:
        rows = csv.DictReader(line for line in f if not line.startswith("#"))
        for row in rows:
            counts[row["radar"]] = counts.get(row["radar"], 0) + 1
    return counts


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--daemon", required=True)
    ap.add_argument("--replay", required=True)
    ap.add_argument("--probe", required=True)
    ap.add_argument("--profiles", required=True)
    ap.add_argument("--domain", type=int, default=0)
    ap.add_argument("--work", required=True)
    args = ap.parse_args()
    args.profiles = os.path.realpath(args.profiles)
    if args.domain == 0:
        args.domain = random.SystemRandom().randint(100, 230)
    shutil.rmtree(args.work, ignore_errors=True)
    os.makedirs(args.work)
    env = dict(os.environ)
    env["FASTRTPS_DEFAULT_PROFILES_FILE"] = args.profiles
    w = args.work
    log("DDS domain %d, profiles %s" % (args.domain, args.profiles))
    try:
        data = os.path.join(w, "data")
        t.builtin_scenario(data)
        port = free_port()
        cfg = os.path.join(w, "config.yaml")
        t.write_config(os.path.join(data, "config.yaml"), cfg, args.domain, args.profiles,
                       ops="  metrics_listen: 127.0.0.1:%d\n  health_input_timeout_s: %g\n" % (port, HEALTH_TIMEOUT_S))
        plots = os.path.join(data, "plots.csv")
        inputs = ["--config", cfg, "--plots", plots, "--tracks", os.path.join(data, "tracks.csv")]
        run([args.replay] + inputs + ["--summary", os.path.join(w, "offline_summary.json"),
                                      "--estimates", os.path.join(w, "offline_estimates.csv")], env)
        summary = json.load(open(os.path.join(w, "offline_summary.json")))
        per_radar = radar_counts(plots)

        d = t.Daemon(args.daemon, cfg, env, os.path.join(w, "daemon.log"))
        if "metrics on http://127.0.0.1:%d/metrics" % port not in d.text():
            fail("the daemon did not log its metrics address:\n" + d.text())

        # 1. nothing yet (the processing loop starts just after the "running" line)
        for _ in range(50):
            status, body = get(port, "/health")
            h = json.loads(body)
            if h["processing_alive"]:
                break
            time.sleep(0.05)
        if status != 503 or h["status"] != "unhealthy" or h["inputs_live"] or not h["processing_alive"]:
            fail("/health before any input: %d %s" % (status, body))
        log("/health before any input: 503 %s" % body.strip())
        s, types = scrape(port)
        for rid in per_radar:
            if s['ssrbias_plots_in_total{radar="%s"}' % rid] != 0:
                fail("plots before the replay")
        if get(port, "/nope")[0] != 404:
            fail("/nope should be 404")

        # 2. + 3. a replay at 300x (2 s of wall time): healthy during it
        rp = subprocess.Popen([args.replay] + inputs + ["--dds", "--speed", "300"], env=env,
                              stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        t.PROCS.append(rp)
        healthy_during = None
        while rp.poll() is None:
            status, body = get(port, "/health")
            if status == 200:
                healthy_during = body
            time.sleep(0.1)
        out = rp.stdout.read()
        log(out.rstrip())
        if rp.returncode != 0:
            fail("replay exit %d" % rp.returncode)
        if healthy_during is None or not json.loads(healthy_during)["inputs_live"]:
            fail("/health never answered 200 during the replay")
        log("/health during the replay: 200 %s" % healthy_during.strip())
        rl = t.replay_line(out)

        s, types = scrape(port)
        n = summary["counts"]
        total_in = total_out = 0
        for rid, count in per_radar.items():
            got = {k: s['ssrbias_plots_%s_total{radar="%s"}' % (k, rid)] for k in ("received", "in", "out")}
            if got != {"received": count, "in": count, "out": count}:
                fail("radar %s: %s, the file has %d plots" % (rid, got, count))
            total_in += got["in"]
            total_out += got["out"]
            rejected = sum(v for k, v in s.items() if k.startswith('ssrbias_plots_rejected_total{radar="%s"' % rid))
            if rejected != 0:
                fail("radar %s: %d rejected, none offline" % (rid, rejected))
        if total_in != n["plots"] or total_out != int(rl["corrected_expected"]):
            fail("plots in %d (offline %d), out %d (the daemon says it published %s)" % (total_in, n["plots"], total_out,
                                                                             rl["corrected_expected"]))
        for key, want in (("ssrbias_pairs_total", n["pairs"]), ("ssrbias_blocks_total", n["blocks"]),
                          ("ssrbias_input_dropped_total", 0), ("ssrbias_sequence_gaps_total", 0)):
            if s[key] != want:
                fail("%s = %g, expected %g" % (key, s[key], want))
        if "pairs_gated" in n and s["ssrbias_pairs_gated_total"] != n["pairs_gated"]:
            fail("gated %g vs %g" % (s["ssrbias_pairs_gated_total"], n["pairs_gated"]))
        log("counters equal the file's and the offline run's: %s plots in/out per radar, %d pairs, %d blocks, 0 rejected"
            % (per_radar, n["pairs"], n["blocks"]))

        last = {}
        for row in csv.DictReader(open(os.path.join(w, "offline_estimates.csv"))):
            last[row["radar"]] = row
        for rid, row in last.items():
            for metric, col in (("ssrbias_range_bias_meters", "range_bias_m"),
                                ("ssrbias_range_bias_sigma_meters", "sigma_range_bias_m"),
                                ("ssrbias_range_gain", "range_gain"),
                                ("ssrbias_range_gain_sigma", "sigma_range_gain"),
                                ("ssrbias_azimuth_bias_degrees", "azimuth_bias_deg"),
                                ("ssrbias_azimuth_bias_sigma_degrees", "sigma_azimuth_bias_deg")):
                got = s['%s{radar="%s"}' % (metric, rid)]
                if not t.close(got, float(row[col])):
                    fail("%s{radar=%s} = %r, offline last block %s" % (metric, rid, got, row[col]))
            if s['ssrbias_estimate_status{radar="%s",status="%s"}' % (rid, row["status"])] != 1:
                fail("status of %s is not %s" % (rid, row["status"]))
        if s["ssrbias_block"] != int(row["block"]):
            fail("ssrbias_block %g, offline %s" % (s["ssrbias_block"], row["block"]))
        log("estimates and sigma of block %s equal the offline run's (1e-9), status %s"
            % (row["block"], row["status"]))

        if types.get("ssrbias_stage_latency_seconds") != "histogram":
            fail("no latency histogram")
        for stage in ("queue", "process", "write", "total"):
            count = s['ssrbias_stage_latency_seconds_count{stage="%s"}' % stage]
            buckets = sorted(((float(k.split('le="')[1].rstrip('"}')), v) for k, v in s.items()
                              if k.startswith('ssrbias_stage_latency_seconds_bucket{stage="%s",' % stage)))
            values = [v for _, v in buckets]
            if values != sorted(values) or values[-1] != count:
                fail("%s histogram not cumulative: %s" % (stage, buckets))
            if count != total_out:
                fail("%s histogram counts %g plots, %d out" % (stage, count, total_out))
        p50 = next(le for le, v in buckets if v >= 0.5 * count)
        p99 = next(le for le, v in buckets if v >= 0.99 * count)
        log("latency plot-in -> corrected-out over %d plots: p50 <= %g s, p99 <= %g s (bucket bounds)"
            % (count, p50, p99))

        # 4. bad live input, counted by radar and reason
        run([args.probe, "--config", cfg, "bad-input", "--timeout", "5"], env, timeout=40)
        r1 = sorted(per_radar)[0]
        time.sleep(0.3)
        s, _ = scrape(port)
        for reason in ("edge_radar_topic_mismatch", "not_finite", "azimuth_out_of_range", "negative_range"):
            key = 'ssrbias_plots_rejected_total{radar="%s",reason="%s"}' % (r1, reason)
            if s[key] != 1:
                fail("%s = %g, the probe sent one" % (key, s[key]))
        if s["ssrbias_tracks_rejected_total"] != 1 or s['ssrbias_plots_received_total{radar="%s"}' % r1] != per_radar[r1] + 5:
            fail("probe: tracks rejected %g, %s received %g" % (s["ssrbias_tracks_rejected_total"], r1,
                                                              s['ssrbias_plots_received_total{radar="%s"}' % r1]))
        log("bad live samples counted under %s by reason" % r1)

        # 5. inputs stop: unhealthy within the timeout
        t0 = time.time()
        while True:
            status, body = get(port, "/health")
            if status == 503:
                break
            if time.time() - t0 > HEALTH_TIMEOUT_S + 3:
                fail("/health still %d %s %.1f s after the last input" % (status, body, time.time() - t0))
            time.sleep(0.1)
        h = json.loads(body)
        if h["inputs_live"] or not h["processing_alive"] or h["last_plot_age_s"] < HEALTH_TIMEOUT_S:
            fail("/health after the inputs stopped: %s" % body)
        log("/health after the inputs stopped: 503 %s" % body.strip())
        s, _ = scrape(port)
        if s["ssrbias_healthy"] != 0 or s["ssrbias_inputs_live"] != 0:
            fail("ssrbias_healthy / ssrbias_inputs_live still 1")

        # 6. the port is taken (by our own daemon): a second one refuses to start
        p = run([args.daemon, "--config", cfg], env, timeout=30, check=False)
        lines = [l for l in p.stderr.splitlines() if l.strip() and ": " in l and "ssrbiasd:" in l]
        if p.returncode != 2 or not lines or "ops.metrics_listen" not in lines[-1]:
            fail("second daemon on a taken port: exit %d, %r" % (p.returncode, p.stderr))
        log("port in use refused at start-up, exit 2: %s" % lines[-1])
        d.stop()
        log("PASS")
        return 0
    finally:
        for proc in t.PROCS:
            if proc.poll() is None:
                proc.kill()
                proc.wait()
        t.shm_clean(args.domain)


if __name__ == "__main__":
    try:
        sys.exit(main())
    except AssertionError as e:
        print("FAIL: %s" % e, flush=True)
        sys.exit(1)
