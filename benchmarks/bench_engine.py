"""Speed and accuracy of fuzzynav's fuzzy engine against its Python peers (issue 2).

Run ``make bench``, i.e.::

    FUZZYNAV_FUZZYLITE_PYTHON=.venv-fuzzylite/bin/python .venv/bin/python benchmarks/bench_engine.py

In one run, on both paper systems (SPEC section 4: ``go_to_target``, ``avoid_obstacle``):

- **fuzzynav**, loaded by name from its packaged FLL files; its batched path also with
  each kernel backend (``fuzzynav.kernels``: numpy, and the numba twin of
  ``fuzzynav[fast]`` when installed), one evaluation on 1-point arrays and the batch;
- **pyfuzzylite**, built by its own FLL importer from the same packaged FLL text, run in its
  own venv (it needs numpy<2) by ``peers/fuzzylite_worker.py``, which times inside that
  process and prints JSON; once with its default ``Centroid`` resolution (1000, the
  configuration the issue's targets quote) and once with the FLL file's (10001);
- **scikit-fuzzy** (``skfuzzy.control``, every universe sampled at 1001 points; it has no
  default: the user always supplies the samples);
- **simpful** (Mamdani, its default 1000 ``subdivisions`` of the output universe).

Measured:

1. one evaluation with scalar inputs, the Python call included (set inputs + compute + read
   the output), median of ``REPEATS`` timeit runs, microseconds;
2. a batch of ``BATCH_SIZE`` random inputs (uniform over the universes): fuzzynav in one
   ``evaluate`` call, pyfuzzylite in its vectorised mode (numpy arrays as input values,
   ``process()`` per chunk of ``FL_CHUNK`` rows, the median chunk), in ns per evaluation;
   scikit-fuzzy and simpful have no batch mode, so a Python loop over the first
   ``LOOP_SIZE`` is timed (in blocks of ``LOOP_BLOCK``, the median block);
3. accuracy: max absolute error over a ``GRID_POINTS`` x ``GRID_POINTS`` grid of the input
   universes (ends and centre included) against ``peers.reference`` (200,001-point
   trapezoid integration of the Mamdani centroid, pure numpy, independent of fuzzynav's
   engine). 43, not 41: a 41-point grid falls exactly on scikit-fuzzy's 1001 universe
   samples (1000 / 40 = 25 steps), where its input interpolation is exact, and would hide
   its error (0.01 rad/s at phi_g = 1, say).

Every peer is first checked against the reference at a few hand-picked points (no rule
fired, the phi_o = 0 tie-break, saturation, interior); an error above
``PEER_TOLERANCE`` means the peer was mis-built and stops the run. The Markdown table is
printed and written to ``benchmarks/results/engine.md`` with the machine and the date.

A second table, in the same run, puts fuzzynav beside pyfuzzylite on engine families beyond
the paper's Mamdani systems: two engines written here (not fuzzylite's GPL examples), a
Takagi-Sugeno engine (:data:`TAKAGI_SUGENO`: Linear and Constant terms, WeightedAverage)
and a hedged Mamdani engine (:data:`HEDGED`: very, somewhat, not, extremely; Gaussian
inputs, Triangle outputs, AlgebraicProduct/AlgebraicSum, default nan). One evaluation:
``Engine.evaluate_scalar`` against pyfuzzylite's scalar ``process()`` over
``FAMILY_SINGLE`` points; batch: one ``Engine.evaluate`` call against one vectorised
``process()`` on ``FAMILY_BATCH`` points; each the median of ``FAMILY_REPEATS`` runs (by
``peers/fuzzylite_family_worker.py`` in pyfuzzylite's venv). The outputs are checked
against each other first (Takagi-Sugeno to 1e-9; the hedged Mamdani to fuzzylite's
resolution, 1e-3 of the range) and a larger difference stops the run.
"""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from peers.paper_systems import PAPER_SYSTEMS, System
from peers.reference import centroid, check_closed_forms, self_consistency
from peers.report import Row, render
from peers.timing import (
    load_average,
    machine_description,
    median_block_seconds,
    median_call_seconds,
    once_seconds,
)

