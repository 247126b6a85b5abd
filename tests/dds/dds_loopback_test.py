#!/usr/bin/python3
"""Integration test of ssrbiasd and ssrbias-replay --dds over loopback.

All DDS traffic stays on this host: the config written here loads
config/dds_profiles_loopback.xml (builtin transports off, SHM + UDPv4 on
127.0.0.1, unicast discovery with initial peers on 127.0.0.1) on a test-only
domain id; FASTRTPS_DEFAULT_PROFILES_FILE points at the same file. Teardown
stops every process this test started and runs `fastdds shm clean`.

What it shows:
  1. the DDS run's estimates equal the offline run's on the same file to 1e-9
     (and the summary and corrected files too), with single plots (--batch 0)
     and with batches (the default, and small span-closed batches paced);
  2. every plot comes out corrected exactly once;
  3. a subscriber started after the first block receives the current
     BiasEstimate at once;
  4. bad live samples are counted, not fatal; a good live plot is corrected;
  5. SIGTERM stops the daemon cleanly (exit 0); a paced replay (--speed) gives
     the same estimates as the full-speed one; with --scenario-wgs84 the
     equality holds for system.projection wgs84 too;
  6. plots that carry only the Mode S address with tracks that carry the
     track number and the address: the daemon's estimates equal the offline
     run's and every plot is served by a track (ServiceStatus);
  7. (--startup-errors-only) a bad profile / config is refused with one line,
     exit 2; so are the replay's bad --batch / --batch-span values and a
     participant it cannot make.
"""
import argparse
import csv
import json
import math
import os
import random
import shutil
import signal
import subprocess
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools"))
from dds_shm import shm_clean  # noqa: E402

TOL = 1e-9
PROCS = []


def log(msg):
    print(msg, flush=True)


def stop_all(domain):
    """Kills every process a test started (PROCS) and cleans its domain's shared memory."""
    for proc in PROCS:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    shm_clean(domain)


def fail(msg):
    raise AssertionError(msg)


# ---------------------------------------------------------------- processes

def run(cmd, env, timeout=120, check=True):
    log("$ " + " ".join(cmd))
    p = subprocess.run(cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, timeout=timeout)
    if p.stdout.strip():
        log(p.stdout.rstrip())
    if p.stderr.strip():
        log(p.stderr.rstrip())
    if check and p.returncode != 0:
        fail("exit %d: %s" % (p.returncode, " ".join(cmd)))
    return p


class Daemon:
    def __init__(self, exe, config, env, logpath):
        self.logpath = logpath
        self.logfile = open(logpath, "w")
        log("$ %s --config %s &" % (exe, config))
        self.proc = subprocess.Popen([exe, "--config", config], env=env, stdout=self.logfile,
                                     stderr=subprocess.STDOUT)
        PROCS.append(self.proc)
        deadline = time.time() + 15
        while time.time() < deadline:
            if "ssrbiasd running" in self.text():
                return
            if self.proc.poll() is not None:
                fail("ssrbiasd exited %d at start:\n%s" % (self.proc.returncode, self.text()))
            time.sleep(0.05)
        fail("ssrbiasd did not start:\n" + self.text())

    def text(self):
        if not self.logfile.closed:
            self.logfile.flush()
        with open(self.logpath) as f:
            return f.read()

    def stop(self):
        t0 = time.time()
        self.proc.send_signal(signal.SIGTERM)
        try:
            rc = self.proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            fail("ssrbiasd did not stop within 10 s of SIGTERM")
        self.logfile.close()
        log("ssrbiasd stopped in %.2f s with exit %d" % (time.time() - t0, rc))
        if rc != 0:
            fail("ssrbiasd exit %d after SIGTERM:\n%s" % (rc, self.text()))
        if "ssrbiasd stopped" not in self.text():
            fail("no clean-stop line in the daemon log")
        return self.text()


# ---------------------------------------------------------------- data

