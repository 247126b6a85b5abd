#!/usr/bin/python3
"""Plot-in -> corrected-out latency of ssrbiasd with batches, and where it goes.

Rounds of `ssrbias-dds-bench --rate R --batch B --batch-delay-ms D` (a
batch's latency counted from its first plot, the batch delay included)
against a fresh daemon, the 2-radar, 200-aircraft configuration of
tools/bench_daemon.py, in three settings, interleaved round by round so
that other load hits each alike:
  * compressed: the bench's synthetic data time runs ~200x real time at
    20,000 plots/s, so a 60 s block fires every ~0.3 s of wall time and its
    solve sits on the plot path of the plots behind it (what the earlier
    figures measured);
  * realtime-blocks: the block period scaled by the same factor, so blocks
    fire once a minute of wall time, as live;
  * single: single-plot samples (--batch 0), realtime blocks, beside them.
For each run: the end-to-end percentiles, and from the daemon's own
/metrics histograms (ssrbias_stage_latency_seconds) the share spent inside the
service: the input queue wait (listener -> processing thread), processing
(Pipeline::Process, block solves included) and the write, p99 read from the
bucket bounds (10 µs ... 1 s, 1-2.5-5 steps). What the service does not
account for (end-to-end minus the service's total) is the two DDS hops and
the scheduling of the five threads on the path. Prints medians over the
rounds, the load average, and the commands.

All DDS traffic on this host (config/dds_profiles_loopback.xml on a
benchmark-only domain); /dev/shm cleaned after every run.

Usage:
  /usr/bin/python3 tools/bench_latency.py --build build [--rounds 3] [--rate 20000] [--batch 64]
      [--delay-ms 0.5] [--duration 8] [--rt 20]
--rt N runs daemon and client under SCHED_FIFO N (chrt; root), --nice N
under nice N (a larger CFS weight; root for N < 0), to tell scheduling from
the service.
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import urllib.request

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from bench_common import LOOPBACK_PROFILES, Daemon, add_build_args, loopback_env, random_domain  # noqa: E402
from bench_daemon import CONFIG  # noqa: E402


def free_port():
    import socket
    s = socket.socket()
    s.bind(("127.0.0.1", 0))
    port = s.getsockname()[1]
    s.close()
    return port


def histogram_p(text, stage, q):
    """Quantile q of stage's histogram (upper bucket bound, s), and its count."""
    buckets = []
    for line in text.splitlines():
        if line.startswith("ssrbias_stage_latency_seconds_bucket") and 'stage="%s"' % stage in line:
            le = line.split('le="')[1].split('"')[0]
            buckets.append((float("inf") if le == "+Inf" else float(le), float(line.rsplit(" ", 1)[1])))
    if not buckets:
        return float("nan"), 0
    buckets.sort()
    total = buckets[-1][1]
    for le, c in buckets:
        if c >= q * total:
            return le, total
    return float("inf"), total


def one_run(args, env, setting, domain):
    port = free_port()
    cfg_text = CONFIG % (domain, LOOPBACK_PROFILES, port)
    if setting != "compressed":
        # Data time per wall second at this rate: rate * scan / (radars * aircraft).
        compression = args.rate * 4.0 / (2 * args.aircraft)
        cfg_text = cfg_text.replace("block_period_s: 60", "block_period_s: %g" % (60.0 * compression))
    cfg = os.path.join(args.work, "latency_%s.yaml" % setting)
    with open(cfg, "w") as f:
        f.write(cfg_text)
    rt = ["chrt", "-f", str(args.rt)] if args.rt else (["nice", "-n", str(args.nice)] if args.nice else [])
    with Daemon(rt + [args.daemon, "--config", cfg], env, os.path.join(args.work, "daemon_%s.log" % setting), domain,
                settle_s=1.0, stop_timeout_s=15) as daemon:
        batch = 0 if setting == "single" else args.batch
        cmd = rt + [args.bench, "--config", cfg, "--rate", str(args.rate), "--duration", str(args.duration),
                    "--warmup", "1", "--aircraft", str(args.aircraft), "--batch", str(batch),
                    "--batch-delay-ms", str(args.delay_ms)]
        p = subprocess.run(cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                           timeout=args.duration + 90)
        lines = [l for l in p.stdout.splitlines() if l.startswith("{")]
        if not lines:
            raise RuntimeError("bench client failed (%d): %s" % (p.returncode, p.stderr.strip()[-500:]))
        r = json.loads(lines[-1])
        r["daemon_cpu_s"] = daemon.cpu_s()
        metrics = urllib.request.urlopen("http://127.0.0.1:%d/metrics" % port, timeout=5).read().decode()
        for stage in ("queue", "process", "write", "total"):
            r["svc_p99_" + stage], _ = histogram_p(metrics, stage, 0.99)
        r["blocks"] = r.get("daemon", {}).get("blocks", float("nan"))
        r["zero_loss"] = r["lost"] == 0 and r["mismatched"] == 0 and r["daemon"]["dropped_queue_full"] == 0
        r["load"] = os.getloadavg()[0]
        r["cmd"] = " ".join(cmd[len(rt):])
        return r


