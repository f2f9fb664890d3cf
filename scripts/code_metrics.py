#!/usr/bin/env python3
"""Structure figures of the C++ module, for issue 25's before/after report.

Prints:
- include edges inside modules/fisheyetri that point *upward* in the layer order below (a file of a
  lower layer including a header of a higher one), and include cycles between files;
- functions longer than 80 lines (a brace matcher over the C++ sources: a function is a top-level
  or namespace-level `{ ... }` block whose opening line looks like a signature);
- the record's field copies: the functions (C++) and top-level statements (Python) that name six or
  more of the point record's fields one by one instead of reading point_record.hpp's lists;
- with --duplicates, the duplicate-pair counts of the duplicate-lines scan (`duplicates --repo DIR`
  over modules, python and bench), when the tool is installed;
- the private headers (src/) each benchmark includes.

Usage: python3 scripts/code_metrics.py [ROOT] [--duplicates]   (ROOT defaults to the repository of this script)
"""
import pathlib
import re
import sys

_ARGS = [a for a in sys.argv[1:] if not a.startswith("--")]
ROOT = pathlib.Path(_ARGS[0] if _ARGS else pathlib.Path(__file__).resolve().parents[1])
MOD = ROOT / "modules" / "fisheyetri"

# Layers, lowest first: a file may include headers of its own layer or lower ones. Patterns are
# matched against the path relative to modules/fisheyetri (without extension) in order.
LAYERS = [
    ("vocabulary", [r"include/opencv2/fisheyetri/types$", r"src/linalg$", r"src/rotation$", r"src/rigorous_pd$",
                    r"src/parallel$", r"src/options$"]),
    ("sdp", [r"src/sdp/"]),
    ("models", [r"src/models/"]),
    ("camera", [r"include/opencv2/fisheyetri/camera$", r"src/camera$", r"src/camera_access$", r"src/input$", r"src/observations$",
                r"src/lift", r"src/rays$", r"src/prepared"]),
    ("relaxation", [r"src/relaxation/"]),
    ("record", [r"include/opencv2/fisheyetri/point_record$", r"include/opencv2/fisheyetri/result$", r"include/opencv2/fisheyetri/params_table$",
                r"src/params_table$", r"include/opencv2/fisheyetri/certificate$"]),
    ("point", [r"src/problem$", r"src/algebraic$", r"src/local_refine$", r"src/gauss_newton$", r"src/certificate",
               r"src/params$", r"src/method_options$", r"src/uncertainty/", r"src/record", r"src/settings"]),
    ("methods", [r"src/sdp_method$", r"src/auto_method$"]),
    ("per-point", [r"src/point_core$"]),
    ("consensus", [r"src/consensus/"]),
    ("dispatch", [r"src/solve_point$"]),
    ("batch", [r"src/batch_core$"]),
    ("entry", [r"include/opencv2/fisheyetri/triangulation$", r"include/opencv2/fisheyetri/observations_batch$",
               r"src/triangulation$", r"src/observation_batch$", r"src/triangulate_observations$",
               r"include/opencv2/fisheyetri/synthetic$", r"src/synthetic$", r"src/observations_batch$"]),
    ("io", [r"include/opencv2/fisheyetri/calibration_io$", r"src/io/", r"src/omnidir_io$", r"src/storage_tree$"]),
    ("umbrella", [r"include/opencv2/fisheyetri$", r"src/internal$"]),
]


def layer_of(rel):
    stem = re.sub(r"\.(hpp|cpp|h)$", "", rel)
    for i, (_, pats) in enumerate(LAYERS):
        if any(re.search(p, stem) for p in pats):
            return i
    return None


def resolve(src, inc):
    cands = [src.parent / inc, MOD / "src" / inc, MOD / "include" / inc]
    for c in cands:
        if c.exists():
            return c.resolve()
    return None


def include_edges():
    files = sorted(p for p in MOD.rglob("*") if p.suffix in (".hpp", ".cpp", ".h"))
    edges = []
    for f in files:
        for line in f.read_text(errors="replace").splitlines():
            m = re.match(r'\s*#\s*include\s+"([^"]+)"', line)
            if not m:
                continue
            tgt = resolve(f, m.group(1))
            if tgt is None or MOD not in tgt.parents:
                continue
            edges.append((f.resolve().relative_to(MOD).as_posix(), tgt.relative_to(MOD).as_posix()))
    return files, edges


