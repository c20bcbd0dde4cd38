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
    "scenario": 3,
    "model": 4,
    "planner": 5,
    "physics": 6,
    "sim": 7,
    "render": 8,
    "study": 8,
    "sweep": 9,
    "app": 10,
    "python": 10,
}
INCLUDE = re.compile(r'^\s*#\s*include\s+"([a-z_]+)/')


def module_of(root: pathlib.Path, path: pathlib.Path) -> str:
    parts = path.relative_to(root).parts
    if parts[0] == "src":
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
            if not m or m.group(1) not in LAYER or m.group(1) == mine:
                continue
            if LAYER[m.group(1)] >= LAYER[mine]:
                print(f"{path.relative_to(root)}:{n}: {mine} -> {m.group(1)} runs up or across the layers")
                bad += 1
    print(f"{len(files)} files checked, {bad} include{'s' if bad != 1 else ''} the wrong way")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
