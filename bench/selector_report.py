#!/usr/bin/env python3
"""selector_report.py DATA_DIR OUT.md OUT.svg: the selector scaling study's section.

Reads the `gapps synth --json` reports that bench/selector.bench.sh left in
DATA_DIR (sel_<n>_generic.json, sel_<n>_ice40.json, sel_<n>_fmax.json,
ex_<name>_generic.json, ex_<name>_ice40.json, exsel_<name>_*.json, and
ex_<name>.widths), writes the Markdown section and the SVG plot of depth
against n. Nothing here measures: every figure comes from those reports.
"""
import glob
import json
import math
import os
import re
import sys


def load(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError):
        return None


def clog2(x):
    return max(0, math.ceil(math.log2(x))) if x > 1 else 0


def sel(rep, name):
    return rep["selectors"][name] if rep and name in rep["selectors"] else None


def generic(rep, name):
    s = sel(rep, name)
    return s["generic"] if s and "generic" in s else None


def ice_core(rep, name):
    s = sel(rep, name)
    return s["ice40"]["core"] if s and "ice40" in s else None


def fmt(v):
    return "-" if v is None else str(v)


def selector_section(data):
    ns = sorted({int(m.group(1)) for p in glob.glob(os.path.join(data, "sel_*_generic.json"))
                 if (m := re.search(r"sel_(\d+)_generic\.json$", p))})
    rows, series = [], {k: [] for k in ("gl", "gg", "il", "ig")}
    misses = {"gdepth": [], "gcells": [], "ldepth": [], "lcells": []}
    tools = None
    for n in ns:
        g = load(os.path.join(data, f"sel_{n}_generic.json"))
        i = load(os.path.join(data, f"sel_{n}_ice40.json"))
        tools = tools or (g and g.get("tools"))
        gl, gg = generic(g, "linear"), generic(g, "log")
        il, ig = ice_core(i, "linear"), ice_core(i, "log")
        bound = clog2(2 * n)
        lutgoal = clog2(n) + 1
        row = [n,
               gl and gl["cells"]["total"], gl and gl["depth"],
               gg and gg["cells"]["total"], gg and gg["depth"], bound,
               il and il["lut4"], il and il["lutDepth"],
               ig and ig["lut4"], ig and ig["lutDepth"], lutgoal]
        rows.append(row)
        for key, d, field in (("gl", gl, "depth"), ("gg", gg, "depth"), ("il", il, "lutDepth"), ("ig", ig, "lutDepth")):
            if d:
                series[key].append((n, d[field]))
        if gg and gg["depth"] > bound + 1:
            misses["gdepth"].append(f"n={n}: {gg['depth']} > {bound + 1}")
        if gg and gl and gg["cells"]["total"] > gl["cells"]["total"]:
            misses["gcells"].append(f"n={n}: {gg['cells']['total']} > {gl['cells']['total']}")
        if ig and ig["lutDepth"] > lutgoal:
            misses["ldepth"].append(f"n={n}: {ig['lutDepth']} > {lutgoal}")
        if ig and il and ig["lut4"] > il["lut4"]:
            misses["lcells"].append(f"n={n}: {ig['lut4']} > {il['lut4']}")

    out = ["## Selector scaling: the selector alone", ""]
    out.append("Programs from `bench/gen_selector.py N 16`: pair i is `(if c<i> (do f0 d<i>))`, a bool condition "
               "and a 16-bit action input, so the emitted core is the first-true-pair selector and nothing else. "
               "Both selectors come from `gapps emit` (not the hand-written `hdl/` modules). Generic: `gapps synth "
               "--target generic` (yosys `synth -flatten`; cells from `stat`, depth from `ltp -noff`). iCE40: "
               "`gapps synth --target ice40 --no-pnr` (`synth_ice40`; SB_LUT4 count, LUT depth = SB_LUT4 cells on "
               "the longest path). The bound is ceil(log2(2n)); the goal is the log selector at bound + 1 generic "
               "levels and ceil(log2 n) + 1 LUT levels, with no more cells than the chain.")
    out.append("")
    out.append("| n | linear cells | linear depth | log cells | log depth | bound | linear LUT4 | linear LUT depth "
               "| log LUT4 | log LUT depth | LUT goal |")
    out.append("|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    for r in rows:
        out.append("| " + " | ".join(fmt(v) for v in r) + " |")
    out.append("")
    out.append("![depth against n](selector_depth.svg)")
    out.append("")
    out.append("Where the goal stands, at every n measured:")
    out.append("")
    labels = {
        "gdepth": "generic depth of the log selector within bound + 1",
        "gcells": "generic cells of the log selector no more than the chain's",
        "ldepth": "LUT depth of the log selector within ceil(log2 n) + 1",
        "lcells": "SB_LUT4 count of the log selector no more than the chain's",
    }
    for k, label in labels.items():
        if misses[k]:
            out.append(f"- {label}: **no** ({'; '.join(misses[k])})")
        else:
            out.append(f"- {label}: yes")
    fm = []
    for p in sorted(glob.glob(os.path.join(data, "sel_*_fmax.json")),
                    key=lambda p: int(re.search(r"sel_(\d+)_fmax", p).group(1))):
        n = int(re.search(r"sel_(\d+)_fmax", p).group(1))
        f = load(p)
        if not f:
            continue
        vals = []
        for s in ("linear", "log"):
            m = sel(f, s)["ice40"].get("module") if sel(f, s) else None
            vals.append(m)
        if all(vals):
            fm.append((n, vals, f["pnr"]))
    if fm:
        out.append("")
        pnr = fm[0][2]
        out.append(f"Fmax of the whole synchronous module (`gapps synth --target ice40`: nextpnr-ice40 "
                   f"--{pnr['device']} --package {pnr['package']}, inputs in a scan-chain wrapper so that every "
                   f"path is register to register; median of seeds {', '.join(map(str, pnr['seeds']))}):")
        out.append("")
        out.append("| n | linear Fmax (MHz) | log Fmax (MHz) | log/linear | seeds linear | seeds log |")
        out.append("|---:|---:|---:|---:|---|---|")
        for n, (a, b), _ in fm:
            sa = ", ".join(f"{x['fmaxMHz']:.1f}" for x in a["seeds"])
            sb = ", ".join(f"{x['fmaxMHz']:.1f}" for x in b["seeds"])
            out.append(f"| {n} | {a['fmaxMHz']:.1f} | {b['fmaxMHz']:.1f} | {b['fmaxMHz'] / a['fmaxMHz']:.2f} "
                       f"| {sa} | {sb} |")
    return out, series, ns, tools


def examples_section(data):
    names = sorted(os.path.basename(p)[3:-13] for p in glob.glob(os.path.join(data, "ex_*_generic.json")))
    if not names:
        return []
    out = ["", "## Whole cores: each example next to its selector alone", ""]
    out.append("Each `rules/` example's emitted core (`gapps synth`, both targets) beside the selector alone for the "
               "same number of pairs and the same action bits (`gen_selector.py` with the example's field widths: "
               "every action an input, the worst case for the selector). The difference is what the rest of the "
               "core costs: comparators and arithmetic in the conditions and actions, merger units, prio guards. "
               "\"From\" is where the longest path of the log core starts (the input bit `ltp` names).")
    out.append("")
    out.append("| example | pairs | action bits | core cells lin / log | core depth lin / log | selector cells lin / log "
               "| selector depth lin / log | depth beyond the selector (log) | core LUT4 lin / log | core LUT depth lin / log "
               "| selector LUT depth lin / log | from |")
    out.append("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|")
    for name in names:
        eg = load(os.path.join(data, f"ex_{name}_generic.json"))
        ei = load(os.path.join(data, f"ex_{name}_ice40.json"))
        sg = load(os.path.join(data, f"exsel_{name}_generic.json"))
        si = load(os.path.join(data, f"exsel_{name}_ice40.json"))
        try:
            with open(os.path.join(data, f"ex_{name}.widths")) as f:
                bits = sum(int(w) for w in f.read().split())
        except OSError:
            bits = None
        def pair(rep, get):
            a, b = get(rep, "linear"), get(rep, "log")
            return a, b
        cg = pair(eg, generic)
        ci = pair(ei, ice_core)
        xg = pair(sg, generic)
        xi = pair(si, ice_core)
        def two(p, key):
            a, b = p
            ga = a if a is None else (a["cells"]["total"] if key == "cells" else a[key])
            gb = b if b is None else (b["cells"]["total"] if key == "cells" else b[key])
            return f"{fmt(ga)} / {fmt(gb)}"
        beyond = cg[1]["depth"] - xg[1]["depth"] if cg[1] and xg[1] else None
        start = cg[1]["longestPath"]["from"] if cg[1] else None
        out.append(f"| {name} | {eg['pairs'] if eg else '-'} | {fmt(bits)} | {two(cg, 'cells')} | {two(cg, 'depth')} "
                   f"| {two(xg, 'cells')} | {two(xg, 'depth')} | {fmt(beyond)} | {two(ci, 'lut4')} "
                   f"| {two(ci, 'lutDepth')} | {two(xi, 'lutDepth')} | `{fmt(start)}` |")
    return out


def svg_plot(series, ns, path):
    """Depth against n, both axes log2, written as plain SVG."""
    W, H, L, R, T, B = 760, 460, 70, 240, 30, 55
    xmin, xmax = 1, max(ns) if ns else 1024
    ymax = max([d for s in series.values() for _, d in s] + [2])
    x0, x1 = math.log2(xmin), math.log2(xmax)
    y0, y1 = 0, math.ceil(math.log2(ymax)) + 0.2

    def X(n):
        return L + (math.log2(n) - x0) / (x1 - x0) * (W - L - R)

    def Y(d):
        return H - B - (math.log2(max(d, 1)) - y0) / (y1 - y0) * (H - T - B)

    e = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{H}" viewBox="0 0 {W} {H}" '
         f'font-family="sans-serif" font-size="12">',
         '<rect width="100%" height="100%" fill="white"/>',
         f'<text x="{L}" y="18" font-size="14">Selector depth against n pairs (16-bit actions), log-log</text>']
    for k in range(int(x0), int(math.ceil(x1)) + 1):
        x = X(2 ** k)
        e.append(f'<line x1="{x:.1f}" y1="{T}" x2="{x:.1f}" y2="{H - B}" stroke="#ddd"/>')
        e.append(f'<text x="{x:.1f}" y="{H - B + 16}" text-anchor="middle">{2 ** k}</text>')
    for k in range(0, int(math.floor(y1)) + 1):
        y = Y(2 ** k)
        e.append(f'<line x1="{L}" y1="{y:.1f}" x2="{W - R}" y2="{y:.1f}" stroke="#ddd"/>')
        e.append(f'<text x="{L - 6}" y="{y + 4:.1f}" text-anchor="end">{2 ** k}</text>')
    e.append(f'<text x="{(L + W - R) / 2}" y="{H - 12}" text-anchor="middle">n (pairs)</text>')
    e.append(f'<text x="16" y="{(T + H - B) / 2}" text-anchor="middle" '
             f'transform="rotate(-90 16 {(T + H - B) / 2})">depth (cells / LUTs on the longest path)</text>')
    e.append(f'<rect x="{L}" y="{T}" width="{W - L - R}" height="{H - T - B}" fill="none" stroke="black"/>')
    # For integer n, ceil(log2(2n)) = ceil(log2 n) + 1: the generic bound is also
    # the LUT goal. It is a staircase that steps up just after each power of two.
    stairs = []
    for k in range(0, int(math.ceil(x1)) + 1):
        lo, hi = (2 ** (k - 1) + 1 if k > 0 else 1), 2 ** k
        if lo <= hi and lo <= xmax:
            stairs += [(lo, k + 1), (min(hi, xmax), k + 1)]
    bounds = [("ceil(log2(2n)) = ceil(log2 n)+1", "#000", "6,3", stairs),
              ("ceil(log2(2n)) + 1", "#888", "2,3", [(n, v + 1) for n, v in stairs])]
    legend = []
    styles = [("generic, linear", "gl", "#d62728", ""), ("generic, log", "gg", "#1f77b4", ""),
              ("iCE40 LUTs, linear", "il", "#ff7f0e", "8,4"), ("iCE40 LUTs, log", "ig", "#2ca02c", "8,4")]
    for label, color, dash, pts in bounds:
        # horizontal runs joined by vertical steps
        d = []
        for i, (n, v) in enumerate(pts):
            if i > 0 and v != pts[i - 1][1]:
                d.append(f"L{X(n):.1f},{Y(pts[i - 1][1]):.1f}")
            d.append(("M" if i == 0 else "L") + f"{X(n):.1f},{Y(v):.1f}")
        e.append(f'<path d="{" ".join(d)}" fill="none" stroke="{color}" stroke-width="1.5" '
                 f'stroke-dasharray="{dash}"/>')
        legend.append((label, color, dash, False))
    for label, key, color, dash in styles:
        pts = series.get(key, [])
        if not pts:
            continue
        d = " ".join(("M" if i == 0 else "L") + f"{X(n):.1f},{Y(v):.1f}" for i, (n, v) in enumerate(pts))
        e.append(f'<path d="{d}" fill="none" stroke="{color}" stroke-width="2" stroke-dasharray="{dash}"/>')
        for n, v in pts:
            e.append(f'<circle cx="{X(n):.1f}" cy="{Y(v):.1f}" r="3" fill="{color}"/>')
        legend.append((label, color, dash, True))
    for i, (label, color, dash, dot) in enumerate(legend):
        y = T + 16 + 20 * i
        x = W - R + 14
        e.append(f'<line x1="{x}" y1="{y}" x2="{x + 28}" y2="{y}" stroke="{color}" stroke-width="2" '
                 f'stroke-dasharray="{dash}"/>')
        if dot:
            e.append(f'<circle cx="{x + 14}" cy="{y}" r="3" fill="{color}"/>')
        e.append(f'<text x="{x + 34}" y="{y + 4}">{label}</text>')
    e.append("</svg>")
    with open(path + ".tmp", "w") as f:
        f.write("\n".join(e) + "\n")
    os.replace(path + ".tmp", path)


def main():
    if len(sys.argv) != 4:
        sys.exit("usage: selector_report.py DATA_DIR OUT.md OUT.svg")
    data, md, svg = sys.argv[1:]
    out, series, ns, _ = selector_section(data)
    out += examples_section(data)
    tools = {}
    for p in sorted(glob.glob(os.path.join(data, "*.json"))):
        tools.update((load(p) or {}).get("tools", {}))
    if tools:
        out += ["", "Tools: " + "; ".join(tools[k] for k in sorted(tools)) + "."]
    with open(md + ".tmp", "w") as f:
        f.write("\n".join(out) + "\n")
    os.replace(md + ".tmp", md)
    svg_plot(series, ns, svg)


if __name__ == "__main__":
    main()
