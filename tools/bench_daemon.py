#!/usr/bin/python3
"""Benchmark of ssrbiasd over DDS on loopback; figures for docs/results/service.md.

Measures, each run against a freshly started daemon:
  * plot-in -> corrected-out latency p50/p99 at fixed rates (default 2,000 and
    20,000 plots/s): ssrbias-dds-bench time-stamps each plot before write()
    and its corrected plot on arrival (same process, steady clock), so the
    figure covers both DDS hops, the queue and the processing thread;
  * the sustained rate with zero loss: a sweep of fixed rates (every plot
    sent must come back corrected, the daemon's input queue must drop none,
    and the latency must stay bounded, i.e. no backlog building up) and a
    closed-loop run (a bounded window of plots in flight) for the ceiling;
  * the daemon's CPU (utime+stime over the run, in % of one core) and peak RSS
    (VmHWM), from /proc.

All DDS traffic stays on this host: the config written here loads
config/dds_profiles_loopback.xml (builtin transports off, SHM + UDPv4 on
127.0.0.1, unicast discovery) on a benchmark-only domain, and
FASTRTPS_DEFAULT_PROFILES_FILE points at the same file. /dev/shm is cleaned
after every run.

Usage:
  /usr/bin/python3 tools/bench_daemon.py --build /work/build-dds [--quick] [--json out.json]
"""
import argparse
import json
import os
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from bench_common import CLK_TCK, ROOT, Daemon, cpu_ticks, status_kib  # noqa: E402,F401 (ROOT: bench_security)
PAGE = os.sysconf("SC_PAGE_SIZE")

CONFIG = """# ssrbias benchmark: the paper's two radars, DDS on loopback only.
system:
  projection: flat
radars:
  - id: R1
    position: {x_m: -100000, y_m: 0}
    sigma_range_m: 30
    sigma_azimuth_deg: 0.05
    max_range_m: 474000
    scan_period_s: 4
  - id: R2
    position: {x_m: 100000, y_m: 0}
    sigma_range_m: 30
    sigma_azimuth_deg: 0.05
    max_range_m: 474000
    scan_period_s: 4
estimation:
  block_period_s: 60
  estimator: mse
  scheme: 4
  combination: bayes
transponder:
  enabled: true
dds:
  domain_id: %d
  profiles_file: %s
  participant_profile: ssrbias_participant
ops:
  metrics_listen: 127.0.0.1:%d    # on, as deployed (a free port: no clash with another daemon)
logging:
  level: warn
  status_period_s: 1
"""


def one_run(args, env, config, rate, duration, warmup, window=4096, client_config=None):
    """client_config: the bench client's own config (another DDS Security
    identity, tools/bench_security.py); default the daemon's."""
    rt = ["chrt", "-f", str(args.rt)] if args.rt else []
    with Daemon(rt + [args.daemon, "--config", config], env, os.path.join(args.work, "daemon.log"), args.domain,
                settle_s=1.0, stop_timeout_s=15) as daemon:
        ticks0, t0 = cpu_ticks(daemon.pid), time.time()
        cmd = rt + [args.bench, "--config", client_config or config, "--rate", str(rate), "--duration", str(duration),
               "--warmup", str(warmup), "--aircraft", str(args.aircraft), "--window", str(window)]
        p = subprocess.run(cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                           timeout=duration + 90)
        ticks1, t1 = cpu_ticks(daemon.pid), time.time()
        hwm_kb, rss_kb = status_kib(daemon.pid, "VmHWM"), status_kib(daemon.pid, "VmRSS")
        lines = [l for l in p.stdout.splitlines() if l.startswith("{")]
        if not lines:
            raise RuntimeError("bench client failed (%d): %s" % (p.returncode, p.stderr.strip()[-500:]))
        r = json.loads(lines[-1])
        # The client's own set-up (discovery, 0.7 s settle) and drain are in
        # [t0, t1]; the daemon idles then, so CPU% is slightly understated.
        r["daemon_cpu_pct"] = 100.0 * (ticks1 - ticks0) / CLK_TCK / (t1 - t0)
        r["daemon_cpu_s_per_Mplots"] = (ticks1 - ticks0) / CLK_TCK / max(1, r["received"]) * 1e6
        r["daemon_peak_rss_mb"] = hwm_kb / 1024.0
        r["client_cpu_pct"] = 100.0 * r.get("client_cpu_s", 0.0) / (t1 - t0)
        r["daemon_rss_mb"] = rss_kb / 1024.0
        r["zero_loss"] = (r["lost"] == 0 and r["mismatched"] == 0 and r["daemon"]["dropped_queue_full"] == 0
                          and r["daemon"]["rejected"] == 0 and r["daemon"]["invalid"] == 0)
        r["load_avg"] = os.getloadavg()[0]
        return r


def fmt_latency(r):
    l = r["latency_us"]
    return "p50 %.0f µs, p99 %.0f µs (p99.9 %.0f, max %.0f)" % (l["p50"], l["p99"], l["p999"], l["max"])


