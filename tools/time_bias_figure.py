#!/usr/bin/python3
"""Figure of the time-stamp bias (docs/results/time-bias.md) from the Monte Carlo's output.

  build/tests/integration/time_bias_montecarlo_tests | tee time_bias_mc.txt
  /usr/bin/python3 tools/time_bias_figure.py time_bias_mc.txt docs/figures/time_bias.png

Left: mean error of each of the twelve radar terms in units of its
Cramér–Rao bound, with the time-stamp biases in the data, for the 3-term
model (time_bias off) and the 4-term one (on); the band is ±2 standard
errors of a mean over the runs. Right: RMSE / CRLB of every term with it on,
the relative time biases included.
"""
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ROW = re.compile(r"^(R\d) (\S+)\s+RMSE (\S+)(?: s)?\s+CRLB (\S+)(?: s)?\s+ratio (\S+)\s+bias (\S+) sigma(?: \| off (\S+) sigma \(RMSE/CRLB off (\S+)\))?")
RUNS = re.compile(r"time_bias on, (\d+) runs")


def main():
    src, dst = sys.argv[1], sys.argv[2]
    runs, terms = None, []
    for line in open(src):
        m = RUNS.search(line)
        if m:
            runs = int(m.group(1))
        m = ROW.match(line.strip())
        if m:
            terms.append(m.groups())
    if not terms or runs is None:
        sys.exit("no Monte Carlo rows in " + src)
    short = {"range_bias": "ΔR", "range_gain": "K", "azimuth_bias": "Δθ", "rel_time_bias": "Δt rel"}
    labels = ["%s %s" % (t[0], short.get(t[1], t[1])) for t in terms]
    three = [i for i, t in enumerate(terms) if t[6] is not None]
    fig, (a, b) = plt.subplots(1, 2, figsize=(12, 4.2))
    x = range(len(three))
    a.bar([i - 0.2 for i in x], [float(terms[i][6]) for i in three], 0.4, label="time_bias off (3 terms)", color="tab:red")
    a.bar([i + 0.2 for i in x], [float(terms[i][5]) for i in three], 0.4, label="time_bias on (4 terms)", color="tab:blue")
    se = 2.0 / runs ** 0.5
    a.axhspan(-se, se, color="0.85", zorder=0, label="±2 standard errors (%d runs)" % runs)
    a.set_xticks(list(x))
    a.set_xticklabels([labels[i] for i in three], rotation=60, fontsize=8)
    a.set_ylabel("mean error / CRLB σ")
    a.set_title("Time stamps +40, −25, 0, +10 ms: bias left in the other terms")
    a.legend(fontsize=8)
    b.bar(range(len(terms)), [float(t[4]) for t in terms], color="tab:blue")
    b.axhline(1.0, color="k", lw=0.8)
    b.axhline(1.25, color="tab:red", lw=0.8, ls="--", label="test limit 1.25")
    b.set_xticks(range(len(terms)))
    b.set_xticklabels(labels, rotation=60, fontsize=8)
    b.set_ylabel("RMSE / CRLB")
    b.set_title("time_bias on: every term at its bound")
    b.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(dst, dpi=110)


if __name__ == "__main__":
    main()
