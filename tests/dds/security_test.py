#!/usr/bin/python3
"""DDS Security over loopback: only authorised participants feed,
steer or impersonate the service.

A test PKI (tools/make-test-pki.sh: one CA, a certificate, key and signed
permissions per role, signed governance) secures the daemon (role ssrbiasd),
the replay (role replay) and the probes (ssrbias-dds-probe, one config per
role). All DDS traffic stays on this host (config/dds_profiles_loopback.xml,
a random test domain); the daemon's counters are read from its metrics
endpoint on 127.0.0.1.

What it shows:
  1. bad credentials are refused at start, exit 2 and one line naming the
     file and the reason: expired certificate, a certificate of another CA,
     unsigned permissions, permissions or governance signed by another CA,
     a key that is not the certificate's, a missing file (the daemon; the
     replay too for one case);
  2. with security on, the replay role's run over DDS equals the offline run
     (estimates, corrected plots, summary; every plot exactly once);
  3. a front-end without credentials gets no plot in (the daemon's
     received counter does not move; it counts the rejected participant),
     while frontend-R1's plots are counted; frontend-R1 cannot publish on
     R2's topic (refused at create);
  4. a rogue publisher of corrected plots and estimates — without
     credentials, with the tracker's (refused at create) or with the
     tracker's identity and self-granted permissions signed by its own CA —
     is not received by a tracker-role reader; the same rogue without
     security on either side is (the check can fail);
  5. a forged END_OF_STREAM (no credentials; tracker and frontend roles are
     refused at create) during a paced replay does not end the stream: the
     run still equals the offline one and the daemon never saw it; the same
     forgery against a daemon without security is honoured (the check can
     fail).
"""
import argparse
import json
import os
import random
import shutil
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import dds_loopback_test as t  # noqa: E402
from dds_loopback_test import fail, log, run  # noqa: E402
from metrics_test import free_port, scrape  # noqa: E402

ROOT = os.path.realpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
PKI_TOOL = os.path.join(ROOT, "tools", "make-test-pki.sh")


def security_block(pki, role, **override):
    files = {
        "identity_ca": os.path.join(pki, "ca.pem"),
        "certificate": os.path.join(pki, role + ".pem"),
        "private_key": os.path.join(pki, role + ".key"),
        "permissions_ca": os.path.join(pki, "ca.pem"),
        "governance": os.path.join(pki, "governance.p7s"),
        "permissions": os.path.join(pki, role + ".permissions.p7s"),
    }
    files.update(override)
    return "  security:\n" + "".join("    %s: %s\n" % kv for kv in files.items())


