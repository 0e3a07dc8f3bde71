"""``fuzzynav run``: the three files, the summary line, and bad input as exit code 2."""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path

import numpy as np
import pytest

from fuzzynav.cli import main
from fuzzynav.cli.run import format_summary, metrics_json, parse_set
from fuzzynav.controllers.registry import make_controller
from fuzzynav.scenarios.loader import load_scenario
from fuzzynav.sim import simulate

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"
#: The metric keys of SPEC section 8, spelled as the SPEC spells them.
SPEC_KEYS = {
    "outcome", "time", "path_length", "path_ratio", "min_clearance", "mean_clearance",
    "max_deviation", "mean_abs_curvature", "max_abs_curvature", "rms_turn_accel", "stops",
    "steps", "compute_us_per_step", "omega_tv", "curvature_tv", "omega_jumps",
    "avoidance_intervals", "excess_deviation", "detour_radius", "initial_turn",
}  # fmt: skip
OUTCOMES = {"reached", "collision", "timeout", "stuck"}
FILES = ("trajectory.csv", "trajectory.json", "metrics.json", "trajectory.png")

SCENE = """\
name = "{name}"
dt = 0.01
time_limit = {time_limit}

[start]
x = 0.0
y = 0.0

[goal]
x = 1.0
y = 0.0
{obstacles}
[controller]
name = "spf"
"""


def _read_csv(path: Path) -> tuple[list[str], np.ndarray]:
    lines = [ln for ln in path.read_text(encoding="utf-8").splitlines() if not ln.startswith("#")]
    rows = list(csv.reader(lines))
    return rows[0], np.array(rows[1:], dtype=np.float64)


def _strict_json(path: Path) -> dict[str, object]:
    def refuse(token: str) -> object:
        raise AssertionError(f"non-JSON number {token} in {path}")

    data: dict[str, object] = json.loads(path.read_text(encoding="utf-8"), parse_constant=refuse)
    return data


def _run(argv: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str, str]:
    # --quiet: progress lines appear when a run takes over a second, which depends on the
    # machine's load (tests/cli/test_robustness.py checks them); here stderr is for errors.
    code = main([*argv, "--quiet"] if argv[:1] == ["run"] else argv)
    captured = capsys.readouterr()
    return code, captured.out, captured.err


