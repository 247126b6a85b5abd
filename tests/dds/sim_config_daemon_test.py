#!/usr/bin/env python3
"""ssrbias-sim's config.yaml runs as written with ssrbiasd.

The config the simulator writes has no dds.profiles_file, so the daemon takes
the default profile (the installed one, or the source tree's from a build
tree) -- the multi-host profile, with multicast discovery. To keep every DDS
packet on this host the daemon runs in its own network namespace (only a
loopback interface) with its own /dev/shm (`unshare -rnm`): nothing it sends
can leave the namespace. Checks: it starts, logs its version and the profile
file it loaded, stays up, and stops with exit 0 on SIGTERM.
Exit 77 (skipped) where unprivileged namespaces are not available.
"""
import argparse
import os
import re
import shutil
import signal
import subprocess
import sys
import time

SKIP = 77


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--sim", required=True)
    ap.add_argument("--daemon", required=True)
    ap.add_argument("--scenario", required=True)
    ap.add_argument("--work", required=True)
    a = ap.parse_args()
    unshare = shutil.which("unshare")
    if unshare is None:
        print("skipped: no unshare")
        return SKIP
    probe = subprocess.run([unshare, "-rnm", "sh", "-c", "mount -t tmpfs tmpfs /dev/shm && ip link set lo up"],
                           stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if probe.returncode != 0:
        print("skipped: cannot make a network namespace here: " + probe.stdout.strip())
        return SKIP

    shutil.rmtree(a.work, ignore_errors=True)
    os.makedirs(a.work)
    out = os.path.join(a.work, "run")
    subprocess.run([a.sim, "--scenario", a.scenario, "--out", out], check=True, stdout=subprocess.DEVNULL)
    config = os.path.join(out, "config.yaml")
    text = open(config).read()
    if "profiles_file" in text:
        print("FAIL: the simulator's config names a profiles_file; this test is about the default")
        return 1

    log_path = os.path.join(a.work, "daemon.log")
    with open(log_path, "w") as log:
        # sh execs the daemon: the Popen pid is the daemon's.
        proc = subprocess.Popen([unshare, "-rnm", "sh", "-c",
                                 'mount -t tmpfs tmpfs /dev/shm && ip link set lo up && exec "$0" --config "$1"',
                                 a.daemon, config], stdout=log, stderr=subprocess.STDOUT)
        deadline = time.time() + 20
        started = False
        while time.time() < deadline and proc.poll() is None:
            if "ssrbiasd running" in open(log_path).read():
                started = True
                break
            time.sleep(0.1)
        if proc.poll() is not None:
            print("FAIL: ssrbiasd exited %d at start:\n%s" % (proc.returncode, open(log_path).read()))
            return 1
        if not started:
            proc.kill()
            proc.wait()
            print("FAIL: ssrbiasd did not start within 20 s:\n" + open(log_path).read())
            return 1
        time.sleep(1.0)  # it stays up
        alive = proc.poll() is None
        proc.send_signal(signal.SIGTERM)
        try:
            rc = proc.wait(timeout=20)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()
            print("FAIL: ssrbiasd did not stop on SIGTERM")
            return 1
    log_text = open(log_path).read()
    print(log_text)
    failures = []
    if not alive:
        failures.append("ssrbiasd did not stay up")
    if rc != 0:
        failures.append("exit %d after SIGTERM, expected 0" % rc)
    m = re.search(r"ssrbiasd \d+\.\d+\.\d+ \(git [^)]+\) starting: config \S+, DDS profiles (\S+)", log_text)
    if m is None:
        failures.append("no start line with the version and the DDS profile file")
    else:
        profile = m.group(1)
        if not (os.path.isabs(profile) and os.path.isfile(profile) and profile.endswith("/dds_profiles.xml")):
            failures.append("default profile %r is not an existing absolute dds_profiles.xml" % profile)
        if os.path.dirname(profile) == out:
            failures.append("default profile resolved against the config's directory: %s" % profile)
    if re.search(r" (error|critical): ", log_text):
        failures.append("errors in the log")
    for f in failures:
        print("FAIL: " + f)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
