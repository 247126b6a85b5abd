#!/usr/bin/python3
"""ssrbias-replay --asterix and --asterix-out, ssrbias-sim --asterix.

1. The paper scenario's plots written as CAT048 by the test converter
   (asterix_from_csv) and replayed give the CSV replay's estimates within
   0.25 sigma (plots only).
2. ssrbias-sim --asterix writes the same run as a recording (CAT048 plots and
   CAT062 tracks, in the replay's merge order); its plots.csv is unchanged by
   the option. The recording replayed gives the CSV replay (plots + tracks)
   within 0.25 sigma; the differences are printed beside the quantisation
   (range 1/256 NM, azimuth 360/2^16 deg, time 1/128 s, velocity 0.25 m/s).
3. --asterix-out of the recording: one CAT048 per input CAT048, in order, every
   byte but I048/040 equal to the input record, I048/040 the corrected
   position of --corrected within half an LSB; one CAT063 per radar per block
   carrying the --estimates values within half an LSB (I063/080 SRG 1e-5, SRB
   1/128 NM, I063/081 360/2^16 deg) under the radars' SAC/SIC.
4. --asterix-out of the CSV run: every plot encoded fully, the position the
   corrected one within half an LSB; the output reads back with --asterix.
"""
import argparse
import csv
import json
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import asterix_py as ax  # noqa: E402


def fail(msg):
    print("FAIL: " + msg)
    sys.exit(1)


def compare(a, b, label, limit=0.25):
    worst = 0.0
    for radar, ea in a["radars"].items():
        eb = b["radars"][radar]
        for term in ("range_bias_m", "range_gain", "azimuth_bias_deg"):
            z = abs(ea[term] - eb[term]) / ea["sigma_" + term]
            worst = max(worst, z)
            print("%s: %s %-17s csv %.6g  asterix %.6g  |diff| %.3g = %.3f sigma" %
                  (label, radar, term, ea[term], eb[term], abs(ea[term] - eb[term]), z))
            if z > limit:
                fail("%s: %s %s differs by %.3f sigma" % (label, radar, term, z))
    return worst


def angle_diff(a, b):
    return abs((a - b + 180.0) % 360.0 - 180.0)