def builtin_scenario(out):
    """Two radars 200 km apart, ten aircraft, 10 min (the paper's §8 shape), seeded."""
    os.makedirs(out, exist_ok=True)
    rng = random.Random(2004)
    radars = [("R1", -100000.0, 100.0, 3.1646e-4, 0.04), ("R2", 100000.0, -60.0, 2.1097e-4, -0.03)]
    aircraft = []
    for a in range(10):
        x, y = rng.uniform(-250e3, 250e3), rng.uniform(-250e3, 250e3)
        hd, v = rng.uniform(0, 2 * math.pi), rng.uniform(130, 250)
        aircraft.append((str(1001 + a), x, y, v * math.sin(hd), v * math.cos(hd), 50.0 if a == 0 else 0.0))
    phase = {(r, a): rng.uniform(0, 4) for r in range(2) for a in range(10)}
    plots = []
    for r, (rid, rx, dr, k, dth) in enumerate(radars):
        for a, (tid, x0, y0, vx, vy, b) in enumerate(aircraft):
            t = phase[(r, a)]
            while t < 600:
                x, y = x0 + vx * t, y0 + vy * t
                R = math.hypot(x - rx, y)
                rm = (1 + k) * R + dr + b + rng.gauss(0, 30)
                az = (math.degrees(math.atan2(x - rx, y)) + dth + rng.gauss(0, 0.05)) % 360.0
                plots.append((t, rid, rm, az, tid))
                t += 4.0
    plots.sort()
    with open(os.path.join(out, "plots.csv"), "w") as f:
        f.write("time_s,radar,range_m,azimuth_deg,track_id\n")
        for p in plots:
            f.write("%.6f,%s,%.3f,%.6f,%s\n" % p)
    with open(os.path.join(out, "tracks.csv"), "w") as f:
        f.write("time_s,track_id,vx_mps,vy_mps\n")
        for s in range(600):
            for (tid, _, _, vx, vy, _) in aircraft:
                f.write("%d,%s,%.3f,%.3f\n" % (s, tid, vx + rng.gauss(0, 1), vy + rng.gauss(0, 1)))
    with open(os.path.join(out, "config.yaml"), "w") as f:
        f.write("system:\n  projection: flat\nradars:\n")
        for rid, rx, *_ in radars:
            f.write("  - id: %s\n    position: {x_m: %g, y_m: 0}\n    sigma_range_m: 30\n"
                    "    sigma_azimuth_deg: 0.05\n    max_range_m: 474000\n    scan_period_s: 4\n" % (rid, rx))
        f.write("estimation:\n  block_period_s: 60\n  estimator: mse\n  scheme: 4\n  combination: bayes\n"
                "transponder:\n  enabled: true\n")


def drop_top_level(text, keys):
    """The YAML text without the top-level blocks `keys` (no YAML library needed)."""
    out, skipping = [], False
    for line in text.splitlines():
        top = line[:1].isalpha()
        if top:
            skipping = line.split(":")[0].strip() in keys
        if not skipping:
            out.append(line)
    return "\n".join(out) + "\n"


def write_config(base_yaml, path, domain, profiles, status_period=1.0, checkpoint=None, ops=None,
                 mode="replay", dds_extra=""):
    """ops: the text of the ops section's keys (default: the metrics endpoint
    off, so that concurrent test runs on one host cannot collide on a port).
    mode: dds.mode — replay by default, since these daemons serve
    ssrbias-replay --dds (a live daemon refuses replayed streams)."""
    text = drop_top_level(open(base_yaml).read(), {"dds", "logging", "state", "ops"})
    text += ("\n# DDS on loopback only (test).\ndds:\n  domain_id: %d\n  profiles_file: %s\n"
             "  participant_profile: ssrbias_participant\n  mode: %s\n%s"
             "logging:\n  level: info\n  status_period_s: %g\n"
             % (domain, profiles, mode, dds_extra, status_period))
    text += "ops:\n" + (ops if ops is not None else '  metrics_listen: ""\n')
    if checkpoint:
        text += "state:\n  checkpoint: %s\n" % checkpoint
    with open(path, "w") as f:
        f.write(text)


# ---------------------------------------------------------------- comparisons

def close(a, b):
    """Equal to 1e-9 relatively (1e-15 absolutely at 0): the DDS run differs
    from the offline one by the deg<->rad conversions at the interface, ~1 ulp,
    and by the order of a few floating-point sums (a range bias of 82 m was
    measured 1.0e-9 m apart, 1.2e-11 relative, on the time-bias network with
    ADS-B). Relative, so that a range gain of 3e-4 is held to 3e-13."""
    d = abs(a - b)
    return a == b or d <= TOL * max(abs(a), abs(b)) or d <= 1e-15


def to_float(s):
    try:
        return float(s)
    except ValueError:
        return None


