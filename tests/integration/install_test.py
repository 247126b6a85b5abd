#!/usr/bin/python3
"""Install test: `cmake --install` into a temporary prefix.

  1. the tree follows GNUInstallDirs: programs in bin/, configuration in
     etc/ssrbias/ (checkpoint on, under the unit's state directory), scenarios,
     IDL and pristine configs under share/ssrbias/, docs under share/doc/ssrbias/,
     the unit in lib/systemd/system/ naming *this* prefix (given at install time);
  2. an operator's edit of ssrbiasd.yaml survives a second install (the new
     default goes beside it as ssrbiasd.yaml.example);
  3. the installed daemon starts with the installed (edited) configuration,
     finds its installed loopback profile, answers /health on the edited port,
     speaks the sd_notify protocol (READY=1, STATUS=, WATCHDOG=1, STOPPING=1 on
     a socket this test listens on), tags its lines with journald priorities
     when its stderr is the JOURNAL_STREAM, and stops cleanly on SIGTERM;
  4. with --prefix /usr and DESTDIR the configuration lands in DESTDIR/etc and
     the unit names /usr/bin and /etc/ssrbias (no DESTDIR inside);
  5. systemd-analyze verify accepts the installed unit and systemd-analyze
     security rates it at most 2.5;
  6. (--cpack) the Debian package holds the /usr tree, marks the three
     configuration files as conffiles and its unit names /usr/bin and /etc.
DDS stays on loopback (the installed loopback profile, a random test domain).
"""
import argparse
import hashlib
import json
import os
import random
import re
import shutil
import signal
import socket
import subprocess
import sys
import time
import urllib.error
import urllib.request

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools"))
from dds_shm import shm_clean  # noqa: E402


def log(msg):
    print(msg, flush=True)


def fail(msg):
    raise AssertionError(msg)


def sha(path):
    return hashlib.sha256(open(path, "rb").read()).hexdigest()


def install(cmake, build, prefix, destdir=None):
    env = dict(os.environ)
    if destdir:
        env["DESTDIR"] = destdir
    cmd = [cmake, "--install", build, "--prefix", prefix]
    log("$ %s%s" % ("DESTDIR=%s " % destdir if destdir else "", " ".join(cmd)))
    p = subprocess.run(cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=120)
    if p.returncode != 0:
        fail("install failed:\n" + p.stdout)
    return p.stdout


def expect_files(root, paths):
    for p in paths:
        if not os.path.isfile(os.path.join(root, p)):
            fail("not installed: %s" % os.path.join(root, p))


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def health(port):
    try:
        with urllib.request.urlopen("http://127.0.0.1:%d/health" % port, timeout=5) as r:
            return r.status, json.loads(r.read())
    except urllib.error.HTTPError as e:
        return e.code, json.loads(e.read())


