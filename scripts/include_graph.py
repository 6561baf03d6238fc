#!/usr/bin/env python3
"""The include graph of include/strapdown/ by floors, the way the data flows
(docs/library.md): the root headers (types, so3, errors, pack, random,
parallel, version), nominal/, instruments/, propagation/, analysis/, io/
(the compiled library's headers), and the umbrella strapdown.hpp.
A header includes only headers of its own floor or a lower one; each
include of a higher floor is a back-arrow.

    scripts/include_graph.py [ROOT]

Prints every back-arrow and their count; exit 1 if there is any.
"""
import pathlib
import re
import sys

FLOORS = {"nominal": 1, "instruments": 2, "propagation": 3, "analysis": 4, "io": 5}
TOP = {"strapdown.hpp": 6}


def floor(rel):
    parts = rel.split("/")
    return TOP.get(parts[0], 0) if len(parts) == 1 else FLOORS[parts[0]]


def main():
    root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else pathlib.Path(__file__).resolve().parent.parent)
    headers = root / "include" / "strapdown"
    arrows = []
    for p in sorted(headers.rglob("*.hpp")):
        rel = p.relative_to(headers).as_posix()
        for m in re.finditer(r'#include "strapdown/([^"]+)"', p.read_text()):
            if floor(m.group(1)) > floor(rel):
                arrows.append(f"{rel} -> {m.group(1)}")
    for a in arrows:
        print("back-arrow:", a)
    print(f"{len(arrows)} back-arrows in {headers}")
    return 1 if arrows else 0


if __name__ == "__main__":
    sys.exit(main())