def compare_csv(name, a_path, b_path, key_columns=None):
    with open(a_path) as f:
        A = list(csv.reader(f))
    with open(b_path) as f:
        B = list(csv.reader(f))
    if A[0] != B[0]:
        fail("%s: headers differ: %s vs %s" % (name, A[0], B[0]))
    if len(A) != len(B):
        fail("%s: %d rows offline, %d over DDS" % (name, len(A) - 1, len(B) - 1))
    worst_abs = worst_rel = 0.0
    for i, (x, y) in enumerate(zip(A[1:], B[1:]), start=2):
        for col, u, v in zip(A[0], x, y):
            fu, fv = to_float(u), to_float(v)
            if fu is None or fv is None or (key_columns and col in key_columns):
                if u != v:
                    fail("%s line %d column %s: %r offline, %r over DDS" % (name, i, col, u, v))
                continue
            if not close(fu, fv):
                fail("%s line %d column %s: %r offline, %r over DDS (beyond %g)" % (name, i, col, u, v, TOL))
            d = abs(fu - fv)
            worst_abs = max(worst_abs, d)
            if d:
                worst_rel = max(worst_rel, d / max(abs(fu), abs(fv)))
    log("%s: %d rows equal (max |diff| %.3g, max rel %.3g)" % (name, len(A) - 1, worst_abs, worst_rel))
    return A, B


# A transponder delay near 0 is known to its σ (metres), not to a nanometre:
# its difference is judged against this scale. Measured: 8e-10 m with ADS-B
# taken as white, 1.6e-9 m with the default adsb.error_tau_s, 1.1e-9 m on
# the bias-step network.
DELAY_SCALE_M = 10.0


def delay_close(a, b):
    return a == b or abs(a - b) <= TOL * max(DELAY_SCALE_M, abs(a), abs(b))


def compare_json(name, a, b, path=""):
    if isinstance(a, dict):
        if set(a) != set(b):
            fail("%s%s: keys differ: %s vs %s" % (name, path, sorted(a), sorted(b)))
        for k in a:
            compare_json(name, a[k], b[k], path + "." + k)
    elif isinstance(a, list):
        if len(a) != len(b):
            fail("%s%s: lengths differ" % (name, path))
        for i, (x, y) in enumerate(zip(a, b)):
            compare_json(name, x, y, "%s[%d]" % (path, i))
    elif isinstance(a, (int, float)) and not isinstance(a, bool):
        same = delay_close if ".transponders." in path and path.endswith(".bias_m") else close
        if not same(float(a), float(b)):
            fail("%s%s: %r offline, %r over DDS" % (name, path, a, b))
    elif a != b:
        fail("%s%s: %r offline, %r over DDS" % (name, path, a, b))


def replay_line(stdout):
    for line in stdout.splitlines():
        if line.startswith("dds-replay:"):
            f = line.split()[1:]
            return {f[i]: f[i + 1] for i in range(0, len(f) - 1, 2)}
    fail("no dds-replay line")


# ---------------------------------------------------------------- checks

def check_exactly_once(off_rows, dds_rows, replay):
    header = off_rows[0]
    t, r = header.index("time_s"), header.index("radar")
    keys = [(row[t], row[r]) for row in dds_rows[1:]]
    if len(keys) != len(set(keys)):
        fail("a plot came out corrected more than once")
    if set(keys) != {(row[t], row[r]) for row in off_rows[1:]}:
        fail("the corrected plots over DDS are not the offline ones")
    n = len(off_rows) - 1
    if int(replay["corrected_received"]) != n or int(replay["corrected_expected"]) != n:
        fail("corrected plots: %s received, %s published by the daemon, %d offline"
             % (replay["corrected_received"], replay["corrected_expected"], n))
    for k in ("corrected_duplicates", "daemon_gaps", "daemon_dropped", "estimates_missing"):
        if int(replay[k]) != 0:
            fail("%s = %s" % (k, replay[k]))
    log("every plot corrected exactly once: %d plots in, %d corrected out, 0 duplicates, 0 lost"
        % (int(replay["plots_published"]), n))


