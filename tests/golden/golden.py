#!/usr/bin/python3
"""Golden outputs of the whole offline job, to refactor against.

For every shipped scenario (and variants: estimators, schemes, couplings,
fixed-transponder modes, Monte Carlo seeds) this runs ssrbias-sim and
ssrbias-replay and reduces their outputs to a small text record:
  - every row of the estimates CSV (every radar, every block), as written;
  - the summary JSON (biases, sigmas, transponders, counts);
  - the corrected-plot CSV reduced to per-column sums and sums of squares,
    plus every 97th row in full.
All numbers are shortest round-trip text, so "equal" can mean bit-equal.

  golden.py record BUILD_DIR GOLDEN_DIR      write the records
  golden.py check  BUILD_DIR GOLDEN_DIR [--rtol R]   compare (default R=1e-12)

check exits 1 on a difference and names the run, file, row and column.
"""
import csv
import json
import math
import os
import re
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
SCEN = os.path.join(ROOT, "config", "scenarios")

# (run name, scenario file, seed or None, {config key path: value})
RUNS = []
for f in sorted(os.listdir(SCEN)):
    if f.endswith(".yaml") and f != "throughput_4radar.yaml":
        RUNS.append((f[:-5], f, None, {}))
for est in ("lse", "ekf"):
    RUNS.append(("paper_2radar-" + est, "paper_2radar.yaml", None, {"estimation.estimator": est}))
for scheme in (1, 2, 3):
    RUNS.append(("paper_2radar-scheme%d" % scheme, "paper_2radar.yaml", None, {"estimation.scheme": scheme}))
    RUNS.append(("network_4radar-scheme%d" % scheme, "network_4radar.yaml", None, {"estimation.scheme": scheme}))
RUNS.append(("network_4radar-pair", "network_4radar.yaml", None, {"estimation.coupling": "pair"}))
RUNS.append(("network_4radar-pair-ekf", "network_4radar.yaml", None,
             {"estimation.coupling": "pair", "estimation.estimator": "ekf"}))
RUNS.append(("fixed_transponders-distributed", "fixed_transponders.yaml", None,
             {"estimation.fixed_transponder_mode": "distributed"}))
RUNS.append(("paper_2radar-nonuisance", "paper_2radar.yaml", None, {"estimation.transponder_nuisance": "false"}))
for seed in range(1000, 1010):
    RUNS.append(("paper_2radar-seed%d" % seed, "paper_2radar.yaml", seed, {}))
    RUNS.append(("network_4radar-seed%d" % seed, "network_4radar.yaml", seed, {}))
for seed in range(1000, 1004):
    RUNS.append(("paper_2radar_wgs84-seed%d" % seed, "paper_2radar_wgs84.yaml", seed, {}))


def set_keys(path, keys):
    """Sets section.key in a config.yaml written by ssrbias-sim (two-level keys)."""
    if not keys:
        return
    lines = open(path).read().split("\n")
    for dotted, value in keys.items():
        section, key = dotted.split(".")
        sec_at = next(i for i, l in enumerate(lines) if l.rstrip() == section + ":")
        end = next((i for i in range(sec_at + 1, len(lines)) if lines[i] and not lines[i].startswith(" ")), len(lines))
        pat = re.compile(r"^(\s+)" + re.escape(key) + r":")
        for i in range(sec_at + 1, end):
            m = pat.match(lines[i])
            if m:
                lines[i] = "%s%s: %s" % (m.group(1), key, value)
                break
        else:
            lines.insert(sec_at + 1, "  %s: %s" % (key, value))
    open(path, "w").write("\n".join(lines))


def run_one(build, name, scenario, seed, keys, tmp):
    out = os.path.join(tmp, name)
    cmd = [os.path.join(build, "apps", "ssrbias-sim"), "--scenario", os.path.join(SCEN, scenario), "--out", out]
    if seed is not None:
        cmd += ["--seed", str(seed)]
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    set_keys(os.path.join(out, "config.yaml"), keys)
    cmd = [os.path.join(build, "apps", "ssrbias-replay"), "--config", os.path.join(out, "config.yaml"),
           "--plots", os.path.join(out, "plots.csv"), "--summary", os.path.join(out, "summary.json"),
           "--estimates", os.path.join(out, "estimates.csv"), "--corrected", os.path.join(out, "corrected.csv")]
    if os.path.exists(os.path.join(out, "tracks.csv")) and os.path.getsize(os.path.join(out, "tracks.csv")) > 0:
        cmd += ["--tracks", os.path.join(out, "tracks.csv")]
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    rec = ["# " + name]
    with open(os.path.join(out, "estimates.csv")) as f:
        for row in f:
            rec.append("E " + row.rstrip("\n"))
    summary = json.load(open(os.path.join(out, "summary.json")))
    rec.append("S " + json.dumps(summary, sort_keys=True))
    with open(os.path.join(out, "corrected.csv")) as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    rec.append("CH " + ",".join(header))
    rec.append("CN %d" % len(body))
    for c, col in enumerate(header):
        vals = []
        for r in body:
            try:
                vals.append(float(r[c]))
            except (ValueError, IndexError):
                pass
        if vals:
            rec.append("CS %s %r %r" % (col, math.fsum(vals), math.fsum(v * v for v in vals)))
    for i in range(0, len(body), 97):
        rec.append("CR " + ",".join(body[i]))
    return rec


