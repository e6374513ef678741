#!/usr/bin/env python3
"""Independent conjunctions: factored circuits against flat ones and against
their goals compiled alone (issue 14). Writes bench/results/factor.md.

Usage: bench/factor_bench.py BUILD_DIR [OUT.md]   (env FACTOR_MS="2 4 6 8 16 30",
FACTOR_FLAT_MAX=4: the largest M whose flat circuit is synthesised, 4^M pairs)

Per M: `gapps emit` time (reduce + lower, best of 3), pairs, and for the log
selector yosys generic cells / depth (synth -flatten, ltp) and iCE40 SB_LUT4
(synth_ice40, no place and route) of the factored core, the flat core (as far
as it is small enough), and the M goals compiled one at a time (cells summed,
deepest depth). The ratios are measured side by side in one run."""
import json, os, re, subprocess, sys, tempfile, time

build = sys.argv[1]
out_md = sys.argv[2] if len(sys.argv) > 2 else os.path.join(os.path.dirname(__file__), "results", "factor.md")
gapps = os.path.join(build, "gapps")
gen = os.path.join(build, "gapps-gen")
ms = [int(x) for x in os.environ.get("FACTOR_MS", "2 4 6 8 16 30").split()]
flat_max = int(os.environ.get("FACTOR_FLAT_MAX", "4"))
tmp = tempfile.mkdtemp(prefix="gapps-factor-bench-")


def run(cmd):
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        raise SystemExit("failed: %s\n%s%s" % (" ".join(cmd), r.stdout, r.stderr))
    return r


def emit_time(path, extra):
    best = None
    for _ in range(3):
        t = time.perf_counter()
        run([gapps, "emit", path, "--selector", "log", "-o", os.path.join(tmp, "emit")] + extra)
        dt = time.perf_counter() - t
        best = dt if best is None else min(best, dt)
    return best


def synth(path, extra, target):
    j = os.path.join(tmp, "s.json")
    cmd = [gapps, "synth", path, "--selector", "log", "--target", target, "--json", j] + extra
    if target == "ice40":
        cmd.append("--no-pnr")
    run(cmd)
    d = json.load(open(j))
    s = d["selectors"]["log"][target]
    if target == "generic":
        return s["cells"]["total"], s["depth"], d["pairs"]
    core = s["core"]
    return core["lut4"], core["lutDepth"], d["pairs"]


def alone(text, m):
    """The M goals compiled one at a time: cells summed, the deepest depth."""
    cells = luts = 0
    depth = 0
    for i in range(m):
        p = os.path.join(tmp, "alone_%d.gapps" % i)
        body = re.sub(r"\(top-goal .*\)\s*$", "(top-goal (ach (g%d)))\n" % i, text, flags=re.S)
        open(p, "w").write(body)
        c, d, _ = synth(p, [], "generic")
        l, _, _ = synth(p, [], "ice40")
        cells += c
        luts += l
        depth = max(depth, d)
    return cells, depth, luts


rows = []
for m in ms:
    path = os.path.join(tmp, "bench_factor_%d.gapps" % m)
    run([gen, "--kind", "bench-factor", "--size", str(m), "--seed", str(m), "-o", path])
    text = open(path).read()
    row = {"m": m, "flat_pairs": 4 ** m}
    row["emit_s"] = emit_time(path, [])
    row["cells"], row["depth"], row["pairs"] = synth(path, [], "generic")
    row["luts"], row["lut_depth"], _ = synth(path, [], "ice40")
    row["alone_cells"], row["alone_depth"], row["alone_luts"] = alone(text, m)
    if m <= flat_max:
        row["flat_emit_s"] = emit_time(path, ["--no-factor"])
        row["flat_cells"], row["flat_depth"], _ = synth(path, ["--no-factor"], "generic")
        row["flat_luts"], row["flat_lut_depth"], _ = synth(path, ["--no-factor"], "ice40")
    rows.append(row)
    print("M=%d done: %s" % (m, row), file=sys.stderr)

# Merger units: the same goals all adding to a shared field v (bench-merge).
# "alone + adds": the goals compiled one at a time (each setting its f_i and v)
# plus one pair adding the M values of v, the merger unit's M - 1 additions.
merge_ms = [int(x) for x in os.environ.get("MERGE_MS", "2 4 8 16 30").split()]
merge_flat_max = int(os.environ.get("MERGE_FLAT_MAX", "4"))
merge_rows = []
for m in merge_ms:
    path = os.path.join(tmp, "bench_merge_%d.gapps" % m)
    run([gen, "--kind", "bench-merge", "--size", str(m), "--seed", str(m), "-o", path])
    text = open(path).read()
    row = {"m": m}
    row["emit_s"] = emit_time(path, [])
    row["cells"], row["depth"], row["pairs"] = synth(path, [], "generic")
    row["luts"], row["lut_depth"], _ = synth(path, [], "ice40")
    row["alone_cells"], row["alone_depth"], row["alone_luts"] = alone(text, m)
    adds = os.path.join(tmp, "adds_%d.gapps" % m)
    terms = " ".join("(shr x%d 0)" % i for i in range(m))
    open(adds, "w").write(re.sub(r"\(top-goal .*\)\s*$", "(top-goal (do v (+ %s)))\n" % terms, text, flags=re.S))
    row["adds_cells"], row["adds_depth"], _ = synth(adds, [], "generic")
    if m <= merge_flat_max:
        row["flat_cells"], row["flat_depth"], row["flat_pairs"] = synth(path, ["--no-factor"], "generic")
    merge_rows.append(row)
    print("merge M=%d done: %s" % (m, row), file=sys.stderr)

