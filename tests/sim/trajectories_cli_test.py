#!/usr/bin/python3
"""ssrbias-trajectories end to end: a simulated recording's CAT062 tracks,
and a position list, flown again.

ssrbias-sim flies a scenario of manoeuvring aircraft (a climbing turn, an
accelerating departure, a hold) with a 4 s track feed and writes it as
ASTERIX (CAT048 plots, CAT062 tracks in its plane, I062/100).
ssrbias-trajectories --cartesian turns the CAT062 tracks back into aircraft.
Checks: one aircraft per scenario aircraft, with its identity; the
straight one starts on its line; the written scenario runs through
ssrbias-sim again, and its noiseless track feed (the flown truth) stays
within metres of the recorded tracks at the same times; the same for the
simulator's tracks.csv read as a position list (--positions); and every
rejection exits 2 with one line naming the problem.
"""
import argparse
import math
import os
import re
import subprocess
import sys

SCENARIO = """
name: trajectories_cli
seed: 7
duration_s: 600
generate_tracks: true
track_period_s: 4
track_velocity_sigma_mps: 0.5
radars:
  - {id: A, sac: 1, sic: 1, position: {x_m: 0, y_m: 0}, sigma_range_m: 20, sigma_azimuth_deg: 0.04,
     scan_period_s: 4, max_range_m: 200000}
aircraft:
  - {track_id: "101", mode_s: "4CA001", mode_3a: "1001", flight_level: 50,
     start: {x_m: 20000, y_m: 10000}, heading_deg: 80, speed_mps: 120,
     legs: [{duration_s: 60, acceleration_mps2: 1.5, climb_rate_mps: 10},
            {turn_deg: 120, turn_rate_deg_s: 3, climb_rate_mps: 10},
            {duration_s: 200, acceleration_mps2: 0.2}]}
  - {track_id: "102", mode_s: "4CA002", mode_3a: "1002", flight_level: 120,
     start: {x_m: -30000, y_m: 40000}, heading_deg: 180, speed_mps: 110,
     legs: [{duration_s: 60}, {turn_deg: 180, turn_rate_deg_s: 1.5}, {duration_s: 60},
            {turn_deg: 180, turn_rate_deg_s: 1.5}, {duration_s: 60}]}
  - {track_id: "103", mode_s: "4CA003", mode_3a: "1003", flight_level: 350,
     start: {x_m: -80000, y_m: -20000}, heading_deg: 45, speed_mps: 240}
"""

BASE = """
duration_s: 600
generate_tracks: true
track_period_s: 4
track_velocity_sigma_mps: 0
radars:
  - {id: A, sac: 1, sic: 1, position: {x_m: 0, y_m: 0}}
"""


def fail(msg):
    print("FAIL: " + msg)
    sys.exit(1)


def run(cmd, expect):
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != expect:
        fail("%s: exit %d, expected %d\n%s%s" % (" ".join(cmd), p.returncode, expect, p.stdout, p.stderr))
    return p


def aircraft_of(yaml_text):
    """track_id -> (start x, start y, start_s) of an aircraft list the tool wrote."""
    out = {}
    for m in re.finditer(r'track_id: "(\d+)", mode_s: "([0-9A-F]*)", mode_3a: "([0-7]*)".*?\n\s+start: '
                         r'\{x_m: ([-\d.e+]+), y_m: ([-\d.e+]+)\}.*?start_s: ([-\d.e+]+)', yaml_text):
        out[m.group(1)] = (m.group(2), m.group(3), float(m.group(4)), float(m.group(5)), float(m.group(6)))
    return out