def run_installed_daemon(prefix, domain):
    conf = os.path.join(prefix, "etc", "ssrbias", "ssrbiasd.yaml")
    profile = os.path.join(prefix, "etc", "ssrbias", "dds_profiles_loopback.xml")
    port = int(re.search(r"metrics_listen: 127\.0\.0\.1:(\d+)", open(conf).read()).group(1))
    work = os.path.join(prefix, "..", "run")
    os.makedirs(work, exist_ok=True)
    sock_path = os.path.join(work, "notify.sock")
    if os.path.exists(sock_path):
        os.remove(sock_path)
    notify = socket.socket(socket.AF_UNIX, socket.SOCK_DGRAM)
    notify.bind(sock_path)
    notify.settimeout(0.1)
    logpath = os.path.join(work, "daemon.log")
    logf = open(logpath, "w")
    st = os.fstat(logf.fileno())
    env = dict(os.environ)
    env.update({"FASTRTPS_DEFAULT_PROFILES_FILE": profile, "NOTIFY_SOCKET": sock_path,
                "WATCHDOG_USEC": "1000000", "JOURNAL_STREAM": "%d:%d" % (st.st_dev, st.st_ino)})
    exe = os.path.join(prefix, "bin", "ssrbiasd")
    log("$ %s --config %s &   (NOTIFY_SOCKET, WATCHDOG_USEC=1000000, JOURNAL_STREAM = its stderr)" % (exe, conf))
    proc = subprocess.Popen([exe, "--config", conf], env=env, stdout=logf, stderr=subprocess.STDOUT)
    messages = []
    try:
        deadline = time.time() + 20
        while time.time() < deadline and not any("READY=1" in m for m in messages):
            if proc.poll() is not None:
                fail("the installed daemon exited %d:\n%s" % (proc.returncode, open(logpath).read()))
            try:
                messages.append(notify.recv(4096).decode())
            except socket.timeout:
                pass
        if not any("READY=1" in m for m in messages):
            fail("no READY=1 within 20 s:\n" + open(logpath).read())
        log("sd_notify: %r" % [m for m in messages if "READY" in m][0])
        status, h = health(port)
        if status != 503 or h["inputs_live"] or not h["processing_alive"]:
            fail("/health of the idle installed daemon: %d %s" % (status, h))
        log("/health on the edited port %d: %d %s" % (port, status, json.dumps(h)))
        t0 = time.time()
        while time.time() - t0 < 3.5:  # pings every 0.5 s, STATUS= every status_period_s (1 s)
            try:
                messages.append(notify.recv(4096).decode())
            except socket.timeout:
                pass
        pings = sum(m == "WATCHDOG=1" for m in messages)
        statuses = [m for m in messages if m.startswith("STATUS=")]
        if pings < 4 or not statuses:
            fail("watchdog pings %d, STATUS= lines %d in 3.5 s: %r" % (pings, len(statuses), messages))
        log("watchdog: %d pings in 3.5 s (WatchdogSec 1 s); %s" % (pings, statuses[-1]))
        proc.send_signal(signal.SIGTERM)
        rc = proc.wait(timeout=15)
        t0 = time.time()
        while time.time() - t0 < 0.5:
            try:
                messages.append(notify.recv(4096).decode())
            except socket.timeout:
                pass
        if rc != 0:
            fail("exit %d after SIGTERM" % rc)
        if not any(m.startswith("STOPPING=1") for m in messages):
            fail("no STOPPING=1")
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
        logf.close()
        notify.close()
    text = open(logpath).read()
    lines = [l for l in text.splitlines() if l.strip()]
    if not any(l.startswith("<6>info: ssrbiasd running") for l in lines):
        fail("no \"<6>info: ssrbiasd running\" line:\n" + text)
    if "ssrbiasd stopped" not in text:
        fail("no clean-stop line:\n" + text)
    untagged = [l for l in lines if not re.match(r"^<[0-7]>", l)]
    if untagged:
        fail("lines without a journald priority: %r" % untagged[:3])
    log("journald priorities on every line (%d lines), e.g. %r" % (len(lines), lines[0]))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cmake", required=True)
    ap.add_argument("--build", required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("--daemon", action="store_true", help="the build has ssrbiasd (Fast DDS)")
    ap.add_argument("--cpack", help="cpack program: also build and inspect the .deb")
    args = ap.parse_args()
    shutil.rmtree(args.work, ignore_errors=True)
    os.makedirs(args.work)
    prefix = os.path.join(os.path.realpath(args.work), "prefix")
    domain = random.SystemRandom().randint(100, 230)
    try:
        # 1. the tree
        install(args.cmake, args.build, prefix)
        conf = os.path.join(prefix, "etc", "ssrbias", "ssrbiasd.yaml")
        expect_files(prefix, ["bin/ssrbias-replay", "bin/ssrbias-sim", "etc/ssrbias/ssrbiasd.yaml",
                              "etc/ssrbias/dds_profiles.xml", "etc/ssrbias/dds_profiles_loopback.xml",
                              "share/ssrbias/config/ssrbiasd.yaml", "share/ssrbias/idl/ssrbias_msgs.idl",
                              "share/ssrbias/scenarios/paper_2radar.yaml", "share/doc/ssrbias/README.md",
                              "share/doc/ssrbias/operations.md", "share/doc/ssrbias/reference/configuration.md",
                              "share/doc/ssrbias/reference/metrics.md", "share/doc/ssrbias/reference/dds.md",
                              "share/doc/ssrbias/reference/file-formats.md"])
        if os.path.exists(os.path.join(prefix, "etc", "ssrbias", "scenarios")):
            fail("scenarios installed under etc/")
        text = open(conf).read()
        if not re.search(r"^state:\n(\s*#.*\n)*\s+checkpoint: /var/lib/ssrbias/checkpoint$", text, re.M):
            fail("the installed configuration does not enable the checkpoint under /var/lib/ssrbias")
        unit = os.path.join(prefix, "lib", "systemd", "system", "ssrbiasd.service")
        if args.daemon:
            expect_files(prefix, ["bin/ssrbiasd", "lib/systemd/system/ssrbiasd.service"])
            u = open(unit).read()
            want = "ExecStart=%s/bin/ssrbiasd --config %s/etc/ssrbias/ssrbiasd.yaml" % (prefix, prefix)
            if want not in u or "@SSRBIAS_" in u:
                fail("the unit does not name this prefix (%s):\n%s" % (want, u))
            log("unit: " + want)
        log("installed tree follows GNUInstallDirs; checkpoint on in the installed configuration")

        # 2. an edited configuration survives a second install
        pristine = sha(conf)
        port = free_port()
        edited = (text.replace("domain_id: 0", "domain_id: %d" % domain)
                      .replace("metrics_listen: 127.0.0.1:9464", "metrics_listen: 127.0.0.1:%d" % port)
                      .replace("status_period_s: 10", "status_period_s: 1")
                      # outside systemd there is no StateDirectory=: the site names its own
                      # (the daemon checks at start that it can write its checkpoint there)
                      .replace("checkpoint: /var/lib/ssrbias/checkpoint",
                               "checkpoint: %s/var/lib/ssrbias/checkpoint" % prefix)
                  + "# edited by the site\n")
        os.makedirs(os.path.join(prefix, "var", "lib", "ssrbias"), exist_ok=True)
        if edited.count("domain_id: %d" % domain) != 1 or ("127.0.0.1:%d" % port) not in edited:
            fail("cannot edit the installed configuration")
        open(conf, "w").write(edited)
        profiles = sha(os.path.join(prefix, "etc", "ssrbias", "dds_profiles.xml"))
        out = install(args.cmake, args.build, prefix)
        if open(conf).read() != edited:
            fail("the second install overwrote the edited %s" % conf)
        example = conf + ".example"
        if not os.path.isfile(example) or sha(example) != pristine:
            fail("the new default was not installed as %s" % example)
        if "Keeping edited" not in out:
            fail("the install did not say it kept the edited file:\n" + out)
        if os.path.exists(os.path.join(prefix, "etc", "ssrbias", "dds_profiles.xml.example")) or \
                sha(os.path.join(prefix, "etc", "ssrbias", "dds_profiles.xml")) != profiles:
            fail("an unedited file was not simply reinstalled")
        log("second install kept the edited ssrbiasd.yaml and put the new default in ssrbiasd.yaml.example")

        # 3. the installed daemon with the installed configuration
        if args.daemon:
            run_installed_daemon(prefix, domain)

        # 4. --prefix /usr with DESTDIR
        dest = os.path.join(os.path.realpath(args.work), "destdir")
        install(args.cmake, args.build, "/usr", destdir=dest)
        expect_files(dest, ["etc/ssrbias/ssrbiasd.yaml", "usr/share/ssrbias/idl/ssrbias_msgs.idl"])
        if os.path.exists(os.path.join(dest, "usr", "etc")):
            fail("configuration under /usr/etc with the /usr prefix")
        if args.daemon:
            u = open(os.path.join(dest, "usr", "lib", "systemd", "system", "ssrbiasd.service")).read()
            if "ExecStart=/usr/bin/ssrbiasd --config /etc/ssrbias/ssrbiasd.yaml" not in u or dest in u:
                fail("the /usr unit:\n" + u)
        log("--prefix /usr: configuration in /etc/ssrbias, unit names /usr/bin and /etc (DESTDIR not in it)")

        # 5. systemd-analyze on the installed unit
        sa = shutil.which("systemd-analyze")
        if args.daemon and sa:
            p = subprocess.run([sa, "verify", unit], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
            if p.returncode != 0 or p.stdout.strip():
                fail("systemd-analyze verify:\n" + p.stdout)
            p = subprocess.run([sa, "security", "--offline=yes", unit], stdout=subprocess.PIPE,
                               stderr=subprocess.STDOUT, text=True)
            m = re.search(r"Overall exposure level for \S+: ([0-9.]+)", p.stdout)
            if not m:
                fail("systemd-analyze security:\n" + p.stdout)
            if float(m.group(1)) > 2.5:
                fail("systemd-analyze security rates the unit %s (> 2.5):\n%s" % (m.group(1), p.stdout))
            log("systemd-analyze verify: clean; systemd-analyze security: %s" % m.group(0))
        # 6. the Debian package
        if args.cpack and shutil.which("dpkg-deb"):
            pkgdir = os.path.join(os.path.realpath(args.work), "package")
            p = subprocess.run([args.cpack, "--config", os.path.join(args.build, "CPackConfig.cmake"), "-B", pkgdir],
                               stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=300)
            debs = [f for f in os.listdir(pkgdir) if f.endswith(".deb")] if os.path.isdir(pkgdir) else []
            if p.returncode != 0 or len(debs) != 1:
                fail("cpack:\n" + p.stdout)
            deb = os.path.join(pkgdir, debs[0])
            files = subprocess.run(["dpkg-deb", "-c", deb], stdout=subprocess.PIPE, text=True).stdout
            for f in ("./etc/ssrbias/ssrbiasd.yaml", "./usr/share/ssrbias/idl/ssrbias_msgs.idl",
                      "./usr/share/doc/ssrbias/operations.md"):
                if f not in files:
                    fail("%s not in %s" % (f, debs[0]))
            ctrl = subprocess.run("dpkg-deb --ctrl-tarfile '%s' | tar -xO ./conffiles" % deb, shell=True,
                                  stdout=subprocess.PIPE, text=True).stdout.split()
            if sorted(ctrl) != ["/etc/ssrbias/dds_profiles.xml", "/etc/ssrbias/dds_profiles_loopback.xml",
                                "/etc/ssrbias/ssrbiasd.yaml"]:
                fail("conffiles: %r" % ctrl)
            if args.daemon:
                u = subprocess.run("dpkg-deb --fsys-tarfile '%s' | tar -xO ./usr/lib/systemd/system/ssrbiasd.service"
                                   % deb, shell=True, stdout=subprocess.PIPE, text=True).stdout
                if "ExecStart=/usr/bin/ssrbiasd --config /etc/ssrbias/ssrbiasd.yaml" not in u:
                    fail("the packaged unit:\n" + u)
            log("%s: /usr tree, conffiles %s, unit names /usr/bin and /etc" % (debs[0], " ".join(ctrl)))
        log("PASS")
        return 0
    finally:
        shm_clean(domain)


if __name__ == "__main__":
    try:
        sys.exit(main())
    except AssertionError as e:
        print("FAIL: %s" % e, flush=True)
        sys.exit(1)
