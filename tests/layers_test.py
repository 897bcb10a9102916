#!/usr/bin/env python3
"""The layer order (cmake/Layers.cmake, docs/design.md) holds for every #include: a file of
src/<layer>/ includes only headers of its own layer or of layers below it. A back edge fails this
test, as a back edge in the link graph fails the CMake configure step. Also: no public header of a
model layer includes nlohmann/json (it stays in the .cpp files and in core's JSON reader)."""
import pathlib
import re
import sys

src = pathlib.Path(sys.argv[1]) / "src"
text = (pathlib.Path(sys.argv[1]) / "cmake" / "Layers.cmake").read_text()
m = re.search(r"set\(PIPECLIMB_LAYERS([^)]*)\)", text)
layers = m.group(1).split()
rank = {name: i for i, name in enumerate(layers)}
problems = []
for layer in layers:
    for path in sorted((src / layer).glob("*")):
        if path.suffix not in (".h", ".cpp"):
            continue
        for no, line in enumerate(path.read_text().splitlines(), 1):
            inc = re.match(r'\s*#\s*include\s+"([a-z_]+)/', line)
            if inc and inc.group(1) in rank and rank[inc.group(1)] > rank[layer]:
                problems.append(f"{path.relative_to(src)}:{no}: layer {layer} includes {inc.group(1)}, "
                                f"which is above it")
            if path.suffix == ".h" and layer != "core" and "nlohmann/json" in line:
                problems.append(f"{path.relative_to(src)}:{no}: a public header of {layer} includes nlohmann")
for p in problems:
    print(p)
print(f"layers: {len(layers)} ({' < '.join(layers)}); {len(problems)} problems")
sys.exit(1 if problems else 0)
