#!/usr/bin/python3
"""Figures of the paper's §8 (Figs 6-12) from an ssrbias run.

  /usr/bin/python3 tools/plot_estimates.py --estimates E.csv [--truth truth.json] \
      [--corrected X.csv] [--summary S.json] --out DIR

Without --truth (a real recording: ssrbias-replay's or the daemon's
estimates) the same figures show the estimates and σ only, and Fig. 12 is
drawn for the aircraft with the largest |delay| in --summary (else the
largest last applied delay in --corrected).

For each radar: ΔR, Δθ (degrees) and K against the number of measures (the
cumulative measurement pairs of that radar, from the `pairs` column of the
estimates CSV), the estimate in red, estimate ± σ in blue and the true value
from truth.json (ssrbias-sim) dashed black, as in the paper. Fig. 12: the
transponder delay of the aircraft with the largest true |delay| against its
number of plots, from the corrected-plots CSV (`transponder_bias_m`), with its
true value; the final ± σ comes from --summary when given (the corrected CSV
carries no σ unless it has a `transponder_sigma_m` column).

Files: fig06_range_bias_<R1>.png, fig07_range_bias_<R2>.png,
fig08_azimuth_bias_<R1>.png, fig09_azimuth_bias_<R2>.png,
fig10_range_gain_<R1>.png, fig11_range_gain_<R2>.png, fig12_transponder.png
(numbered 6 + quantity·N + radar for N radars) and overview.png.
"""
import argparse
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

# (column, σ column, file stem, title, y label, scale for display)
QUANTITIES = [
    ("range_bias_m", "sigma_range_bias_m", "range_bias", "Range bias (ΔR)", "ΔR (m)"),
    ("azimuth_bias_deg", "sigma_azimuth_bias_deg", "azimuth_bias", "Azimuth bias (Δθ)", "Δθ (°)"),
    ("range_gain", "sigma_range_gain", "range_gain", "Propagation bias (K)", "K"),
]


def read_estimates(path, pairs_mode):
    """Rows per radar, in file order: x (cumulative pairs) and the quantities."""
    per_radar = {}
    order = []
    with open(path, newline="") as f:
        rows = [r for r in csv.DictReader(line for line in f if not line.startswith("#"))]
    need = {"radar", "pairs"} | {q[0] for q in QUANTITIES} | {q[1] for q in QUANTITIES}
    if rows and not need <= set(rows[0].keys()):
        sys.exit("plot_estimates: %s lacks columns %s" % (path, sorted(need - set(rows[0].keys()))))
    for r in rows:
        rid = r["radar"]
        if rid not in per_radar:
            per_radar[rid] = {"x": [], "status": [], **{q[0]: [] for q in QUANTITIES},
                              **{q[1]: [] for q in QUANTITIES}, "_cum": 0}
            order.append(rid)
        d = per_radar[rid]
        pairs = int(float(r["pairs"] or 0))
        d["_cum"] = pairs if pairs_mode == "cumulative" else d["_cum"] + pairs
        if r.get("status", "valid") == "no_estimate":
            continue  # nothing estimated yet: nothing to draw
        d["x"].append(d["_cum"])
        d["status"].append(r.get("status", ""))
        for q in QUANTITIES:
            d[q[0]].append(float(r[q[0]]))
            d[q[1]].append(float(r[q[1]]))
    return order, per_radar


def draw_estimate(ax, x, est, sig, truth, title, ylabel):
    lo = [e - s for e, s in zip(est, sig)]
    hi = [e + s for e, s in zip(est, sig)]
    ax.plot(x, est, "r.-", lw=1.5, label="estimate")
    ax.plot(x, hi, "b-", lw=0.9, label="estimate ± σ")
    ax.plot(x, lo, "b-", lw=0.9)
    if truth is not None:
        ax.axhline(truth, color="k", ls="--", lw=1.0, label="true value")
    ax.set_title(title, fontsize=10)
    ax.set_xlabel("number of measures (pairs)")
    ax.set_ylabel(ylabel)
    ax.grid(True, alpha=0.3)
    ax.ticklabel_format(axis="y", style="sci", scilimits=(-3, 4), useOffset=False)


