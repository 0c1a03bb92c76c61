#!/usr/bin/env python3
r"""Measure gridnav's src/: lines, function lengths, module cycles, duplicates.

Usage: python3 tools/measure.py [TREE]   (default TREE: the repository holding
this script, the folder above tools/). Plain text, sorted, so that two runs
(before and after a change) can be compared side by side. Standard library
only; reads TREE/src/**/*.rs and runs `duplicates`; writes nothing.

A file's line count is its number of newlines, plus one if it does not end in one.

1. Lines per folder. Module `x` = src/x.rs plus every .rs file below src/x/;
   src/lib.rs alone is `lib.rs`; src/bin/** is the binary, not the library.
   share = module lines / library lines (all of src/ but src/bin/), in %.
   Subfolders: each folder two or more levels below src/ (src/output/figures,
   src/bin/gridnav, ...) with the lines of the .rs files below it, and, where a
   file src/a/b.rs sits beside folder src/a/b/, the total with that file.

2. Function lengths. Every `fn NAME` with a body in src/**/*.rs (the binary
   too), except inside a `#[cfg(test)]` inline `mod NAME { ... }` and in files
   below a `tests` folder; `fn f(..);` declarations are skipped. Length = lines
   from the line holding `fn NAME` through the line of the body's closing
   brace, inclusive. The body opens at the first `{` after the name outside
   () and []; its `}` is found by brace matching on a copy of the file whose
   comments (line, nested block, doc), strings (normal, byte, C, raw r"..",
   r#".."#) and char literals ('{', '\'', '\u{7B}') are blanked; a quote not
   closed two characters on is a lifetime or label ('a). Nested fns count as
   items of their own (and within their parent). p50, p90 are nearest-rank:
   the value at rank ceil(p/100 * n) ascending. "over 60" is length > 60.
   Binary files: each file's line count and whether it is under 400.

3. Import cycles. Module of a library file: src/lib.rs is the root `crate`,
   src/a/mod.rs is `a`, src/a/b.rs is `a::b`; src/bin/** is left out. Edges
   come from every path in code (not comments, strings or #[cfg(test)]
   modules) that starts with crate::, $crate::, self:: or super:: (each
   super:: in a chain goes up one), with use-groups expanded: crate::{a::b,
   c::{self, d}} gives crate::a::b, crate::c, crate::c::d. A path resolves to
   its longest prefix that is a module file, then through one level of
   re-exports: where that module's file has `pub use self::child::..::A` (or
   pub(crate), `as B` naming it B), a path going on with A resolves to the
   module of self::child::.. instead. An edge runs from the file's module to
   the resolved one (not to itself); its example is the least file:line where
   such a path starts. At depth d = 1..4 both ends are cut to their first d
   components, self-edges and edges between a module and its ancestor are
   dropped, and each strongly connected component (Tarjan) of more than one
   node is printed with the edges inside it.

4. Duplicates. Runs `duplicates --repo TREE --most 200 --seconds 120`; prints
   its first line, its rows (`ID a:L1-L2 ~ b:L3-L4 ...`) counted as those with
   a side under src/ (of which both sides) and the rest, and its other lines
   ((+N more pairs), left out:, incomplete:).
"""
import bisect
import math
import re
import subprocess
import sys
from pathlib import Path

LONG_FN = 60
BIN_LIMIT = 400


def line_count(text):
    return text.count("\n") + (1 if text and not text.endswith("\n") else 0)


# One token that is blanked: a line comment, the start of a (nested) block
# comment, the start of a raw string (group 1: its #s), a string, a char literal.
LITERAL = re.compile(r"""//[^\n]*|/\*|(?<!\w)[bc]?r(#*)"|"(?:\\.|[^"\\])*"|"""
                     r"""'(?:\\(?:u\{[^}\n]*\}|x\w\w|.)|[^\\\n'])'""", re.S)


def blank(out, a, b):
    """Replace out[a:b] (a list of characters) by spaces, keeping newlines."""
    out[a:b] = [c if c == "\n" else " " for c in out[a:b]]