def check_late_subscriber(probe, config, env, est_rows):
    header = est_rows[0]
    last = {}
    for row in est_rows[1:]:
        last[row[header.index("radar")]] = dict(zip(header, row))
    p = run([probe, "--config", config, "late-bias", "--timeout", "5"], env, timeout=30)
    got = [json.loads(l) for l in p.stdout.splitlines() if l.startswith("{")]
    if len(got) != len(last):
        fail("late subscriber: %d radars answered, %d expected" % (len(got), len(last)))
    for g in got:
        if not g["received"]:
            fail("late subscriber: nothing on ssr/bias/%s" % g["radar"])
        e = last[g["radar"]]
        if g["samples"] != 1:
            fail("late subscriber: %s received %d samples, expected only the current one" % (g["radar"], g["samples"]))
        if g["block"] != int(e["block"]):
            fail("late subscriber: %s block %d, current is %s" % (g["radar"], g["block"], e["block"]))
        for k in ("range_bias_m", "range_gain", "azimuth_bias_deg"):
            if not close(g[k], float(e[k])):
                fail("late subscriber: %s %s %r, current %s" % (g["radar"], k, g[k], e[k]))
        # Discovery of the daemon takes up to one announcement period (0.5 s in
        # the loopback profile); once matched the current sample must follow at once.
        # (matched_after_s is polled every 10 ms: it may come after the sample)
        discovery = min(g["after_s"], max(0.0, g["matched_after_s"]))
        delivery = g["after_s"] - discovery
        if g["after_s"] > 2.0 or delivery > 0.25:
            fail("late subscriber: %s matched after %.3f s, sample after %.3f s"
                 % (g["radar"], g["matched_after_s"], g["after_s"]))
        log("late subscriber: ssr/bias/%s delivered block %d (the current one, and only it) %.3f s after the "
            "reader was created (%.3f s of it discovery)" % (g["radar"], g["block"], g["after_s"], discovery))


