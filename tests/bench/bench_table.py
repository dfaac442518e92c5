#!/usr/bin/env python3
"""Turns `gaitcast-bench --benchmark_format=json` output into the markdown table of docs/estimator.md.

Usage: gaitcast-bench --benchmark_format=json > bench.json; tests/bench/bench_table.py bench.json
"""
import json
import re
import sys


def main(path):
    with open(path) as f:
        data = json.load(f)
    rows = {}
    for b in data["benchmarks"]:
        m = re.match(r"BM_Step/(\w+)/m:(\d+)/N:(\d+)", b["name"])
        if not m:
            continue
        form, modes, window = m.group(1), int(m.group(2)), int(m.group(3))
        rows[(modes, window, form)] = b
    ctx = data.get("context", {})
    print(f"Measured {ctx.get('date', '?')} on {ctx.get('num_cpus', '?')} CPUs "
          f"({ctx.get('mhz_per_cpu', '?')} MHz); per-step time of estimate + predict (3 horizons + events), µs.\n")
    print("| m | N | condensed vars | condensed p50 | p99 | max | evals | full vars | full p50 | p99 | max | evals |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for modes in sorted({k[0] for k in rows}):
        for window in sorted({k[1] for k in rows if k[0] == modes}):
            cells = [str(modes), str(window)]
            for form in ("condensed", "full"):
                b = rows.get((modes, window, form))
                if b is None:
                    cells += ["–"] * 5
                    continue
                cells += [f"{b['vars']:.0f}", f"{b['p50_us']:.0f}", f"{b['p99_us']:.0f}", f"{b['max_us']:.0f}",
                          f"{b['evals']:.1f}"]
            print("| " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "/dev/stdin")
