#!/usr/bin/python3
"""The instruction budget: instructions per plot of the per-plot paths,
counted by callgrind, against tools/perf_budget.txt.

Each figure is a marginal cost: the instructions of a run on a larger file
minus those on a smaller one, over the difference in plots, so that start-up
(configuration, projection set-up, Fast DDS's libraries) cancels. Callgrind's
counts are deterministic, unlike timings on a shared machine: a figure moves
only when the code (or the compiler) does. Wall-clock figures stay in the
benchmarks (tests/bench, tools/bench_replay.sh), never here.

Figures (names as in the budget file):
  replay_csv      ssrbias-replay --plots P.csv, estimates, summary and the
                  corrected-plot CSV written (parsing and writing included)
  replay_asterix  ssrbias-replay --asterix P.ast (CAT048), the same outputs
  core_plots      Pipeline::Process only, plots without tracks (perf_probe core)
  core_tracks     Pipeline::Process with the tracker's states (perf_probe core --tracks)
  daemon_batch    the daemon's batch path without a DDS participant: CDR decode,
                  FromMsg, Process, ToMsg, CDR of the corrected batches
                  (perf_probe batch)
The files: config/scenarios/throughput_4radar.yaml (4 radars, manoeuvring
aircraft) with fewer aircraft and a shorter duration, so that both files span
several estimation blocks and callgrind (~50x slower) finishes in minutes.

  /usr/bin/python3 tools/perf_budget.py --build build            check (exit 1 over budget)
  /usr/bin/python3 tools/perf_budget.py --build build --only core_plots
  /usr/bin/python3 tools/perf_budget.py --build build --print    measure, no verdict
  /usr/bin/python3 tools/perf_budget.py --build build --print --breakdown
      and instructions per plot per stage (callgrind inclusive costs of the
      stages' functions, marginal as above), so a regression shows where it is

A figure fails when it exceeds its budget by more than --tolerance (10%).
Lowering a budget (after a speed-up) is a commit that says why.
"""
import argparse
import concurrent.futures
import os
import re
import shutil
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
SCENARIO = os.path.join(ROOT, "config", "scenarios", "throughput_4radar.yaml")
BUDGET = os.path.join(HERE, "perf_budget.txt")
FIGURES = ("replay_csv", "replay_asterix", "core_plots", "core_tracks", "daemon_batch")
AIRCRAFT = 100  # of the scenario's 600: ~92 plots/s, a block (60 s) every ~5,500 plots
SIZES = {"small": 120, "large": 480}  # simulated seconds: ~11 k and ~44 k plots


def read_budget(path):
    """name -> instructions per plot; lines `name value  # why`."""
    budget = {}
    for line in open(path):
        line = line.split("#", 1)[0].strip()
        if not line:
            continue
        name, value = line.split()
        budget[name] = float(value)
    return budget


def scenario_variant(work, duration_s):
    text = open(SCENARIO).read()
    text, n1 = re.subn(r"(?m)^duration_s: *\d+", "duration_s: %d" % duration_s, text)
    text, n2 = re.subn(r"(?m)^(random_aircraft:\n  count:) *\d+", r"\g<1> %d" % AIRCRAFT, text)
    if n1 != 1 or n2 != 1:
        sys.exit("perf_budget: %s no longer has duration_s / random_aircraft.count where expected" % SCENARIO)
    path = os.path.join(work, "scenario_%d.yaml" % duration_s)
    open(path, "w").write(text)
    return path


def simulate(build, work, size):
    """Two data sets per size: with tracks (tracks.csv), and plots only with the
    same plots as an ASTERIX recording (CAT048 only, as a site's)."""
    sim = os.path.join(build, "apps", "ssrbias-sim")
    scen = scenario_variant(work, SIZES[size])
    tracks = os.path.join(work, size + "_tracks")
    plots = os.path.join(work, size + "_plots")
    subprocess.run([sim, "--scenario", scen, "--out", tracks], check=True, stdout=subprocess.DEVNULL)
    n = count_plots(os.path.join(tracks, "plots.csv"))
    subprocess.run([sim, "--scenario", scen, "--out", plots, "--plots-only", str(n),
                    "--asterix", os.path.join(plots, "plots.ast")], check=True, stdout=subprocess.DEVNULL)
    return {"tracks": tracks, "plots": plots}


