#!/usr/bin/python3
"""The whole DDS loop beside the offline replay of the same file.

A 200,000-plot file of config/scenarios/throughput_4radar.yaml (4 radars, 600
manoeuvring aircraft, plots only: `ssrbias-sim --plots-only`), replayed
  * offline: `ssrbias-replay --plots P --summary --estimates --corrected`,
    plots / wall time of the process;
  * over DDS: `ssrbias-replay --dds --speed 0 [--batch N]` with the same
    outputs into a freshly started `ssrbiasd --mode replay`, recorded back
    complete (every corrected plot, every block's estimates, the summary):
    plots / loop_s, the replay's time from its first sample published to its
    last output recorded (the participant's discovery before it, ~1 s, is
    not in it; wall_s, the whole process, is printed too).
Every DDS run must be complete with zero loss (complete 1, 0 gaps, 0 drops,
0 duplicates) and its estimates and corrected files must equal the offline ones (to 1e-9).

All DDS traffic on this host: config/dds_profiles_loopback.xml on a
benchmark-only domain; /dev/shm cleaned after every run.

The file has no ADS-B feed: the offline replay runs without the ADS-B stage
(it runs only for --adsb or --asterix), and the daemon is configured alike
(adsb.enabled false, no ADS-B subscription); --adsb-stage on measures the
daemon with the stage on (the results are the same).

Usage:
  /usr/bin/python3 tools/bench_dds_replay.py --build build [--runs 5] [--plots 200000] [--single]
      [--adsb-stage off|on]
--single adds the single-plot replay (--batch 0) beside the batched one.
Prints each run, then the medians with the load average and the CPU seconds
of the replay process and of the daemon (the load-independent figure).
"""
import argparse
import os
import resource
import statistics
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from bench_common import (ROOT, Daemon, add_build_args, check_lossless, loopback_env, random_domain,  # noqa: E402
                          replay_line, same_file, write_config)


def offline(args, cfg, plots, out):
    t0 = time.time()
    subprocess.run([args.replay, "--config", cfg, "--plots", plots, "--summary", out + "_summary.json",
                    "--estimates", out + "_estimates.csv", "--corrected", out + "_corrected.csv", "--quiet"],
                   check=True)
    wall = time.time() - t0
    ru = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = ru.ru_utime + ru.ru_stime - over_dds.children_cpu
    over_dds.children_cpu = ru.ru_utime + ru.ru_stime
    return wall, cpu