def upward(edges):
    out, unknown = [], set()
    for a, b in edges:
        la, lb = layer_of(a), layer_of(b)
        if la is None:
            unknown.add(a)
        if lb is None:
            unknown.add(b)
        if la is not None and lb is not None and lb > la:
            out.append((a, LAYERS[la][0], b, LAYERS[lb][0]))
    return out, sorted(unknown)


def file_cycles(edges):
    # Cycles between compilation units: a.cpp/a.hpp count as one unit "a".
    unit = lambda p: re.sub(r"\.(hpp|cpp|h)$", "", p)
    g = {}
    for a, b in edges:
        ua, ub = unit(a), unit(b)
        if ua != ub:
            g.setdefault(ua, set()).add(ub)
    cycles = set()
    for u in g:
        for v in g[u]:
            if u in g.get(v, ()):
                cycles.add(tuple(sorted((u, v))))
    return sorted(cycles)


SIG = re.compile(r"^[A-Za-z_~].*\)\s*(const)?\s*(noexcept)?\s*(override)?\s*(->\s*[\w:<>]+\s*)?\{?\s*$")


def functions(paths):
    """Every function of the C++ files: (first line, last line, file, signature line, lines). A function is
    a top-level or namespace-level `{ ... }` block whose opening line looks like a signature."""
    out = []
    for f in paths:
        lines = f.read_text(errors="replace").splitlines()
        depth, start, name, ns_depth = 0, None, None, 0
        pending = None
        for i, raw in enumerate(lines):
            line = re.sub(r"//.*", "", raw)
            line = re.sub(r'"(\\.|[^"\\])*"', '""', line)
            stripped = line.strip()
            if start is None and re.match(r"^(namespace\b.*|extern \"C\".*)\{\s*$", stripped):
                ns_depth += 1
                depth += line.count("{") - line.count("}")
                continue
            if start is None and depth == ns_depth:
                if SIG.match(stripped) and not stripped.startswith(("if", "for", "while", "switch", "return")):
                    pending = (i, stripped)
                if stripped.startswith("{") and pending is None:
                    pass
            opens, closes = line.count("{"), line.count("}")
            if start is None and depth == ns_depth and opens > closes and pending is not None and pending[0] >= i - 3:
                start, name = pending[0], pending[1]
            depth += opens - closes
            if start is not None and depth == ns_depth:
                out.append((start + 1, i + 1, f, name, lines[start : i + 1]))
                start, name, pending = None, None, None
            if depth < ns_depth:
                ns_depth = depth
    return out


def long_functions(paths, limit=80):
    out = []
    for first, last, f, name, _ in functions(paths):
        n = last - first + 1
        if n > limit:
            out.append((n, f.relative_to(ROOT).as_posix(), first, name[:70]))
    return sorted(out, reverse=True)


# ------------------------------------------------------------------------------------------ record
# The point record's field names (point_record.hpp's X-macro lists), for the field-copy count: a place
# that names many of them one by one copies the record by hand instead of reading the lists. Generic
# words (point, status, cost, gap, bound, exact, iterations, ...) are left out: they name other things
# too. Names are compared without case and underscores, so "residual_lower_bound" counts as
# residualLowerBound.
RECORD_HEADER = MOD / "include" / "opencv2" / "fisheyetri" / "point_record.hpp"
GENERIC = {"point", "points", "status", "cost", "gap", "bound", "exact", "iterations", "direction", "directions",
           "covariance", "inliers", "solvetime"}
COPY_MIN = 6  # distinct record fields named in one block


def record_field_names():
    """The record's field names from point_record.hpp's lists: name and batchName of the point fields,
    the batchName (solverStatus, ...) of the solver's (its bare names are the SDP solver's own
    vocabulary), the names of the view and count fields."""
    text = RECORD_HEADER.read_text()
    names = set()
    for block in re.split(r"^#define ", text, flags=re.M)[1:]:
        kind = block.split("(", 1)[0]
        for m in re.finditer(r"^\s*X\(([^\n]*)", block, re.M):
            args = [a.strip() for a in m.group(1).split(",")]
            picks = {"CV_FISHEYETRI_POINT_FIELDS": args[1:3], "CV_FISHEYETRI_SOLVER_FIELDS": args[2:3],
                     "CV_FISHEYETRI_VIEW_FIELDS": args[1:2], "CV_FISHEYETRI_COUNT_FIELDS": args[:1]}.get(kind, [])
            names.update(a.replace("_", "").lower() for a in picks if re.fullmatch(r"[A-Za-z_]\w*", a))
    return names - GENERIC