FloatArray = NDArray[np.float64]
PeerFn = Callable[[Mapping[str, float]], float]
"""A peer's one evaluation: input name -> value in, the output [rad/s] out."""

FAMILY_BATCH = 5_000
FAMILY_SINGLE = 200
FAMILY_REPEATS = 5

TAKAGI_SUGENO = """Engine: ts_demo
InputVariable: a
  range: 0.0 10.0
  lock-range: true
  term: low Ramp 10.0 0.0
  term: mid Triangle 0.0 5.0 10.0
  term: high Ramp 0.0 10.0
InputVariable: b
  range: -1.0 1.0
  lock-range: true
  term: neg Gaussian -1.0 0.6
  term: pos Gaussian 1.0 0.6
OutputVariable: y
  range: -20.0 20.0
  lock-range: false
  aggregation: none
  defuzzifier: WeightedAverage TakagiSugeno
  default: nan
  lock-previous: false
  term: flat Constant 1.5
  term: rise Linear 1.0 2.0 0.5
  term: fall Linear -1.0 0.5 3.0
RuleBlock: rules
  conjunction: AlgebraicProduct
  disjunction: Maximum
  implication: none
  activation: General
  rule: if a is low and b is neg then y is fall
  rule: if a is mid then y is flat
  rule: if a is high or b is pos then y is rise
  rule: if a is high and b is neg then y is fall with 0.5
"""

HEDGED = """Engine: hedged_demo
InputVariable: a
  range: 0.0 10.0
  lock-range: true
  term: low Gaussian 0.0 2.5
  term: mid Gaussian 5.0 2.0
  term: high Gaussian 10.0 2.5
InputVariable: b
  range: 0.0 1.0
  lock-range: true
  term: small Triangle 0.0 0.0 0.6
  term: large Triangle 0.4 1.0 1.0
OutputVariable: z
  range: 0.0 30.0
  lock-range: false
  aggregation: Maximum
  defuzzifier: Centroid
  default: nan
  lock-previous: false
  term: little Triangle 0.0 5.0 12.0
  term: some Triangle 8.0 15.0 22.0
  term: much Triangle 18.0 25.0 30.0
RuleBlock: rules
  conjunction: AlgebraicProduct
  disjunction: AlgebraicSum
  implication: Minimum
  activation: General
  rule: if a is very low or b is extremely small then z is little
  rule: if a is somewhat mid and b is not small then z is some
  rule: if a is very very high then z is much
  rule: if a is not extremely mid and b is somewhat large then z is much with 0.5
"""

SEED = 20261214
GRID_POINTS = 43  # odd: the centre is on it; 41 would sit exactly on skfuzzy's samples
BATCH_SIZE = 100_000
LOOP_SIZE = 1_000
FL_CHUNK = 1_000  # best of 100 ... 20,000 rows per process() measured for pyfuzzylite
FL_FLL_BATCH = 4_000  # pyfuzzylite at Centroid 10001: ~0.2-0.8 ms/eval; 100,000 = minutes
REPEATS = 15  # many short runs: the median then skips other processes' bursts of work
MIN_TIME = 0.02  # [s] per timeit run
LOOP_BLOCK = 100  # the loops are timed in blocks of this many; median block
PEER_TOLERANCE = 0.05  # [rad/s], 0.5 % of the output range: far above discretisation
HERE = Path(__file__).resolve().parent
RESULTS = HERE / "results" / "engine.md"

SCALAR_POINTS = {"go_to_target": (0.3, 0.5), "avoid_obstacle": (0.8, -0.05)}
"""Inputs of the one-evaluation timing: two rules fire (go_to_target), all three (avoid)."""