def blank_literals(text):
    """Text with comments and string/char literals replaced by spaces (newlines
    kept, so offsets and line numbers hold). A quote not closed two characters
    on (nor an escape) is a lifetime or label and is left: 'a, 'outer."""
    out, i = list(text), 0
    while m := LITERAL.search(text, i):
        end = m.end()
        if m.group() == "/*":
            depth = 1
            while end < len(text) and depth:
                step = text[end:end + 2]
                depth += {"/*": 1, "*/": -1}.get(step, 0)
                end += 2 if step in ("/*", "*/") else 1
        elif m.group(1) is not None:
            k = text.find('"' + m.group(1), end)
            end = len(text) if k < 0 else k + 1 + len(m.group(1))
        blank(out, m.start(), end)
        i = end
    return "".join(out)


def match_brace(code, i):
    """Index of the `}` matching the `{` at i in blanked code (or len-1)."""
    depth = 0
    for m in re.compile(r"[{}]").finditer(code, i):
        depth += 1 if m.group() == "{" else -1
        if depth == 0:
            return m.start()
    return len(code) - 1


TEST_MOD = re.compile(r"#\s*\[\s*cfg\s*\(\s*test\s*\)\s*\](?:\s*#\s*!?\[[^\]]*\])*"
                      r"\s*(?:pub(?:\s*\([^)]*\))?\s+)?mod\s+\w+\s*\{")


def blank_tests(code):
    """Blank every `#[cfg(test)] mod NAME { ... }` block of blanked code."""
    out = list(code)
    for m in TEST_MOD.finditer(code):
        blank(out, m.start(), match_brace(code, m.end() - 1) + 1)
    return "".join(out)


class Source:
    def __init__(self, src, path):
        self.rel = path.relative_to(src.parent).as_posix()
        self.parts = path.relative_to(src).parts
        self.text = path.read_text(encoding="utf-8", errors="replace")
        self.lines = line_count(self.text)
        self.code = blank_tests(blank_literals(self.text))
        self.starts = [0] + [m.end() for m in re.finditer("\n", self.text)]

    def line_of(self, offset):
        return bisect.bisect_right(self.starts, offset)

    def module(self):
        """Module path as a tuple, or None for binary files."""
        p = self.parts
        if p[0] == "bin" or p == ("main.rs",):
            return None
        return p[:-1] + (() if p[-1] == "mod.rs" or p == ("lib.rs",) else (p[-1][:-3],))


FN = re.compile(r"\bfn\s+(?:r#)?([A-Za-z_]\w*)")
SIGNATURE_STOP = re.compile(r"[()\[\]{;]")


def functions(f):
    """(line, name, length) of every fn with a body in the file's test-blanked code."""
    code, found = f.code, []
    for m in FN.finditer(code):
        depth = 0
        for stop in SIGNATURE_STOP.finditer(code, m.end()):
            depth += (stop.group() in "([") - (stop.group() in ")]")
            if depth == 0 and stop.group() in "{;":
                break
        else:
            continue
        if stop.group() == "{":
            first, last = f.line_of(m.start()), f.line_of(match_brace(code, stop.start()))
            found.append((first, m.group(1), last - first + 1))
    return found


def nearest_rank(sorted_values, p):
    return sorted_values[max(1, math.ceil(p / 100 * len(sorted_values))) - 1]


# ---- paths -----------------------------------------------------------------

PATH_START = re.compile(r"(?<![\w:])(?:\$)?(crate|super|self)\s*::")
WORD = re.compile(r"\s*(?:r#)?([A-Za-z_]\w*)")
ALIAS = re.compile(r"\s+as\s+(?:r#)?([A-Za-z_]\w*)")


def skip_ws(code, i):
    return re.compile(r"\s*").match(code, i).end()


def parse_tree(code, i, prefix=()):
    """Parse a path or use-tree at i: ([(segments, alias)], end)."""
    segs = list(prefix)
    while True:
        j = skip_ws(code, i)
        if code.startswith("{", j):
            found, j = [], j + 1
            while True:
                j = skip_ws(code, j)
                if j >= len(code) or code[j] == "}":
                    return found, j + 1
                sub, j = parse_tree(code, j, segs)
                found += sub
                j = skip_ws(code, j)
                if j < len(code) and code[j] == ",":
                    j += 1
                elif j < len(code) and code[j] != "}":
                    return found, j  # not a use-tree after all
        if code.startswith("*", j):
            return [(tuple(segs), None)], j + 1
        m = WORD.match(code, j)
        if not m:
            return [(tuple(segs), None)], j
        segs.append(m.group(1))
        k = skip_ws(code, m.end())
        if code.startswith("::", k):
            i = k + 2
            continue
        a = ALIAS.match(code, m.end())
        return [(tuple(segs), a.group(1) if a else None)], (a.end() if a else m.end())