def count_plots(path):
    with open(path) as f:
        return sum(1 for _ in f) - 1


def command(build, figure, data, out):
    replay = os.path.join(build, "apps", "ssrbias-replay")
    probe = os.path.join(build, "tests", "bench", "perf_probe")
    d = data["tracks"] if figure == "core_tracks" else data["plots"]
    outputs = ["--summary", out + "_summary.json", "--estimates", out + "_estimates.csv",
               "--corrected", out + "_corrected.csv", "--quiet"]
    cfg = ["--config", os.path.join(d, "config.yaml")]
    if figure == "replay_csv":
        return [replay] + cfg + ["--plots", os.path.join(d, "plots.csv")] + outputs, None
    if figure == "replay_asterix":
        return [replay] + cfg + ["--asterix", os.path.join(d, "plots.ast")] + outputs, None
    if figure == "core_plots":
        return [probe, "core", d], "*MeasuredCore*"
    if figure == "core_tracks":
        return [probe, "core", d, "--tracks"], "*MeasuredCore*"
    if figure == "daemon_batch":
        return [probe, "batch", d], "*MeasuredBatch*"
    raise ValueError(figure)


def callgrind(cmd, toggle, out_file, plots):
    """Instructions executed (Ir) by cmd; with toggle, inside that function
    only (perf_probe, which must say it processed every plot)."""
    vg = ["valgrind", "--tool=callgrind", "--callgrind-out-file=" + out_file]
    if toggle:
        vg.append("--toggle-collect=" + toggle)
    r = subprocess.run(vg + cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if r.returncode != 0:
        raise RuntimeError("%s exited %d:\n%s" % (" ".join(cmd), r.returncode, r.stderr[-2000:]))
    if toggle and r.stdout.split() != ["plots", str(plots)]:
        raise RuntimeError("%s: processed %r, not the file's %d plots" % (" ".join(cmd), r.stdout.strip(), plots))
    for line in open(out_file):
        if line.startswith("summary:") or line.startswith("totals:"):
            return int(line.split()[1])
    raise RuntimeError("no totals in " + out_file)


# Stage -> the function whose inclusive cost it is (the release build inlines
# the intake's field checks, the clock, the duplicate test and the identity
# check into Pipeline::Process: they are its "other" row).
STAGES = [
    ("parsing (CSV lines / ASTERIX records, time merge)", r"ssrbias::io::(TimeMerge|AsterixFeed)::Next\(\)"),
    ("correction (delay, height, corrector)", r"ssrbias::Pipeline::Impl::Place\("),
    ("screen (plot screen: kinematic chi2, one per scan)", r"ssrbias::PlotScreen::Judge\("),
    ("kinematics (own IMM update, projection of the plot)", r"ssrbias::AircraftTable::UpdateOwnVelocity\("),
    ("grouping (network bank: plot groups, gate, velocity)", r"ssrbias::NetworkFilterBank::AddPlot\("),
    ("filter (block path: groups flushed, network filter)", r"ssrbias::Pipeline::Impl::FireBlock\("),
    ("writing (corrected-plot CSV)", r"ssrbias::io::CorrectedCsvWriter::Write\("),
]
PROCESS = r"ssrbias::Pipeline::Process\("


def inclusive(path):
    """function -> inclusive Ir (callgrind_annotate --inclusive=yes)."""
    out = subprocess.run(["callgrind_annotate", "--inclusive=yes", "--threshold=100", path],
                         stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True).stdout
    d = {}
    for line in out.splitlines():
        m = re.match(r"\s*([\d,]+)\s+\([^)]*\)\s+\S*?:(.*?)( \[.*\])?$", line)
        if m:
            d[m.group(2)] = d.get(m.group(2), 0) + int(m.group(1).replace(",", ""))
    return d


def stage_cost(d, pattern):
    return sum(v for k, v in d.items() if re.search(pattern, k) and "'" not in k)  # 'N: recursion copies


def breakdown(work, figure, n_s, n_l):
    small = inclusive(os.path.join(work, figure + "_small.callgrind"))
    large = inclusive(os.path.join(work, figure + "_large.callgrind"))
    per = lambda pat: (stage_cost(large, pat) - stage_cost(small, pat)) / float(n_l - n_s)
    rows = [(name, per(pat)) for name, pat in STAGES]
    inside = sum(v for (name, v), (_, pat) in zip(rows, STAGES)
                 if not pat.startswith("ssrbias::io::"))
    rows.insert(len(rows) - 1, ("other in Process (intake checks, clock, duplicates, identity, ADS-B, glue)",
                                per(PROCESS) - inside))
    print("\n%s, instructions per plot by stage:\n\n| stage | instructions per plot |\n|---|---:|" % figure)
    for name, v in rows:
        if v > 0.5:
            print("| %s | %.0f |" % (name, v))


def plots_of(figure, data):
    d = data["tracks"] if figure == "core_tracks" else data["plots"]
    return count_plots(os.path.join(d, "plots.csv"))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--budget", default=BUDGET)
    ap.add_argument("--work", help="scratch directory (default: a temporary one, removed)")
    ap.add_argument("--only", action="append", choices=FIGURES, help="measure these figures only")
    ap.add_argument("--tolerance", type=float, default=0.10, help="allowed excess over the budget (0.10 = 10%%)")
    ap.add_argument("--print", action="store_true", help="print the figures, no verdict")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--breakdown", action="store_true", help="also instructions per plot per stage")
    args = ap.parse_args()
    if shutil.which("valgrind") is None:
        sys.exit("perf_budget: valgrind not found (tools/install-deps.sh installs it)")
    budget = read_budget(args.budget)
    figures = args.only or list(FIGURES)
    missing = [f for f in figures if f not in budget]
    if missing and not args.print:
        sys.exit("perf_budget: no budget for %s in %s" % (", ".join(missing), args.budget))
    work = args.work or tempfile.mkdtemp(prefix="perf_budget_")
    os.makedirs(work, exist_ok=True)
    try:
        data = {s: simulate(args.build, work, s) for s in SIZES}
        jobs = {}
        with concurrent.futures.ThreadPoolExecutor(max_workers=args.jobs) as pool:
            for f in figures:
                for s in SIZES:
                    out = os.path.join(work, "%s_%s" % (f, s))
                    cmd, toggle = command(args.build, f, data[s], out)
                    jobs[(f, s)] = pool.submit(callgrind, cmd, toggle, out + ".callgrind", plots_of(f, data[s]))
        failed = []
        print("| figure | plots small / large | Ir small / large | instructions per plot | budget | ratio |")
        print("|---|---:|---:|---:|---:|---:|")
        for f in figures:
            n_s, n_l = plots_of(f, data["small"]), plots_of(f, data["large"])
            i_s, i_l = jobs[(f, "small")].result(), jobs[(f, "large")].result()
            per_plot = (i_l - i_s) / float(n_l - n_s)
            b = budget.get(f)
            ratio = per_plot / b if b else float("nan")
            verdict = ""
            if b and not args.print:
                if ratio > 1.0 + args.tolerance:
                    verdict = " OVER BUDGET"
                    failed.append(f)
                elif ratio < 1.0 - 2 * args.tolerance:
                    verdict = " (well under: lower the budget in a commit that says why)"
            print("| %s | %d / %d | %d / %d | %.0f | %s | %.3f |%s" %
                  (f, n_s, n_l, i_s, i_l, per_plot, "%.0f" % b if b else "-", ratio, verdict))
        if args.breakdown:
            for f in figures:
                if f.startswith("replay") or f.startswith("core"):
                    breakdown(work, f, plots_of(f, data["small"]), plots_of(f, data["large"]))
        if failed:
            print("perf_budget: FAILED: %s above budget by more than %.0f%% (%s)" %
                  (", ".join(failed), 100 * args.tolerance, args.budget))
            return 1
        if not args.print:
            print("perf_budget: every figure within %.0f%% of its budget" % (100 * args.tolerance))
        return 0
    finally:
        if not args.work:
            shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