class Setup:
    def __init__(self, args, env):
        self.args, self.env = args, env
        self.w = args.work
        self.data = os.path.join(self.w, "data")
        t.builtin_scenario(self.data)
        self.base = os.path.join(self.data, "config.yaml")
        self.pki = os.path.join(self.w, "pki")
        self.other = os.path.join(self.w, "pki_other")  # another CA; its ssrbiasd certificate expired
        run([PKI_TOOL, self.pki, "R1", "R2"], env)
        e = dict(env, SSRBIAS_PKI_EXPIRED="ssrbiasd")
        run([PKI_TOOL, self.other, "R1", "R2"], e)
        self.rogue = self.make_rogue()

    def config(self, name, security=None, ops=None):
        path = os.path.join(self.w, name + ".yaml")
        t.write_config(self.base, path, self.args.domain, self.args.profiles, ops=ops,
                       dds_extra=security or "")
        return path

    def role(self, role):
        return self.config("role_" + role, security_block(self.pki, role))

    def make_rogue(self):
        """The tracker's genuine identity with permissions it granted itself
        (every topic, both ways), signed by a CA of its own: locally valid
        (its permissions_ca is that CA), refused by every honest peer."""
        d = os.path.join(self.w, "rogue")
        os.makedirs(d, exist_ok=True)
        ca, key = os.path.join(d, "ca.pem"), os.path.join(d, "ca.key")
        run(["openssl", "ecparam", "-name", "prime256v1", "-genkey", "-noout", "-out", key], self.env)
        run(["openssl", "req", "-x509", "-new", "-key", key, "-sha256", "-days", "30", "-subj", "/CN=rogue CA",
             "-out", ca], self.env)
        text = open(os.path.join(self.pki, "tracker.permissions.xml")).read()
        head, rest = text.split("<allow_rule>", 1)
        _, tail = rest.split("</allow_rule>", 1)
        allow = ("<allow_rule>\n        <domains><id_range><min>0</min><max>232</max></id_range></domains>\n"
                 "        <publish><topics><topic>*</topic></topics></publish>\n"
                 "        <subscribe><topics><topic>*</topic></topics></subscribe>\n      </allow_rule>")
        with open(os.path.join(d, "tracker.permissions.xml"), "w") as f:
            f.write(head + allow + tail)
        for name in ("tracker.permissions", "governance"):
            src = os.path.join(d if name != "governance" else self.pki, name + ".xml")
            run(["openssl", "smime", "-sign", "-in", src, "-text", "-out", os.path.join(d, name + ".p7s"),
                 "-signer", ca, "-inkey", key], self.env)
        return security_block(self.pki, "tracker", permissions_ca=ca,
                              governance=os.path.join(d, "governance.p7s"),
                              permissions=os.path.join(d, "tracker.permissions.p7s"))


def one_line_refusal(what, cmd, env, needles):
    p = run(cmd, env, timeout=30, check=False)
    lines = [l for l in p.stderr.splitlines() if l.strip()]
    if p.returncode != 2 or len(lines) != 1 or not all(n in lines[0] for n in needles):
        fail("%s: expected exit 2 and one line naming %s, got exit %d: %r" % (what, needles, p.returncode, lines))
    log("%s: refused at start, exit 2: %s" % (what, lines[0]))


def startup_refusals(s):
    pki, other = s.pki, s.other
    cases = [
        ("expired certificate", dict(certificate=os.path.join(other, "ssrbiasd.pem"),
                                     private_key=os.path.join(other, "ssrbiasd.key"),
                                     identity_ca=os.path.join(other, "ca.pem")),
         ["dds.security.certificate", "ssrbiasd.pem", "expired on 2021-01-01"]),
        ("certificate of another CA", dict(identity_ca=os.path.join(other, "ca.pem")),
         ["dds.security.certificate", "not signed by dds.security.identity_ca"]),
        ("unsigned permissions", dict(permissions=os.path.join(pki, "ssrbiasd.permissions.xml")),
         ["dds.security.permissions", "ssrbiasd.permissions.xml", "not an S/MIME signed document"]),
        ("permissions signed by another CA", dict(permissions=os.path.join(other, "ssrbiasd.permissions.p7s")),
         ["dds.security.permissions", "signature does not verify against dds.security.permissions_ca"]),
        ("governance signed by another CA", dict(governance=os.path.join(other, "governance.p7s")),
         ["dds.security.governance", "signature does not verify"]),
        ("key of another certificate", dict(private_key=os.path.join(pki, "tracker.key")),
         ["dds.security.private_key", "tracker.key", "does not match dds.security.certificate"]),
        ("permissions of another role", dict(permissions=os.path.join(pki, "tracker.permissions.p7s")),
         ["dds.security.permissions", "tracker.permissions.p7s", "no grant whose subject_name is the certificate's subject",
          "CN=ssrbiasd"]),
        ("missing file", dict(permissions_ca=os.path.join(pki, "nope.pem")),
         ["dds.security.permissions_ca", "nope.pem", "no such file"]),
    ]
    for what, override, needles in cases:
        cfg = s.config("bad", security_block(pki, "ssrbiasd", **override))
        one_line_refusal(what, [s.args.daemon, "--config", cfg], s.env, needles)
    # The replay (and every other participant) goes through the same check.
    cfg = s.config("bad_replay", security_block(pki, "replay", permissions=os.path.join(pki, "replay.permissions.xml")))
    one_line_refusal("replay --dds, unsigned permissions",
                     [s.args.replay, "--config", cfg, "--plots", os.path.join(s.data, "plots.csv"), "--dds"],
                     s.env, ["dds.security.permissions", "not an S/MIME signed document"])


