#!/usr/bin/python3
"""kill -9 loop over DDS: ssrbiasd with state.checkpoint,
fed by ssrbias-replay --dds, killed at random moments and restarted.

All DDS traffic stays on this host (config/dds_profiles_loopback.xml, a
test-only domain id, FASTRTPS_DEFAULT_PROFILES_FILE the same file); teardown
kills what this test started and runs `fastdds shm clean`.

The data (a shipped scenario, simulated) is cut into consecutive time
segments, one replay per daemon life: a life replays its segment at --speed
and is killed (SIGKILL) at a seeded random moment — while replaying, right
after its start (around the resume and the start-up write), or the moment a
checkpoint write is in progress (the test-only hook
SSRBIAS_TEST_CHECKPOINT_PAUSE_MS holds each write between the temporary
file's fsync and its rename; the test kills when a temporary file appears).
What the segment had after the kill is lost, as in a real crash. The last
life replays its segment to the end and stops cleanly.

Asserted:
  1. every restart resumes the full state (its log line), none is refused;
  2. after every kill the checkpoint parses with its record counts and its
     FNV-1a checksum (never torn, never partial) — temporaries left by a kill
     inside a write are removed by the next start;
  3. at the end, σ of every term (each radar's ΔR, K, Δθ; each aircraft's
     delay) ≥ the uninterrupted run's (the offline replay of all the data,
     equal to an uninterrupted daemon to 1e-9, dds_loopback_test.py);
  4. a file cut short is refused, moved aside to <state>.rejected-1 with a
     logged line, and the daemon starts from no estimate.
"""
import argparse
import json
import math
import os
import random
import re
import shutil
import signal
import subprocess
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools"))
from dds_shm import shm_clean  # noqa: E402

PROCS = []


def log(msg):
    print(msg, flush=True)


def fail(msg):
    raise AssertionError(msg)


def run(cmd, env, timeout=120):
    log("$ " + " ".join(cmd))
    p = subprocess.run(cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, timeout=timeout)
    if p.returncode != 0:
        fail("exit %d: %s\n%s%s" % (p.returncode, " ".join(cmd), p.stdout, p.stderr))
    return p


# ------------------------------------------------------------- checkpoint file

def fnv1a64(data):
    h = 1469598103934665603
    for c in data:
        h ^= c
        h = (h * 1099511628211) & 0xFFFFFFFFFFFFFFFF
    return h


def parse_checkpoint(path):
    """The file's records, or an AssertionError if it is torn or partial
    (src/io/checkpoint.cpp: the end line's counts and checksum)."""
    data = open(path, "rb").read()
    if not data.endswith(b"\n"):
        fail("%s: does not end with a line break (torn)" % path)
    body_end = data.rstrip(b"\n").rfind(b"\n") + 1
    end = data[body_end:].decode().split()
    if not end or end[0] != "end" or len(end) != 6:
        fail("%s: no version 4 end line (partial): %r" % (path, data[body_end:][:80]))
    lines = data[:body_end].decode().splitlines()
    if lines[0] != "ssrbias-checkpoint 4":
        fail("%s: header %r" % (path, lines[0]))
    kinds = {"radar": 0, "transponder": 0, "aircraft": 0, "state": 0}
    radars, transponders, blocks = {}, {}, None
    for line in lines[1:]:
        f = line.split()
        if f[0] == "blocks":
            blocks = int(f[1])
        elif f[0] in kinds:
            kinds[f[0]] += 1
            if f[0] == "radar":
                cov = [float(v) for v in f[6:15]]
                radars[f[1]] = {"x": [float(v) for v in f[3:6]], "sigma": [math.sqrt(cov[0]), math.sqrt(cov[4]),
                                                                           math.sqrt(cov[8])], "status": f[2]}
            elif f[0] == "transponder":
                transponders[f[1]] = {"bias_m": float(f[2]), "sigma_m": float(f[3]), "updates": int(f[5])}
            elif f[0] == "state" and int(f[2]) != len(f) - 3:
                fail("%s: state %s has %d values, says %s" % (path, f[1], len(f) - 3, f[2]))
        else:
            fail("%s: unknown line %r" % (path, f[0]))
    counts = [int(v) for v in end[1:5]]
    if counts != [kinds["radar"], kinds["transponder"], kinds["aircraft"], kinds["state"]]:
        fail("%s: counts %s, end line says %s" % (path, kinds, counts))
    if "%016x" % fnv1a64(data[:body_end]) != end[5]:
        fail("%s: checksum mismatch" % path)
    if kinds["state"] == 0:
        fail("%s: no full state" % path)
    return {"blocks": blocks, "radars": radars, "transponders": transponders, "size": len(data)}


