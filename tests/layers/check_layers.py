#!/usr/bin/env python3
"""Fails when a source file includes a module at its own layer or above (docs/architecture.md).

Usage: check_layers.py SOURCE_DIR. Prints every include that runs the wrong way as
file:line: module -> module, and exits 1 if there is one.
"""
import pathlib
import re
import sys

# The layers of docs/architecture.md, bottom (0) to top. A module may include its own headers and
# those of lower layers only; two modules on one layer include neither of each other.
LAYER = {
    "core": 0,
    "image": 1,
    "lattice": 1,
    "cost": 2,
    "planner": 3,  # the interface and the planner libraries (astar/, dstar_lite/, clonal/)
    "scenario": 4,
    "model": 5,
    "planners": 6,  # the registry: src/planner/factory.* and tables.*, above every planner
    "physics": 7,
    "sim": 8,
    "render": 9,
    "study": 9,
    "sweep": 10,
    "app": 11,
    "python": 11,
}
# The registry's files: they sit in src/planner/ but form the layer above the scenario loader.
REGISTRY = {"factory", "tables"}
INCLUDE = re.compile(r'^\s*#\s*include\s+"([a-z_]+)/([a-z_]+)')


def include_module(first: str, second: str) -> str:
    if first == "planner" and second in REGISTRY:
        return "planners"
    return first




def module_of(root: pathlib.Path, path: pathlib.Path) -> str:
    parts = path.relative_to(root).parts
    if parts[0] == "src":
        if parts[1] == "planner" and len(parts) == 3 and path.stem in REGISTRY:
            return "planners"
        return parts[1]
    return parts[0]  # render/, python/


def main() -> int:
    root = pathlib.Path(sys.argv[1])
    files = []
    for top in (root / "src", root / "render", root / "python" / "src"):
        files += [p for p in sorted(top.rglob("*")) if p.suffix in (".h", ".cc")]
    if not files:
        print(f"no sources under {root}", file=sys.stderr)
        return 2
    bad = 0
    for path in files:
        mine = module_of(root, path)
        if mine not in LAYER:
            print(f"{path.relative_to(root)}: module '{mine}' has no layer; add it to LAYER and docs/architecture.md")
            bad += 1
            continue
        for n, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1):
            m = INCLUDE.match(line)
            if not m:
                continue
            theirs = include_module(m.group(1), m.group(2))
            if theirs not in LAYER or theirs == mine:
                continue
            if LAYER[theirs] >= LAYER[mine]:
                print(f"{path.relative_to(root)}:{n}: {mine} -> {theirs} runs up or across the layers")
                bad += 1
    print(f"{len(files)} files checked, {bad} include{'s' if bad != 1 else ''} the wrong way")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