def probe(s, cfg, *cmd, timeout=60, check=False):
    p = run([s.args.probe, "--config", cfg] + list(cmd), s.env, timeout=timeout, check=check)
    out = [json.loads(l) for l in p.stdout.splitlines() if l.startswith("{")]
    return p.returncode, (out[-1] if out else {})


def start_probe(s, cfg, *cmd):
    log("$ %s --config %s %s &" % (s.args.probe, cfg, " ".join(cmd)))
    p = subprocess.Popen([s.args.probe, "--config", cfg] + list(cmd), env=s.env, stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True)
    t.PROCS.append(p)
    return p


def finish_probe(p, timeout=60):
    out, err = p.communicate(timeout=timeout)
    if err.strip():
        log(err.rstrip())
    res = [json.loads(l) for l in out.splitlines() if l.startswith("{")]
    log(out.rstrip())
    return p.returncode, (res[-1] if res else {})


def metric(port, name, radar=None):
    samples, _ = scrape(port)
    key = name + ('{radar="%s"}' % radar if radar else "")
    if key not in samples:
        fail("no metric %s" % key)
    return samples[key]


def replay_equals_offline(s, tag, cfg_replay, extra=("--speed", "0")):
    inputs = ["--plots", os.path.join(s.data, "plots.csv"), "--tracks", os.path.join(s.data, "tracks.csv")]
    out = lambda k: ["--summary", os.path.join(s.w, k + "_summary.json"), "--estimates",
                     os.path.join(s.w, k + "_estimates.csv"), "--corrected", os.path.join(s.w, k + "_corrected.csv")]
    p = run([s.args.replay, "--config", cfg_replay] + inputs + out(tag) + ["--dds"] + list(extra), s.env, timeout=180)
    est, _ = t.compare_csv("estimates (%s)" % tag, os.path.join(s.w, "offline_estimates.csv"),
                           os.path.join(s.w, tag + "_estimates.csv"), key_columns={"block", "radar", "status"})
    if len(est) < 3:
        fail("too few blocks to compare")
    cor_off, cor_dds = t.compare_csv("corrected (%s)" % tag, os.path.join(s.w, "offline_corrected.csv"),
                                     os.path.join(s.w, tag + "_corrected.csv"))
    t.compare_json("summary (%s)" % tag, json.load(open(os.path.join(s.w, "offline_summary.json"))),
                   json.load(open(os.path.join(s.w, tag + "_summary.json"))))
    t.check_exactly_once(cor_off, cor_dds, t.replay_line(p.stdout))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--daemon", required=True)
    ap.add_argument("--replay", required=True)
    ap.add_argument("--probe", required=True)
    ap.add_argument("--profiles", required=True)
    ap.add_argument("--domain", type=int, required=True, help="DDS domain id; 0 = a random one in [100, 230]")
    ap.add_argument("--work", required=True)
    args = ap.parse_args()
    args.profiles = os.path.realpath(args.profiles)
    if args.domain == 0:
        args.domain = random.SystemRandom().randint(100, 230)
    log("DDS domain %d, profiles %s" % (args.domain, args.profiles))
    shutil.rmtree(args.work, ignore_errors=True)
    os.makedirs(args.work)
    env = dict(os.environ)
    env["FASTRTPS_DEFAULT_PROFILES_FILE"] = args.profiles
    try:
        s = Setup(args, env)
        w = s.w

        # 1. bad credentials: refused at start
        startup_refusals(s)

        # offline reference
        plain = s.config("plain")
        run([args.replay, "--config", plain, "--plots", os.path.join(s.data, "plots.csv"), "--tracks",
             os.path.join(s.data, "tracks.csv"), "--summary", os.path.join(w, "offline_summary.json"),
             "--estimates", os.path.join(w, "offline_estimates.csv"), "--corrected",
             os.path.join(w, "offline_corrected.csv")], env)

        # 2. secured daemon + secured replay = offline
        port = free_port()
        daemon_cfg = s.config("role_ssrbiasd", security_block(s.pki, "ssrbiasd"),
                              ops='  metrics_listen: "127.0.0.1:%d"\n' % port)
        d = t.Daemon(args.daemon, daemon_cfg, env, os.path.join(w, "daemon.log"))
        if "dds.security: participant \"ssrbiasd\" as O=ssrbias test PKI,CN=ssrbiasd" not in d.text():
            fail("the daemon's log does not say which identity it runs as:\n" + d.text())
        replay_cfg = s.role("replay")
        replay_equals_offline(s, "secured", replay_cfg)
        log("secured replay: equal to the offline run")

        # 3. who may feed plots
        received = lambda r: metric(port, "ssrbias_plots_received_total", r)
        r1, r2 = received("R1"), received("R2")
        rejected0 = metric(port, "ssrbias_dds_participants_rejected_total")
        rc, res = probe(s, plain, "publish-plots", "--radar", "R1", "--count", "20", "--timeout", "3")
        if res.get("written", -1) != 0 or res.get("matched"):
            fail("a front-end without credentials matched the daemon: %s" % res)
        time.sleep(0.5)
        if received("R1") != r1:
            fail("plots without credentials reached the daemon: %g -> %g" % (r1, received("R1")))
        rejected1 = metric(port, "ssrbias_dds_participants_rejected_total")
        denied1 = metric(port, "ssrbias_dds_security_denied_total")
        log("front-end without credentials: unmatched, 0 plots in (received R1 stays %d); daemon counted %d "
            "rejected participant(s)" % (r1, rejected1 - rejected0))
        if rejected1 <= rejected0:
            fail("the daemon did not count the participant without credentials as rejected")
        fr1 = s.role("frontend-R1")
        rc, res = probe(s, fr1, "publish-plots", "--radar", "R1", "--count", "20", "--timeout", "10")
        if rc != 0 or res.get("written") != 20:
            fail("frontend-R1 could not publish on its own topic: %s" % res)
        deadline = time.time() + 5
        while received("R1") < r1 + 20 and time.time() < deadline:
            time.sleep(0.1)
        if received("R1") != r1 + 20:
            fail("frontend-R1's 20 plots: received R1 %g -> %g" % (r1, received("R1")))
        log("frontend-R1 on ssr/plots/R1: 20 plots in (received R1 %d -> %d)" % (r1, received("R1")))
        rc, res = probe(s, fr1, "publish-plots", "--radar", "R2", "--count", "20", "--timeout", "3")
        if rc != 3 or res.get("created") is not False:
            fail("frontend-R1 was allowed a writer on ssr/plots/R2: %s" % res)
        if received("R2") != r2:
            fail("plots reached R2: %g -> %g" % (r2, received("R2")))
        log("frontend-R1 on ssr/plots/R2: refused at create (%s)" % res["error"])

        # 4. rogue outputs are not received by a tracker
        tracker = s.role("tracker")
        rogue_cfg = s.config("rogue", s.rogue)
        sink = start_probe(s, tracker, "tracker-sink", "--timeout", "9")
        if sink.stdout.readline().strip() != "ready":
            fail("tracker-sink did not start")
        rogues = [start_probe(s, plain, "rogue-outputs", "--radar", "R1", "--timeout", "6"),
                  start_probe(s, rogue_cfg, "rogue-outputs", "--radar", "R1", "--timeout", "6")]
        rc, res = probe(s, tracker, "rogue-outputs", "--radar", "R1", "--timeout", "1")
        if res.get("corrected_created") is not False or res.get("bias_created") is not False:
            fail("the tracker role was allowed to publish outputs: %s" % res)
        log("tracker role: output writers refused at create")
        for p, what in zip(rogues, ("without credentials", "self-granted permissions")):
            rc, res = finish_probe(p)
            if what == "self-granted permissions" and not res.get("corrected_created"):
                fail("the self-granted rogue did not even start (the test would prove nothing): %s" % res)
            if res.get("corrected_matched", 0) or res.get("bias_matched", 0):
                fail("rogue (%s) matched a reader: %s" % (what, res))
        rc, res = finish_probe(sink)
        if res.get("rogue_corrected") != 0 or res.get("rogue_bias") != 0:
            fail("the tracker received rogue outputs: %s" % res)
        log("tracker-role reader: 0 rogue corrected plots, 0 rogue estimates (%s)" % res)
        rejected2 = metric(port, "ssrbias_dds_participants_rejected_total")
        denied2 = metric(port, "ssrbias_dds_security_denied_total")
        log("daemon: %d participants rejected, %d security refusals logged, %d authenticated"
            % (rejected2, denied2, metric(port, "ssrbias_dds_participants_authenticated_total")))
        # the rogue without credentials (authentication) and the self-granted
        # one (its permissions do not verify against the daemon's permissions_ca)
        if rejected2 < rejected1 + 2 or denied2 <= denied1:
            fail("the daemon did not count both rogues as rejected participants (%d -> %d, refusals %d -> %d)"
                 % (rejected1, rejected2, denied1, denied2))

        # 5. forged control during a paced replay (a fresh daemon: a second
        #    stream into the same one carries its state over)
        d.stop()
        d = t.Daemon(args.daemon, daemon_cfg, env, os.path.join(w, "daemon2.log"))
        forgers = [start_probe(s, plain, "forge-control", "--stream", "deadbeef", "--timeout", "4")]
        for role in ("tracker", "frontend-R1"):
            rc, res = probe(s, s.role(role), "forge-control", "--timeout", "0.5")
            if rc != 3 or res.get("created") is not False:
                fail("role %s was allowed a control writer: %s" % (role, res))
            log("role %s: control writer refused at create" % role)
        replay_equals_offline(s, "forged", replay_cfg, extra=["--speed", "150"])
        for p in forgers:
            rc, res = finish_probe(p)
            if res.get("matched", 0):
                fail("the forger without credentials matched the daemon: %s" % res)
        if "deadbeef" in d.text():
            fail("the daemon took the forged control message:\n" + d.text())
        log("forged END_OF_STREAM: not received; the paced replay still equals the offline run")
        d.stop()

        # 4b/5b. the same rogue and forger without security anywhere: they work
        # (so the checks above could fail)
        open_daemon = t.Daemon(args.daemon, plain, env, os.path.join(w, "daemon_open.log"))
        sink = start_probe(s, plain, "tracker-sink", "--timeout", "4")
        sink.stdout.readline()
        probe(s, plain, "rogue-outputs", "--radar", "R1", "--timeout", "2.5")
        rc, res = finish_probe(sink)
        if not res.get("rogue_corrected") or not res.get("rogue_bias"):
            fail("without security the rogue outputs were not received either: the check proves nothing (%s)" % res)
        probe(s, plain, "forge-control", "--stream", "deadbeef", "--timeout", "2")
        if "deadbeef: end announced" not in open_daemon.text():
            fail("without security the forged control was not taken either: the check proves nothing")
        log("without security: %d rogue corrected plots and %d rogue estimates received, forged END_OF_STREAM "
            "taken (replayed stream deadbeef)" % (res["rogue_corrected"], res["rogue_bias"]))
        open_daemon.stop()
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
