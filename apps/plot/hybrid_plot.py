#!/usr/bin/env python3
"""HyEQ-style plots of hybrid arcs written by `hybridsim run --out` (CSV with
header t,j,<components>; a jump is two rows with the same t).

Conventions (HyEQ Toolbox): flows are solid lines, jumps dashed lines with a
marker at both ends. Kinds:
  t       components against t
  j       components against j
  3d      the hybrid-time view (t, j, x) of one component
  phase   one component against another
  logdist log10 of a column or of |x|_A = sqrt(sigma^2 + v^2 + dz(phi)^2)
Usage: hybrid_plot.py --kind t --out fig.png [--format png] [--components a,b] [--Fs 1] [--title T] FILE.csv [...]
"""
import argparse
import csv
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_arc(path):
    with open(path, newline="") as f:  # csv splits LF and CRLF lines itself
        rows = list(csv.reader(f))
    header = rows[0]
    if header[:2] != ["t", "j"]:
        sys.exit(f"{path}: header must start with t,j (got {','.join(header[:2])})")
    data = [[float(v) for v in r] for r in rows[1:] if r]
    return header, data


def pieces(data):
    """Split samples into flow pieces (same j) and jumps (pairs with j+1)."""
    flows, jumps, cur = [], [], [data[0]]
    for a, b in zip(data, data[1:]):
        if b[1] != a[1]:
            flows.append(cur)
            jumps.append((a, b))
            cur = [b]
        else:
            cur.append(b)
    flows.append(cur)
    return flows, jumps


def dist_a(row, idx, fs):
    s, p, v = row[idx["sigma"]], row[idx["phi"]], row[idx["v"]]
    dz = max(0.0, abs(p) - fs)
    return math.sqrt(s * s + v * v + dz * dz)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("files", nargs="+")
    ap.add_argument("--kind", default="t", choices=["t", "j", "3d", "phase", "logdist"])
    ap.add_argument("--components", default="")
    ap.add_argument("--out", required=True)
    ap.add_argument("--Fs", type=float, default=1.0)
    ap.add_argument("--title", default="")
    # hybridsim draws into a temporary and renames it: the format is said
    # here, not read from the temporary's name.
    ap.add_argument("--format", default=None)
    a = ap.parse_args()
    arcs = [read_arc(f) for f in a.files]
    header = arcs[0][0]
    comps = [c for c in a.components.split(",") if c] or header[2:]
    for c in comps:
        if c not in header:
            sys.exit(f"unknown component '{c}' (have {', '.join(header[2:])})")
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    if a.kind == "3d":
        fig = plt.figure(figsize=(7, 5))
        ax = fig.add_subplot(projection="3d")
        c = header.index(comps[0])
        for k, (_, data) in enumerate(arcs):
            col = colors[k % len(colors)]
            flows, jumps = pieces(data)
            for fl in flows:
                ax.plot([r[0] for r in fl], [r[1] for r in fl], [r[c] for r in fl], color=col)
            for p, q in jumps:
                ax.plot([p[0], q[0]], [p[1], q[1]], [p[c], q[c]], "--", color=col, marker="o", ms=3)
        ax.set_xlabel("t")
        ax.set_ylabel("j")
        ax.set_zlabel(comps[0])
    elif a.kind == "phase":
        fig, ax = plt.subplots(figsize=(6, 5))
        cx, cy = header.index(comps[0]), header.index(comps[1])
        for k, (_, data) in enumerate(arcs):
            col = colors[k % len(colors)]
            flows, jumps = pieces(data)
            for fl in flows:
                ax.plot([r[cx] for r in fl], [r[cy] for r in fl], color=col)
            for p, q in jumps:
                ax.plot([p[cx], q[cx]], [p[cy], q[cy]], "--", color=col, marker="o", ms=3)
        ax.set_xlabel(comps[0])
        ax.set_ylabel(comps[1])
    else:
        n = 1 if a.kind == "logdist" else len(comps)
        fig, axes = plt.subplots(n, 1, figsize=(7, 2.2 * n + 0.6), sharex=True, squeeze=False)
        for k, (_, data) in enumerate(arcs):
            col = colors[k % len(colors)]
            flows, jumps = pieces(data)
            idx = {name: i for i, name in enumerate(header)}
            for r, name in enumerate(comps[:n]):
                ax = axes[r][0]
                xcol = 0 if a.kind in ("t", "logdist") else 1
                if a.kind == "logdist":
                    f = (lambda row: dist_a(row, idx, a.Fs)) if name not in idx or name == header[2] else None
                    if {"sigma", "phi", "v"} <= set(idx):
                        f = lambda row: dist_a(row, idx, a.Fs)  # noqa: E731
                    else:
                        f = lambda row, c=idx[name]: abs(row[c])  # noqa: E731
                    y = lambda row: math.log10(max(f(row), 1e-300))  # noqa: E731
                    ax.set_ylabel("log10 |x|_A" if {"sigma", "phi", "v"} <= set(idx) else f"log10 |{name}|")
                else:
                    y = lambda row, c=idx[name]: row[c]  # noqa: E731
                    ax.set_ylabel(name)
                for fl in flows:
                    ax.plot([row[xcol] for row in fl], [y(row) for row in fl], color=col, lw=1)
                for p, q in jumps:
                    ax.plot([p[xcol], q[xcol]], [y(p), y(q)], "--", color=col, marker="o", ms=2, lw=0.8)
        axes[-1][0].set_xlabel("t" if a.kind in ("t", "logdist") else "j")
    if a.title:
        fig.suptitle(a.title)
    fig.tight_layout()
    fig.savefig(a.out, format=a.format)
    print(a.out)


if __name__ == "__main__":
    main()