def startup_errors(args, env):
    work = args.work
    base = os.path.join(work, "base.yaml")
    with open(base, "w") as f:
        f.write("radars:\n  - id: R1\n    position: {x_m: 0, y_m: 0}\n"
                "  - id: R2\n    position: {x_m: 200000, y_m: 0}\n")
    cases = [
        ("missing profile file", os.path.join(work, "nope.xml"), "ssrbias_participant", "dds.profiles_file"),
        ("unknown participant profile", args.profiles, "no_such_profile", "dds.participant_profile"),
    ]
    for what, profiles, profile, needle in cases:
        cfg = os.path.join(work, "bad.yaml")
        text = open(base).read() + ("dds:\n  domain_id: %d\n  profiles_file: %s\n  participant_profile: %s\n"
                                    % (args.domain, profiles, profile))
        with open(cfg, "w") as f:
            f.write(text)
        p = run([args.daemon, "--config", cfg], env, timeout=30, check=False)
        lines = [l for l in p.stderr.splitlines() if l.strip()]
        if p.returncode != 2 or len(lines) != 1 or needle not in lines[0]:
            fail("%s: expected exit 2 and one line naming %s, got exit %d: %r" % (what, needle, p.returncode, lines))
        log("%s: refused at start-up, exit 2: %s" % (what, lines[0]))
    p = run([args.daemon, "--bogus"], env, check=False)
    if p.returncode != 2:
        fail("--bogus: exit %d" % p.returncode)
    p = run([args.daemon, "--help"], env, check=False)
    if p.returncode != 0 or "usage" not in p.stdout:
        fail("--help")
    p = run([args.daemon, "--config", os.path.join(work, "missing.yaml")], env, check=False)
    if p.returncode != 2:
        fail("missing config: exit %d" % p.returncode)
    # The replay's batch options are refused before any DDS entity exists.
    cfg = os.path.join(work, "good.yaml")
    with open(cfg, "w") as f:
        f.write(open(base).read() + "dds:\n  domain_id: %d\n  profiles_file: %s\n" % (args.domain, args.profiles))
    plots = os.path.join(work, "plots.csv")
    with open(plots, "w") as f:
        f.write("time_s,radar,range_m,azimuth_deg\n1.0,R1,100000,10\n")
    for extra, needle in ((["--batch", "257"], "--batch"), (["--batch", "-1"], "--batch"),
                          (["--batch-span", "-0.5"], "--batch-span"),
                          (["--batch-span", "nan"], "--batch-span"),
                          (["--batch-span", "3", "--speed", "2"], "more than 1 s")):
        p = run([args.replay, "--config", cfg, "--plots", plots, "--dds"] + extra, env, timeout=30, check=False)
        lines = [l for l in p.stderr.splitlines() if l.strip()]
        if p.returncode != 2 or not lines or needle not in lines[-1]:
            fail("replay %s: expected exit 2 naming %s, got exit %d: %r" % (" ".join(extra), needle, p.returncode, lines))
        log("replay %s refused: %s" % (" ".join(extra), lines[-1]))
    p = run([args.replay, "--config", cfg, "--plots", plots, "--batch", "8"], env, timeout=30, check=False)
    if p.returncode != 2:
        fail("--batch without --dds: exit %d" % p.returncode)
    # A participant the replay cannot make is refused as the daemon's is.
    cfg = os.path.join(work, "bad_replay.yaml")
    with open(cfg, "w") as f:
        f.write(open(base).read() + "dds:\n  domain_id: %d\n  profiles_file: %s\n"
                % (args.domain, os.path.join(work, "nope.xml")))
    p = run([args.replay, "--config", cfg, "--plots", plots, "--dds"], env, timeout=30, check=False)
    lines = [l for l in p.stderr.splitlines() if l.strip()]
    if p.returncode != 2 or len(lines) != 1 or "dds.profiles_file" not in lines[0]:
        fail("replay --dds, missing profile file: expected exit 2 and one line naming dds.profiles_file, "
             "got exit %d: %r" % (p.returncode, lines))
    log("replay --dds, missing profile file: refused, exit 2: %s" % lines[0])


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--daemon", required=True)
    ap.add_argument("--replay", required=True)
    ap.add_argument("--probe", required=True)
    ap.add_argument("--sim")
    ap.add_argument("--scenario")
    ap.add_argument("--scenario-wgs84")
    ap.add_argument("--profiles", required=True)
    ap.add_argument("--domain", type=int, required=True, help="DDS domain id; 0 = a random one in [100, 230]")
    ap.add_argument("--work", required=True)
    ap.add_argument("--startup-errors-only", action="store_true")
    args = ap.parse_args()
    args.profiles = os.path.realpath(args.profiles)
    if args.domain == 0:
        # RUN_SERIAL keeps the DDS tests of one ctest apart; a random domain
        # keeps this run apart from another build's ctest on the same host.
        args.domain = random.SystemRandom().randint(100, 230)
    log("DDS domain %d, profiles %s" % (args.domain, args.profiles))

    shutil.rmtree(args.work, ignore_errors=True)
    os.makedirs(args.work)
    env = dict(os.environ)
    # Any participant, even one made without our explicit profile, gets the loopback QoS.
    env["FASTRTPS_DEFAULT_PROFILES_FILE"] = args.profiles
    try:
        if args.startup_errors_only:
            startup_errors(args, env)
            log("PASS")
            return 0
        w = args.work
        data = os.path.join(w, "data")
        if args.sim and args.scenario:
            run([args.sim, "--scenario", args.scenario, "--out", data], env)
        else:
            builtin_scenario(data)
        cfg = os.path.join(w, "config.yaml")
        write_config(os.path.join(data, "config.yaml"), cfg, args.domain, args.profiles)
        inputs = ["--config", cfg, "--plots", os.path.join(data, "plots.csv"), "--tracks",
                  os.path.join(data, "tracks.csv")]
        outputs = lambda tag: ["--summary", os.path.join(w, tag + "_summary.json"),
                               "--estimates", os.path.join(w, tag + "_estimates.csv"),
                               "--corrected", os.path.join(w, tag + "_corrected.csv")]

        # 1. offline reference
        run([args.replay] + inputs + outputs("offline"), env)

        # 2. the same file over DDS, full speed, single plots (--batch 0:
        #    ssr/plots/<radar> in, tracker/corrected_plots out), into a fresh daemon
        d = Daemon(args.daemon, cfg, env, os.path.join(w, "daemon0.log"))
        p = run([args.replay] + inputs + outputs("single") + ["--dds", "--speed", "0", "--batch", "0"], env,
                timeout=120)
        rl = replay_line(p.stdout)
        if int(rl["batches_published"]) != 0:
            fail("--batch 0 published %s batches" % rl["batches_published"])
        compare_csv("estimates (single plots)", os.path.join(w, "offline_estimates.csv"),
                    os.path.join(w, "single_estimates.csv"), key_columns={"block", "radar", "status"})
        c_off, c_dds = compare_csv("corrected (single plots)", os.path.join(w, "offline_corrected.csv"),
                                   os.path.join(w, "single_corrected.csv"))
        compare_json("summary (single plots)", json.load(open(os.path.join(w, "offline_summary.json"))),
                     json.load(open(os.path.join(w, "single_summary.json"))))
        check_exactly_once(c_off, c_dds, rl)
        d.stop()

        #    and batched (the default, --batch 256: ssr/plot_batches/<radar>
        #    in, tracker/corrected_plot_batches out; at --speed 0 no data-time
        #    span: batches close when full, at a flow-control wait, at the end),
        #    into a fresh daemon
        d = Daemon(args.daemon, cfg, env, os.path.join(w, "daemon1.log"))
        p = run([args.replay] + inputs + outputs("dds") + ["--dds", "--speed", "0"], env, timeout=120)
        rl = replay_line(p.stdout)
        nb, npub = int(rl["batches_published"]), int(rl["plots_published"])
        if not 0 < nb < npub / 4:
            fail("batched replay: %d batches for %d plots" % (nb, npub))
        log("batched: %d plots in %d batches" % (npub, nb))
        est_off, _ = compare_csv("estimates", os.path.join(w, "offline_estimates.csv"),
                                 os.path.join(w, "dds_estimates.csv"), key_columns={"block", "radar", "status"})
        if len(est_off) < 3:
            fail("too few blocks to compare")
        cor_off, cor_dds = compare_csv("corrected", os.path.join(w, "offline_corrected.csv"),
                                       os.path.join(w, "dds_corrected.csv"))
        compare_json("summary", json.load(open(os.path.join(w, "offline_summary.json"))),
                     json.load(open(os.path.join(w, "dds_summary.json"))))
        log("summary: equal")
        check_exactly_once(cor_off, cor_dds, rl)

        # 3. a front-end that starts after the blocks
        check_late_subscriber(args.probe, cfg, env, est_off)

        # 4. bad live input is counted, not fatal
        p = run([args.probe, "--config", cfg, "bad-input", "--timeout", "5"], env, timeout=40)
        log("bad input counted at the edge / by the pipeline; the good live plot came back corrected")

        # 5. clean stop
        text = d.stop()
        if "status: plots in" not in text:
            fail("no status line in the daemon log")

        # 6. paced replay into a fresh daemon: the same estimates
        d = Daemon(args.daemon, cfg, env, os.path.join(w, "daemon2.log"))
        t0 = time.time()
        #    (small batches closed by their data-time span: 0.5 s of data,
        #    1.7 ms at 300x)
        p = run([args.replay] + inputs + ["--estimates", os.path.join(w, "paced_estimates.csv"),
                                          "--corrected", os.path.join(w, "paced_corrected.csv"),
                                          "--dds", "--speed", "300", "--batch", "64", "--batch-span", "0.5"],
                env, timeout=120)
        rl = replay_line(p.stdout)
        if not int(rl["plots_published"]) / 64 < int(rl["batches_published"]) < int(rl["plots_published"]):
            fail("paced batches: %s batches for %s plots, expected more than full ones (closed by span)"
                 % (rl["batches_published"], rl["plots_published"]))
        compare_csv("corrected (paced, batched)", os.path.join(w, "offline_corrected.csv"),
                    os.path.join(w, "paced_corrected.csv"))
        log("paced replay (600 s of data at 300x) took %.2f s" % (time.time() - t0))
        compare_csv("estimates (paced)", os.path.join(w, "offline_estimates.csv"),
                    os.path.join(w, "paced_estimates.csv"), key_columns={"block", "radar", "status"})
        d.stop()

        # 7a. plots with only the Mode S address, as a CAT048-fed front-end
        #     publishes them, and tracks with the track number and the
        #     address, as the tracker does: the daemon links them exactly as
        #     the offline run (core/track_links.hpp), and ServiceStatus says
        #     every plot was served by a track.
        if args.sim and args.scenario:
            with open(os.path.join(data, "plots.csv")) as f:
                rows = list(csv.reader(f))
            ti, ri = rows[0].index("track_id"), rows[0].index("radar")
            per_radar = {}
            with open(os.path.join(w, "plots_address.csv"), "w", newline="") as f:
                out = csv.writer(f, lineterminator="\n")
                out.writerow(rows[0])
                for r in rows[1:]:
                    r[ti] = ""
                    per_radar[r[ri]] = per_radar.get(r[ri], 0) + 1
                    out.writerow(r)
            ainputs = ["--config", cfg, "--plots", os.path.join(w, "plots_address.csv"), "--tracks",
                       os.path.join(data, "tracks.csv")]
            run([args.replay] + ainputs + outputs("offline_address"), env)
            d = Daemon(args.daemon, cfg, env, os.path.join(w, "daemon_address.log"))
            run([args.replay] + ainputs + outputs("dds_address") + ["--dds", "--speed", "0"], env, timeout=120)
            d.stop()
            compare_csv("estimates (address-only plots)", os.path.join(w, "offline_address_estimates.csv"),
                        os.path.join(w, "dds_address_estimates.csv"), key_columns={"block", "radar", "status"})
            sa = json.load(open(os.path.join(w, "dds_address_summary.json")))
            compare_json("summary (address-only plots)",
                         json.load(open(os.path.join(w, "offline_address_summary.json"))), sa)
            for radar, e in sa["radars"].items():
                if e.get("plots_served_by_track") != per_radar[radar]:
                    fail("daemon, address-only plots: %s has %s plots served by a track of %d"
                         % (radar, e.get("plots_served_by_track"), per_radar[radar]))
            log("address-only plots: the daemon links them to the tracks; every plot served")

        # 7. system.projection wgs84 (the geo layer's projection in the daemon
        #    as in the offline replay): the same equality.
        if args.sim and args.scenario_wgs84:
            data84 = os.path.join(w, "data_wgs84")
            run([args.sim, "--scenario", args.scenario_wgs84, "--out", data84], env)
            cfg84 = os.path.join(w, "config_wgs84.yaml")
            write_config(os.path.join(data84, "config.yaml"), cfg84, args.domain, args.profiles)
            in84 = ["--config", cfg84, "--plots", os.path.join(data84, "plots.csv"), "--tracks",
                    os.path.join(data84, "tracks.csv")]
            run([args.replay] + in84 + outputs("offline84"), env)
            d = Daemon(args.daemon, cfg84, env, os.path.join(w, "daemon3.log"))
            p = run([args.replay] + in84 + outputs("dds84") + ["--dds", "--speed", "0"], env, timeout=120)
            compare_csv("estimates (wgs84)", os.path.join(w, "offline84_estimates.csv"),
                        os.path.join(w, "dds84_estimates.csv"), key_columns={"block", "radar", "status"})
            c_off, c_dds = compare_csv("corrected (wgs84)", os.path.join(w, "offline84_corrected.csv"),
                                       os.path.join(w, "dds84_corrected.csv"))
            compare_json("summary (wgs84)", json.load(open(os.path.join(w, "offline84_summary.json"))),
                         json.load(open(os.path.join(w, "dds84_summary.json"))))
            check_exactly_once(c_off, c_dds, replay_line(p.stdout))
            d.stop()
        # 8. restart: nothing estimated is lost. The daemon writes its
        #    checkpoint after every block; a restarted daemon resumes from it.
        state = os.path.join(w, "state")
        cfgs = os.path.join(w, "config_state.yaml")
        write_config(os.path.join(data, "config.yaml"), cfgs, args.domain, args.profiles, checkpoint=state)
        d = Daemon(args.daemon, cfgs, env, os.path.join(w, "daemon4.log"))
        run([args.replay] + ["--config", cfgs] + inputs[2:] +
            ["--estimates", os.path.join(w, "state_estimates.csv"), "--dds", "--speed", "0"], env, timeout=120)
        d.stop()
        if not os.path.exists(state):
            fail("no checkpoint written at %s" % state)
        radars = {}
        for line in open(state):
            f = line.split()
            if f and f[0] == "radar":
                radars[f[1]] = float(f[3])
        last = {}
        for row in csv.DictReader(open(os.path.join(w, "offline_estimates.csv"))):
            last[row["radar"]] = float(row["range_bias_m"])
        for rid, v in last.items():
            if rid not in radars or not close(radars[rid], v):
                fail("checkpoint range bias of %s: %s, last block %s" % (rid, radars.get(rid), v))
        log("checkpoint holds the last block's estimates of %d radars" % len(radars))
        d = Daemon(args.daemon, cfgs, env, os.path.join(w, "daemon5.log"))
        text = d.stop()
        if "resumed from" not in text:
            fail("the restarted daemon did not resume from its checkpoint:\n" + text)
        log("restarted daemon resumed from the checkpoint")
        log("PASS")
        return 0
    finally:
        stop_all(args.domain)


if __name__ == "__main__":
    try:
        sys.exit(main())
    except AssertionError as e:
        print("FAIL: %s" % e, flush=True)
        sys.exit(1)