def identity_matcher(identity):
    """Row predicate for an aircraft identity ("track:1001", "mode_s:3C4A21", "mode_3a:2101")."""
    kind, _, value = identity.partition(":")
    if kind == "track":
        return lambda r: r.get("track_id", "") == value
    if kind == "mode_s":
        return lambda r: not r.get("track_id") and r.get("mode_s", "").upper() == value.upper()
    if kind == "mode_3a":
        return lambda r: not r.get("track_id") and not r.get("mode_s") and r.get("mode_3a", "") == value
    return lambda r: False


def read_transponder(path, identity):
    match = identity_matcher(identity)
    x, b, s = [], [], []
    with open(path, newline="") as f:
        reader = csv.DictReader(line for line in f if not line.startswith("#"))
        if "transponder_bias_m" not in (reader.fieldnames or []):
            sys.exit("plot_estimates: %s has no transponder_bias_m column" % path)
        has_sigma = "transponder_sigma_m" in reader.fieldnames
        n = 0
        for r in reader:
            if not match(r):
                continue
            n += 1
            x.append(n)
            b.append(float(r["transponder_bias_m"]))
            if has_sigma:
                s.append(float(r["transponder_sigma_m"]))
    return x, b, (s if s else None)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--estimates", required=True, help="estimates CSV (ssrbias-replay --estimates)")
    ap.add_argument("--truth", help="truth.json (ssrbias-sim); without it no true values are drawn")
    ap.add_argument("--corrected", help="corrected plots CSV (ssrbias-replay --corrected), for Fig. 12")
    ap.add_argument("--summary", help="summary JSON (ssrbias-replay --summary): final σ of Fig. 12")
    ap.add_argument("--aircraft", help="identity for Fig. 12 (default: largest true |delay|)")
    ap.add_argument("--pairs", choices=["block", "cumulative"], default="block",
                    help="the pairs column counts pairs per block (default) or cumulatively")
    ap.add_argument("--out", required=True, help="output directory")
    ap.add_argument("--dpi", type=int, default=120)
    a = ap.parse_args()

    try:
        truth = json.load(open(a.truth)) if a.truth else {}
        order, est = read_estimates(a.estimates, a.pairs)
    except (OSError, ValueError, KeyError) as e:
        sys.exit("plot_estimates: %s" % e)
    if not order:
        sys.exit("plot_estimates: %s has no estimates" % a.estimates)
    truth_radars = truth.get("radars", {})
    order = [r for r in truth_radars if r in est] + [r for r in order if r not in truth_radars]
    os.makedirs(a.out, exist_ok=True)
    n = len(order)
    written = []

    def fig_number(qi, ri):
        return 6 + qi * n + ri

    for qi, (col, scol, stem, title, ylabel) in enumerate(QUANTITIES):
        for ri, rid in enumerate(order):
            d = est[rid]
            t = truth_radars.get(rid, {}).get(col)
            fig, ax = plt.subplots(figsize=(6.4, 4.0))
            num = fig_number(qi, ri)
            draw_estimate(ax, d["x"], d[col], d[scol], t, "Fig. %d. %s estimation of radar %s" % (num, title, rid),
                          ylabel)
            ax.legend(fontsize=8, loc="best")
            fig.tight_layout()
            path = os.path.join(a.out, "fig%02d_%s_%s.png" % (num, stem, rid))
            fig.savefig(path, dpi=a.dpi)
            plt.close(fig)
            written.append(path)
            if d["x"]:
                final, sig = d[col][-1], d[scol][-1]
                err = "" if t is None else ", error %+.3g (%.1f σ)" % (final - t, (final - t) / sig if sig else math.inf)
                print("%s %s: %.6g ± %.3g (true %s)%s" % (rid, col, final, sig, "?" if t is None else "%.6g" % t, err))

    # Fig. 12: the aircraft with the largest true |delay| (the baseline crosser).
    tx = truth.get("transponders", {})
    ident = a.aircraft or (max(tx, key=lambda k: abs(tx[k]["bias_m"])) if tx else None)
    if ident is None and not tx:
        ident = largest_estimated_delay(a.summary, a.corrected)
    trans = None
    if a.corrected and ident:
        x, b, s = read_transponder(a.corrected, ident)
        true_b = tx.get(ident, {}).get("bias_m")
        final = None  # (bias, σ) after the last block, from the summary
        if a.summary:
            t = json.load(open(a.summary)).get("transponders", {}).get(ident, {})
            if "bias_m" in t and "sigma_m" in t:
                final = (t["bias_m"], t["sigma_m"])
        trans = (x, b, s, true_b, final)
        fig, ax = plt.subplots(figsize=(6.4, 4.0))
        draw_transponder(ax, ident, *trans, fig_number(3, 0))
        fig.tight_layout()
        path = os.path.join(a.out, "fig%02d_transponder.png" % fig_number(3, 0))
        fig.savefig(path, dpi=a.dpi)
        plt.close(fig)
        written.append(path)
        if b:
            print("%s transponder_bias_m: last applied %.4g%s (true %s)" % (
                ident, b[-1], "" if final is None else ", final %.4g ± %.3g" % final, true_b))

    # Overview: a row per quantity, a column per radar, Fig. 12 underneath.
    rows = 3 + (1 if trans else 0)
    fig = plt.figure(figsize=(5.2 * n, 3.2 * rows))
    gs = fig.add_gridspec(rows, n)
    for qi, (col, scol, stem, title, ylabel) in enumerate(QUANTITIES):
        for ri, rid in enumerate(order):
            ax = fig.add_subplot(gs[qi, ri])
            d = est[rid]
            draw_estimate(ax, d["x"], d[col], d[scol], truth_radars.get(rid, {}).get(col),
                          "Fig. %d. %s, %s" % (fig_number(qi, ri), title, rid), ylabel)
    if trans:
        ax = fig.add_subplot(gs[3, :])
        draw_transponder(ax, ident, *trans, fig_number(3, 0))
    fig.legend(*fig.axes[0].get_legend_handles_labels(), loc="upper right", fontsize=8)
    fig.tight_layout(rect=(0, 0, 0.97, 1))
    path = os.path.join(a.out, "overview.png")
    fig.savefig(path, dpi=a.dpi)
    plt.close(fig)
    written.append(path)
    for p in written:
        print("wrote", p)
    return 0