def main():
    ap = argparse.ArgumentParser()
    for a in ("--sim", "--replay", "--convert", "--scenario", "--work"):
        ap.add_argument(a, required=True)
    o = ap.parse_args()
    os.makedirs(o.work, exist_ok=True)
    w = lambda f: os.path.join(o.work, f)
    run = lambda cmd: subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)

    # ---- 1. the converter's recording (plots only)
    run([o.sim, "--scenario", o.scenario, "--out", w("sim")])
    subprocess.run([o.convert, "--config", w("sim/config.yaml"), "--plots", w("sim/plots.csv"),
                    "--out-config", w("config_ast.yaml"), "--out", w("plots.ast")], check=True)
    run([o.replay, "--config", w("sim/config.yaml"), "--plots", w("sim/plots.csv"),
         "--summary", w("csv.json"), "--corrected", w("csv_corrected.csv"), "--quiet"])
    run([o.replay, "--config", w("config_ast.yaml"), "--asterix", w("plots.ast"),
         "--summary", w("ast.json"), "--corrected", w("ast_corrected.csv"), "--quiet"])
    worst1 = compare(json.load(open(w("csv.json"))), json.load(open(w("ast.json"))), "converter")
    rows_csv = sum(1 for _ in open(w("csv_corrected.csv"))) - 1
    rows = list(csv.DictReader(open(w("ast_corrected.csv"))))
    if len(rows) != rows_csv:
        fail("%d corrected rows from the recording, %d from the CSV" % (len(rows), rows_csv))
    if any(r["status"] != "corrected" for r in rows):
        fail("a plot of the recording was not corrected")

    # ---- 2. the simulator's own recording (plots and tracks)
    run([o.sim, "--scenario", o.scenario, "--out", w("simx"), "--asterix", w("simx/run.ast")])
    if open(w("simx/plots.csv")).read() != open(w("sim/plots.csv")).read():
        fail("--asterix changed the simulated plots")
    cfg = w("simx/config.yaml")
    run([o.replay, "--config", cfg, "--plots", w("simx/plots.csv"), "--tracks", w("simx/tracks.csv"),
         "--summary", w("simx_csv.json"), "--estimates", w("simx_csv_est.csv"), "--quiet",
         "--asterix-out", w("simx_csv_out.ast"), "--corrected", w("simx_csv_corrected.csv")])
    run([o.replay, "--config", cfg, "--asterix", w("simx/run.ast"), "--summary", w("simx_ast.json"),
         "--estimates", w("simx_ast_est.csv"), "--corrected", w("simx_ast_corrected.csv"),
         "--asterix-out", w("simx_ast_out.ast"), "--asterix-source", "7/9", "--quiet"])
    a, b = json.load(open(w("simx_csv.json"))), json.load(open(w("simx_ast.json")))
    worst2 = compare(a, b, "sim --asterix")
    # The same run as a pcap and a pcapng capture (UDP datagrams): the same estimates.
    for ext in ("pcap", "pcapng"):
        run([o.sim, "--scenario", o.scenario, "--out", w("sim_" + ext), "--asterix", w("run." + ext)])
        run([o.replay, "--config", cfg, "--asterix", w("run." + ext), "--summary", w(ext + ".json"), "--quiet"])
        c = json.load(open(w(ext + ".json")))
        if c["radars"] != b["radars"] or c["counts"] != b["counts"]:
            fail("ssrbias-sim --asterix run.%s replays differently from the raw recording" % ext)
    print("sim --asterix run.pcap / run.pcapng: the raw recording's estimates exactly")
    if b["counts"]["plots"] != a["counts"]["plots"]:
        fail("plots: csv %d, recording %d" % (a["counts"]["plots"], b["counts"]["plots"]))
    print("quantisation: range 1/256 NM = %.2f m, azimuth 360/2^16 = %.5f deg, time 1/128 s, velocity 0.25 m/s"
          % (ax.RHO_LSB, ax.ANGLE_LSB))

    # ---- 3. --asterix-out of the recording
    data_in = open(w("simx/run.ast"), "rb").read()
    data_out = open(w("simx_ast_out.ast"), "rb").read()
    rec_in = ax.all_records(data_in, 48, ax.CAT048)
    rec_out = ax.all_records(data_out, 48, ax.CAT048)
    corrected = list(csv.DictReader(open(w("simx_ast_corrected.csv"))))
    if not (len(rec_in) == len(rec_out) == len(corrected)):
        fail("CAT048: %d in, %d out, %d corrected rows" % (len(rec_in), len(rec_out), len(corrected)))
    worst_r = worst_a = 0.0
    for i, ((bin_, iin), (bout, iout), row) in enumerate(zip(rec_in, rec_out, corrected)):
        if len(bin_) != len(bout) or sorted(iin) != sorted(iout):
            fail("record %d: FSPEC or length changed" % i)
        for f in iin:
            if f != 4 and iin[f] != iout[f]:
                fail("record %d: item FRN %d changed" % (i, f))
        if iout[4] == iin[4] and abs(float(row["range_corrected_m"]) - float(row["range_m"])) > ax.RHO_LSB:
            fail("record %d: I048/040 not replaced by the corrected position" % i)
        rng, az = ax.i048_position(iout)
        dr = abs(rng - float(row["range_corrected_m"]))
        da = angle_diff(az, float(row["azimuth_corrected_deg"]))
        worst_r, worst_a = max(worst_r, dr), max(worst_a, da)
        if dr > ax.RHO_LSB / 2 + 1e-6 or da > ax.ANGLE_LSB / 2 + 1e-9:
            fail("record %d: I048/040 %.3f m %.5f deg, corrected %s m %s deg" %
                 (i, rng, az, row["range_corrected_m"], row["azimuth_corrected_deg"]))
    print("--asterix-out: %d CAT048, only I048/040 changed; |I048/040 - corrected| <= %.3f m, %.6f deg "
          "(half LSB %.3f m, %.6f deg)" % (len(rec_out), worst_r, worst_a, ax.RHO_LSB / 2, ax.ANGLE_LSB / 2))
    st = [ax.i063(items) for _, items in ax.all_records(data_out, 63, ax.CAT063)]
    est = list(csv.DictReader(open(w("simx_ast_est.csv"))))
    if len(st) != len(est):
        fail("%d CAT063 records, %d estimate rows" % (len(st), len(est)))
    sources = radar_sources(cfg)
    worst = {"range_gain": 0.0, "range_bias_m": 0.0, "azimuth_bias_deg": 0.0}
    half = {"range_gain": 0.5e-5, "range_bias_m": 1852.0 / 256.0, "azimuth_bias_deg": ax.ANGLE_LSB / 2}
    for s, e in zip(st, est):  # both block by block, radars in config order
        if s["sensor"] != sources[e["radar"]]:
            fail("CAT063 sensor %s for radar %s (sac/sic %s)" % (s["sensor"], e["radar"], sources[e["radar"]]))
        t = float(e["time_s"]) % 86400.0
        if abs(s["tod"] - t) > 1.0 / 256 + 1e-9:
            fail("CAT063 time of day %.4f, block time %s" % (s["tod"], e["time_s"]))
        for term in worst:
            d = abs(s[term] - float(e[term]))
            worst[term] = max(worst[term], d)
            if d > half[term] * (1 + 1e-9):
                fail("CAT063 %s %.6g, estimate %s (block %s radar %s)" % (term, s[term], e[term], e["block"], e["radar"]))
    first = ax.blocks(data_out)
    cat063_src = [r for c, p in first if c == 63 for r in ax.records(p, ax.CAT063)]
    if any(items[1] != bytes([7, 9]) for _, items in cat063_src):
        fail("I063/010 is not --asterix-source 7/9")
    print("--asterix-out: %d CAT063 (%d blocks x %d radars); |CAT063 - estimate| <= SRG %.2g, SRB %.3f m, "
          "azimuth %.6f deg (half LSB 5e-6, %.3f m, %.6f deg)" %
          (len(st), len(st) // len(sources), len(sources), worst["range_gain"], worst["range_bias_m"],
           worst["azimuth_bias_deg"], half["range_bias_m"], half["azimuth_bias_deg"]))

    # ---- 4. --asterix-out of the CSV run: encoded fully, and readable
    data_csv = open(w("simx_csv_out.ast"), "rb").read()
    rec_csv = ax.all_records(data_csv, 48, ax.CAT048)
    rows = list(csv.DictReader(open(w("simx_csv_corrected.csv"))))
    if len(rec_csv) != len(rows):
        fail("CSV --asterix-out: %d CAT048 for %d plots" % (len(rec_csv), len(rows)))
    for i, ((_, items), row) in enumerate(zip(rec_csv, rows)):
        rng, az = ax.i048_position(items)
        if abs(rng - float(row["range_corrected_m"])) > ax.RHO_LSB / 2 + 1e-6 or \
                angle_diff(az, float(row["azimuth_corrected_deg"])) > ax.ANGLE_LSB / 2 + 1e-9:
            fail("CSV --asterix-out record %d: position %.3f m %.5f deg, corrected %s %s" %
                 (i, rng, az, row["range_corrected_m"], row["azimuth_corrected_deg"]))
        if row.get("mode_s") and items.get(8) != bytes.fromhex(row["mode_s"]):
            fail("CSV --asterix-out record %d: I048/220 is not the plot's Mode S address" % i)
    run([o.replay, "--config", cfg, "--asterix", w("simx_csv_out.ast"), "--summary", w("reread.json"), "--quiet"])
    n = json.load(open(w("reread.json")))["counts"]["plots"]
    if n != len(rows):
        fail("the CSV run's --asterix-out reads back as %d plots, not %d" % (n, len(rows)))
    print("CSV --asterix-out: %d CAT048 encoded, positions within half an LSB, reads back with --asterix" % n)
    print("asterix replay = csv replay within %.3f sigma (converter), %.3f sigma (ssrbias-sim --asterix, with tracks)"
          % (worst1, worst2))
    return 0


def radar_sources(config_path):
    """radar id -> (sac, sic) from a config ssrbias wrote (radars: - id: ..., sac: ..., sic: ...)."""
    out, rid, sac = {}, None, None
    for line in open(config_path):
        t = line.strip().lstrip("- ").strip()
        if t.startswith("id:"):
            rid, sac = t.split(":", 1)[1].strip().strip('"'), None
        elif t.startswith("sac:") and rid:
            sac = int(t.split(":", 1)[1])
        elif t.startswith("sic:") and rid and sac is not None:
            out[rid] = (sac, int(t.split(":", 1)[1]))
    return out


if __name__ == "__main__":
    sys.exit(main())