# ------------------------------------------------------------- data

def split_csv(path, out_dir, stem, edges):
    """Rows of a CSV with time_s first, cut at the times `edges` (one file per segment)."""
    with open(path) as f:
        header = f.readline()
        rows = f.readlines()
    files = [os.path.join(out_dir, "%s_%02d.csv" % (stem, k)) for k in range(len(edges) - 1)]
    outs = [open(p, "w") for p in files]
    for o in outs:
        o.write(header)
    k = 0
    for row in rows:
        t = float(row.split(",", 1)[0])
        while k + 1 < len(edges) - 1 and t >= edges[k + 1]:
            k += 1
        outs[k].write(row)
    for o in outs:
        o.close()
    return files


def write_config(base_yaml, path, domain, profiles, checkpoint, block_period_s):
    out, skipping = [], False
    replaced = False
    for line in open(base_yaml).read().splitlines():
        if line[:1].isalpha():
            skipping = line.split(":")[0].strip() in {"dds", "logging", "state", "ops"}
        if skipping:
            continue
        m = re.match(r"^(\s*)block_period_s:", line)
        if m:
            line = "%sblock_period_s: %g" % (m.group(1), block_period_s)
            replaced = True
        out.append(line)
    if not replaced:
        fail("no estimation.block_period_s in %s" % base_yaml)
    text = "\n".join(out) + "\n"
    text += ("\n# DDS on loopback only (test).\ndds:\n  domain_id: %d\n  profiles_file: %s\n"
             "  participant_profile: ssrbias_participant\n  mode: replay\nlogging:\n  level: info\n  status_period_s: 0.2\n"
             "ops:\n  metrics_listen: \"\"\nstate:\n  checkpoint: %s\n" % (domain, profiles, checkpoint))
    with open(path, "w") as f:
        f.write(text)


# ------------------------------------------------------------- daemon

class Daemon:
    def __init__(self, exe, config, env, logpath):
        self.logpath = logpath
        self.logfile = open(logpath, "w")
        self.proc = subprocess.Popen([exe, "--config", config], env=env, stdout=self.logfile,
                                     stderr=subprocess.STDOUT)
        PROCS.append(self.proc)

    def text(self):
        if not self.logfile.closed:
            self.logfile.flush()
        with open(self.logpath) as f:
            return f.read()

    def wait_running(self, timeout=15):
        deadline = time.time() + timeout
        while time.time() < deadline:
            if "ssrbiasd running" in self.text():
                return
            if self.proc.poll() is not None:
                fail("ssrbiasd exited %d at start:\n%s" % (self.proc.returncode, self.text()))
            time.sleep(0.01)
        fail("ssrbiasd did not start:\n" + self.text())

    def kill9(self):
        self.proc.send_signal(signal.SIGKILL)
        self.proc.wait()
        self.logfile.close()

    def stop(self):
        self.proc.send_signal(signal.SIGTERM)
        try:
            rc = self.proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            fail("ssrbiasd did not stop within 10 s of SIGTERM")
        self.logfile.close()
        if rc != 0:
            fail("ssrbiasd exit %d after SIGTERM:\n%s" % (rc, self.text()))
        return self.text()


