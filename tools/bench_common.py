"""What the DDS benchmark scripts share (tools/bench_dds_replay.py,
bench_latency.py, bench_national.py, bench_daemon.py): the loopback profile
and a benchmark-only domain, the daemon started fresh and always stopped
(SIGTERM, then kill) with /dev/shm cleaned before and after, a process's CPU
time, the service configuration written from a scenario's, and the DDS
replay's result line."""
import os
import random
import signal
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, HERE)
from dds_shm import shm_clean  # noqa: E402

CLK_TCK = os.sysconf("SC_CLK_TCK")
LOOPBACK_PROFILES = os.path.join(ROOT, "config", "dds_profiles_loopback.xml")


def add_build_args(ap, work, build="build"):
    ap.add_argument("--build", default=build, help="CMake build directory")
    ap.add_argument("--work", default=work, help="scratch directory (data, configs, outputs, logs)")


def random_domain():
    """A benchmark-only DDS domain (the tests use others)."""
    return random.SystemRandom().randint(100, 230)


def loopback_env(profiles=LOOPBACK_PROFILES):
    env = dict(os.environ)
    env["FASTRTPS_DEFAULT_PROFILES_FILE"] = profiles
    return env


def cpu_ticks(pid):
    with open("/proc/%d/stat" % pid) as f:
        fields = f.read().rsplit(")", 1)[1].split()
    return int(fields[11]) + int(fields[12])  # utime + stime


def status_kib(pid, key):
    """A /proc/PID/status field in KiB (VmHWM, VmRSS); 0 when absent."""
    with open("/proc/%d/status" % pid) as f:
        for line in f:
            if line.startswith(key + ":"):
                return int(line.split()[1])
    return 0


class Daemon:
    """`with Daemon(cmd, env, log, domain) as d:` a fresh ssrbiasd for one run.
    /dev/shm is cleaned before it starts and after it stops; it is stopped
    however the block ends (SIGTERM, `stop_timeout_s`, then kill). d.cpu_s()
    is its CPU time since it settled."""

    def __init__(self, cmd, env, log_path, domain, settle_s=0.5, stop_timeout_s=20):
        self.cmd, self.env, self.log_path, self.domain = cmd, env, log_path, domain
        self.settle_s, self.stop_timeout_s = settle_s, stop_timeout_s
        self.proc = None

    def __enter__(self):
        shm_clean(self.domain)
        self.log = open(self.log_path, "w")
        try:
            self.proc = subprocess.Popen(self.cmd, env=self.env, stdout=self.log, stderr=subprocess.STDOUT)
            time.sleep(self.settle_s)
            if self.proc.poll() is not None:
                raise RuntimeError("ssrbiasd exited %d (log: %s)" % (self.proc.returncode, self.log_path))
            self.ticks0 = cpu_ticks(self.proc.pid)
        except BaseException:
            self.__exit__(None, None, None)
            raise
        return self

    @property
    def pid(self):
        return self.proc.pid

    def cpu_s(self):
        return (cpu_ticks(self.proc.pid) - self.ticks0) / CLK_TCK

    def __exit__(self, *exc):
        if self.proc is not None and self.proc.poll() is None:
            self.proc.send_signal(signal.SIGTERM)
            try:
                self.proc.wait(timeout=self.stop_timeout_s)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
        self.log.close()
        shm_clean(self.domain)
        return False


def write_config(base, path, domain, profiles, adsb_enabled=None):
    """The scenario's service configuration with the benchmark's dds (replay
    mode, this domain, these profiles), logging (warn) and no metrics port;
    adsb_enabled True/False sets adsb.enabled (None: as the scenario says)."""
    keep = []
    skip = False
    section = None
    for line in open(base):
        top = line[:1] not in (" ", "\t", "#", "\n", "")
        if top:
            section = line.split(":")[0]
            skip = section in ("dds", "logging", "ops", "state")
        if skip:
            continue
        if adsb_enabled is not None and section == "adsb" and not top and line.strip().startswith("enabled:"):
            continue
        keep.append(line)
        if adsb_enabled is not None and top and section == "adsb":
            keep.append("  enabled: %s\n" % ("true" if adsb_enabled else "false"))
    text = "".join(keep)
    if adsb_enabled is not None and not any(l.startswith("adsb:") for l in keep):
        text += "\nadsb:\n  enabled: %s\n" % ("true" if adsb_enabled else "false")
    text += ("\ndds:\n  domain_id: %d\n  profiles_file: %s\n  mode: replay\n"
             "logging:\n  level: warn\n  status_period_s: 10\nops:\n  metrics_listen: \"\"\n" % (domain, profiles))
    with open(path, "w") as f:
        f.write(text)


def replay_line(stdout):
    """The `dds-replay:` line of `ssrbias-replay --dds` as a dict."""
    for line in stdout.splitlines():
        if line.startswith("dds-replay:"):
            f = line.split()[1:]
            return {f[i]: f[i + 1] for i in range(0, len(f) - 1, 2)}
    raise RuntimeError("no dds-replay line in:\n" + stdout)


def check_lossless(r):
    """A DDS replay result: complete, no gap, drop, duplicate or missing block."""
    for k in ("daemon_gaps", "daemon_dropped", "corrected_duplicates", "estimates_missing"):
        if int(r[k]) != 0:
            raise RuntimeError("%s = %s" % (k, r[k]))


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