def largest_estimated_delay(summary, corrected):
    """Identity of the aircraft with the largest estimated |delay| (no truth):
    from the summary's final estimates, else the last delay applied per
    aircraft in the corrected-plots CSV."""
    if summary:
        t = json.load(open(summary)).get("transponders", {})
        if t:
            return max(t, key=lambda k: abs(t[k].get("bias_m", 0.0)))
    if corrected:
        last = {}
        with open(corrected) as f:
            for r in csv.DictReader(line for line in f if not line.startswith("#")):
                ident = ("track:" + r["track_id"] if r.get("track_id") else
                         "mode_s:" + r["mode_s"] if r.get("mode_s") else
                         "mode_3a:" + r["mode_3a"] if r.get("mode_3a") else None)
                if ident and r.get("transponder_bias_m"):
                    last[ident] = float(r["transponder_bias_m"])
        if last:
            return max(last, key=lambda k: abs(last[k]))
    return None


def draw_transponder(ax, ident, x, b, s, true_b, final, num):
    ax.plot(x, b, "r-", lw=1.2, label="estimate (applied to each plot)")
    if s:
        ax.plot(x, [v + e for v, e in zip(b, s)], "b-", lw=0.8, label="estimate ± σ")
        ax.plot(x, [v - e for v, e in zip(b, s)], "b-", lw=0.8)
    elif final is not None and x:
        ax.errorbar([x[-1]], [final[0]], yerr=[final[1]], fmt="ro", ecolor="b", ms=4, capsize=4,
                    label="final estimate ± σ (summary)")
    if true_b is not None:
        ax.axhline(true_b, color="k", ls="--", lw=1.0, label="true value")
    ax.set_title("Fig. %d. Target transponder bias (b_aircraft), %s" % (num, ident), fontsize=10)
    ax.set_xlabel("number of measures (plots of the aircraft)")
    ax.set_ylabel("b (m)")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8, loc="best")


if __name__ == "__main__":
    sys.exit(main())
