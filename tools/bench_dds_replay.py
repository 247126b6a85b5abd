#!/usr/bin/python3
"""The whole DDS loop beside the offline replay of the same file (issue 12).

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

Usage:
  /usr/bin/python3 tools/bench_dds_replay.py --build build [--runs 5] [--plots 200000] [--single]
--single adds the single-plot replay (--batch 0) beside the batched one.
"""
import argparse
import os
import random
import resource
import signal
import statistics
import subprocess
import sys
import time

CLK_TCK = os.sysconf("SC_CLK_TCK")
HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, HERE)
from dds_shm import shm_clean  # noqa: E402


def replay_line(stdout):
    for line in stdout.splitlines():
        if line.startswith("dds-replay:"):
            f = line.split()[1:]
            return {f[i]: f[i + 1] for i in range(0, len(f) - 1, 2)}
    raise RuntimeError("no dds-replay line in:\n" + stdout)


def write_config(base, path, domain, profiles):
    keep = []
    skip = False
    for line in open(base):
        top = line[:1] not in (" ", "\t", "#", "\n", "")
        if top:
            skip = line.split(":")[0] in ("dds", "logging", "ops", "state")
        if not skip:
            keep.append(line)
    text = "".join(keep) + ("\ndds:\n  domain_id: %d\n  profiles_file: %s\n  mode: replay\n"
                            "logging:\n  level: warn\n  status_period_s: 10\nops:\n  metrics_listen: \"\"\n"
                            % (domain, profiles))
    with open(path, "w") as f:
        f.write(text)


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
    shm_clean(domain)
    log = open(out + "_daemon.log", "w")
    daemon = subprocess.Popen([args.daemon, "--config", cfg], env=env, stdout=log, stderr=subprocess.STDOUT)
    try:
        time.sleep(0.5)
        if daemon.poll() is not None:
            raise RuntimeError("ssrbiasd exited %d" % daemon.returncode)
        ticks0 = cpu_ticks(daemon.pid)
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
        r["daemon_cpu_s"] = (cpu_ticks(daemon.pid) - ticks0) / CLK_TCK
        for k in ("daemon_gaps", "daemon_dropped", "corrected_duplicates", "estimates_missing"):
            if int(r[k]) != 0:
                raise RuntimeError("%s = %s" % (k, r[k]))
        if r["corrected_received"] != r["plots_published"]:
            raise RuntimeError("%s corrected of %s plots" % (r["corrected_received"], r["plots_published"]))
        return r
    finally:
        daemon.send_signal(signal.SIGTERM)
        try:
            daemon.wait(timeout=20)
        except subprocess.TimeoutExpired:
            daemon.kill()
            daemon.wait()
        ru = resource.getrusage(resource.RUSAGE_CHILDREN)  # the daemon, reaped: not the next run's
        over_dds.children_cpu = ru.ru_utime + ru.ru_stime
        log.close()
        shm_clean(domain)


over_dds.children_cpu = 0.0


def cpu_ticks(pid):
    with open("/proc/%d/stat" % pid) as f:
        fields = f.read().rsplit(")", 1)[1].split()
    return int(fields[11]) + int(fields[12])  # utime + stime


def same_file(a, b, tol=1e-9):
    """The same rows; numbers equal to tol (relative, or absolute near 0)."""
    with open(a) as x, open(b) as y:
        for la, lb in zip(x, y):
            if la == lb:
                continue
            for fa, fb in zip(la.rstrip("\n").split(","), lb.rstrip("\n").split(",")):
                if fa == fb:
                    continue
                try:
                    va, vb = float(fa), float(fb)
                except ValueError:
                    return False
                if not abs(va - vb) <= tol * max(1.0, abs(va), abs(vb)):
                    return False
        return x.read() == "" and y.read() == ""


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--build", default="build")
    ap.add_argument("--work", default="out/bench_dds_replay")
    ap.add_argument("--plots", type=int, default=200000)
    ap.add_argument("--runs", type=int, default=5)
    ap.add_argument("--batch", type=int, default=256)
    ap.add_argument("--batch-span", type=float, default=None, help="the replay's --batch-span (default: its default)")
    ap.add_argument("--single", action="store_true", help="also the single-plot replay (--batch 0)")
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
    domain = random.SystemRandom().randint(100, 230)
    profiles = os.path.join(ROOT, "config", "dds_profiles_loopback.xml")
    cfg = os.path.join(args.work, "config.yaml")
    write_config(os.path.join(data, "config.yaml"), cfg, domain, profiles)
    env = dict(os.environ)
    env["FASTRTPS_DEFAULT_PROFILES_FILE"] = profiles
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
    print("\n%d plots of throughput_4radar (4 radars, 600 aircraft), medians of %d runs, load average %.1f:"
          % (n, args.runs, os.getloadavg()[0]))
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