CHECK_POINTS = {
    "go_to_target": [(0.3, 1.0), (0.0, 0.0), (0.3, 0.5), (0.1, -0.7), (0.5, -3.0)],
    "avoid_obstacle": [(math.pi / 2, 0.0), (0.8, -0.05), (0.0, 0.0), (1.2, 2.0), (0.4, -1.5)],
}
"""Sanity points: saturation, no rule fired (0, 0), interior, the phi_o = 0 tie-break."""


@dataclass(frozen=True, slots=True)
class Case:
    """One paper system with its inputs and reference outputs.

    Attributes:
        system: the SPEC transcription (names, universes).
        fll: the packaged FLL text (what fuzzynav and pyfuzzylite load).
        grid: one flat array per input, the grid's ``GRID_POINTS**2`` points.
        grid_reference: reference outputs on the grid [rad/s].
        checks: sanity points, one tuple of inputs each; ``check_reference`` their outputs.
        batch: one array of ``BATCH_SIZE`` random inputs per input variable.
        reference_consistency: max |reference(200,001) - reference(100,001)| on the grid.
    """

    system: System
    fll: str
    grid: tuple[NDArray[np.float64], ...]
    grid_reference: NDArray[np.float64]
    checks: tuple[tuple[float, ...], ...]
    check_reference: NDArray[np.float64]
    batch: tuple[NDArray[np.float64], ...]
    reference_consistency: float

    @property
    def names(self) -> list[str]:
        """Input names, in the order of ``grid``, ``batch`` and the check tuples."""
        return [v.name for v in self.system.inputs]

    def mapping(self, values: tuple[float, ...]) -> dict[str, float]:
        """Input name -> value for one point."""
        return dict(zip(self.names, values, strict=True))

    def grid_points(self) -> list[dict[str, float]]:
        """The grid as a list of input mappings (for the scalar-only peers)."""
        return [self.mapping(p) for p in zip(*(g.tolist() for g in self.grid), strict=True)]


def build_case(system: System, rng: np.random.Generator) -> Case:
    """Grid, batch (drawn from ``rng``), reference values and FLL text for ``system``."""
    axes = [np.linspace(*v.universe, GRID_POINTS) for v in system.inputs]
    grid = tuple(g.ravel() for g in np.meshgrid(*axes, indexing="ij"))
    names = [v.name for v in system.inputs]
    grid_mapping = dict(zip(names, grid, strict=True))
    checks = tuple(CHECK_POINTS[system.name])
    check_mapping = {n: np.array([c[i] for c in checks]) for i, n in enumerate(names)}
    batch = tuple(rng.uniform(*v.universe, BATCH_SIZE) for v in system.inputs)
    fll = resources.files("fuzzynav.fuzzy").joinpath("data", f"{system.name}.fll").read_text()
    return Case(
        system,
        fll,
        grid,
        centroid(system, grid_mapping),
        checks,
        centroid(system, check_mapping),
        batch,
        self_consistency(system, grid_mapping),
    )


def max_error(values: NDArray[np.float64], reference: NDArray[np.float64]) -> float:
    """Max absolute difference [rad/s]."""
    return float(np.max(np.abs(np.asarray(values, dtype=np.float64) - reference)))


def require_close(label: str, case: Case, values: list[float]) -> None:
    """Stop the run when a peer misses the reference at the sanity points (a mis-build)."""
    error = np.abs(np.asarray(values) - case.check_reference)
    worst = int(np.argmax(error))
    if error[worst] > PEER_TOLERANCE:
        raise SystemExit(
            f"bench_engine: {label} on {case.system.name}: expected the reference "
            f"{case.check_reference[worst]:.6f} at {case.mapping(case.checks[worst])}, "
            f"got {values[worst]:.6f} (error {error[worst]:.3g} > {PEER_TOLERANCE}): "
            "the peer is mis-built"
        )


