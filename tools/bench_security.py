#!/usr/bin/python3
"""Cost of DDS Security through ssrbiasd (docs/results/security.md): throughput and latency
with security off, signed (governance SIGN: GMAC on data, submessages,
discovery and liveliness) and encrypted (ENCRYPT: AES-GCM), in one run.

Each round runs the three modes back to back against a fresh daemon (role
ssrbiasd) fed by ssrbias-dds-bench (role replay: it publishes every radar's
plots and reads the corrected ones): a fixed-rate run for the plot-in ->
corrected-out latency (p50/p99), and a closed-loop run (a bounded window of
plots in flight) for the throughput. Rounds interleave the modes so that a
change of the host's load hits all three alike; the table gives medians over
the rounds. PKIs from tools/make-test-pki.sh (SSRBIAS_PKI_PROTECTION=sign /
encrypt). Loopback only (config/dds_profiles_loopback.xml, a random domain).

Usage:
  /usr/bin/python3 tools/bench_security.py --build build [--rounds 3] [--rate 5000] [--json out.json]
"""
import argparse
import json
import os
import socket
import statistics
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bench_daemon as bd  # noqa: E402

SECURITY = """  security:
    identity_ca: {pki}/ca.pem
    certificate: {pki}/{role}.pem
    private_key: {pki}/{role}.key
    permissions_ca: {pki}/ca.pem
    governance: {pki}/governance.p7s
    permissions: {pki}/{role}.permissions.p7s
"""


def configs(args, profiles, mode):
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        port = sock.getsockname()[1]
    base = bd.CONFIG % (args.domain, profiles, port)
    if mode == "off":
        path = os.path.join(args.work, "off.yaml")
        with open(path, "w") as f:
            f.write(base)
        return path, path
    pki = os.path.join(args.work, "pki_" + mode)
    out = []
    for role in ("ssrbiasd", "replay"):
        text = base.replace("  participant_profile: ssrbias_participant\n",
                            "  participant_profile: ssrbias_participant\n" + SECURITY.format(pki=pki, role=role))
        path = os.path.join(args.work, "%s_%s.yaml" % (mode, role))
        with open(path, "w") as f:
            f.write(text)
        out.append(path)
    return out[0], out[1]


def main():
    ap = argparse.ArgumentParser(description="cost of DDS Security through ssrbiasd")
    ap.add_argument("--build", default="build")
    ap.add_argument("--profiles", default=os.path.join(bd.ROOT, "config", "dds_profiles_loopback.xml"))
    ap.add_argument("--domain", type=int, default=0)
    ap.add_argument("--aircraft", type=int, default=200)
    ap.add_argument("--rate", type=int, default=5000, help="plots/s of the latency runs")
    ap.add_argument("--duration", type=float, default=8.0)
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--json")
    ap.add_argument("--work", default="/tmp/ssrbias-bench-security")
    args = ap.parse_args()
    args.rt = 0
    args.daemon = os.path.join(args.build, "apps", "ssrbiasd")
    args.bench = os.path.join(args.build, "tests", "integration", "ssrbias-dds-bench")
    for exe in (args.daemon, args.bench):
        if not os.access(exe, os.X_OK):
            sys.exit("missing %s: cmake --build %s --target ssrbiasd ssrbias-dds-bench" % (exe, args.build))
    os.makedirs(args.work, exist_ok=True)
    if args.domain == 0:
        import random
        args.domain = random.SystemRandom().randint(100, 230)
    profiles = os.path.realpath(args.profiles)
    env = dict(os.environ)
    env["FASTRTPS_DEFAULT_PROFILES_FILE"] = profiles
    tool = os.path.join(bd.ROOT, "tools", "make-test-pki.sh")
    for mode in ("sign", "encrypt"):
        subprocess.run([tool, os.path.join(args.work, "pki_" + mode), "R1", "R2"], check=True,
                       env=dict(env, SSRBIAS_PKI_PROTECTION=mode), stdout=subprocess.DEVNULL)
    modes = ("off", "sign", "encrypt")
    results = {m: {"latency": [], "closed_loop": []} for m in modes}
    print("DDS Security cost through ssrbiasd: %d CPUs, load %.2f at start, %d aircraft, 2 radars, %d rounds"
          % (os.cpu_count(), os.getloadavg()[0], args.aircraft, args.rounds), flush=True)
    for k in range(args.rounds):
        for mode in modes:
            daemon_cfg, client_cfg = configs(args, profiles, mode)
            r = bd.one_run(args, env, daemon_cfg, args.rate, args.duration, warmup=2.0, client_config=client_cfg)
            results[mode]["latency"].append(r)
            c = bd.one_run(args, env, daemon_cfg, 0, args.duration, warmup=1.0, client_config=client_cfg)
            results[mode]["closed_loop"].append(c)
            print("round %d %-7s: @%d/s %s, lost %d, daemon CPU %.0f%%; closed loop %.0f plots/s, lost %d (load %.1f)"
                  % (k + 1, mode, args.rate, bd.fmt_latency(r), r["lost"], r["daemon_cpu_pct"], c["throughput"],
                     c["lost"], c["load_avg"]), flush=True)
    med = lambda xs: statistics.median(xs)
    print("\n| security | closed-loop throughput | latency @ %d plots/s p50 | p99 | daemon CPU @ %d/s | lost |"
          % (args.rate, args.rate))
    print("|---|---:|---:|---:|---:|---:|")
    for mode in modes:
        L, C = results[mode]["latency"], results[mode]["closed_loop"]
        print("| %s | %.0f plots/s | %.0f µs | %.0f µs | %.0f%% | %d |"
              % (mode, med([c["throughput"] for c in C]), med([r["latency_us"]["p50"] for r in L]),
                 med([r["latency_us"]["p99"] for r in L]), med([r["daemon_cpu_pct"] for r in L]),
                 sum(r["lost"] for r in L) + sum(c["lost"] for c in C)))
    if args.json:
        with open(args.json, "w") as f:
            json.dump(results, f, indent=2)
    return 0


if __name__ == "__main__":
    sys.exit(main())
