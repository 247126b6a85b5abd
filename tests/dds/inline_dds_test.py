#!/usr/bin/python3
"""The in-line guarantee over DDS, loopback only.

  1. Replay isolation: a live daemon (dds.mode: live) with a checkpoint.
     ssrbias-replay --dds onto it is refused up front (exit 2, one line
     saying why); replay-style samples that reach it anyway (the benchmark
     client's --sequenced stream) are refused by the daemon itself — counted,
     none forwarded to the tracker, none estimated — and its checkpoint is
     byte-identical afterwards.
  2. A stopped consumer cannot block the service: a second reader of
     tracker/corrected_plots is frozen with SIGSTOP while live plots flow;
     the healthy reader still receives every plot, the daemon drops nothing.
  3. Hot standby: two live daemons on the same inputs, the primary with the
     higher dds.ownership_strength. The tracker-side reader (exclusive
     ownership) receives the primary's corrected plots; the primary is
     killed with SIGKILL mid-stream; the standby's take over within the
     liveliness lease: zero duplicates, loss within the lease's worth.
  5. Batches: plots published as PlotBatch samples come back as
     CorrectedPlotBatch samples, every one, in order, while a reader of the
     single-plot topic beside it receives every one too.
  4. Paced replay: one line stamped an hour ahead does not stall a
     --speed 20 replay (before: it slept ~14 h), and SIGTERM stops a paced
     replay at once.
"""
import argparse
import json
import os
import random
import shutil
import signal
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import dds_loopback_test as t  # noqa: E402
from dds_loopback_test import fail, log, run  # noqa: E402

# 0.25 s: a lease shorter than the scheduling hiccups of a loaded 2-core CI
# machine makes a live primary look dead (a spurious failover and back).
LEASE_S = float(os.environ.get("LEASE_S", "0.25"))


def bench(args, env, cfg, extra, timeout=120):
    p = run([args.bench, "--config", cfg] + extra, env, timeout=timeout, check=False)
    lines = [l for l in p.stdout.splitlines() if l.startswith("{")]
    if not lines:
        fail("ssrbias-dds-bench printed no result (exit %d):\n%s" % (p.returncode, p.stderr))
    return json.loads(lines[-1])


def isolation(args, env, w, data):
    state = os.path.join(w, "live_state")
    cfg = os.path.join(w, "live.yaml")
    t.write_config(os.path.join(data, "config.yaml"), cfg, args.domain, args.profiles, checkpoint=state, mode="live")
    d = t.Daemon(args.daemon, cfg, env, os.path.join(w, "live.log"))
    before = open(state, "rb").read()
    inputs = ["--config", cfg, "--plots", os.path.join(data, "plots.csv"), "--tracks", os.path.join(data, "tracks.csv")]
    p = run([args.replay] + inputs + ["--dds", "--speed", "0"], env, timeout=60, check=False)
    lines = [l for l in p.stderr.splitlines() if l.strip() and "ssrbias-replay:" in l]
    if p.returncode != 2 or len(lines) != 1 or "serves live traffic" not in lines[0]:
        fail("replay onto a live daemon: expected exit 2 and one line saying it serves live traffic, got exit %d: %r"
             % (p.returncode, p.stderr[-2000:]))
    log("replay onto a live daemon refused: %s" % lines[0])
    # Replay-style samples that reach a live daemon anyway.
    r = bench(args, env, cfg, ["--sequenced", "--rate", "500", "--duration", "1", "--warmup", "0", "--drain", "1"])
    text = d.stop()
    if r["received"] != 0:
        fail("a live daemon forwarded %d replayed plot(s) to the tracker" % r["received"])
    if "refused: this ssrbiasd serves live traffic" not in text:
        fail("the live daemon did not log the refusal:\n" + text[-3000:])
    status = r["daemon"]
    if status["plots_in"] != 0 or status["plots_out"] != 0:
        fail("replayed samples reached the live pipeline: %r" % status)
    if open(state, "rb").read() != before:
        fail("the live checkpoint changed")
    log("live daemon: %d replayed plot(s) refused, none forwarded or estimated; checkpoint byte-identical"
        % r["sent"])