def test_run_writes_trajectory_metrics_and_plot(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "a"
    code, stdout, stderr = _run(["run", "paper/a", "--out", str(out)], capsys)
    assert (code, stderr) == (0, "")
    assert all((out / name).is_file() for name in FILES)

    png = out / "trajectory.png"
    assert png.read_bytes()[:8] == PNG_MAGIC
    import matplotlib.image

    image = matplotlib.image.imread(png)
    assert image.ndim == 3
    assert image.shape[0] > 100
    assert image.shape[1] > 100

    header, table = _read_csv(out / "trajectory.csv")
    assert header[:6] == ["t", "x", "y", "theta", "v", "omega"]
    # One row per control step including the start: the same run in-process agrees row
    # for row, bit for bit (the file holds round-trippable floats).
    scenario = load_scenario("paper/a")
    expected = simulate(scenario, make_controller(scenario.controller.name))
    assert table.shape == (len(expected), len(header))
    for j, name in enumerate(header[:6]):
        np.testing.assert_array_equal(table[:, j], expected[name])
    np.testing.assert_allclose(np.diff(table[:, 0]), scenario.dt, rtol=1e-9)

    metrics = _strict_json(out / "metrics.json")
    assert set(metrics) == SPEC_KEYS
    assert metrics["outcome"] == expected.outcome
    assert metrics["steps"] == len(expected) - 1
    assert metrics["time"] == pytest.approx(table[-1, 0])
    for key in SPEC_KEYS - {"outcome"}:
        assert metrics[key] is None or isinstance(metrics[key], (int, float)), key

    lines = stdout.splitlines()
    assert len(lines) == 1
    assert lines[0] == format_summary("paper/a", "fuzzy", metrics, out)
    assert lines[0].startswith(f"paper/a fuzzy: {metrics['outcome']} ")
    assert f"{metrics['time']:.2f} s" in lines[0]
    assert f"path {metrics['path_length']:.2f} m" in lines[0]
    assert f"min clearance {metrics['min_clearance']:.3f} m" in lines[0]
    assert lines[0].endswith(f"-> {out}")


def test_existing_out_dir_is_written_into_not_emptied(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "keep"
    out.mkdir()
    (out / "notes.txt").write_text("mine", encoding="utf-8")
    (out / "metrics.json").write_text("stale", encoding="utf-8")
    code, _, stderr = _run(["run", "paper/a", "--controller", "spf", "--out", str(out)], capsys)
    assert (code, stderr) == (0, "")
    assert (out / "notes.txt").read_text(encoding="utf-8") == "mine"
    assert _strict_json(out / "metrics.json")["outcome"] in OUTCOMES  # overwritten
    assert {p.name for p in out.iterdir()} == {"notes.txt", *FILES}


def test_default_out_dir_and_nested_out_dir(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    monkeypatch.chdir(tmp_path)
    code, stdout, _ = _run(["run", "paper/b", "--controller", "spf"], capsys)
    assert code == 0
    default = Path("out") / "run-paper-b-spf"
    assert all((tmp_path / default / name).is_file() for name in FILES)
    assert stdout.rstrip().endswith(f"-> {default}")

    nested = tmp_path / "x" / "y" / "z"
    assert _run(["run", "paper/b", "--controller", "spf", "--out", str(nested)], capsys)[0] == 0
    assert all((nested / name).is_file() for name in FILES)


def test_controller_and_set_override_the_scenario(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "spf"
    argv = ["run", "paper/a", "--controller", "spf", "--set", "v0=0.2", "--out", str(out)]
    code, stdout, _ = _run(argv, capsys)
    assert code == 0
    assert stdout.startswith("paper/a spf: ")
    assert json.loads((out / "trajectory.json").read_text(encoding="utf-8"))["controller"] == "spf"
    assert (out / "trajectory.csv").read_text(encoding="utf-8").startswith("t,x,y,theta,v,omega")
    header, table = _read_csv(out / "trajectory.csv")
    v = table[:-1, header.index("v")]  # the applied commands
    assert v.max() == pytest.approx(0.2)  # the spf drives at the constant speed v0


def test_a_scenario_file_and_its_controller_section(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = tmp_path / "open.toml"
    path.write_text(SCENE.format(name="open", time_limit=30.0, obstacles=""), encoding="utf-8")
    out = tmp_path / "o"
    code, stdout, _ = _run(["run", str(path), "--out", str(out), "--seed", "7"], capsys)
    assert code == 0
    assert stdout.startswith("open spf: reached in ")
    metrics = _strict_json(out / "metrics.json")  # no NaN/inf tokens in the file
    assert metrics["outcome"] == "reached"
    assert metrics["min_clearance"] is None  # no obstacle: inf clearance, written as null
    assert "min clearance n/a" in stdout


def test_outcomes_other_than_reached_exit_zero(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = tmp_path / "short.toml"
    path.write_text(SCENE.format(name="short", time_limit=0.5, obstacles=""), encoding="utf-8")
    code, stdout, stderr = _run(["run", str(path), "--out", str(tmp_path / "s")], capsys)
    assert (code, stderr) == (0, "")
    assert stdout.startswith("short spf: timeout at 0.50 s")


def _bad_inputs(tmp: Path) -> list[tuple[list[str], tuple[str, ...]]]:
    """(argv, substrings the one stderr line must contain)."""
    a_file = tmp / "file.txt"
    a_file.write_text("x", encoding="utf-8")
    blocked = tmp / "blocked"
    (blocked / "trajectory.csv").mkdir(parents=True)  # a directory where the file goes
    broken = tmp / "broken.toml"
    broken.write_text("name = \n", encoding="utf-8")
    return [
        (["run", "paper/aa"], ("paper/aa", "did you mean")),
        (["run", "paper/a", "--controller", "fuzy"], ("fuzy", "did you mean 'fuzzy'")),
        (["run", "paper/a", "--set", "v0"], ("--set", "KEY=VALUE")),
        (["run", "paper/a", "--set", "=0.2"], ("--set", "KEY=VALUE")),
        (["run", "paper/a", "--set", "v0=1.2.3"], ("v0", "expected")),
        (["run", "paper/a", "--set", "v0=[1, 2]"], ("v0", "expected")),
        (["run", "paper/a", "--set", "v0=nan"], ("v0", "finite")),
        (["run", "paper/a", "--set", "v00=0.2"], ("v00", "did you mean 'v0'")),
        (["run", "paper/a", "--set", "v0=true"], ("v0",)),
        (["run", "paper/a", "--set", "v0=-1"], ("v0",)),
        (["run", str(tmp / "missing.toml")], ("missing.toml",)),
        (["run", str(broken)], ("broken.toml",)),
        (["run", "paper/a", "--out", str(a_file)], (str(a_file), "directory")),
        (["run", "paper/a", "--out", str(a_file / "sub")], (str(a_file / "sub"),)),
        (["run", "paper/a", "--out", str(blocked)], ("trajectory.csv", "cannot write")),
        (["run", "paper/a", "--seed", "x"], ("--seed",)),
        (["run", "paper/a", "--seed", "-1"], ("--seed", ">= 0")),
        (["run"], ("SCENARIO",)),
        (["run", "paper/a", "--perception", "lidr"], ("--perception", "did you mean 'lidar'")),
        (["run", "paper/a", "--perception", "lidar", "--faults", "dropot=0.2"],
         ("--faults", "did you mean 'dropout'")),
        (["run", "paper/a", "--perception", "lidar", "--faults", "dropout=2"],
         ("--faults", "dropout")),
        (["run", "paper/a", "--perception", "lidar", "--faults", "noise"],
         ("--faults", "KEY=VALUE")),
        (["run", "paper/a", "--faults", "noise=0.1"], ("--faults", "oracle")),
    ]  # fmt: skip


def test_bad_input_is_one_line_and_exit_code_2(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    cases = _bad_inputs(tmp_path)
    for argv, needles in cases:
        run_argv = argv if "--out" in argv else [*argv, "--out", str(tmp_path / "never")]
        code, stdout, stderr = _run(run_argv, capsys)
        assert code == 2, argv
        assert stdout == "", argv
        assert stderr.endswith("\n"), argv
        assert stderr.count("\n") == 1, (argv, stderr)
        assert "Traceback" not in stderr, argv
        for needle in needles:
            assert needle in stderr, (argv, stderr)
    assert not (tmp_path / "never").exists()  # bad input is found before anything is written


def test_parse_set_reads_toml_scalars() -> None:
    parsed = parse_set(["a=1", "b=-2.5e-1", "c=true", 'd="two words"', "e=pause", "a=3"])
    assert parsed == {"a": 3, "b": -0.25, "c": True, "d": "two words", "e": "pause"}
    assert type(parsed["a"]) is int
    assert type(parsed["c"]) is bool


def test_metrics_json_writes_nan_and_inf_as_null() -> None:
    text = metrics_json(
        {"outcome": "reached", "time": np.float64(1.5), "min_clearance": math.inf, "x": math.nan}
    )
    assert json.loads(text) == {"outcome": "reached", "time": 1.5, "min_clearance": None, "x": None}
    assert "NaN" not in text
    assert "Infinity" not in text


def test_summary_says_n_a_for_a_missing_number() -> None:
    line = format_summary(
        "s", "c", {"outcome": "timeout", "time": 60, "path_length": 1, "min_clearance": None}, "d"
    )
    assert line == "s c: timeout at 60.00 s, path 1.00 m, min clearance n/a -> d"


def test_animate_writes_a_gif_with_several_frames(tmp_path: Path) -> None:
    from PIL import Image

    out = tmp_path / "anim"
    assert main(["run", "paper/a", "--controller", "spf", "--out", str(out), "--animate"]) == 0
    gif = out / "animation.gif"
    assert gif.read_bytes()[:6] in (b"GIF87a", b"GIF89a")
    with Image.open(gif) as image:
        assert image.n_frames > 10
    # Without the flag no GIF is written.
    plain = tmp_path / "plain"
    assert main(["run", "paper/a", "--controller", "spf", "--out", str(plain)]) == 0
    assert not (plain / "animation.gif").exists()


def _motion(path: Path) -> np.ndarray:
    """The t, x, y, theta, v, omega columns (``compute_us`` is a timing, never equal)."""
    header, data = _read_csv(path)
    return data[:, [header.index(k) for k in ("t", "x", "y", "theta", "v", "omega")]]


def test_run_with_lidar_and_faults_names_them_and_is_reproducible(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    argv = ["run", "paper/c", "--perception", "lidar", "--faults", "dropout=0.2,noise=0.02"]
    outs = []
    for tag in ("one", "two"):
        code, stdout, _ = _run([*argv, "--seed", "3", "--out", str(tmp_path / tag)], capsys)
        assert code == 0
        assert "(lidar, faults dropout=0.2,noise=0.02)" in stdout
        assert "reached" in stdout
        for name in FILES:
            assert (tmp_path / tag / name).stat().st_size > 0
        assert (tmp_path / tag / "trajectory.png").read_bytes()[:8] == PNG_MAGIC
        outs.append(_motion(tmp_path / tag / "trajectory.csv"))
    assert np.array_equal(outs[0], outs[1])  # the same seed gives the same noisy run
    _, stdout, _ = _run([*argv, "--seed", "4", "--out", str(tmp_path / "other")], capsys)
    other = _motion(tmp_path / "other" / "trajectory.csv")
    assert other.shape != outs[0].shape or not np.array_equal(other, outs[0])
    code, stdout, _ = _run(["run", "paper/c", "--out", str(tmp_path / "oracle")], capsys)
    assert code == 0
    assert stdout.startswith("paper/c fuzzy: reached")  # oracle: no perception named


def test_set_takes_an_fll_path_and_the_rules_change_the_run(tmp_path: Path) -> None:
    from fuzzynav.fuzzy.systems import system_text

    # go_to_target with its Far set moved: "Far" from 0.3 m on instead of 0.5 m.
    text, _ = system_text("go_to_target")
    edited = text.replace("term: Far Triangle 0.0 0.5 1.0", "term: Far Triangle 0.0 0.3 1.0")
    assert edited != text
    fll = tmp_path / "go.fll"
    fll.write_text(edited, encoding="utf-8")
    out = tmp_path / "edited"
    assert main(["run", "paper/a", "--set", f"go_to_target={fll}", "--out", str(out)]) == 0
    rows = list(csv.DictReader(line for line in (out / "trajectory.csv").open() if line[0] != "#"))
    scenario = load_scenario("paper/a")
    expected = simulate(scenario, make_controller("fuzzy", go_to_target=str(fll)))
    default = simulate(scenario, make_controller("fuzzy"))
    assert len(rows) == len(expected)
    assert [float(r["omega"]) for r in rows] == list(expected["omega"])
    assert not np.array_equal(expected["omega"], default["omega"])  # the edit mattered


def test_inflate_off_on_the_command_line_and_in_a_scenario_file(tmp_path: Path) -> None:
    """SPEC 3: the literal r_eff = r_o narrows every width, so fuzzy passes closer."""
    import json as json_

    from fuzzynav.cli import main
    from fuzzynav.scenarios.loader import load_scenario

    clearance = {}
    for tag, args in (("on", []), ("off", ["--inflate", "off"])):
        out = tmp_path / tag
        assert main(["run", "paper/c", "--out", str(out), *args]) == 0
        metrics = json_.loads((out / "metrics.json").read_text(encoding="utf-8"))
        clearance[tag] = metrics["min_clearance"]
    assert clearance["off"] < clearance["on"]
    text = Path(load_scenario("paper/c").source).read_text(encoding="utf-8")
    literal = tmp_path / "literal.toml"
    literal.write_text(text + "\n[perception]\ninflate = false\n", encoding="utf-8")
    assert load_scenario(literal).inflate is False
    assert main(["run", str(literal), "--out", str(tmp_path / "file")]) == 0
    metrics = json_.loads((tmp_path / "file" / "metrics.json").read_text(encoding="utf-8"))
    assert metrics["min_clearance"] == clearance["off"]
    literal.write_text(text + "\n[perception]\ninflate = 0\n", encoding="utf-8")
    with pytest.raises(Exception, match=r"\[perception\]\.inflate: expected true or false"):
        load_scenario(literal)


def test_front_on_the_command_line_and_in_a_scenario_file(tmp_path: Path) -> None:
    """SPEC 3 v2: ``front`` (all | cone | cos) reaches the controller from ``--set`` and
    from ``[controller]``, and gives the Python controller's episode."""
    scenario = load_scenario("paper/e")
    expected = {f: simulate(scenario, make_controller("fuzzy", front=f)) for f in ("all", "cone")}
    assert not np.array_equal(expected["all"]["omega"], expected["cone"]["omega"])
    out = tmp_path / "set"
    assert main(["run", "paper/e", "--set", "front=cone", "--out", str(out)]) == 0
    rows = list(csv.DictReader((out / "trajectory.csv").open(encoding="utf-8")))
    assert [float(r["omega"]) for r in rows] == list(expected["cone"]["omega"])
    text = Path(scenario.source).read_text(encoding="utf-8")
    assert '[controller]\nname = "fuzzy"\n' in text
    cone = tmp_path / "cone.toml"
    cone.write_text(text.replace('name = "fuzzy"\n', 'name = "fuzzy"\nfront = "cone"\n'), "utf-8")
    assert load_scenario(cone).controller.params["front"] == "cone"
    out = tmp_path / "file"
    assert main(["run", str(cone), "--out", str(out)]) == 0
    rows = list(csv.DictReader((out / "trajectory.csv").open(encoding="utf-8")))
    assert [float(r["omega"]) for r in rows] == list(expected["cone"]["omega"])
    bad = tmp_path / "bad.toml"
    bad.write_text(text.replace('name = "fuzzy"\n', 'name = "fuzzy"\nfront = "side"\n'), "utf-8")
    assert main(["run", str(bad), "--out", str(tmp_path / "bad")]) == 2
