"""Count fuzzylite's .fis examples that load, round-trip and match their .fld (docs/fis.md).

Usage: ``python tools/check_fis_examples.py DIR [-v]`` with ``DIR`` the ``examples/`` folder
of github.com/fuzzylite/fuzzylite (GPL: read from a local clone, never copied here). A
``.fld`` row matches within 1e-2 of each output's range (the files print 3 decimals), and
NaN must be NaN in both. Prints one line per file that does not load, round-trip or
match, then the counts.
"""

import sys
from pathlib import Path

import numpy as np

from fuzzynav.fuzzy import Engine

root = Path(sys.argv[1])
verbose = "-v" in sys.argv
files = sorted(root.rglob("*.fis"))
loaded = rt = have = matched = 0
for path in files:
    name = str(path.relative_to(root))
    try:
        e = Engine.from_fis(path.read_text())
    except Exception as exc:
        print(f"LOAD {name}: {type(exc).__name__}: {exc}")
        continue
    loaded += 1
    try:
        if Engine.from_fis(e.to_fis()) == e:
            rt += 1
        else:
            print(f"RT   {name}: differs")
    except Exception as exc:
        print(f"RT   {name}: {type(exc).__name__}: {exc}")
    fld = path.with_suffix(".fld")
    if not fld.exists():
        continue
    have += 1
    lines = fld.read_text().splitlines()
    data = np.array([[float(v) for v in row.split()] for row in lines[1:] if row.strip()])
    n_in = len(e.inputs)
    try:
        out = e.evaluate({v.name: data[:, i] for i, v in enumerate(e.inputs)})
    except Exception as exc:
        print(f"EVAL {name}: {type(exc).__name__}: {exc}")
        continue
    worst = 0.0
    bad = ""
    for j, v in enumerate(e.outputs):
        lo, hi = v.universe
        scale = hi - lo if hi > lo else 1.0
        exp, got = data[:, n_in + j], out[v.name]
        if not np.array_equal(np.isnan(exp), np.isnan(got)):
            rows = int(np.sum(np.isnan(exp) != np.isnan(got)))
            bad += f" nan-mismatch {v.name} ({rows} rows)"
        both = ~np.isnan(exp) & ~np.isnan(got)
        if both.any():
            worst = max(worst, float(np.max(np.abs(exp[both] - got[both])) / scale))
    if worst <= 1e-2 and not bad:
        matched += 1
        if verbose:
            print(f"OK   {name}: {worst:.3g}")
    else:
        print(f"FLD  {name}: worst {worst:.3g}{bad}")
print(f"{len(files)} files: {loaded} load, {rt} round-trip, {have} with .fld, {matched} match")
