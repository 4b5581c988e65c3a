#!/usr/bin/python3
"""ctest house.layers: engine/'s folders are layers, each including only itself and the layers below it
(README, Architecture), so the include graph has no cycle and nothing points up. Fails naming each
include that points up. Usage: check_layers.py SOURCE_DIR"""
import pathlib
import re
import sys

# Bottom to top. A folder may include its own headers and those of any folder to its left.
LAYERS = ["core", "neighbor", "contact", "integrate", "scene", "sim", "setup", "observe", "io", "app",
          "campaign", "cli", "bench"]

engine = pathlib.Path(sys.argv[1]) / "engine"
rank = {name: k for k, name in enumerate(LAYERS)}
include = re.compile(r'^\s*#\s*include\s+"([a-z_]+)/')
bad, unknown = [], set()
for path in sorted(engine.rglob("*.[ch]pp")):
    layer = path.relative_to(engine).parts[0]
    if layer not in rank:
        unknown.add(layer)
        continue
    for line_no, line in enumerate(path.read_text().splitlines(), 1):
        m = include.match(line)
        if not m:
            continue
        target = m.group(1)
        if target not in rank:
            unknown.add(target)
        elif rank[target] > rank[layer]:
            bad.append(f"{path.relative_to(engine.parent)}:{line_no}: {layer}/ includes {target}/, a layer above it")
if unknown:
    bad.append("folders not in the layer list (tests/house/check_layers.py): " + ", ".join(sorted(unknown)))
if bad:
    print("\n".join(bad))
    sys.exit(1)
print("house.layers: engine/'s includes respect " + " < ".join(LAYERS))