def ms(s):
    return "%.2f" % (s * 1e3) if s != float("inf") else "> 1000"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    add_build_args(ap, "out/bench_latency")
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--rate", type=float, default=20000)
    ap.add_argument("--batch", type=int, default=64)
    ap.add_argument("--delay-ms", type=float, default=0.5)
    ap.add_argument("--duration", type=float, default=8)
    ap.add_argument("--aircraft", type=int, default=200)
    ap.add_argument("--rt", type=int, default=0)
    ap.add_argument("--nice", type=int, default=0, help="run daemon and client under nice N (e.g. -10; root)")
    ap.add_argument("--settings", default="compressed,realtime-blocks,single")
    args = ap.parse_args()
    args.daemon = os.path.join(args.build, "apps", "ssrbiasd")
    args.bench = os.path.join(args.build, "tests", "integration", "ssrbias-dds-bench")
    os.makedirs(args.work, exist_ok=True)
    env = loopback_env()
    domain = random_domain()
    settings = args.settings.split(",")
    res = {s: [] for s in settings}
    loads = []
    for i in range(args.rounds):
        for s in settings:
            r = one_run(args, env, s, domain)
            res[s].append(r)
            loads.append(r["load"])
            l = r["latency_us"]
            print("round %d %-15s p50 %7.0f us  p99 %8.0f us  p99.9 %8.0f us  max %8.0f us | service p99: queue %s "
                  "process %s write %s total %s ms | blocks %s | %s | daemon CPU %.2f s | load %.1f"
                  % (i + 1, s, l["p50"], l["p99"], l["p999"], l["max"], ms(r["svc_p99_queue"]),
                     ms(r["svc_p99_process"]), ms(r["svc_p99_write"]), ms(r["svc_p99_total"]), r["blocks"],
                     "zero loss" if r["zero_loss"] else "LOSS %d" % r["lost"], r["daemon_cpu_s"], r["load"]),
                  flush=True)
    print("\n%g plots/s, batches of %d, batch delay %g ms (a batch's latency from its first plot), %d rounds, "
          "load average %.1f-%.1f (now %.1f %.1f %.1f)%s:"
          % (args.rate, args.batch, args.delay_ms, args.rounds, min(loads), max(loads), *os.getloadavg(),
             ", SCHED_FIFO %d" % args.rt if args.rt else (", nice %d" % args.nice if args.nice else "")))
    print("| setting | p50 µs | p99 µs | p99.9 µs | service p99 (queue / process / write / total), ms | zero loss |")
    print("|---|---:|---:|---:|---|---|")
    for s in settings:
        med = lambda k: statistics.median(r["latency_us"][k] for r in res[s])
        smed = lambda k: statistics.median(r["svc_p99_" + k] for r in res[s])
        print("| %s | %.0f | %.0f | %.0f | %s / %s / %s / %s | %s |"
              % (s, med("p50"), med("p99"), med("p999"), ms(smed("queue")), ms(smed("process")), ms(smed("write")),
                 ms(smed("total")), "all" if all(r["zero_loss"] for r in res[s]) else "no"))
    for s in settings:
        print("%s: %s" % (s, res[s][0]["cmd"]))


if __name__ == "__main__":
    main()
