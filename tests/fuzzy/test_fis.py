"""MATLAB / Octave ``.fis``: parameter orders, rule encoding, evalfis, round trip, bad input."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from fuzzynav.cli import main
from fuzzynav.fuzzy import Engine
from fuzzynav.fuzzy.matlab import FISError, evaluate_sampled, fis_to_fll

TIPPER = Path(__file__).with_name("data") / "tipper.fis"


def _fis(mf_in: str, rules: str, *, kind: str = "mamdani", out: str = "") -> str:
    out = out or "MF1='low':'trimf',[0 0 5]\nMF2='high':'trimf',[5 10 10]"
    n_out = out.count("MF")
    return (
        f"[System]\nName='t'\nType='{kind}'\nNumInputs=2\nNumOutputs=1\n"
        "AndMethod='min'\nOrMethod='max'\nImpMethod='min'\nAggMethod='max'\n"
        f"DefuzzMethod='{'centroid' if kind == 'mamdani' else 'wtaver'}'\n\n"
        f"[Input1]\nName='a'\nRange=[0 10]\nNumMFs=2\n{mf_in}\n\n"
        "[Input2]\nName='b'\nRange=[0 10]\nNumMFs=2\n"
        "MF1='lo':'trimf',[0 0 10]\nMF2='hi':'trimf',[0 10 10]\n\n"
        f"[Output1]\nName='o'\nRange=[0 10]\nNumMFs={n_out}\n{out}\n\n[Rules]\n{rules}\n"
    )


_TWO = "MF1='x':'trimf',[0 0 10]\nMF2='y':'trimf',[0 10 10]"


def test_tipper_matches_mathworks_at_101_points_and_is_exact_without() -> None:
    engine = Engine.from_fis(TIPPER.read_text(), source=str(TIPPER))
    sampled = evaluate_sampled(engine, {"service": 2.0, "food": 1.0}, 101)["tip"]
    assert round(sampled, 4) == 7.0169  # MathWorks' documented evalfis([2 1]) for tipper
    exact = engine.evaluate_scalar({"service": 2.0, "food": 1.0})["tip"]
    # The exact centroid, from a very fine midpoint sum of the same aggregated set:
    x = np.linspace(0.0, 30.0, 2_000_001)
    mu_in = {
        "poor": math.exp(-(2.0**2) / (2 * 1.5**2)),
        "good": math.exp(-((2.0 - 5) ** 2) / (2 * 1.5**2)),
        "excellent": math.exp(-((2.0 - 10) ** 2) / (2 * 1.5**2)),
    }
    rancid, delicious = 1.0, 0.0  # trapmf [0 0 1 3] and [7 9 10 10] at food = 1
    tri = lambda a, b, c: np.clip(np.minimum((x - a) / (b - a), (c - x) / (c - b)), 0, 1)  # noqa: E731
    f = np.maximum.reduce([
        np.minimum(max(mu_in["poor"], rancid), tri(0, 5, 10)),
        np.minimum(mu_in["good"], tri(10, 15, 20)),
        np.minimum(max(mu_in["excellent"], delicious), tri(20, 25, 30)),
    ])  # fmt: skip
    assert exact == pytest.approx(float((x * f).sum() / f.sum()), abs=1e-6)
    assert abs(exact - sampled) > 1e-3  # the 101-point answer is not the exact centroid


def test_tipper_round_trips() -> None:
    engine = Engine.from_fis(TIPPER.read_text())
    assert Engine.from_fis(engine.to_fis()) == engine
    assert Engine.from_fll(engine.to_fll()) == engine


@pytest.mark.parametrize(
    ("mf", "fll"),
    [
        ("'x':'gaussmf',[1.5 4]", "Gaussian 4.0 1.5"),
        ("'x':'gbellmf',[2 3 4]", "Bell 4.0 2.0 3.0"),
        ("'x':'sigmf',[2 4]", "Sigmoid 4.0 2.0"),
        ("'x':'gauss2mf',[1 2 3 4]", "GaussianProduct 2.0 1.0 4.0 3.0"),
        ("'x':'dsigmf',[1 2 3 4]", "SigmoidDifference 2.0 1.0 3.0 4.0"),
        ("'x':'psigmf',[1 2 3 4]", "SigmoidProduct 2.0 1.0 3.0 4.0"),
        ("'x':'pimf',[1 2 3 4]", "PiShape 1.0 2.0 3.0 4.0"),
        ("'x':'smf',[1 2]", "SShape 1.0 2.0"),
    ],
)
def test_matlab_parameter_orders(mf: str, fll: str) -> None:
    text = _fis(f"MF1={mf}\nMF2='y':'trimf',[0 10 10]", "1 1, 1 (1) : 1")
    assert f"term: x {fll}\n" in fis_to_fll(text)
    engine = Engine.from_fis(text)
    assert Engine.from_fis(engine.to_fis()) == engine


def test_gbellmf_degree_by_hand() -> None:
    engine = Engine.from_fis(
        _fis("MF1='x':'gbellmf',[2 3 4]\nMF2='y':'trimf',[0 10 10]", "1 0, 2 (1) : 1")
    )
    term = engine.input("a").terms[0]
    for x in (0.0, 3.0, 4.0, 5.5):
        assert term.degree(x) == pytest.approx(1.0 / (1.0 + abs((x - 4.0) / 2.0) ** 6))


@pytest.mark.parametrize(
    ("rule", "text"),
    [
        ("1 2, 1 (1) : 1", "if a is x and b is hi then o is low"),
        ("1 2, 1 (1) : 2", "if a is x or b is hi then o is low"),
        ("-1 0, 2 (0.5) : 1", "if a is not x then o is high with 0.5"),
        ("0 -2, 1 (1) : 1", "if b is not hi then o is low"),
        ("1.2 0, 1 (1) : 1", "if a is very x then o is low"),
        ("2.05 1, 1 (1) : 1", "if a is somewhat y and b is lo then o is low"),
        ("-1.3 0, 1 (1) : 1", "if a is not extremely x then o is low"),
        ("1.4 0, 1 (1) : 1", "if a is very very x then o is low"),
    ],
)
def test_rule_encoding_by_hand(rule: str, text: str) -> None:
    fll = fis_to_fll(_fis(_TWO, rule))
    assert f"  rule: {text}\n" in fll
    engine = Engine.from_fis(_fis(_TWO, rule))
    assert Engine.from_fis(engine.to_fis()) == engine


def test_rule_degrees_by_hand() -> None:
    engine = Engine.from_fis(_fis(_TWO, "-1.2 2, 2 (0.5) : 1"))
    # a=4: x = 0.6 -> very x = 0.36 -> not very x = 0.64; b=3: hi = 0.3; and=min; weight .5
    activation = 0.5 * min(1.0 - 0.6**2, 0.3)
    value = engine.evaluate_scalar({"a": 4.0, "b": 3.0})["o"]
    # the clipped triangle high = trimf [5 10 10] at height h: centroid by hand
    h = activation
    xa = 5.0 + 5.0 * h  # where the rising edge reaches h
    area = h * (10.0 - xa) + 0.5 * (xa - 5.0) * h
    moment = h * (10.0**2 - xa**2) / 2 + h / (xa - 5.0) * (
        (xa**3 - 5.0**3) / 3 - 5.0 * (xa**2 - 5.0**2) / 2
    )
    assert value == pytest.approx(moment / area, rel=1e-12)


def test_octave_dialect_comments_and_quoted_names() -> None:
    text = _fis(_TWO, "1 1, 1 (1) : 1").replace("Name='a'", "Name='Food-Quality'")
    text = "## an Octave comment\n# another\n" + text.replace(
        "[Rules]", "% MATLAB comment\n[Rules]"
    )
    fll = fis_to_fll(text)
    assert "InputVariable: Food_Quality" in fll
    assert "if Food_Quality is x and b is lo" in fll
    engine = Engine.from_fis(text)
    assert engine.evaluate_scalar({"Food_Quality": 1.0, "b": 1.0})["o"] < 5.0


def test_sugeno_constant_and_linear() -> None:
    out = "MF1='c':'constant',[2]\nMF2='l':'linear',[1 2 3]"
    engine = Engine.from_fis(_fis(_TWO, "1 0, 1 (1) : 1\n2 0, 2 (1) : 1", kind="sugeno", out=out))
    a, b = 4.0, 3.0
    w1, w2 = 1 - a / 10, a / 10
    expected = (w1 * 2.0 + w2 * (a + 2 * b + 3)) / (w1 + w2)
    assert engine.evaluate_scalar({"a": a, "b": b})["o"] == pytest.approx(expected, rel=1e-13)
    assert Engine.from_fis(engine.to_fis()) == engine


def test_no_rule_fires_nan_exact_middle_sampled() -> None:
    engine = Engine.from_fis(_fis(_TWO, "1 0, 1 (1) : 1"))
    assert math.isnan(engine.evaluate_scalar({"a": 10.0, "b": 0.0})["o"])
    assert evaluate_sampled(engine, {"a": 10.0, "b": 0.0}, 101)["o"] == 5.0


@pytest.mark.parametrize(
    ("change", "message"),
    [
        (("NumMFs=2\nMF1='x'", "NumMFs=2\nMF1='x'  "), None),
        (
            ("MF1='x':'trimf',[0 0 10]", "MF1='x':'trimff',[0 0 10]"),
            "unknown membership function 'trimff'",
        ),
        (("MF1='x':'trimf',[0 0 10]", "MF1='x':'trimf',[0 0]"), "trimf expects 3 parameters"),
        (("MF1='x':'trimf',[0 0 10]", "MF1='x' 'trimf' [0 0 10]"), "expected 'NAME':'TYPE'"),
        (("1 1, 1 (1) : 1", "1 1, 1 (1) : 3"), "': 2' (or)"),
        (("1 1, 1 (1) : 1", "3 1, 1 (1) : 1"), "index 3.0 of 'a'"),
        (("1 1, 1 (1) : 1", "1 1 1 (1) : 1"), "expected 'IN1 IN2 ..., OUT1"),
        (("1 1, 1 (1) : 1", "1 1 1, 1 (1) : 1"), "expected 2 input and 1 output"),
        (("Type='mamdani'", "Type='tsk'"), "expected 'mamdani', 'sugeno'"),
        (("AndMethod='min'", "AndMethod='mean'"), "unknown method 'mean'"),
    ],
)
def test_bad_fis_is_one_line_with_line_and_column(
    change: tuple[str, str], message: str | None, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    text = _fis(_TWO, "1 1, 1 (1) : 1")
    assert change[0] in text
    path = tmp_path / "bad.fis"
    bad = text.replace(change[0], change[1], 1)
    path.write_text(bad)
    where = next(
        i for i, line in enumerate(bad.splitlines(), 1) if change[1].splitlines()[0] in line
    )
    if message is None:  # trailing spaces are fine
        assert main(["fis", "show", str(path)]) == 0
        return
    assert main(["fis", "show", str(path)]) == 2
    err = capsys.readouterr().err.strip()
    assert "\n" not in err
    assert "Traceback" not in err
    assert f"{path}:{where}:" in err, err
    assert message in err, err


def test_cli_eval_samples_and_convert(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["fis", "eval", str(TIPPER), "service=2", "food=1", "--samples", "101"]) == 0
    assert capsys.readouterr().out.strip() == "tip = 7.016879"
    assert main(["fis", "eval", str(TIPPER), "service=2", "food=1"]) == 0
    exact = float(capsys.readouterr().out.split("=")[1])
    assert exact == pytest.approx(7.015062, abs=1e-6)
    fll, fis = tmp_path / "t.fll", tmp_path / "t.fis"
    assert main(["fis", "convert", str(TIPPER), str(fll)]) == 0
    assert main(["fis", "convert", str(fll), str(fis)]) == 0
    assert Engine.from_fis(fis.read_text()) == Engine.from_fis(TIPPER.read_text())
    assert main(["fis", "convert", str(TIPPER), str(tmp_path / "t.txt")]) == 2


def test_export_refuses_what_fis_cannot_express() -> None:
    hedged = Engine.from_fll(Engine.from_fis(TIPPER.read_text()).to_fll().replace(  # no Octave code
        "if service is good", "if service is somewhat very good"))  # fmt: skip
    with pytest.raises(FISError, match="FIS cannot express rule"):
        hedged.to_fis()
    spike = Engine.from_fll(Engine.from_fis(TIPPER.read_text()).to_fll().replace(
        "cheap Triangle 0.0 5.0 10.0", "cheap Triangle 0.0 5.0 10.0 0.5"))  # fmt: skip
    with pytest.raises(FISError, match="with a height"):
        spike.to_fis()


# -- fuzzylite's own FIS: function MFs, 'any', 'none', MATLAB's padding, refusals ----------


def test_function_mf_and_any_load_evaluate_and_round_trip() -> None:
    out = "MF1='f':'function',[sin(a) / (1 + b)]"
    text = _fis(_TWO, "0.99 0, 1 (1) : 1", kind="sugeno", out=out)
    fll = fis_to_fll(text)
    assert "  term: f Function sin(a) / (1 + b)\n" in fll
    assert "  rule: if a is any then o is f\n" in fll
    engine = Engine.from_fis(text)
    got = engine.evaluate_scalar({"a": 2.0, "b": 3.0})["o"]
    assert got == pytest.approx(math.sin(2.0) / 4.0, rel=1e-12)
    again = Engine.from_fis(engine.to_fis())
    assert again == engine
    assert again.evaluate_scalar({"a": 2.0, "b": 3.0})["o"] == got


def test_no_operator_round_trips_as_an_empty_method() -> None:
    text = _fis(_TWO, "1 0, 1 (1) : 1").replace("AndMethod='min'", "AndMethod=''")
    engine = Engine.from_fis(text)
    assert "  conjunction: none\n" in engine.to_fll()
    assert "AndMethod=''" in engine.to_fis()
    assert Engine.from_fis(engine.to_fis()) == engine


def test_matlab_zero_padding_is_dropped_not_read_as_a_height() -> None:
    padded = "MF1='x':'gaussmf',[2 3 0 0]\nMF2='y':'trimf',[0 10 10]"
    fll = fis_to_fll(_fis(padded, "1 0, 1 (1) : 1"))
    assert "  term: x Gaussian 3.0 2.0\n" in fll  # no height 0 (a term identically 0)
    height = "MF1='x':'gaussmf',[2 3 0.5]\nMF2='y':'trimf',[0 10 10]"
    assert "  term: x Gaussian 3.0 2.0 0.5\n" in fis_to_fll(_fis(height, "1 0, 1 (1) : 1"))


@pytest.mark.parametrize(
    ("edit", "expected"),
    [
        (("Type='mamdani'", "Type='hybrid'"), "per-output defuzzifiers"),
        (("1 0, 1 (1) : 1", "0 0, 1 (1) : 2"), "chaining"),
        (("NumMFs=2\nMF1='lo'", "NumMFs=2\nMF1='x':'trimf',[0 0 1]\nMF1='lo'"), "given twice"),
    ],
)
def test_what_fuzzylite_s_fis_cannot_hold_is_one_line(edit: tuple[str, str], expected: str) -> None:
    text = _fis(_TWO, "1 0, 1 (1) : 1").replace(*edit)
    with pytest.raises(FISError, match=r"^f\.fis:\d+:1: ") as info:
        Engine.from_fis(text, source="f.fis")
    assert expected in str(info.value)
    assert "\n" not in str(info.value)


def test_tsukamoto_type_round_trips() -> None:
    out = "MF1='down':'rampmf',[10 0]\nMF2='up':'rampmf',[0 10]"
    text = _fis(_TWO, "1 0, 1 (1) : 1\n2 0, 2 (1) : 1", kind="sugeno", out=out)
    engine = Engine.from_fis(text.replace("Type='sugeno'", "Type='tsukamoto'"))
    assert "Type='tsukamoto'" in engine.to_fis()
    assert Engine.from_fis(engine.to_fis()) == engine
    # a = 4: x = 0.6, y = 0.4; Tsukamoto: down at 0.6 is 4, up at 0.4 is 4
    assert engine.evaluate_scalar({"a": 4.0, "b": 5.0})["o"] == pytest.approx(4.0, abs=1e-12)