def temporaries(state):
    d, base = os.path.split(state)
    return [n for n in os.listdir(d) if n.startswith(base + ".tmp.")]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--daemon", required=True)
    ap.add_argument("--replay", required=True)
    ap.add_argument("--sim", required=True)
    ap.add_argument("--scenario", required=True)
    ap.add_argument("--profiles", required=True)
    ap.add_argument("--domain", type=int, required=True, help="DDS domain id; 0 = a random one in [100, 230]")
    ap.add_argument("--work", required=True)
    ap.add_argument("--kills", type=int, default=21)
    ap.add_argument("--seed", type=int, default=9009)
    ap.add_argument("--speed", type=float, default=25.0)
    ap.add_argument("--block-period", type=float, default=10.0)
    ap.add_argument("--pause-ms", type=int, default=120)
    args = ap.parse_args()
    args.profiles = os.path.realpath(args.profiles)
    if args.domain == 0:
        args.domain = random.SystemRandom().randint(100, 230)
    rng = random.Random(args.seed)
    log("DDS domain %d, profiles %s, seed %d" % (args.domain, args.profiles, args.seed))
    t_start = time.time()
    shutil.rmtree(args.work, ignore_errors=True)
    os.makedirs(args.work)
    env = dict(os.environ)
    env["FASTRTPS_DEFAULT_PROFILES_FILE"] = args.profiles
    denv = dict(env)
    denv["SSRBIAS_TEST_CHECKPOINT_PAUSE_MS"] = str(args.pause_ms)
    try:
        w = args.work
        data = os.path.join(w, "data")
        run([args.sim, "--scenario", args.scenario, "--out", data], env)
        sdir = os.path.join(w, "state")
        os.makedirs(sdir)
        state = os.path.join(sdir, "checkpoint")
        cfg = os.path.join(w, "config.yaml")
        write_config(os.path.join(data, "config.yaml"), cfg, args.domain, args.profiles, state, args.block_period)
        plots, tracks = os.path.join(data, "plots.csv"), os.path.join(data, "tracks.csv")

        # The uninterrupted run: the offline replay of all the data.
        ref_json = os.path.join(w, "uninterrupted_summary.json")
        run([args.replay, "--config", cfg, "--plots", plots, "--tracks", tracks, "--summary", ref_json], env)
        ref = json.load(open(ref_json))

        # Lives: kills + the last one; the ones killed at start replay nothing.
        lives = args.kills + 1
        modes = []
        for k in range(lives - 1):
            modes.append("in_write" if k % 3 == 1 else ("at_start" if k % 5 == 3 else "random"))
        modes.append("finish")
        replaying = [k for k in range(lives) if modes[k] != "at_start"]
        with open(plots) as f:
            f.readline()
            times = [float(l.split(",", 1)[0]) for l in f]
        t0, t1 = min(times), max(times) + 1e-6
        edges = [t0 + (t1 - t0) * i / len(replaying) for i in range(len(replaying) + 1)]
        seg_plots = split_csv(plots, data, "plots", edges)
        seg_tracks = split_csv(tracks, data, "tracks", edges)
        log("%d lives, %d kills (%s), %d segments of %.1f s of data, block period %g s, replay at %gx, "
            "checkpoint writes held %d ms" % (lives, args.kills, ", ".join("%s %d" % (m, modes.count(m)) for m in
                                                                            ("random", "in_write", "at_start")),
                                              len(replaying), edges[1] - edges[0], args.block_period, args.speed,
                                              args.pause_ms))

        resumes = refused = in_write = tmp_removed = 0
        seg = 0
        sizes = []
        for k in range(lives):
            existed = os.path.exists(state)
            tmps_before = temporaries(state)
            d = Daemon(args.daemon, cfg, denv, os.path.join(w, "daemon_%02d.log" % k))
            if modes[k] == "at_start":
                after = rng.uniform(0.02, 0.4)
                time.sleep(after)
                d.kill9()
                what = "killed %.0f ms after its start" % (after * 1000)
            else:
                d.wait_running()
                rp = subprocess.Popen([args.replay, "--config", cfg, "--plots", seg_plots[seg], "--tracks",
                                       seg_tracks[seg], "--dds", "--speed", "%g" % args.speed], env=env,
                                      stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
                PROCS.append(rp)
                seg += 1
                what = ""
                if modes[k] == "random":
                    time.sleep(rng.uniform(0.8, 3.0))  # the replay connects in ~1 s, then publishes
                    d.kill9()
                    what = "killed at a random moment"
                elif modes[k] == "in_write":
                    deadline = time.time() + 8.0
                    while time.time() < deadline and not (set(temporaries(state)) - set(tmps_before)):
                        time.sleep(0.002)
                    d.kill9()
                    what = "killed inside a checkpoint write"
                if modes[k] != "finish":
                    rp.kill()
                    rp.wait()
                else:
                    out, _ = rp.communicate(timeout=120)
                    if rp.returncode != 0:
                        fail("the last replay failed (%d):\n%s" % (rp.returncode, out))
                    d.stop()
                    what = "replayed its segment to the end, stopped"
            text = open(d.logpath).read()
            # (1) every restart resumes, none refused
            if "moved aside" in text:
                refused += 1
                fail("life %d: the checkpoint was refused:\n%s" % (k, text))
            if existed:
                if re.search(r"resumed from .*\(full state\)", text):
                    resumes += 1
                elif modes[k] == "at_start" and "ssrbiasd running" not in text and "resumed" not in text:
                    pass  # killed before the resume's log line
                else:
                    fail("life %d: did not resume the full state:\n%s" % (k, text))
            if tmps_before and set(tmps_before) & set(temporaries(state)) and "ssrbiasd running" in text:
                fail("life %d: stale temporaries %s not removed at start" % (k, tmps_before))
            if tmps_before and "ssrbiasd running" in text:
                tmp_removed += len(tmps_before)
            # (2) never torn
            left = set(temporaries(state)) - set(tmps_before)
            if left:
                in_write += 1
            if os.path.exists(state):
                c = parse_checkpoint(state)
                sizes.append(c["size"])
                log("life %2d: %-40s checkpoint: block %3d, %d bytes, intact%s" %
                    (k, what, c["blocks"], c["size"], " (a write was in progress: %s left)" % sorted(left)
                     if left else ""))
            elif existed:
                fail("life %d: the checkpoint disappeared" % k)
        if in_write < 3:
            fail("only %d kills landed inside a checkpoint write" % in_write)
        final = parse_checkpoint(state)

        # (3) σ never below the uninterrupted run's
        def ref_sigmas(r):
            e = ref["radars"][r]
            return [e["sigma_range_bias_m"], e["sigma_range_gain"], e["sigma_azimuth_bias_deg"] * math.pi / 180.0]
        worst = {"radar": 1e300, "delay": 1e300}
        for rid in ref["radars"]:
            if rid not in final["radars"]:
                fail("radar %s missing from the final checkpoint" % rid)
            for i, (su, sr) in enumerate(zip(ref_sigmas(rid), final["radars"][rid]["sigma"])):
                if sr < su * (1 - 1e-9):
                    fail("radar %s term %d: σ %.6g after the restarts < %.6g uninterrupted" % (rid, i, sr, su))
                worst["radar"] = min(worst["radar"], sr / su)
        n_delays = 0
        for aid, t in ref["transponders"].items():
            got = final["transponders"].get(aid)
            if got is None or got["updates"] == 0:
                continue  # never estimated after the losses: σ is the prior's
            n_delays += 1
            if got["sigma_m"] < t["sigma_m"] * (1 - 1e-9):
                fail("aircraft %s: delay σ %.6g after the restarts < %.6g uninterrupted" % (aid, got["sigma_m"],
                                                                                           t["sigma_m"]))
            worst["delay"] = min(worst["delay"], got["sigma_m"] / t["sigma_m"])
        log("final σ / uninterrupted σ: radars min %.4f, delays min %.4f (%d aircraft)" %
            (worst["radar"], worst["delay"], n_delays))

        # (4) a file cut short is refused and moved aside
        data_bytes = open(state, "rb").read()
        with open(state, "wb") as f:
            f.write(data_bytes[:len(data_bytes) // 2])
        d = Daemon(args.daemon, cfg, denv, os.path.join(w, "daemon_torn.log"))
        d.wait_running()
        text = d.stop()
        aside = state + ".rejected-1"
        if not os.path.exists(aside) or "moved aside to " + aside not in text or "starting from no estimate" not in text:
            fail("a torn file was not refused and moved aside:\n" + text)
        if open(aside, "rb").read() != data_bytes[:len(data_bytes) // 2]:
            fail("the moved-aside file is not the refused one")
        parse_checkpoint(state)  # the new start wrote a fresh, intact one
        log("a file cut in half: refused, moved aside to %s, fresh start" % os.path.basename(aside))
        log("%d kills (%d inside a checkpoint write), %d restarts resumed the full state, %d refused, "
            "%d stale temporaries removed, checkpoint %d-%d bytes, %.1f s" %
            (args.kills, in_write, resumes, refused, tmp_removed, min(sizes), max(sizes), time.time() - t_start))
        log("PASS")
        return 0
    finally:
        for proc in PROCS:
            if proc.poll() is None:
                proc.kill()
                proc.wait()
        shm_clean(args.domain)


if __name__ == "__main__":
    try:
        sys.exit(main())
    except AssertionError as e:
        print("FAIL: %s" % e, flush=True)
        sys.exit(1)