examples = []
rules = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "rules")
for f in sorted(os.listdir(rules)):
    if not f.endswith(".gapps"):
        continue
    p = os.path.join(rules, f)
    fa = synth(p, [], "generic")
    fl = synth(p, ["--no-factor"], "generic")
    examples.append((f, fl, fa))

yosys = run(["yosys", "-V"]).stdout.strip()
L = []
L.append("# Independent conjunctions: factored against flat\n")
L.append("Made by `make bench` (bench/factor_bench.py); %s; log selector." % yosys)
L.append("Programs: `gapps-gen --kind bench-factor --size M`, the conjunction of M goals, each with 4")
L.append("alternatives on a field and an input of its own (4^M flat pairs, 4M factored). \"alone\": the")
L.append("M goals compiled one at a time, cells summed, the deepest depth. Cells: yosys `synth -flatten`")
L.append("generic cells of the core; depth: `ltp -noff`; LUT4: `synth_ice40` SB_LUT4 (no place and route).")
L.append("Emit: `gapps emit` wall time, best of 3 (reduce and lower). Flat only up to M = %d.\n" % flat_max)
L.append("| M | flat pairs | factored pairs | emit s | cells / depth | alone: cells / deepest | cells / alone | LUT4 / depth | alone LUT4 | flat emit s | flat cells / depth | flat LUT4 / depth |")
L.append("|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
for r in rows:
    fl = ("%.3f | %d / %d | %d / %d" % (r["flat_emit_s"], r["flat_cells"], r["flat_depth"], r["flat_luts"],
                                       r["flat_lut_depth"])
          if "flat_cells" in r else "- | - | -")
    L.append("| %d | %d | %d | %.3f | %d / %d | %d / %d | %.2f | %d / %d | %d | %s |" % (
        r["m"], r["flat_pairs"], r["pairs"], r["emit_s"], r["cells"], r["depth"], r["alone_cells"],
        r["alone_depth"], r["cells"] / r["alone_cells"], r["luts"], r["lut_depth"], r["alone_luts"], fl))
L.append("\n## Merger units\n")
L.append("Programs: `gapps-gen --kind bench-merge --size M`: the goals above, each alternative also")
L.append("setting a shared field v, `(defmerge v (a b) (+ a b))` with mergeability true: one product whose")
L.append("merger unit adds the M parts' chosen values. \"alone + adds\": the M goals compiled one at a time")
L.append("plus a one-pair program computing the M - 1 additions of the M values (the merger unit's work,")
L.append("written `(+ x0 .. xM-1)`, which folds left: a chain; the merger unit, + being associative, is a")
L.append("balanced tree).\n")
L.append("| M | factored pairs | emit s | cells / depth | alone + adds: cells / deepest + adds | cells / (alone + adds) | LUT4 / depth | flat pairs | flat cells / depth |")
L.append("|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
for r in merge_rows:
    fl = "%d | %d / %d" % (r["flat_pairs"], r["flat_cells"], r["flat_depth"]) if "flat_cells" in r else "- | -"
    base = r["alone_cells"] + r["adds_cells"]
    L.append("| %d | %d | %.3f | %d / %d | %d / %d + %d | %.2f | %d / %d | %s |" % (
        r["m"], r["pairs"], r["emit_s"], r["cells"], r["depth"], base, r["alone_depth"], r["adds_depth"],
        r["cells"] / base, r["luts"], r["lut_depth"], fl))
L.append("\n## Every example, flat (`--no-factor`) and factored\n")
L.append("| example | flat pairs | flat cells / depth | factored pairs | factored cells / depth |")
L.append("|---|---:|---:|---:|---:|")
for f, fl, fa in examples:
    L.append("| %s | %d | %d / %d | %d | %d / %d |" % (f, fl[2], fl[0], fl[1], fa[2], fa[0], fa[1]))
os.makedirs(os.path.dirname(out_md), exist_ok=True)
open(out_md, "w").write("\n".join(L) + "\n")
print("wrote " + out_md, file=sys.stderr)