def main():
    ap = argparse.ArgumentParser()
    for a in ("--sim", "--trajectories", "--work"):
        ap.add_argument(a, required=True)
    o = ap.parse_args()
    os.makedirs(o.work, exist_ok=True)
    w = lambda f: os.path.join(o.work, f)
    with open(w("scenario.yaml"), "w") as f:
        f.write(SCENARIO)
    with open(w("base.yaml"), "w") as f:
        f.write(BASE)
    run([o.sim, "--scenario", w("scenario.yaml"), "--out", w("sim"), "--asterix", w("rec.ast")], 0)

    p = run([o.trajectories, "--asterix", w("rec.ast"), "--cartesian", "--scenario", w("base.yaml"),
             "--out", w("flown.yaml"), "--min-duration-s", "60"], 0)
    if "3 flown" not in p.stdout:
        fail("expected 3 aircraft flown:\n" + p.stdout)
    text = open(w("flown.yaml")).read()
    flown = aircraft_of(text)
    if sorted(flown) != ["101", "102", "103"]:
        fail("identities: %s" % sorted(flown))
    for tid, (mode_s, mode_3a, x, y, t0) in flown.items():
        if mode_s != "4CA00" + tid[-1]:
            fail("%s: mode_s %s" % (tid, mode_s))
        if mode_3a != "100" + tid[-1]:
            fail("%s: mode_3a %s" % (tid, mode_3a))
        if not (0.0 <= t0 < 8.0):
            fail("%s: starts at %g s (time 0 is the first track update)" % (tid, t0))
    # Aircraft 103 flies straight: its start is on the line from (-80 km, -20 km) at 45°.
    _, _, x, y, t0 = flown["103"]
    along = 240.0 * t0
    ex, ey = -80000 + along * math.sin(math.radians(45)), -20000 + along * math.cos(math.radians(45))
    if math.hypot(x - ex, y - ey) > 60.0:
        fail("103 starts %.1f m from the original" % math.hypot(x - ex, y - ey))

    # The flown scenario runs again; its noiseless track feed (the flown
    # truth) follows the original's recorded positions at the same times.
    run([o.sim, "--scenario", w("flown.yaml"), "--out", w("again")], 0)
    orig, again = track_positions(w("sim/tracks.csv")), track_positions(w("again/tracks.csv"))
    for tid in ("101", "102", "103"):
        common = sorted(set(orig[tid]) & set(again[tid]))
        if len(common) < 100:
            fail("%s: %d common track times" % (tid, len(common)))
        d = [math.hypot(orig[tid][t][0] - again[tid][t][0], orig[tid][t][1] - again[tid][t][1]) for t in common]
        rms = math.sqrt(sum(x * x for x in d) / len(d))
        print("%s: flown vs recorded over %d updates: RMS %.1f m, max %.1f m" % (tid, len(d), rms, max(d)))
        if rms > 15.0 or max(d) > 60.0:
            fail("%s strays from the recording" % tid)

    # A position list: the simulator's tracks.csv (time_s, track_id, mode_s,
    # mode_3a, x_m, y_m) flown again through --positions --cartesian.
    p = run([o.trajectories, "--positions", w("sim/tracks.csv"), "--cartesian", "--scenario", w("base.yaml"),
             "--out", w("listed.yaml"), "--min-duration-s", "60"], 0)
    if "3 flown" not in p.stdout or "0 without a usable position" not in p.stdout:
        fail("position list: expected 3 aircraft flown from every line:\n" + p.stdout)
    listed = aircraft_of(open(w("listed.yaml")).read())
    if sorted(listed) != ["101", "102", "103"] or listed["101"][0] != "4CA001" or listed["102"][1] != "1002":
        fail("position list identities: %s" % listed)
    run([o.sim, "--scenario", w("listed.yaml"), "--out", w("listed")], 0)
    flown_again = track_positions(w("listed/tracks.csv"))
    for tid in ("101", "102", "103"):
        common = sorted(set(orig[tid]) & set(flown_again[tid]))
        d = [math.hypot(orig[tid][t][0] - flown_again[tid][t][0], orig[tid][t][1] - flown_again[tid][t][1])
             for t in common]
        rms = math.sqrt(sum(x * x for x in d) / max(1, len(d)))
        print("%s: flown from the position list vs its positions over %d updates: RMS %.1f m, max %.1f m"
              % (tid, len(d), rms, max(d) if d else float("nan")))
        if len(common) < 100 or rms > 15.0 or max(d) > 60.0:
            fail("%s strays from the position list" % tid)

    # Rejections: one line, exit 2.
    with open(w("bad.csv"), "w") as f:
        f.write("a,b\n1,2\n")
    empty = w("empty.ast")
    open(empty, "wb").close()
    for args, words in (([], "--out"),
                        (["--out", w("x.yaml")], "--positions"),
                        (["--asterix", w("rec.ast"), "--positions", w("sim/tracks.csv"), "--out", w("x.yaml")],
                         "excludes"),
                        (["--positions", w("sim/tracks.csv"), "--out", w("x.yaml")], "lat_deg"),
                        (["--positions", w("bad.csv"), "--cartesian", "--out", w("x.yaml")], "time_s"),
                        (["--positions", w("missing.csv"), "--out", w("x.yaml")], "missing.csv"),
                        (["--asterix", w("rec.ast")], "--out"),
                        (["--asterix", w("rec.ast"), "--out", w("x.yaml"), "--origin", "41"], "--origin"),
                        (["--asterix", w("rec.ast"), "--out", w("x.yaml"), "--origin", "91,12"], "latitude"),
                        (["--asterix", w("rec.ast"), "--out", w("x.yaml"), "--cartesian", "--origin", "41,12"],
                         "excludes"),
                        (["--asterix", w("rec.ast"), "--out", w("x.yaml"), "--leg-s", "0"], "--leg-s"),
                        (["--asterix", w("rec.ast"), "--out", w("x.yaml")], "I062/105"),
                        (["--asterix", w("missing.ast"), "--out", w("x.yaml")], "missing.ast")):
        p = run([o.trajectories] + args, 2)
        lines = p.stderr.strip().splitlines()
        if len(lines) != 1 or words not in lines[0]:
            fail("%s: stderr %r should be one line naming %r" % (args, p.stderr, words))
    print("ok")


def track_positions(path):
    """track_id -> {time (ms) -> (x, y)} of a tracks.csv."""
    import csv
    out = {}
    with open(path) as f:
        for r in csv.DictReader(f):
            out.setdefault(r["track_id"], {})[round(float(r["time_s"]) * 1000)] = (float(r["x_m"]), float(r["y_m"]))
    return out


if __name__ == "__main__":
    main()