def paths_in(code):
    """(offset, segments, alias) of every crate/super/self path in code."""
    i, found = 0, []
    while True:
        m = PATH_START.search(code, i)
        if not m:
            return found
        trees, i = parse_tree(code, m.start(1))
        found += [(m.start(), segs, alias) for segs, alias in trees]
        i = max(i, m.end())


def absolute(segs, here):
    head = segs[0]
    base = () if head == "crate" else here if head == "self" else here[:-1]
    rest = list(segs[1:])
    while rest and rest[0] in ("super", "self"):
        base = base[:-1] if rest.pop(0) == "super" else base
    return base + tuple(s for s in rest if s != "self")


def longest_module(full, modules):
    for k in range(len(full), -1, -1):
        if full[:k] in modules:
            return full[:k], k
    return (), 0


def module_graph(files):
    """{(from, to): sorted [(file, line)]} over library files."""
    lib = [f for f in files if f.module() is not None]
    modules = {f.module() for f in lib} | {()}
    reexports = {}  # module -> {name: child module}
    for f in lib:
        here = f.module()
        for m in re.finditer(r"\bpub\s*(?:\(\s*crate\s*\))?\s*use\s+(?=self\s*::)", f.code):
            for segs, alias in parse_tree(f.code, m.end())[0]:
                child, _ = longest_module(absolute(segs[:-1], here), modules)
                if child != here:
                    reexports.setdefault(here, {})[alias or segs[-1]] = child
    edges = {}
    for f in lib:
        here = f.module()
        for offset, segs, _ in paths_in(f.code):
            full = absolute(segs, here)
            to, k = longest_module(full, modules)
            if k < len(full) and full[k] in reexports.get(to, {}):
                to = reexports[to][full[k]]
            if to != here:
                edges.setdefault((here, to), []).append((f.rel, f.line_of(offset)))
    return {e: sorted(ex) for e, ex in edges.items()}


def tarjan(nodes, succ):
    index, low, stack, on, sccs = {}, {}, [], set(), []

    def visit(v):
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in succ.get(v, ()):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            scc = set()
            while v not in scc:
                scc.add(stack.pop())
            on.difference_update(scc)
            sccs.append(scc)

    sys.setrecursionlimit(10000)
    for v in sorted(nodes):
        if v not in index:
            visit(v)
    return sccs


def name(mod):
    return "::".join(mod) if mod else "crate"


# ---- report ----------------------------------------------------------------

def report_lines(src, files):
    print("\n== 1. lines per folder (.rs files) ==")
    groups = {}
    for f in files:
        key = "lib.rs" if f.parts == ("lib.rs",) else f.parts[0].removesuffix(".rs")
        groups.setdefault(key, []).append(f.lines)
    lib_total = sum(sum(v) for k, v in groups.items() if k != "bin")
    print(f"{'module':<24}{'files':>6}{'lines':>8}{'share':>9}")
    for key in sorted(groups):
        v = groups[key]
        share = "" if key == "bin" else f"{100 * sum(v) / lib_total:8.1f}%"
        print(f"{key:<24}{len(v):>6}{sum(v):>8}{share:>9}")
    print(f"{'library (all but bin)':<24}{'':>6}{lib_total:>8}")
    print(f"{'src total':<24}{len(files):>6}{sum(f.lines for f in files):>8}")
    print(f"\n{'subfolder':<28}{'files':>6}{'lines':>8}  with sibling .rs")
    for d in sorted(p for p in src.rglob("*") if p.is_dir() and len(p.relative_to(src).parts) >= 2):
        parts = d.relative_to(src).parts
        inside = [f for f in files if f.parts[:len(parts)] == parts]
        total = sum(f.lines for f in inside)
        sib = [f for f in files if f.parts == parts[:-1] + (parts[-1] + ".rs",)]
        extra = f"  {total + sib[0].lines} (+{sib[0].parts[-1]})" if sib else ""
        print(f"{'src/' + '/'.join(parts) + '/':<28}{len(inside):>6}{total:>8}{extra}")