def measure_fuzzynav(cases: list[Case]) -> list[Row]:
    """fuzzynav: ``evaluate_scalar`` and ``evaluate`` on 0-d inputs, one batch call, grid."""
    import fuzzynav
    from fuzzynav.fuzzy.systems import load_system

    fast: dict[str, float] = {}
    zero_d: dict[str, float] = {}
    batch: dict[str, float] = {}
    errors: dict[str, float] = {}
    for case in cases:
        name, out = case.system.name, case.system.output.name
        engine = load_system(name)
        point = case.mapping(SCALAR_POINTS[name])
        inputs = dict(zip(case.names, case.batch, strict=True))

        def one_fast(e: Any = engine, p: dict[str, float] = point, o: str = out) -> float:
            return float(e.evaluate_scalar(p)[o])

        def one_zero_d(e: Any = engine, p: dict[str, float] = point, o: str = out) -> float:
            return float(e.evaluate(p)[o])

        def one_batch(e: Any = engine, x: dict[str, FloatArray] = inputs) -> object:
            return e.evaluate(x)

        fast[name] = median_call_seconds(one_fast, REPEATS, MIN_TIME)
        zero_d[name] = median_call_seconds(one_zero_d, REPEATS, MIN_TIME)
        batch[name] = once_seconds(one_batch, REPEATS) / BATCH_SIZE
        # accuracy of both paths: one vectorised call on the grid, and a scalar loop
        grid = engine.evaluate(dict(zip(case.names, case.grid, strict=True)))[out]
        loop = np.array([engine.evaluate_scalar(p)[out] for p in case.grid_points()])
        errors[name] = max(
            max_error(grid, case.grid_reference), max_error(loop, case.grid_reference)
        )
    version = fuzzynav.__version__
    return [
        Row("fuzzynav", version, fast, batch, "one `evaluate` call", errors, True),
        Row("fuzzynav, `evaluate` on 0-d inputs", version, zero_d, None, "", None),
        *measure_kernels(cases),
    ]


def measure_kernels(cases: list[Case]) -> list[Row]:
    """fuzzynav's batched path, numpy beside numba (issue 12): ``evaluate`` on 1-point
    arrays (the whole batched path for one point) and on the batch; the numba outputs must
    equal numpy's bit for bit, else the run stops. No rows without numba."""
    import fuzzynav
    from fuzzynav import kernels
    from fuzzynav.fuzzy.systems import load_system

    try:
        kernels.use("numba")
    except kernels.KernelsError as error:
        print(f"  numba rows left out: {error}", flush=True)
        return []
    rows = []
    for backend in kernels.BACKENDS:
        kernels.use(backend)
        one: dict[str, float] = {}
        batch: dict[str, float] = {}
        errors: dict[str, float] = {}
        for case in cases:
            name, out = case.system.name, case.system.output.name
            engine = load_system(name)
            point = {k: np.array([v]) for k, v in case.mapping(SCALAR_POINTS[name]).items()}
            inputs = dict(zip(case.names, case.batch, strict=True))
            engine.evaluate(inputs)  # compiles (or loads the compiled cache) once

            def one_array(e: Any = engine, p: dict[str, FloatArray] = point) -> object:
                return e.evaluate(p)

            def one_batch(e: Any = engine, x: dict[str, FloatArray] = inputs) -> object:
                return e.evaluate(x)

            one[name] = median_call_seconds(one_array, REPEATS, MIN_TIME)
            batch[name] = once_seconds(one_batch, REPEATS) / BATCH_SIZE
            grid = engine.evaluate(dict(zip(case.names, case.grid, strict=True)))[out]
            errors[name] = max_error(grid, case.grid_reference)
            kernels.use("numpy")
            expected = engine.evaluate(inputs)[out]
            kernels.use(backend)
            if not np.array_equal(engine.evaluate(inputs)[out], expected):
                raise SystemExit(f"bench_engine: {backend} kernels differ from numpy on {name}")
        label = f"fuzzynav, {backend} kernels: `evaluate` on 1-point arrays / batch"
        rows.append(Row(label, fuzzynav.__version__, one, batch, "one `evaluate` call", errors))
    kernels.use("numpy")
    return rows