def over_dds(args, env, cfg, plots, out, batch, domain):
    try:
        with Daemon([args.daemon, "--config", cfg], env, out + "_daemon.log", domain) as daemon:
            p = subprocess.Popen([args.replay, "--config", cfg, "--plots", plots, "--summary", out + "_summary.json",
                                  "--estimates", out + "_estimates.csv", "--corrected", out + "_corrected.csv",
                                  "--dds", "--speed", "0", "--batch", str(batch), "--log-level", "warn"] +
                                 (["--batch-span", str(args.batch_span)] if args.batch_span is not None else []),
                                 env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
            stdout, stderr = p.communicate(timeout=600)
            ru = resource.getrusage(resource.RUSAGE_CHILDREN)
            r = replay_line(stdout)
            if p.returncode != 0 or r["complete"] != "1":
                raise RuntimeError("incomplete DDS replay (exit %d): %s\n%s" % (p.returncode, r, stderr[-2000:]))
            # CPU of the whole replay process (its discovery and the corrected
            # file's second pass included) and of the daemon over the replay.
            r["replay_cpu_s"] = ru.ru_utime + ru.ru_stime - over_dds.children_cpu
            over_dds.children_cpu = ru.ru_utime + ru.ru_stime
            r["daemon_cpu_s"] = daemon.cpu_s()
            check_lossless(r)
            if r["corrected_received"] != r["plots_published"]:
                raise RuntimeError("%s corrected of %s plots" % (r["corrected_received"], r["plots_published"]))
            return r
    finally:
        ru = resource.getrusage(resource.RUSAGE_CHILDREN)  # the daemon, reaped: not the next run's
        over_dds.children_cpu = ru.ru_utime + ru.ru_stime


over_dds.children_cpu = 0.0


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    add_build_args(ap, "out/bench_dds_replay")
    ap.add_argument("--plots", type=int, default=200000)
    ap.add_argument("--runs", type=int, default=5)
    ap.add_argument("--batch", type=int, default=256)
    ap.add_argument("--batch-span", type=float, default=None, help="the replay's --batch-span (default: its default)")
    ap.add_argument("--single", action="store_true", help="also the single-plot replay (--batch 0)")
    ap.add_argument("--adsb-stage", choices=("off", "on"), default="off",
                    help="the daemon's adsb.enabled (default off: the file has no ADS-B feed, and the offline "
                         "replay turns the stage off for it; on measures the stage's cost)")
    args = ap.parse_args()
    args.replay = os.path.join(args.build, "apps", "ssrbias-replay")
    args.daemon = os.path.join(args.build, "apps", "ssrbiasd")
    sim = os.path.join(args.build, "apps", "ssrbias-sim")
    os.makedirs(args.work, exist_ok=True)
    data = os.path.join(args.work, "n%d" % args.plots)
    plots = os.path.join(data, "plots.csv")
    if not os.path.exists(plots):
        subprocess.run([sim, "--scenario", os.path.join(ROOT, "config", "scenarios", "throughput_4radar.yaml"),
                        "--out", data, "--plots-only", str(args.plots)], check=True, stdout=subprocess.DEVNULL)
    domain = random_domain()
    env = loopback_env()
    cfg = os.path.join(args.work, "config.yaml")
    write_config(os.path.join(data, "config.yaml"), cfg, domain, env["FASTRTPS_DEFAULT_PROFILES_FILE"],
                 adsb_enabled=args.adsb_stage == "on")
    load0 = os.getloadavg()
    w = lambda tag: os.path.join(args.work, tag)

    modes = [("batched", args.batch)] + ([("single", 0)] if args.single else [])
    off, off_cpu, res = [], [], {m: [] for m, _ in modes}
    for i in range(args.runs):  # alternately, so that other load hits every mode alike
        wall, cpu = offline(args, cfg, plots, w("offline"))
        off.append(wall)
        off_cpu.append(cpu)
        for m, b in modes:
            r = over_dds(args, env, cfg, plots, w(m), b, domain)
            if not same_file(w("offline") + "_estimates.csv", w(m) + "_estimates.csv"):
                raise RuntimeError("%s: the DDS estimates differ from the offline run's" % m)
            if not same_file(w("offline") + "_corrected.csv", w(m) + "_corrected.csv"):
                raise RuntimeError("%s: the DDS corrected file differs from the offline run's" % m)
            res[m].append(r)
            print("run %d %s: %s plots in %s batches, loop %s s, publish %s s, wall %s s, complete, 0 lost; "
                  "CPU s: replay %.2f, daemon %.2f; offline %.3f s (CPU %.2f s)"
                  % (i + 1, m, r["plots_published"], r["batches_published"], r["loop_s"], r["publish_s"], r["wall_s"],
                     r["replay_cpu_s"], r["daemon_cpu_s"], off[-1], off_cpu[-1]), flush=True)
    n = args.plots
    print("\n%d plots of throughput_4radar (4 radars, 600 aircraft, plots only), medians of %d runs, daemon "
          "adsb.enabled %s; load average at the start %.1f %.1f %.1f, at the end %.1f %.1f %.1f:"
          % (n, args.runs, "true" if args.adsb_stage == "on" else "false", *load0, *os.getloadavg()))
    print("| replay | median plots/s | median s | runs (plots/s) | median CPU s (process; + daemon) |\n"
          "|---|---:|---:|---|---:|")
    mo = statistics.median(off)
    print("| offline (`ssrbias-replay --plots`, wall) | %.0f | %.3f | %s | %.2f |"
          % (n / mo, mo, ", ".join("%.0f" % (n / t) for t in off), statistics.median(off_cpu)))
    for m, b in modes:
        loops = [float(r["loop_s"]) for r in res[m]]
        walls = [float(r["wall_s"]) for r in res[m]]
        ml = statistics.median(loops)
        span = " --batch-span %g" % args.batch_span if args.batch_span is not None and b > 0 else ""
        print("| `--dds --speed 0 --batch %d%s`, first sample out → last output recorded | %.0f | %.3f | %s | "
              "%.2f + %.2f |" % (b, span, n / ml, ml, ", ".join("%.0f" % (n / t) for t in loops),
                                statistics.median([r["replay_cpu_s"] for r in res[m]]),
                                statistics.median([r["daemon_cpu_s"] for r in res[m]])))
        print("| same, the whole process (discovery included) | %.0f | %.3f | | |"
              % (n / statistics.median(walls), statistics.median(walls)))
    for m, _ in modes:
        print("DDS/offline (%s): %.2f" % (m, mo / statistics.median([float(r["loop_s"]) for r in res[m]])))


if __name__ == "__main__":
    sys.exit(main())