def main():
    ap = argparse.ArgumentParser(description="ssrbiasd loopback benchmark")
    ap.add_argument("--build", default="/work/build-dds", help="CMake build directory")
    ap.add_argument("--profiles", default=os.path.join(ROOT, "config", "dds_profiles_loopback.xml"))
    ap.add_argument("--domain", type=int, default=0, help="DDS domain (0 = a random one in [100, 230])")
    ap.add_argument("--aircraft", type=int, default=200)
    ap.add_argument("--latency-rates", default="2000,20000")
    ap.add_argument("--latency-duration", type=float, default=20.0)
    ap.add_argument("--sweep-rates", default="40000,50000,60000,70000,80000,100000")
    ap.add_argument("--sweep-duration", type=float, default=10.0)
    ap.add_argument("--closed-loop-duration", type=float, default=10.0)
    ap.add_argument("--quick", action="store_true", help="short runs (a smoke test of the script)")
    ap.add_argument("--rt", type=int, default=0, metavar="PRIO",
                    help="run daemon and client SCHED_FIFO at this priority (chrt -f; as the unit's "
                         "CPUSchedulingPolicy=fifo option); 0 = ordinary scheduling")
    ap.add_argument("--json", help="write all results here")
    ap.add_argument("--work", default="/tmp/ssrbias-bench")
    args = ap.parse_args()
    if args.quick:
        args.latency_duration, args.sweep_duration, args.closed_loop_duration = 4.0, 3.0, 3.0
        args.sweep_rates = "50000"
    args.daemon = os.path.join(args.build, "apps", "ssrbiasd")
    args.bench = os.path.join(args.build, "tests", "integration", "ssrbias-dds-bench")
    for exe in (args.daemon, args.bench):
        if not os.access(exe, os.X_OK):
            sys.exit("missing %s: ninja -C %s ssrbiasd ssrbias-dds-bench" % (exe, args.build))
    os.makedirs(args.work, exist_ok=True)
    if args.domain == 0:
        import random
        args.domain = random.SystemRandom().randint(100, 230)
    profiles = os.path.realpath(args.profiles)
    config = os.path.join(args.work, "bench.yaml")
    with open(config, "w") as f:
        import socket
        with socket.socket() as sock:
            sock.bind(("127.0.0.1", 0))
            port = sock.getsockname()[1]
        f.write(CONFIG % (args.domain, profiles, port))
    env = dict(os.environ)
    env["FASTRTPS_DEFAULT_PROFILES_FILE"] = profiles

    results = {"host": {"cpus": os.cpu_count(), "load_avg_start": os.getloadavg()},
               "aircraft": args.aircraft, "latency": [], "sweep": [], "closed_loop": None}
    print("ssrbiasd benchmark on loopback: %d CPUs, load average %.2f at start, %d aircraft, 2 radars, %s"
          % (os.cpu_count(), os.getloadavg()[0], args.aircraft,
             "SCHED_FIFO %d" % args.rt if args.rt else "ordinary scheduling"), flush=True)
    results["rt_priority"] = args.rt

    for rate in [int(x) for x in args.latency_rates.split(",") if x]:
        r = one_run(args, env, config, rate, args.latency_duration, warmup=2.0)
        results["latency"].append(r)
        print("latency @ %6d plots/s: %s; lost %d; daemon CPU %.0f%%, peak RSS %.1f MB; client CPU %.0f%% (load %.1f)"
              % (rate, fmt_latency(r), r["lost"], r["daemon_cpu_pct"], r["daemon_peak_rss_mb"], r["client_cpu_pct"],
                 r["load_avg"]), flush=True)

    best = None
    for rate in [int(x) for x in args.sweep_rates.split(",") if x]:
        r = one_run(args, env, config, rate, args.sweep_duration, warmup=1.0)
        results["sweep"].append(r)
        # Sustained: the client really sent at the rate, every plot came back
        # and no backlog built up (p99 latency well under a second).
        sustained = r["zero_loss"] and r["send_rate"] >= 0.98 * rate and r["latency_us"]["p99"] < 100000
        r["sustained"] = sustained
        print("sweep   @ %6d plots/s: sent %.0f/s, received %d/%d, dropped %d, %s; %s; daemon CPU %.0f%%, "
              "peak RSS %.1f MB (load %.1f)"
              % (rate, r["send_rate"], r["received"], r["sent"], r["daemon"]["dropped_queue_full"],
                 "SUSTAINED, zero loss" if sustained else "not sustained", fmt_latency(r), r["daemon_cpu_pct"],
                 r["daemon_peak_rss_mb"], r["load_avg"]), flush=True)
        if sustained:
            best = r

    r = one_run(args, env, config, 0, args.closed_loop_duration, warmup=1.0)
    results["closed_loop"] = r
    print("closed loop (4096 in flight): %.0f plots/s, lost %d, %s; daemon CPU %.0f%%, peak RSS %.1f MB (load %.1f)"
          % (r["throughput"], r["lost"], fmt_latency(r), r["daemon_cpu_pct"], r["daemon_peak_rss_mb"],
             r["load_avg"]), flush=True)

    print("\n| measure | result |\n|---|---|")
    if best:
        print("| sustained, zero loss (fixed rate) | %d plots/s (%.0f%% daemon CPU, %.1f µs CPU/plot) |"
              % (best["rate_target"], best["daemon_cpu_pct"], best["daemon_cpu_s_per_Mplots"]))
    print("| closed loop, zero loss | %.0f plots/s |" % results["closed_loop"]["throughput"])
    for r in results["latency"]:
        print("| latency @ %d plots/s | p50 %.0f µs, p99 %.0f µs |"
              % (r["rate_target"], r["latency_us"]["p50"], r["latency_us"]["p99"]))
    allr = results["latency"] + results["sweep"] + [results["closed_loop"]]
    print("| daemon peak RSS | %.1f MB (max over runs) |" % max(x["daemon_peak_rss_mb"] for x in allr))
    if args.json:
        with open(args.json, "w") as f:
            json.dump(results, f, indent=2)
    return 0


if __name__ == "__main__":
    sys.exit(main())
