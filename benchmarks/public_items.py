"""Counts a crate's public items from its rustdoc HTML (`cargo doc -p CRATE
--no-deps`): the items `all.html` lists (structs, enums, functions,
constants, types, traits, macros, statics) plus, on each type's page, its
inherent methods, associated constants, public fields and variants (trait
implementations not counted). For issue 32's before/after figure:

    cargo doc -p marsim-core --no-deps && python3 benchmarks/public_items.py marsim_core
"""

import re
import sys
from collections import Counter
from pathlib import Path


def count(crate: str, doc: Path = Path("target/doc")) -> Counter:
    root = doc / crate
    listed = re.findall(r'<li><a href="([^"]+)">', (root / "all.html").read_text())
    c = Counter(Path(h).name.split(".")[0] for h in listed)
    for h in listed:
        kind = Path(h).name.split(".")[0]
        if kind not in ("struct", "enum", "union"):
            continue
        page = (root / h).read_text()
        # Inherent items only: what comes before the trait implementations.
        own = page.split('id="trait-implementations"')[0]
        for anchor, name in [
            ("method.", "method"),
            ("associatedconstant.", "associated constant"),
            ("structfield.", "field"),
            ("variant.", "variant"),
        ]:
            c[name] += len(set(re.findall(rf'id="{re.escape(anchor)}([A-Za-z0-9_]+)"', own)))
    return c


if __name__ == "__main__":
    crate = sys.argv[1] if len(sys.argv) > 1 else "marsim_core"
    c = count(crate)
    for k, v in sorted(c.items()):
        print(f"{k:20} {v}")
    print(f"{'total':20} {sum(c.values())}")