def report_functions(files):
    print("\n== 2. function lengths (fn items outside #[cfg(test)] modules) ==")
    fns = [(f.rel, line, n, length) for f in files if "tests" not in f.parts[:-1]
           for line, n, length in functions(f)]
    lengths = sorted(x[3] for x in fns)
    long = sorted((x for x in fns if x[3] > LONG_FN), key=lambda x: (-x[3], x[0], x[1]))
    if lengths:
        print(f"count {len(lengths)}  p50 {nearest_rank(lengths, 50)}  "
              f"p90 {nearest_rank(lengths, 90)}  max {lengths[-1]}  over {LONG_FN}: {len(long)}")
    print(f"\nover {LONG_FN} lines (file:line name length):")
    for rel, line, n, length in long:
        print(f"  {rel}:{line} {n} {length}")
    print(f"\nbinary files (src/bin/**): lines, under {BIN_LIMIT}")
    for f in files:
        if f.parts[0] == "bin":
            print(f"  {f.rel:<36}{f.lines:>6}  {'yes' if f.lines < BIN_LIMIT else 'NO'}")


def report_cycles(files):
    print("\n== 3. import cycles (crate::/super::/self:: paths, outside tests) ==")
    edges = module_graph(files)
    for d in (1, 2, 3, 4):
        cut = {}
        for (a, b), ex in edges.items():
            a, b = a[:d], b[:d]
            if a[:len(b)] == b or b[:len(a)] == a:
                continue
            cut[(a, b)] = min(cut.get((a, b), ex[0]), ex[0])
        succ = {}
        for a, b in cut:
            succ.setdefault(a, []).append(b)
        nodes = {m for e in cut for m in e}
        sccs = sorted(sorted(map(name, s)) for s in tarjan(nodes, succ) if len(s) > 1)
        print(f"\ndepth {d}: {len(nodes)} modules, {len(cut)} edges")
        if not sccs:
            print("  no cycles")
        for scc in sccs:
            print("  cycle: " + ", ".join(scc))
            for (a, b), (rel, line) in sorted(cut.items(), key=lambda e: (name(e[0][0]), name(e[0][1]))):
                if name(a) in scc and name(b) in scc:
                    print(f"    {name(a)} -> {name(b)}  ({rel}:{line})")


ROW = re.compile(r"^\S+ (.+?):\d+-\d+ ~ (.+?):\d+-\d+(?:\s|$)")


def report_duplicates(tree):
    print("\n== 4. duplicates --most 200 --seconds 120 ==")
    cmd = ["duplicates", "--repo", str(tree), "--most", "200", "--seconds", "120"]
    try:
        out = subprocess.run(cmd, capture_output=True, text=True, timeout=600).stdout
    except (OSError, subprocess.TimeoutExpired) as e:
        print(f"could not run duplicates: {e}")
        return
    lines = out.splitlines()
    print(lines[0] if lines else "(no output)")
    rows = [m.groups() for m in map(ROW.match, lines[1:]) if m]
    in_src = [r for r in rows if any(s.startswith("src/") for s in r)]
    both = [r for r in in_src if all(s.startswith("src/") for s in r)]
    print(f"rows {len(rows)}: with a side under src/ {len(in_src)} (both sides {len(both)}), "
          f"rest {len(rows) - len(in_src)}")
    for line in lines[1:]:
        if not ROW.match(line):
            print(line)


def main():
    args = sys.argv[1:]
    if args and args[0] in ("-h", "--help"):
        print(__doc__)
        return
    tree = Path(args[0] if args else Path(__file__).resolve().parent.parent).resolve()
    src = tree / "src"
    if not src.is_dir():
        sys.exit(f"measure.py: no src/ folder in {tree}")
    files = [Source(src, p) for p in sorted(src.rglob("*.rs"))]
    print(f"measure.py: {tree}")
    report_lines(src, files)
    report_functions(files)
    report_cycles(files)
    report_duplicates(tree)


if __name__ == "__main__":
    main()
