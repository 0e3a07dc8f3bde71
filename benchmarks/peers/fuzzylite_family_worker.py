"""Time pyfuzzylite 8 on one FLL engine (run in the fuzzylite venv, not fuzzynav's).

Reads JSON ``{"fll": ..., "inputs": {name: [...]}, "single": K, "repeats": R}`` from
stdin; writes ``{"batch_ns": ns per point of one vectorised process(), "single_ns": ns per
point of K scalar process() calls, "outputs": {name: [...]}}`` (the batch outputs, for
checking); each time is the median of ``R`` runs (default 1).
"""

from __future__ import annotations

import json
import statistics
import sys
import time

import fuzzylite as fl
import numpy as np


def main() -> int:
    request = json.load(sys.stdin)
    engine = fl.FllImporter().from_string(request["fll"])
    inputs = {k: np.asarray(v, dtype=float) for k, v in request["inputs"].items()}
    n = len(next(iter(inputs.values())))
    repeats = int(request.get("repeats", 1))
    runs = []
    for _ in range(repeats):
        for name, values in inputs.items():
            engine.input_variable(name).value = values
        t0 = time.perf_counter_ns()
        engine.process()
        runs.append((time.perf_counter_ns() - t0) / n)
    batch = statistics.median(runs)
    outputs = {
        o.name: np.atleast_1d(o.value).astype(float).tolist() for o in engine.output_variables
    }
    k = int(request["single"])
    runs = []
    for _ in range(repeats):
        t0 = time.perf_counter_ns()
        for i in range(k):
            for name, values in inputs.items():
                engine.input_variable(name).value = float(values[i])
            engine.process()
        runs.append((time.perf_counter_ns() - t0) / k)
    single = statistics.median(runs)
    json.dump({"batch_ns": batch, "single_ns": single, "outputs": outputs}, sys.stdout)
    return 0


if __name__ == "__main__":
    sys.exit(main())
