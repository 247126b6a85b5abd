#!/usr/bin/env python3
"""Table of each bias: true, estimated, ±σ, error in σ (summary JSON vs truth JSON).

    compare_truth.py --summary S.json --truth truth.json [--markdown]
Exit 0; prints the table on stdout. Standard library only.
"""
import argparse
import json
import math
import sys

TERMS = [("range_bias_m", "ΔR [m]", 1.0, "{:.2f}"),
         ("range_gain", "K [1e-6]", 1e6, "{:.1f}"),
         ("azimuth_bias_deg", "Δθ [mdeg]", 1e3, "{:.2f}")]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--summary", required=True)
    ap.add_argument("--truth", required=True)
    ap.add_argument("--markdown", action="store_true", help="markdown table")
    a = ap.parse_args()
    try:
        with open(a.summary) as f:
            est = json.load(f)
        with open(a.truth) as f:
            tru = json.load(f)
    except (OSError, ValueError) as e:
        print(f"compare_truth.py: {e}", file=sys.stderr)
        return 2
    rows = []
    for rid, t in tru["radars"].items():
        e = est["radars"].get(rid)
        for key, label, scale, fmt in TERMS:
            if e is None:
                rows.append([rid, label, fmt.format(t[key] * scale), "-", "-", "-"])
                continue
            s = e["sigma_" + key]
            err = e[key] - t[key]
            rows.append([rid, label, fmt.format(t[key] * scale), fmt.format(e[key] * scale),
                         fmt.format(s * scale), "{:+.2f}".format(err / s) if s > 0 else "-"])
    for aid, t in tru.get("transponders", {}).items():
        if abs(t["bias_m"]) < 1e-9:
            continue  # list the aircraft with a delay (the paper's Fig. 12)
        e = est.get("transponders", {}).get(aid)
        if e is None:
            continue
        s = e["sigma_m"]
        rows.append([aid, "b [m]", "{:.2f}".format(t["bias_m"]), "{:.2f}".format(e["bias_m"]),
                     "{:.2f}".format(s), "{:+.2f}".format((e["bias_m"] - t["bias_m"]) / s) if s > 0 else "-"])
    head = ["radar/aircraft", "bias", "true", "estimated", "±σ", "error/σ"]
    if a.markdown:
        print("| " + " | ".join(head) + " |")
        print("|" + "|".join("---" for _ in head) + "|")
        for r in rows:
            print("| " + " | ".join(r) + " |")
    else:
        w = [max(len(h), *(len(r[i]) for r in rows)) for i, h in enumerate(head)]
        print("  ".join(h.ljust(w[i]) for i, h in enumerate(head)))
        for r in rows:
            print("  ".join(c.rjust(w[i]) if i > 1 else c.ljust(w[i]) for i, c in enumerate(r)))
    c = est.get("counts", {})
    print(f"\n{c.get('plots', 0)} plots, {c.get('pairs', 0)} pairs, {c.get('blocks', 0)} blocks, "
          f"{c.get('rejected', 0)} rejected")
    return 0


if __name__ == "__main__":
    sys.exit(main())