NUM = re.compile(r"-?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?|nan|inf|-inf")


def same(a, b, rtol):
    """Token-wise: numbers within rtol (relative), everything else equal."""
    ta, tb = NUM.split(a), NUM.split(b)
    na, nb = NUM.findall(a), NUM.findall(b)
    if ta != tb or len(na) != len(nb):
        return False, "text differs"
    worst = 0.0
    for x, y in zip(na, nb):
        fx, fy = float(x), float(y)
        if fx == fy or (math.isnan(fx) and math.isnan(fy)):
            continue
        rel = abs(fx - fy) / max(abs(fx), abs(fy), 1e-300)
        worst = max(worst, rel)
        if rel > rtol:
            return False, "%s vs %s (relative %.3g)" % (x, y, rel)
    return True, worst


def leaves(obj, prefix=""):
    if isinstance(obj, dict):
        for k, v in obj.items():
            yield from leaves(v, prefix + "/" + k)
    else:
        yield prefix, obj


def compare(rec, want, rtol):
    """Compares a run with its golden record. The estimates (E lines) must be
    equal row by row. The summary (S) and the corrected plots (CH/CN/CS/CR)
    are compared field by field for what the golden record has: an output
    that gained a field (a new counter, a new column) still compares, a new
    counter must be 0, and a changed or missing field fails."""
    worst = 0.0
    def num_same(a, b, where):
        nonlocal worst
        ok, info = same(str(a), str(b), rtol)
        if not ok:
            return "%s: %s vs %s (%s)" % (where, a, b, info)
        worst = max(worst, info)
        return None
    got = {"E": [], "S": None, "CH": None, "CN": None, "CS": {}, "CR": []}
    gold = {"E": [], "S": None, "CH": None, "CN": None, "CS": {}, "CR": []}
    for lines, d in ((rec, got), (want, gold)):
        for l in lines:
            tag, _, rest = l.partition(" ")
            if tag == "E":
                d["E"].append(rest)
            elif tag == "S":
                d["S"] = json.loads(rest)
            elif tag == "CH":
                d["CH"] = rest.split(",")
            elif tag == "CN":
                d["CN"] = int(rest)
            elif tag == "CS":
                col, a, b = rest.split(" ")
                d["CS"][col] = (a, b)
            elif tag == "CR":
                d["CR"].append(rest)
    if len(got["E"]) != len(gold["E"]):
        return False, "estimates: %d rows, golden %d" % (len(got["E"]), len(gold["E"]))
    for i, (a, b) in enumerate(zip(got["E"], gold["E"])):
        e = num_same(a, b, "estimates row %d" % i)
        if e:
            return False, e
    gs, ws = dict(leaves(got["S"])), dict(leaves(gold["S"]))
    for k, v in ws.items():
        if k not in gs:
            return False, "summary %s missing" % k
        e = num_same(gs[k], v, "summary " + k)
        if e:
            return False, e
    for k, v in gs.items():
        if k not in ws and k.startswith("/counts/") and v not in (0, 0.0):
            return False, "summary %s = %s (new counter, not 0)" % (k, v)
    if got["CN"] != gold["CN"]:
        return False, "corrected plots: %s rows, golden %s" % (got["CN"], gold["CN"])
    for col, v in gold["CS"].items():
        if col not in got["CS"]:
            return False, "corrected column %s missing" % col
        e = num_same(" ".join(got["CS"][col]), " ".join(v), "corrected column sums " + col)
        if e:
            return False, e
    gi = {c: i for i, c in enumerate(got["CH"])}
    for r, (a, b) in enumerate(zip(got["CR"], gold["CR"])):
        av, bv = next(csv.reader([a])), next(csv.reader([b]))
        for j, col in enumerate(gold["CH"]):
            e = num_same(av[gi[col]], bv[j], "corrected sample row %d column %s" % (r, col))
            if e:
                return False, e
    return True, worst


def main():
    if len(sys.argv) < 4 or sys.argv[1] not in ("record", "check"):
        print(__doc__)
        return 2
    mode, build, golden = sys.argv[1], sys.argv[2], sys.argv[3]
    rtol = float(sys.argv[sys.argv.index("--rtol") + 1]) if "--rtol" in sys.argv else 1e-12
    only = sys.argv[sys.argv.index("--only") + 1] if "--only" in sys.argv else None
    os.makedirs(golden, exist_ok=True)
    bad = 0
    worst_all = 0.0
    exact = 0
    with tempfile.TemporaryDirectory() as tmp:
        for name, scenario, seed, keys in RUNS:
            if only and not re.search(only, name):
                continue
            rec = run_one(build, name, scenario, seed, keys, tmp)
            path = os.path.join(golden, name + ".txt")
            if mode == "record":
                open(path, "w").write("\n".join(rec) + "\n")
                print("recorded", name, len(rec), "lines")
                continue
            want = open(path).read().rstrip("\n").split("\n")
            ok, info = compare(rec, want, rtol)
            if not ok:
                print("FAIL %s: %s" % (name, info))
                bad += 1
                continue
            exact += info == 0.0
            worst_all = max(worst_all, info)
            print("ok %s (worst relative difference %.3g)" % (name, info))
    if mode == "check":
        print("%d runs bit-identical, worst relative difference %.3g, %d failed" % (exact, worst_all, bad))
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