def python_blocks(path):
    """(first line, last line, name, lines) of each top-level statement of a Python file (a def, a class's
    methods one by one, an assignment)."""
    import ast

    src = path.read_text(errors="replace")
    lines = src.splitlines()
    tree = ast.parse(src)
    out = []
    for node in tree.body:
        parts = node.body if isinstance(node, ast.ClassDef) else [node]
        for n in parts:
            name = getattr(n, "name", None) or type(n).__name__
            out.append((n.lineno, n.end_lineno, name, lines[n.lineno - 1 : n.end_lineno]))
    return out


def field_copies(cpp_paths, py_paths):
    """Blocks (C++ functions, Python top-level statements) that name at least COPY_MIN of the record's
    fields one by one: (count, file, line, name)."""
    fields = record_field_names()
    blocks = [(f, first, name, body) for first, _, f, name, body in functions(cpp_paths)]
    blocks += [(f, first, name, body) for f in py_paths for first, _, name, body in python_blocks(f)]
    out = []
    for f, first, name, body in blocks:
        words = {w.replace("_", "").lower() for w in re.findall(r"[A-Za-z_]\w*", "\n".join(body))}
        hit = words & fields
        if len(hit) >= COPY_MIN:
            out.append((len(hit), f.relative_to(ROOT).as_posix(), first, name[:60]))
    return sorted(out, reverse=True)


# ------------------------------------------------------------------------------------------ duplicates
DUPLICATE_TREES = ["modules", "python", "bench"]


def duplicate_pairs():
    """{tree: the first line of `duplicates --repo tree --seconds 120`} (the duplicate-lines scan of
    /work/.library/duplicates), or None when the tool is not installed."""
    import shutil
    import subprocess

    tool = shutil.which("duplicates")
    if tool is None:
        return None
    out = {}
    for tree in DUPLICATE_TREES:
        r = subprocess.run([tool, "--repo", str(ROOT / tree), "--seconds", "120"], capture_output=True, text=True)
        out[tree] = (r.stdout.splitlines() or ["(no output)"])[0]
    return out


def bench_private_includes():
    out = {}
    for f in sorted((ROOT / "bench").glob("*.cpp")):
        incs = [m.group(1) for m in re.finditer(r'#\s*include\s+"([^"]+)"', f.read_text())]
        priv = [i for i in incs if not i.startswith("opencv2/") and (MOD / "src" / i).exists()]
        out[f.name] = priv
    return out


def main():
    files, edges = include_edges()
    up, unknown = upward(edges)
    print(f"files: {len(files)}  include edges inside the module: {len(edges)}")
    print(f"upward include edges: {len(up)}")
    for a, la, b, lb in up:
        print(f"  {a} ({la}) -> {b} ({lb})")
    if unknown:
        print(f"files outside the layer table: {len(unknown)}: " + ", ".join(unknown))
    cyc = file_cycles(edges)
    print(f"include cycles between units: {len(cyc)}")
    for a, b in cyc:
        print(f"  {a} <-> {b}")
    srcs = [p for p in files if p.suffix == ".cpp"] + sorted((ROOT / "python" / "src").glob("*.cpp"))
    longf = long_functions(srcs)
    print(f"functions over 80 lines (module and bindings): {len(longf)}")
    for n, f, ln, name in longf:
        print(f"  {n:4d} {f}:{ln} {name}")
    pys = sorted(p for p in (ROOT / "python" / "fisheyetri").glob("*.py"))
    copies = field_copies(srcs + sorted(p for p in files if p.suffix == ".hpp" and p != RECORD_HEADER) +
                          sorted((ROOT / "python" / "src").glob("*.hpp")), pys)
    print(f"record field copies (a function or Python statement naming >= {COPY_MIN} of the record's fields "
          f"one by one; point_record.hpp's lists excepted): {len(copies)}")
    for n, f, ln, name in copies:
        print(f"  {n:3d} fields  {f}:{ln} {name}")
    if "--duplicates" in sys.argv:
        pairs = duplicate_pairs()
        if pairs is None:
            print("duplicate pairs: the `duplicates` tool is not installed (see /work/.library/duplicates)")
        else:
            for tree, line in pairs.items():
                print(f"duplicate pairs (duplicates --repo {tree}): {line}")
    else:
        print("duplicate pairs: add --duplicates (runs `duplicates --repo DIR` over " + ", ".join(DUPLICATE_TREES) + ")")
    priv = bench_private_includes()
    tot = sum(len(v) for v in priv.values())
    print(f"private headers included by benchmarks: {tot} includes over {sum(1 for v in priv.values() if v)} files")
    for k, v in priv.items():
        if v:
            print(f"  {k}: {', '.join(v)}")


if __name__ == "__main__":
    main()