def measure_python_peer(
    label: str,
    version: str,
    factory: Callable[[System], PeerFn],
    cases: list[Case],
) -> Row:
    """A scalar-only peer (scikit-fuzzy, simpful): checks, one eval, a loop, the grid."""
    scalar: dict[str, float] = {}
    batch: dict[str, float] = {}
    errors: dict[str, float] = {}
    for case in cases:
        name = case.system.name
        peer = factory(case.system)
        require_close(label, case, [peer(case.mapping(c)) for c in case.checks])
        point = case.mapping(SCALAR_POINTS[name])
        loop = [
            case.mapping(x) for x in zip(*(b[:LOOP_SIZE].tolist() for b in case.batch), strict=True)
        ]

        def one(f: PeerFn = peer, p: dict[str, float] = point) -> float:
            return f(p)

        scalar[name] = median_call_seconds(one, REPEATS, MIN_TIME)
        blocks = [loop[i : i + LOOP_BLOCK] for i in range(0, LOOP_SIZE, LOOP_BLOCK)]
        batch[name] = median_block_seconds(peer, blocks) / LOOP_BLOCK
        grid = np.array([peer(p) for p in case.grid_points()])
        errors[name] = max_error(grid, case.grid_reference)
    note = f"Python loop over {LOOP_SIZE:,} inputs, timed in blocks of {LOOP_BLOCK}, median block"
    return Row(label, version, scalar, batch, note, errors)


def run_worker(python: str, name: str, request: Mapping[str, Any]) -> Any:
    """Run ``peers/NAME`` in pyfuzzylite's interpreter with ``request`` as JSON; its answer."""
    worker = HERE / "peers" / name
    done = subprocess.run(
        [python, str(worker)],
        input=json.dumps(request),
        capture_output=True,
        text=True,
        check=False,
    )
    if done.returncode != 0:
        raise SystemExit(f"bench_engine: {worker.name} failed:\n{done.stderr.strip()}")
    return json.loads(done.stdout)


def measure_fuzzylite(cases: list[Case]) -> tuple[list[Row], dict[str, str]]:
    """pyfuzzylite, through ``peers/fuzzylite_worker.py`` in its own interpreter."""
    python = os.environ.get("FUZZYNAV_FUZZYLITE_PYTHON", "")
    if not python or not Path(python).exists():
        raise SystemExit(
            "bench_engine: expected FUZZYNAV_FUZZYLITE_PYTHON to name pyfuzzylite's python, "
            f"got {python!r}; run `make bench` (it creates .venv-fuzzylite)"
        )
    variants = [
        {"label": "default", "resolution": "default", "batch_size": BATCH_SIZE},
        {"label": "fll", "resolution": "fll", "batch_size": FL_FLL_BATCH},
    ]
    request = {
        "repeats": REPEATS,
        "min_time": MIN_TIME,
        "chunk": FL_CHUNK,
        "variants": variants,
        "systems": [
            {
                "name": c.system.name,
                "fll": c.fll,
                "inputs": c.names,
                "output": c.system.output.name,
                "scalar_point": list(SCALAR_POINTS[c.system.name]),
                "check_points": [list(p) for p in c.checks],
                "grid": [g.tolist() for g in c.grid],
                "batch": [b.tolist() for b in c.batch],
            }
            for c in cases
        ],
    }
    answer = run_worker(python, "fuzzylite_worker.py", request)
    by_case = {c.system.name: c for c in cases}
    rows = []
    for variant in variants:
        results = [r for r in answer["results"] if r["label"] == variant["label"]]
        resolution = {r["resolution"] for r in results}
        label = f"pyfuzzylite, Centroid {'/'.join(map(str, sorted(resolution)))}"
        label += " (its default)" if variant["label"] == "default" else " (as in our FLL)"
        errors = {}
        for r in results:
            case = by_case[r["system"]]
            require_close(label, case, r["check"])
            errors[r["system"]] = max_error(np.array(r["grid"]), case.grid_reference)
        size = results[0]["batch_size"]
        rows.append(
            Row(
                label,
                answer["version"],
                {r["system"]: r["scalar_us"] * 1e-6 for r in results},
                {r["system"]: r["batch_ns"] * 1e-9 for r in results},
                f"vectorised, {size:,} inputs in chunks of {FL_CHUNK:,}, median chunk",
                errors,
            )
        )
    meta = {"pyfuzzylite interpreter": f"python {answer['python']}, numpy {answer['numpy']}"}
    return rows, meta


