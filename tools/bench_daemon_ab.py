#!/usr/bin/python3
"""Two ssrbiasd builds, interleaved (A B A B ...) on the same host in the same
run: the daemon's CPU per plot and the plot-in -> corrected-out latency at a
fixed rate, each run against a freshly started daemon (bench_daemon.one_run).
The median of each side is what compares: interleaving spreads the host's
load over both alike. DDS on loopback only (as bench_daemon.py).

Usage:
  /usr/bin/python3 tools/bench_daemon_ab.py --a OLD_BUILD --b NEW_BUILD [--rate 20000] [--rounds 5]
The bench client (ssrbias-dds-bench) is B's for both sides.
"""
import argparse
import os
import random
import socket
import statistics
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bench_daemon  # noqa: E402
from bench_common import ROOT  # noqa: E402


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--a", required=True, help="build directory A (before)")
    ap.add_argument("--b", required=True, help="build directory B (after)")
    ap.add_argument("--rate", type=int, default=20000)
    ap.add_argument("--duration", type=float, default=5.0)
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--aircraft", type=int, default=200)
    ap.add_argument("--work", default="/tmp/ssrbias-bench-ab")
    ap.add_argument("--profiles", default=os.path.join(ROOT, "config", "dds_profiles_loopback.xml"))
    args = ap.parse_args()
    args.rt = 0
    args.domain = random.SystemRandom().randint(100, 230)
    os.makedirs(args.work, exist_ok=True)
    profiles = os.path.realpath(args.profiles)
    config = os.path.join(args.work, "bench.yaml")
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        port = sock.getsockname()[1]
    with open(config, "w") as f:
        f.write(bench_daemon.CONFIG % (args.domain, profiles, port))
    env = dict(os.environ)
    env["FASTRTPS_DEFAULT_PROFILES_FILE"] = profiles
    args.bench = os.path.join(args.b, "tests", "integration", "ssrbias-dds-bench")
    side = {"A": [], "B": []}
    for k in range(args.rounds):
        for name, build in (("A", args.a), ("B", args.b)):
            args.daemon = os.path.join(build, "apps", "ssrbiasd")
            r = bench_daemon.one_run(args, env, config, args.rate, args.duration, warmup=1.0)
            side[name].append(r)
            print("round %d %s: %.2f µs daemon CPU/plot, p50 %.0f µs p99 %.0f µs, lost %d, zero loss %s (load %.1f)"
                  % (k + 1, name, r["daemon_cpu_s_per_Mplots"], r["latency_us"]["p50"], r["latency_us"]["p99"],
                     r["lost"], r["zero_loss"], r["load_avg"]), flush=True)
    print("\n| build | daemon CPU per plot (median) | latency p50 (median) | latency p99 (median) | runs zero loss |")
    print("|---|---|---|---|---|")
    for name in ("A", "B"):
        rs = side[name]
        print("| %s | %.2f µs | %.0f µs | %.0f µs | %d/%d |"
              % (name, statistics.median(r["daemon_cpu_s_per_Mplots"] for r in rs),
                 statistics.median(r["latency_us"]["p50"] for r in rs),
                 statistics.median(r["latency_us"]["p99"] for r in rs),
                 sum(1 for r in rs if r["zero_loss"]), len(rs)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
