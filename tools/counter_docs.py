#!/usr/bin/python3
"""Writes the counter tables of docs/reference/metrics.md and
docs/reference/dds.md from the one list of each counter
(include/ssrbias/core/counters.hpp, include/ssrbias/ops/service_counters.hpp),
between the <!-- counters:NAME begin/end --> markers.

    tools/counter_docs.py          rewrite the docs
    tools/counter_docs.py --check  exit 1 if they are not up to date
"""
import os
import re
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def entries(header, macro):
    """The X(...) rows of `macro` in `header`, each a list of its arguments
    (an identifier, or the text of adjacent string literals joined)."""
    text = open(os.path.join(ROOT, header)).read()
    body = text[text.index("#define " + macro) + len("#define " + macro):]
    body = body[:body.index("// clang-format on")]
    tokens = re.findall(r'"(?:[^"\\]|\\.)*"|\w+|[(),]', body)
    rows, args, depth, cur = [], [], 0, None
    for tok in tokens:
        if tok == "(":
            depth += 1
            if depth == 1:
                args, cur = [], ""
        elif tok == ")":
            depth -= 1
            if depth == 0:
                rows.append(args + [cur])
        elif depth == 1 and tok == ",":
            args.append(cur)
            cur = ""
        elif depth == 1:
            cur += tok[1:-1] if tok.startswith('"') else tok
    return rows


def tables():
    pipeline = entries("include/ssrbias/core/counters.hpp", "SSRBIAS_PIPELINE_COUNTERS(X)")
    service = entries("include/ssrbias/ops/service_counters.hpp", "SSRBIAS_SERVICE_COUNTERS(X)")
    out = {}
    out["metrics-pipeline"] = ["| metric | unit | summary key | meaning |", "|---|---|---|---|"] + [
        "| `%s` | %s | `%s` | %s |" % (metric, unit, key, help) for _, key, metric, unit, help in pipeline]
    out["metrics-service"] = ["| metric | unit | meaning |", "|---|---|---|"] + [
        "| `%s` | %s | %s |" % (metric, unit, help) for _, metric, unit, help in service]
    out["dds"] = ["| `ServiceStatus` field | table | unit | meaning |", "|---|---|---|---|"] + [
        "| `%s` | pipeline | %s | %s |" % (name, unit, help) for name, _, _, unit, help in pipeline] + [
        "| `%s` | service | %s | %s |" % (name, unit, help) for name, _, unit, help in service]
    return out


def main():
    check = "--check" in sys.argv
    t = tables()
    stale = []
    for doc, names in (("docs/reference/metrics.md", ["metrics-pipeline", "metrics-service"]),
                       ("docs/reference/dds.md", ["dds"])):
        path = os.path.join(ROOT, doc)
        text = open(path).read()
        new = text
        for n in names:
            begin, end = "<!-- counters:%s begin -->\n" % n, "<!-- counters:%s end -->" % n
            a, b = new.index(begin) + len(begin), new.index(end)
            new = new[:a] + "\n".join(t[n]) + "\n" + new[b:]
        if new != text:
            stale.append(doc)
            if not check:
                open(path, "w").write(new)
    if check and stale:
        print("not up to date (run tools/counter_docs.py):", ", ".join(stale))
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