def measure_families(rng: np.random.Generator) -> str:
    """fuzzynav beside pyfuzzylite on :data:`TAKAGI_SUGENO` and :data:`HEDGED` (a table)."""
    from fuzzynav.fuzzy import Engine

    python = os.environ.get("FUZZYNAV_FUZZYLITE_PYTHON", "")
    lines = [
        "| engine | fuzzynav one eval [us] | pyfuzzylite one eval [us] | ratio "
        "| fuzzynav batch [ns/eval] | pyfuzzylite batch [ns/eval] | ratio | max diff |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for label, fll, tolerance in (
        ("Takagi-Sugeno (`ts_demo`)", TAKAGI_SUGENO, 1e-9),
        ("hedged Mamdani (`hedged_demo`)", HEDGED, 1e-3 * 30.0),
    ):
        engine = Engine.from_fll(fll)
        inputs = {v.name: rng.uniform(*v.universe, FAMILY_BATCH) for v in engine.inputs}
        request = {
            "fll": fll,
            "inputs": {k: v.tolist() for k, v in inputs.items()},
            "single": FAMILY_SINGLE,
            "repeats": FAMILY_REPEATS,
        }
        theirs = run_worker(python, "fuzzylite_family_worker.py", request)
        out = engine.outputs[0].name
        ours = engine.evaluate(inputs)[out]
        expected = np.asarray(theirs["outputs"][out], dtype=np.float64)
        diff = float(np.nanmax(np.abs(ours - expected)))
        if diff > tolerance or not np.array_equal(np.isnan(ours), np.isnan(expected)):
            raise SystemExit(f"bench_engine: {engine.name}: pyfuzzylite differs by {diff:.3g}")
        points = [{k: float(v[i]) for k, v in inputs.items()} for i in range(FAMILY_SINGLE)]

        def singles(e: Any = engine, ps: list[dict[str, float]] = points) -> None:
            for p in ps:
                e.evaluate_scalar(p)

        def batch(e: Any = engine, x: dict[str, FloatArray] = inputs) -> object:
            return e.evaluate(x)

        single_ns = once_seconds(singles, FAMILY_REPEATS) / FAMILY_SINGLE * 1e9
        batch_ns = once_seconds(batch, FAMILY_REPEATS) / FAMILY_BATCH * 1e9
        fs, fb = float(theirs["single_ns"]), float(theirs["batch_ns"])
        lines.append(
            f"| {label} | {single_ns / 1e3:.1f} | {fs / 1e3:.1f} | {fs / single_ns:.1f}x "
            f"| {batch_ns:,.0f} | {fb:,.0f} | {fb / batch_ns:.1f}x | {diff:.2g} |"
        )
    return "\n".join(lines)


