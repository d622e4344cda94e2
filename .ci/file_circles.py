"""No circles of files in any crate (issue 32): within each crate, file A
depends on file B when A's code (not its comments) names a path into B
(`crate::x::y`, `super::y`, `self::y`, or a `mod y;` child's items used by
name through those). A file and its parent module count as one room.
A strongly connected group of two or more files is a
circle; this lists each and exits 1 if there is any.

    python3 .ci/file_circles.py            # every crate under crates/
"""

import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def module_of(src: Path, f: Path) -> tuple:
    """The module path of file `f` under `src` (lib.rs / main.rs: ())."""
    rel = f.relative_to(src).with_suffix("")
    parts = list(rel.parts)
    if parts[-1] in ("mod", "lib", "main"):
        parts = parts[:-1]
    return tuple(parts)


def code_lines(text: str) -> str:
    """The text without comments, and without `#[cfg(test)]` test modules
    (a test may use its parent's siblings freely)."""
    text = text.split("#[cfg(test)]\nmod tests")[0]
    out = []
    for line in text.splitlines():
        s = line.strip()
        if s.startswith("//"):
            continue
        out.append(line.split("//")[0] if "://" not in line else line)
    return "\n".join(out)


def crate_graph(src: Path) -> dict:
    files = sorted(src.rglob("*.rs"))
    mods = {module_of(src, f): f for f in files}
    graph = {f: set() for f in files}
    for f in files:
        here = module_of(src, f)
        text = code_lines(f.read_text())
        # Paths: crate::a::b, super::a, self::a (also inside use {...}).
        for m in re.finditer(r"\b(crate|super|self)((?:::[a-z_][a-z0-9_]*)+)", text):
            head, rest = m.group(1), [p for p in m.group(2).split("::") if p]
            if head == "crate":
                base = ()
            elif head == "super":
                base = here[:-1]
            else:
                base = here
            path = base + tuple(rest)
            # The deepest module the path names.
            while path and path not in mods:
                path = path[:-1]
            target = mods.get(path)
            # A module and its own children are one room: a child naming
            # its parent (`super::App`) is no circle.
            if target is not None and target != f and path != here[: len(path)]:
                graph[f].add(target)
        # Grouped imports: crate::{a::x, b}
        for m in re.finditer(r"\bcrate::\{([^}]*)\}", text):
            for item in m.group(1).split(","):
                first = item.strip().split("::")[0]
                target = mods.get((first,))
                if target is not None and target != f:
                    graph[f].add(target)
    return graph


def circles(graph: dict) -> list:
    """Tarjan's strongly connected components of two or more files."""
    index, low, on, stack, out = {}, {}, set(), [], []
    counter = [0]

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in sorted(graph[v]):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    sys.setrecursionlimit(10000)
    for v in sorted(graph):
        if v not in index:
            visit(v)
    return out


def main() -> int:
    found = 0
    for src in sorted(ROOT.glob("crates/*/src")):
        for comp in circles(crate_graph(src)):
            found += 1
            names = " <-> ".join(str(p.relative_to(src)) for p in comp)
            print(f"circle in {src.parent.name}: {names}")
    if found:
        print(f"{found} circle(s) of files")
        return 1
    print("no circles of files")
    return 0


if __name__ == "__main__":
    sys.exit(main())