def stopped_consumer(args, env, w, data):
    cfg = os.path.join(w, "consumer.yaml")
    t.write_config(os.path.join(data, "config.yaml"), cfg, args.domain, args.profiles, mode="live")
    d = t.Daemon(args.daemon, cfg, env, os.path.join(w, "consumer.log"))
    sink = subprocess.Popen([args.probe, "--config", cfg, "sink", "--timeout", "60"], env=env,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    t.PROCS.append(sink)
    if sink.stdout.readline().strip() != "matched":
        fail("the sink did not match the daemon")
    sink.send_signal(signal.SIGSTOP)
    log("second consumer of tracker/corrected_plots matched, then frozen (SIGSTOP)")
    try:
        r = bench(args, env, cfg, ["--rate", "5000", "--duration", "6", "--warmup", "1", "--drain", "10"])
    finally:
        sink.send_signal(signal.SIGCONT)
        sink.kill()
    d.stop()
    log("with a frozen consumer: sent %d, the healthy reader received %d, lost %d, daemon dropped %d, p99 %.0f us"
        % (r["sent"], r["received"], r["lost"], r["daemon"]["dropped_queue_full"], r["latency_us"]["p99"]))
    if r["lost"] != 0 or r["mismatched"] != 0 or r["daemon"]["dropped_queue_full"] != 0:
        fail("a frozen consumer cost the healthy one plots: %r" % r)
    return r


def failover(args, env, w, data):
    extra = lambda strength: "  ownership_strength: %d\n  liveliness_lease_s: %g\n" % (strength, LEASE_S)
    primary, standby = os.path.join(w, "primary.yaml"), os.path.join(w, "standby.yaml")
    t.write_config(os.path.join(data, "config.yaml"), primary, args.domain, args.profiles, mode="live",
                   dds_extra=extra(20))
    t.write_config(os.path.join(data, "config.yaml"), standby, args.domain, args.profiles, mode="live",
                   dds_extra=extra(10))
    d1 = t.Daemon(args.daemon, primary, env, os.path.join(w, "primary.log"))
    d2 = t.Daemon(args.daemon, standby, env, os.path.join(w, "standby.log"))
    rate, duration = 2000, 10.0
    # The tracker side: the bench reads with exclusive ownership (its config
    # has a strength > 0) and matches plots by (radar, time), counting
    # duplicates and losses.
    proc = subprocess.Popen([args.bench, "--config", primary, "--rate", str(rate), "--duration", str(duration),
                             "--warmup", "1", "--drain", "3", "--match-by-time", "--corrected-writers", "2"], env=env,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    t.PROCS.append(proc)
    kill_at = 2.0 + random.Random(args.domain).uniform(3.0, 6.0)  # after discovery (~1.5 s) and warm-up
    time.sleep(kill_at)
    d1.proc.send_signal(signal.SIGKILL)
    d1.proc.wait()
    log("primary killed (SIGKILL) %.2f s after the tracker side started" % kill_at)
    out, err = proc.communicate(timeout=60)
    lines = [l for l in out.splitlines() if l.startswith("{")]
    if not lines:
        fail("bench printed nothing:\n" + err[-3000:])
    r = json.loads(lines[-1])
    for l in err.splitlines():
        if l.startswith("duplicate:"):
            log(l)
    text = d2.stop()
    lost = r["sent"] - r["received"]
    budget = int(rate * (LEASE_S + 0.15)) + 1  # the lease plus one announcement and scheduling slack
    log("failover: sent %d, received %d, lost %d (%.2f%%; the lease's worth is %d), duplicates %d after the first "
        "second (%d in it, while ownership settles), mismatched %d; longest silence of the corrected stream %.0f ms "
        "(at %.2f s of sending)"
        % (r["sent"], r["received"], lost, 100.0 * lost / max(1, r["sent"]), int(rate * LEASE_S),
           r["duplicates"], r["warmup_duplicates"], r["mismatched"], r["max_gap_ms"], r["max_gap_at_s"]))
    if r["duplicates"] != 0:
        fail("the tracker received %d duplicate plot(s) across the failover" % r["duplicates"])
    if r["mismatched"] != 0:
        fail("%d corrected plot(s) matched no sent plot" % r["mismatched"])
    if lost > budget:
        fail("lost %d plots across the failover, more than the lease allows (%d)" % (lost, budget))
    if r["received"] < r["sent"] * (kill_at + 1.0) / duration:
        fail("the standby did not take over: only %d of %d received" % (r["received"], r["sent"]))
    if "exclusive outputs of strength 10" not in text:
        fail("the standby did not run with exclusive outputs")
    return r, lost


def pacing(args, env, w, data):
    cfg = os.path.join(w, "pacing.yaml")
    t.write_config(os.path.join(data, "config.yaml"), cfg, args.domain, args.profiles, mode="replay")
    plots = open(os.path.join(data, "plots.csv")).read().splitlines()
    header, rows = plots[0], plots[1:]
    k = 200
    f = rows[k].split(",")
    f[0] = repr(float(f[0]) + 3600.0)
    rows[k] = ",".join(f)
    wild = os.path.join(w, "wild_plots.csv")
    with open(wild, "w") as out:
        out.write("\n".join([header] + rows[: k + 1] + rows[k + 1: k + 400]) + "\n")
    d = t.Daemon(args.daemon, cfg, env, os.path.join(w, "pacing.log"))
    t0 = time.time()
    # 600 lines, about 120 s of data: 6 s at 20x — and 180 s more if the +3600 s line were waited for.
    p = run([args.replay, "--config", cfg, "--plots", wild, "--dds", "--speed", "20"], env, timeout=90, check=False)
    took = time.time() - t0
    if p.returncode != 0:
        fail("paced replay with a wild stamp: exit %d\n%s" % (p.returncode, p.stderr[-2000:]))
    if "sent without waiting" not in p.stderr:
        fail("the replay did not report the capped pause:\n" + p.stderr[-2000:])
    log("paced replay (--speed 20) of %d lines with one stamped +3600 s: %.1f s, the wild line sent without waiting"
        % (len(rows[: k + 400]), took))
    # SIGTERM during a paced replay (600 s of data at 1x).
    proc = subprocess.Popen([args.replay, "--config", cfg, "--plots", os.path.join(data, "plots.csv"),
                             "--dds", "--speed", "1"], env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True)
    t.PROCS.append(proc)
    time.sleep(4.0)
    ts = time.time()
    proc.send_signal(signal.SIGTERM)
    try:
        proc.communicate(timeout=10)
    except subprocess.TimeoutExpired:
        fail("a paced replay did not stop within 10 s of SIGTERM")
    log("paced replay stopped %.2f s after SIGTERM (exit %d)" % (time.time() - ts, proc.returncode))
    if time.time() - ts > 3.0:
        fail("a paced replay took %.1f s to stop after SIGTERM" % (time.time() - ts))
    d.stop()


def batches(args, env, w, data):
    cfg = os.path.join(w, "batches.yaml")
    t.write_config(os.path.join(data, "config.yaml"), cfg, args.domain, args.profiles, mode="live")
    d = t.Daemon(args.daemon, cfg, env, os.path.join(w, "batches.log"))
    sink = subprocess.Popen([args.probe, "--config", cfg, "sink", "--timeout", "12"], env=env,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    t.PROCS.append(sink)
    if sink.stdout.readline().strip() != "matched":
        fail("the sink did not match the daemon")
    r = bench(args, env, cfg, ["--rate", "20000", "--duration", "4", "--warmup", "1", "--drain", "5",
                               "--batch", "64", "--batch-delay-ms", "1"])
    out, _ = sink.communicate(timeout=30)
    taken = json.loads([l for l in out.splitlines() if l.startswith("{")][-1])["taken"]
    d.stop()
    log("batches: sent %d plots in %d batches, %d came back in batches in order, %d on the single-plot topic; "
        "p50 %.0f us p99 %.0f us from each batch's first plot"
        % (r["sent"], r["batches_sent"], r["received"], taken, r["latency_us"]["p50"], r["latency_us"]["p99"]))
    if r["lost"] != 0 or r["mismatched"] != 0 or r["batches_sent"] == 0:
        fail("batches: %r" % r)
    if taken != r["sent"]:
        fail("the single-plot reader got %d of %d" % (taken, r["sent"]))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--daemon", required=True)
    ap.add_argument("--replay", required=True)
    ap.add_argument("--probe", required=True)
    ap.add_argument("--bench", required=True)
    ap.add_argument("--profiles", required=True)
    ap.add_argument("--domain", type=int, default=0)
    ap.add_argument("--work", required=True)
    ap.add_argument("--only", choices=["isolation", "consumer", "failover", "pacing", "batches"])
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
        if args.only in (None, "isolation"):
            isolation(args, env, w, data)
        if args.only in (None, "consumer"):
            stopped_consumer(args, env, w, data)
        if args.only in (None, "failover"):
            failover(args, env, w, data)
        if args.only in (None, "pacing"):
            pacing(args, env, w, data)
        if args.only in (None, "batches"):
            batches(args, env, w, data)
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