def main() -> int:
    """Measure everything, print the table, write ``benchmarks/results/engine.md``."""
    try:
        from peers.skfuzzy_peer import SKFUZZY_POINTS, SkfuzzyPeer
    except ModuleNotFoundError as error:
        raise SystemExit(
            f"bench_engine: scikit-fuzzy's control API needs {error.name!r}, which "
            f"{sys.executable} lacks (add it to the test extras in pyproject.toml)"
        ) from error
    from peers.simpful_peer import SIMPFUL_SUBDIVISIONS, SimpfulPeer

    start = time.perf_counter()

    def stage(what: str) -> None:
        print(f"[{time.perf_counter() - start:5.1f} s] {what} ...", flush=True)

    load_at_start = load_average()
    rng = np.random.default_rng(SEED)
    stage("the grid, the batch and the 200,001-point references")
    closed_form_error = check_closed_forms(PAPER_SYSTEMS)
    cases = [build_case(PAPER_SYSTEMS[n], rng) for n in ("go_to_target", "avoid_obstacle")]

    rows: list[Row] = []
    fuzzynav_problem = ""
    stage("fuzzynav")
    try:
        rows += measure_fuzzynav(cases)
    except Exception as error:  # report the engine's state, measure the peers anyway
        fuzzynav_problem = f"{type(error).__name__}: {error}"
        print(f"  fuzzynav unavailable: {fuzzynav_problem}", flush=True)
    stage("pyfuzzylite (in its venv)")
    fl_rows, meta = measure_fuzzylite(cases)
    rows += fl_rows
    stage("scikit-fuzzy")
    rows.append(
        measure_python_peer(
            f"scikit-fuzzy, {SKFUZZY_POINTS}-point universes",
            SkfuzzyPeer.version,
            SkfuzzyPeer,
            cases,
        )
    )
    stage("simpful")
    rows.append(
        measure_python_peer(
            f"simpful, {SIMPFUL_SUBDIVISIONS} subdivisions (its default)",
            SimpfulPeer.version,
            SimpfulPeer,
            cases,
        )
    )

    stage("engine families: Takagi-Sugeno and hedged, fuzzynav beside pyfuzzylite")
    families = measure_families(rng)

    stage("done")
    machine = machine_description(load_at_start, meta)
    consistency = " / ".join(f"{c.reference_consistency:.1e}" for c in cases)
    method = (
        "One eval: scalar inputs, the Python call included (set inputs, compute, read the "
        f"output as a float), median of {REPEATS} timeit runs. Ratios: the peer's time over "
        "fuzzynav's (`evaluate_scalar` for one eval; one `evaluate` call on "
        f"{BATCH_SIZE:,} random inputs for the batch). Max error: over a {GRID_POINTS} x "
        f"{GRID_POINTS} grid of the input universes, against a 200,001-point trapezoid "
        "integration of the Mamdani centroid (`benchmarks/peers/reference.py`, pure numpy, "
        "independent of fuzzynav's engine; it matches hand-worked closed forms such as 10/3 "
        f"and 25/42 to {closed_form_error:.0e}), whose own error is about a third of "
        f"|ref(200,001) - ref(100,001)| = {consistency} rad/s: errors near 1e-10 are the "
        "reference's, not the library's."
    )
    busiest = max(float(load_at_start.split()[0]), os.getloadavg()[0])
    cores = os.cpu_count() or 1
    if busiest > cores - 0.5:
        method += (
            f" This machine was busy during the run (1-minute load up to {busiest:.1f} on "
            f"{cores} cores): absolute times are inflated; the ratios, taken in one run, "
            "less so."
        )
    text = render(rows, machine, method, fuzzynav_problem)
    text += (
        "\n## Engine families beyond the paper's systems\n\n"
        f"Same run and machine. One eval: `evaluate_scalar` over {FAMILY_SINGLE} random points "
        f"against pyfuzzylite's scalar `process()`; batch: one call on {FAMILY_BATCH:,} points "
        "against one vectorised `process()`; medians of "
        f"{FAMILY_REPEATS} runs. Ratio: pyfuzzylite's time over fuzzynav's. Max diff: "
        "between the two libraries' batch outputs (pyfuzzylite's Centroid resolution is "
        "1000).\n\n" + families + "\n"
    )
    print()
    print(text)
    RESULTS.parent.mkdir(parents=True, exist_ok=True)
    RESULTS.write_text(text, encoding="utf-8")
    print(f"written to {RESULTS.relative_to(HERE.parent)}")
    return 1 if fuzzynav_problem else 0


if __name__ == "__main__":
    raise SystemExit(main())
