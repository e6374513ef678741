#!/usr/bin/env python3
"""selector_report.py DATA_DIR OUT.md OUT.svg: the selector scaling study's section.

Reads the `gapps synth --json` reports that bench/selector.bench.sh left in
DATA_DIR (sel_<n>_generic.json, sel_<n>_ice40.json, sel_<n>_fmax.json,
ex_<name>_generic.json, ex_<name>_ice40.json, exsel_<name>_*.json, and
ex_<name>.widths), and for the attribution of the whole cores its yosys
netlists and figures (ex_<name>.v, ex_<name>_front_net.json and _front_ltp.txt,
ex_<name>_nodes_net.json, ex_<name>_<selector>_share<0|1>_{ltp.txt,stat.json});
writes the Markdown section and the SVG plot of depth against n. Nothing here
synthesizes: every figure comes from those files (levels on a netlist are
counted here, as `ltp -noff` counts them: cells on the longest path).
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
               "Both selectors come from `gapps emit` (not the hand-written `hdl/` modules); `log` is, from 4 pairs "
               "on, a tree of first-valid nodes over the n pairs and the defaults as its last leaf, each node giving "
               "its right subtree the largest power of two below its leaf count (ceil(log2(n + 1)) levels), and the "
               "chain up to 3 pairs, where the chain is within the bound (n <= ceil(log2(2n))) and maps to fewer "
               "LUTs. Generic: `gapps synth "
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
    out += lut_exceptions(rows)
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


def lut_exceptions(rows):
    """Why the log selector has more SB_LUT4 than the chain at the n where it does."""
    out = []
    for n, lc, ld, gc, gd, bound, ll, lld, gl, gld, lutgoal in rows:
        if None in (ld, gd, ll, gl) or gl <= ll:
            continue
        pct = 100.0 * (gl - ll) / ll
        t = f"  - n={n}: the tree maps to {gl} SB_LUT4, the chain to {ll} (+{gl - ll}, {pct:.1f}%). "
        if ld <= bound + 1:
            t += (f"The chain would meet the depth goal here ({ld} <= {bound + 1}) but is {ld - gd} generic "
                  f"level{'s' if ld - gd != 1 else ''} deeper than the tree ({ld} against {gd}), at "
                  f"{'a better' if lld < gld else 'the same' if lld == gld else 'a worse'} LUT depth ({lld} "
                  f"against {gld}); gapps keeps the tree (\"Small cores\" below compares the two on the examples "
                  f"of 4 and 5 pairs).")
        else:
            t += f"The chain is {ld} levels deep, beyond the goal ({bound + 1}), so it cannot replace the tree here."
        out.append(t)
    if out:
        equal = all(r[1] == r[3] for r in rows if None not in (r[1], r[3]))
        out = ["", "The exceptions to \"no more cells than the chain\" are on iCE40" + (
               " only (generic cells are equal at every n)" if equal else "") + ". The LUT mapping is abc's "
               "(`synth_ice40`): the tree's first-valid ORs, the selects its muxes share, are logic the chain does "
               "not have, and at these n the chain's 2:1 muxes pack into LUT4s a little better:"] + out
    return out


# ---- where the rest of a core comes from: netlists ------------------------------------

# Operation classes of the DAG nodes, by the op `gapps emit` writes in each wire's comment.
OP_CLASS = {"=": "comparisons", "/=": "comparisons", "<": "comparisons", "<=": "comparisons",
            "+": "arithmetic", "-": "arithmetic", "*": "arithmetic", "abs": "arithmetic",
            "min": "min/max", "max": "min/max",
            "and": "and/or/not", "or": "and/or/not", "not": "and/or/not", "xor": "and/or/not",
            "if": "if", "bitand": "bit ops", "bitor": "bit ops", "bitxor": "bit ops", "bitnot": "bit ops",
            "shl": "bit ops", "shr": "bit ops"}
CLASSES = ["comparisons", "arithmetic", "min/max", "and/or/not", "if", "bit ops"]


class Netlist:
    """One module of a yosys write_json netlist: cells, their levels (cells on the longest
    path from an input, as ltp -noff counts), and input cones."""

    def __init__(self, path, top):
        m = json.load(open(path))["modules"][top]
        self.ports, self.cells = m["ports"], m["cells"]
        self.driver, self.inputs = {}, {}
        for name, c in self.cells.items():
            ins = []
            for port, d in c["port_directions"].items():
                bits = [b for b in c["connections"][port] if isinstance(b, int)]
                if d == "output":
                    for b in bits:
                        self.driver[b] = name
                else:
                    ins += bits
            self.inputs[name] = ins
        self.level = {}
        for name in self.cells:  # iterative depth-first: a deep netlist needs no recursion limit
            stack = [name]
            while stack:
                c = stack[-1]
                if c in self.level:
                    stack.pop()
                    continue
                todo = [self.driver[b] for b in self.inputs[c] if b in self.driver and self.driver[b] not in self.level]
                if todo:
                    stack += todo
                    continue
                self.level[c] = 1 + max([self.level[self.driver[b]] for b in self.inputs[c] if b in self.driver] + [0])
                stack.pop()

    def arrival(self, bits):
        return max([self.level[self.driver[b]] for b in bits if isinstance(b, int) and b in self.driver] + [0])

    def depth(self):
        return max(self.level.values(), default=0)

    def cone(self, bits):
        seen, stack = set(), [self.driver[b] for b in bits if isinstance(b, int) and b in self.driver]
        while stack:
            c = stack.pop()
            if c in seen:
                continue
            seen.add(c)
            stack += [self.driver[b] for b in self.inputs[c] if b in self.driver]
        return seen


def pair_ports(net, conds):
    """Output ports p<k>_<goal>_cond / p<k>_<goal>_<field> of a front netlist (`conds`: the
    condition wires' names): {k: {"cond": bits, "act": bits}}."""
    pairs = {}
    for name, p in net.ports.items():
        m = re.fullmatch(r"p(\d+)_(.+)", name)
        if m and p["direction"] == "output":
            e = pairs.setdefault(int(m.group(1)), {"cond": [], "act": []})
            e["cond" if name in conds else "act"] += p["bits"]
    return pairs


def cond_wires(text):
    """The pair condition wires of an emitted core: each the first wire after its
    `// pair k:` comment (a field wire's name can end in _cond too)."""
    return set(re.findall(r"^\s*// pair \d+:.*\n\s*wire (p\d+_\w+) =", text, re.M))


def verilog_wires(text, conds):
    """From the emitted core: the op of each expression wire t<N> (its comment), the
    expression wire each pair wire reads (None for a literal), and the literal pair fields."""
    op, alias, literal = {}, {}, 0
    for m in re.finditer(r"^\s*wire\b[^=;]*?\b(t\d+(?:_\w+)?|p\d+_\w+)\s*=\s*([^;]*);(?:\s*//\s*\((\S+))?",
                         text, re.M):
        name, rhs, o = m.groups()
        if name.startswith("t"):
            if o:
                op[name] = o
        else:
            t = re.search(r"\b(t\d+(?:_\w+)?)\b", rhs)
            alias[name] = t.group(1) if t else None
            if not t and name not in conds and re.fullmatch(r"\(?-?\d+'[bd]\d+\)?", rhs.strip()):
                literal += 1
    return op, alias, literal


def chain_depth(arr):
    """Unit-delay depth of the chain over per-pair arrival times (cond, data), no
    optimization: sel_chain_k = c_k ? d_k : sel_chain_(k+1); sel_any an OR tree."""
    cur = 0
    for c, d in reversed(arr):
        cur = max(c, d, cur) + 1
    return max(cur, max(c for c, _ in arr) + clog2(len(arr)))


def tree_depth(arr):
    """The same for the generated tree (verilog.cpp): first-valid nodes (v, d) =
    (v1 | v2, v1 ? d1 : d2) over the pairs and the defaults as a last leaf that is
    always valid, each node's right subtree the largest power of two below its leaf
    count; sel_any is the OR of the pairs along the same tree."""
    n = len(arr)
    if n <= 3:  # gapps emits the chain there
        return chain_depth(arr)
    NONE = -1  # the defaults: a constant, no level

    def build(a, b):  # (v, d) of leaves a..b, leaf n the defaults (v: NONE there)
        if a == b:
            return (NONE, NONE) if a == n else arr[a]
        m, right = b - a + 1, 1
        while right * 2 < m:
            right *= 2
        (v1, d1), (v2, d2) = build(a, b - right), build(b - right + 1, b)
        v = max(v1, v2) + 1 if v2 != NONE else v1  # the OR of the pairs only
        return v, max(v1, d1, d2) + 1

    v, d = build(0, n)
    return max(v, d)


def read_ltp(path):
    try:
        with open(path) as f:
            m = re.search(r"\(length=(\d+)\)", f.read())
            return int(m.group(1)) if m else None
    except OSError:
        return None


def stat_cells(path):
    rep = load(path)
    if not rep:
        return None
    return sum(m["num_cells"] for m in rep["modules"].values())


def attribution(data, name, core_name):
    """The figures of one example's front and nodes, or None when the bench left none."""
    fpath = os.path.join(data, f"ex_{name}_front_net.json")
    npath = os.path.join(data, f"ex_{name}_nodes_net.json")
    vpath = os.path.join(data, f"ex_{name}.v")
    if not (os.path.exists(fpath) and os.path.exists(npath) and os.path.exists(vpath)):
        return None
    with open(vpath) as f:
        text = f.read()
    conds = cond_wires(text)
    op, alias, literal = verilog_wires(text, conds)
    # Whether the example's source has a merger function that adds (the source named
    # in the emitted file's header, when it is still there).
    merge_plus = False
    with open(vpath) as f:
        m = re.search(r"^// \S+\.v: generated by gapps \S+ from (.+); do not edit\.$", f.readline())
    if m and os.path.exists(m.group(1)):
        with open(m.group(1)) as f:
            merge_plus = re.search(r"\(defmerge\s+\S+\s+\([^)]*\)\s+\(\+", f.read()) is not None
    front = Netlist(fpath, core_name)
    pairs = pair_ports(front, conds)
    cbits = [b for e in pairs.values() for b in e["cond"]]
    abits = [b for e in pairs.values() for b in e["act"]]
    cc, ca = front.cone(cbits), front.cone(abits)
    arr = [(front.arrival(pairs[k]["cond"]), front.arrival(pairs[k]["act"])) for k in sorted(pairs)]
    a = {"cells": len(front.cells), "depth": front.depth(), "ltp": read_ltp(os.path.join(data, f"ex_{name}_front_ltp.txt")),
         "cond_only": len(cc - ca), "act_only": len(ca - cc), "both": len(cc & ca),
         "cond_at": max((c for c, _ in arr), default=0), "act_at": max((d for _, d in arr), default=0),
         "arr": arr, "literal": literal, "fields": sum(1 for k in alias if k not in conds),
         "const_true": [k for k in alias if k in conds and alias[k] is None],
         "model": (chain_depth(arr), tree_depth(arr)) if arr else (None, None),
         "act_ops": {}, "merge_plus": merge_plus}
    for k, t in alias.items():
        if t is not None and k not in conds and t in op:
            a["act_ops"][op[t]] = a["act_ops"].get(op[t], 0) + 1
    # Cells by operation: with every t<N> cut, a cell belongs to the node whose output
    # (the t<N> port, or the pair wire that took over the driver of an aliased t<N>) it feeds.
    nodes = Netlist(npath, core_name)
    owners = {}
    for pname, p in nodes.ports.items():
        if p["direction"] != "output":
            continue
        node = pname if pname in op else alias.get(pname)
        if node is None or node not in op:
            continue
        for c in nodes.cone(p["bits"]):
            owners.setdefault(c, set()).add(OP_CLASS.get(op[node], op[node]))
    byclass = {}
    for c in nodes.cells:
        cls = owners.get(c, set())
        key = next(iter(cls)) if len(cls) == 1 else ("shared" if cls else "unattributed")
        byclass[key] = byclass.get(key, 0) + 1
    a["byclass"], a["nodes_cells"] = byclass, len(nodes.cells)
    share = {}
    for s in ("linear", "log"):
        for k in (1, 0):
            share[(s, k)] = (read_ltp(os.path.join(data, f"ex_{name}_{s}_share{k}_ltp.txt")),
                             stat_cells(os.path.join(data, f"ex_{name}_{s}_share{k}_stat.json")))
    a["share"] = share
    return a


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
    cores = {}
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
        cores[name] = {"pairs": eg["pairs"] if eg else None, "g": cg, "i": ci, "module": eg["module"] if eg else None}
    out += where_the_rest_comes_from(data, cores)
    return out


def where_the_rest_comes_from(data, cores):
    att = {}
    for name, c in cores.items():
        if c["module"]:
            a = attribution(data, name, c["module"] + "_core")
            if a:
                att[name] = a
    if not att:
        return []
    out = ["", "### Where the rest of a core comes from (generic)", ""]
    out.append("The selector's inputs are the pair wires `p<k>_<goal>_cond` and `p<k>_<goal>_<field>`; everything in front of "
               "them (the \"front\") is the program's own logic: comparators, arithmetic, merger functions, prio "
               "guards. `selector.bench.sh` cuts the emitted core there (the pair wires made outputs, every cell "
               "outside their input cone deleted, then the same `synth -flatten`), and counts levels on the "
               "netlist as `ltp -noff` does. Conditions / actions / both: the front's cells in the input cone of "
               "the conditions only, of the actions only, of both. \"Arrive\": the latest level at which a "
               "condition, an action reaches the selector. Core minus front is what the selector costs in place, "
               "after synthesis optimized across the cut (it can be negative). Composed depth: the front's arrival "
               "times put through the selector's structure, one level per 2:1 mux or OR, nothing optimized "
               "(constants are not folded, so it overestimates where actions or conditions are constant).")
    out.append("")
    out.append("| example | pairs | front cells | conditions / actions / both | front depth | conditions arrive "
               "| actions arrive | core cells lin / log | core − front lin / log | core depth lin / log "
               "| core depth − front depth lin / log | composed depth lin / log |")
    out.append("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    notes = []
    for name, a in att.items():
        (gl, gg) = cores[name]["g"]
        if gl is None or gg is None:
            continue
        if a["ltp"] is not None and a["ltp"] != a["depth"]:
            notes.append(f"{name}: the front depth counted here ({a['depth']}) differs from ltp's ({a['ltp']})")
        cl, cg = gl["cells"]["total"], gg["cells"]["total"]
        out.append(f"| {name} | {cores[name]['pairs']} | {a['cells']} | {a['cond_only']} / {a['act_only']} / "
                   f"{a['both']} | {a['depth']} | {a['cond_at']} | {a['act_at']} | {cl} / {cg} | "
                   f"{cl - a['cells']} / {cg - a['cells']} | {gl['depth']} / {gg['depth']} | "
                   f"{gl['depth'] - a['depth']} / {gg['depth'] - a['depth']} | {a['model'][0]} / {a['model'][1]} |")
    if notes:
        out += ["", "Check failed: " + "; ".join(notes) + "."]
    out.append("")
    out.append("The front's cells by operation, with every expression wire `t<N>` cut as well, so that each DAG node "
               "is synthesized alone (no optimization across nodes, hence the total differs from the front's): "
               "a cell counts for the class of the node whose output it feeds, \"shared\" when it feeds nodes of "
               "two classes (logic abc shares between them). Merger functions are not a class of their own: gapps "
               "inlines them into the actions (a `defmerge` of `+` is an adder there), and mergeability tests into "
               "the conditions.")
    out.append("")
    cols = CLASSES + ["shared", "unattributed"]
    present = [c for c in cols if any(a["byclass"].get(c) for a in att.values())]
    out.append("| example | " + " | ".join(present) + " | sum (nodes alone) | front |")
    out.append("|---|" + "---:|" * (len(present) + 2))
    for name, a in att.items():
        out.append(f"| {name} | " + " | ".join(str(a["byclass"].get(c, 0)) for c in present)
                   + f" | {a['nodes_cells']} | {a['cells']} |")
    # opt_share, and whether the spelled-out flow is synth's
    srows, reproduced, moved = [], True, []
    for name, a in att.items():
        (gl, gg) = cores[name]["g"]
        sh = a["share"]
        if any(v is None for pair in sh.values() for v in pair) or gl is None or gg is None:
            continue
        if (sh[("linear", 1)] != (gl["depth"], gl["cells"]["total"])
                or sh[("log", 1)] != (gg["depth"], gg["cells"]["total"])):
            reproduced = False
        if sh[("linear", 1)] != sh[("linear", 0)] or sh[("log", 1)] != sh[("log", 0)]:
            moved.append(name)
        srows.append(f"| {name} | {sh[('linear', 1)][0]} / {sh[('log', 1)][0]} | {sh[('linear', 0)][0]} / "
                     f"{sh[('log', 0)][0]} | {sh[('linear', 1)][1]} / {sh[('log', 1)][1]} | "
                     f"{sh[('linear', 0)][1]} / {sh[('log', 0)][1]} |")
    if srows:
        out.append("")
        out.append("yosys's `synth -flatten` written out pass by pass (as `help synth` and `help opt` list them), "
                   "with and without `opt_share`, the resource sharing inside `opt -full` (two cells of one type that "
                   "share an input and feed the two data inputs of one mux become one cell, the mux moved to their "
                   "other inputs). " + ("With `opt_share` it reproduces `gapps synth`'s depth and cells of every core "
                                    "exactly, so the columns without it isolate that one pass."
                                    if reproduced else
                                    "**With `opt_share` it does not reproduce `gapps synth`'s figures of every "
                                    "core**, so the columns without it are not a clean comparison."))
        out.append("")
        out.append("| example | depth with opt_share lin / log | without | cells with opt_share lin / log | without |")
        out.append("|---|---:|---:|---:|---:|")
        out += srows
    out += outliers(att, cores, moved)
    return out


def outliers(att, cores, moved):
    """Why a log core is deeper, or larger, than its linear core, from the figures above."""
    out = []
    for name, a in att.items():
        (gl, gg) = cores[name]["g"]
        if gl is None or gg is None:
            continue
        sh = a["share"]
        if gg["depth"] > gl["depth"]:
            t = (f"- **{name}: the log core is deeper than the linear one ({gg['depth']} against {gl['depth']}).** "
                 f"The front is {a['depth']} levels deep; its conditions arrive by level {a['cond_at']} and its "
                 f"actions by level {a['act_at']}. ")
            if name in moved and sh[("log", 0)][0] is not None and sh[("log", 0)][0] < sh[("log", 1)][0]:
                d0, c0, c1 = sh[("log", 0)][0], sh[("log", 0)][1], sh[("log", 1)][1]
                sums, acts = a["act_ops"].get("+", 0) + a["act_ops"].get("-", 0), sum(a["act_ops"].values())
                merge = a["merge_plus"]
                t += (f"Without `opt_share` the log core is {d0} deep and {c0} cells, against {gg['depth']} and "
                      f"{c1} with it. {sums} of the {acts} action wires that are not literals are sums or "
                      f"differences" + (" (the example's merger functions, `defmerge` of `+` in its source, are "
                                         "inlined into the actions as adders)" if merge else "") +
                      f", so the two data inputs of a first-level tree mux, `sel_<a>_<b>_d = p<a>_<goal>_cond ? ... : ...`, "
                      f"can be two adders with an operand in common, and opt_share makes one adder of the two "
                      f"behind a mux on their other operands. That "
                      f"saves {c1 - c0 if c1 > c0 else c0 - c1} cells and puts the pair condition (arriving at level "
                      f"{a['cond_at']} at the latest) in front of the adder instead of beside it: {gg['depth'] - d0} "
                      f"of the levels. No chain mux has two sums on its inputs (each has one pair's action and the "
                      f"rest of the chain), so opt_share does nothing to the linear core. ")
                rest = d0 - gl["depth"]
            else:
                rest = gg["depth"] - gl["depth"]
            if rest > 0:
                late = max(max(c, d) for c, d in a["arr"])
                lk = [str(k) for k, (c, d) in enumerate(a["arr"]) if max(c, d) >= late - 1]
                n = len(a["arr"])
                t += (f"The remaining {rest} level{'s' if rest != 1 else ''} the composed depths show as well "
                      f"({a['model'][0]} for the chain, {a['model'][1]} for the tree): pair k's inputs pass k + 1 "
                      f"muxes of the chain but ceil(log2 n) + 1 = {clog2(n) + 1} levels of the tree, and the inputs "
                      f"arriving last (within a level of {late}) are those of pair{'s' if len(lk) > 1 else ''} "
                      f"{', '.join(lk)}, which pass {', '.join(str(int(k) + 1) for k in lk)} muxes of the chain "
                      f"(arrivals per pair, condition / action: " + ", ".join(f"{c}/{d}" for c, d in a["arr"]) +
                      ").")
            out.append(t)
        if gg["cells"]["total"] > gl["cells"]["total"]:
            cl, cg = gl["cells"]["total"], gg["cells"]["total"]
            mux = (gl["cells"]["byType"].get("$_MUX_", 0), gg["cells"]["byType"].get("$_MUX_", 0))
            t = (f"- **{name}: the log core has more cells than the linear one ({cg} against {cl}, "
                 f"+{100.0 * (cg - cl) / cl:.0f}%).** In place, after the front's {a['cells']} cells, the chain "
                 f"costs {cl - a['cells']} cells and the tree {cg - a['cells']}. ")
            if a["fields"] and a["literal"] == a["fields"]:
                t += (f"{a['literal']} of the {a['fields']} pair fields are literals"
                      + (f", and the condition of pair {', '.join(k[1:k.index('_')] for k in a['const_true'])} is the "
                         f"constant 1 (so sel_any is 1 and no pair after it matters)" if a["const_true"] else "")
                      + ". With a constant on one data input, a chain mux `c ? k : rest` folds into one AND or OR "
                        "of its condition per bit, which abc then treats as plain boolean logic; the tree keeps its "
                        "first-valid ORs (the selects of its muxes) and real muxes where both inputs are results of "
                        f"subtrees ($_MUX_ cells: {mux[0]} in the linear core, {mux[1]} in the log core)."
                      + (f" That the chain is no mux chain any more shows in its depth: {gl['depth']} levels, where "
                         f"the composed depth of a chain of muxes is {a['model'][0]} (abc rebalances boolean logic, "
                         f"not a chain of data muxes)." if a["model"][0] and a["model"][0] > gl["depth"] + 1 else "")
                      + (f" The log core is still the shallower one ({gg['depth']} against {gl['depth']})."
                         if gg["depth"] < gl["depth"] else ""))
            else:
                ratios = [100.0 * (c["g"][1]["cells"]["total"] - c["g"][0]["cells"]["total"])
                          / c["g"][0]["cells"]["total"] for c in cores.values() if None not in c["g"]]
                t += (f"The selectors alone have equal cells (the table above); in place, synthesis optimizes "
                      f"across the cut differently for the two shapes, and over the examples that puts the log "
                      f"core at {min(ratios):+.0f}% to {max(ratios):+.0f}% of the linear core's cells; this one "
                      f"is at {100.0 * (cg - cl) / cl:+.0f}%, the same depth or less "
                      f"({gg['depth']} against {gl['depth']}).")
            out.append(t)
    if out:
        out = ["", "Outliers, from the figures above:", ""] + out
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
