"""The self costs in a callgrind output file, cost line by cost line: the
one reader of that format for the measuring scripts (issue 33's
`line_shares.py` by source line, `bounds_checks.py` by instruction).

The file is in callgrind's default compressed form:
- `positions:` names the positions of a cost line, `line` (the default)
  or `instr line` (with `--dump-instr=yes`);
- a position is absolute (decimal, or hex after `0x`), relative (`+n`,
  `-n`) or the same as the last (`*`);
- `ob=`/`cob=` name objects, and `fl=`/`fi=`/`fe=`/`cfi=`/`cfl=` files,
  each kind compressed as `(n) name` on first use and `(n)` after;
  `ob=`, `fl=`, `fi=` and `fe=` set what the next cost lines belong to;
- the cost line after `calls=` is the call's inclusive cost, which
  belongs to the callee, so it is skipped (its position still counts).
"""

import re
from typing import Iterator, NamedTuple

NAMED = re.compile(r"\((\d+)\)(?: (.*))?$")


class Cost(NamedTuple):
    """One cost line's self cost: its object, its file (as named, a path),
    its instruction's address (None without `instr` positions), its line
    and its first event's count."""

    obj: str
    file: str
    instr: int | None
    line: int
    cost: int


def costs(path: str) -> Iterator[Cost]:
    """Every self cost line of the callgrind file at `path`, in order."""
    objects: dict[str, str] = {}
    files: dict[str, str] = {}
    kinds = ["line"]
    last = {"instr": 0, "line": 0}
    obj, file, after_call = "?", "?", False

    def named(table: dict[str, str], text: str) -> str:
        m = NAMED.match(text)
        if not m:
            return text
        if m.group(2) is not None:
            table[m.group(1)] = m.group(2)
        return table.get(m.group(1), "?")

    def at(token: str, kind: str) -> int:
        if token == "*":
            return last[kind]
        if token.startswith("0x"):
            return int(token, 16)
        if token[0] in "+-":
            return last[kind] + int(token)
        return int(token)

    with open(path) as f:
        for raw in f:
            text = raw.rstrip("\n")
            if text.startswith("positions:"):
                kinds = text.split(":", 1)[1].split()
            elif text.startswith("ob="):
                obj = named(objects, text[3:])
            elif text.startswith("cob="):
                named(objects, text[4:])
            elif text.startswith(("fl=", "fi=", "fe=")):
                file = named(files, text[3:])
            elif text.startswith(("cfi=", "cfl=")):
                named(files, text[4:])
            elif text.startswith("calls="):
                after_call = True
            elif text[:1].isdigit() or text[:1] in "+-*":
                parts = text.split()
                if len(parts) <= len(kinds):
                    continue
                for kind, token in zip(kinds, parts):
                    last[kind] = at(token, kind)
                if after_call:
                    after_call = False
                    continue
                instr = last["instr"] if "instr" in kinds else None
                yield Cost(obj, file, instr, last["line"], int(parts[len(kinds)]))
