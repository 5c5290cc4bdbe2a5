"""Bad input raises the package's exceptions (all ValueErrors) with the command line's
messages, never crashes the interpreter."""
import json

import pytest

import tlmp
from conftest import EXAMPLE1


def test_hierarchy():
    for error in (tlmp.ParseError, tlmp.WorldError, tlmp.LimitError):
        assert issubclass(error, tlmp.Error)
    assert issubclass(tlmp.Error, ValueError)


@pytest.mark.parametrize("text,line,column", [
    ("F (area1 &", 1, 11),
    ("a U U b", 1, 5),
    ("G (a", 1, 5),
    ("\"unterminated", 1, 1),
])
def test_formula_parse_errors_match_cli(cli, text, line, column):
    with pytest.raises(tlmp.ParseError) as caught:
        tlmp.parse(text)
    assert (caught.value.line, caught.value.column) == (line, column)
    status, _, message = cli("ltl", "classify", text, expect=(2,))
    assert str(caught.value) == message


def test_word_parse_errors_match_cli(cli):
    with pytest.raises(tlmp.ParseError) as caught:
        tlmp.parse("F a").evaluate("a; (b")
    _, _, message = cli("ltl", "eval", "F a", "--word", "a; (b", expect=(2,))
    assert str(caught.value) == message and caught.value.column == 4


def test_automaton_parse_error():
    with pytest.raises(tlmp.ParseError) as caught:
        tlmp.read_automaton("HOA: v1\nStates: x\n")
    assert caught.value.line == 2


@pytest.mark.parametrize("mutate,field", [
    (lambda d: d.update(boundary=[[0, 0], [1, 0]]), "boundary"),
    (lambda d: d["regions"][1].update(polygon=[[0, 0], [1, 1], [1, 1], [0, 1]]), "regions[1].polygon[2]"),
    (lambda d: d.update(initial="nowhere"), "initial"),
])
def test_world_errors_match_cli(cli, tmp_path, mutate, field):
    d = tlmp.World.load(str(EXAMPLE1)).to_dict()
    mutate(d)
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(d))
    with pytest.raises(tlmp.WorldError) as caught:
        tlmp.World.load(str(path))
    _, _, message = cli("plan", path, "F area1", expect=(2,))
    assert str(caught.value) == message
    assert caught.value.field is not None and caught.value.field.startswith(field.split("[")[0])
    with pytest.raises(tlmp.WorldError):
        tlmp.World.from_dict(d)


def test_world_syntax_error_matches_cli(cli, tmp_path):
    path = tmp_path / "broken.json"
    path.write_text('{"name": "x",\n "boundary": [[0, 0], }')
    with pytest.raises(tlmp.WorldError) as caught:
        tlmp.World.load(str(path))
    _, _, message = cli("plan", path, "F a", expect=(2,))
    assert str(caught.value) == message and caught.value.field is None
    with pytest.raises(tlmp.WorldError):
        tlmp.World.load(str(tmp_path / "missing.json"))


def test_limits_match_cli(cli, example1):
    with pytest.raises(tlmp.LimitError) as caught:
        tlmp.plan(example1, "F area1 & F area2 & F area3 & F area4", max_product_states=10)
    _, _, message = cli("plan", EXAMPLE1, "F area1 & F area2 & F area3 & F area4",
                        "--max-product-states", 10, expect=(2,))
    assert str(caught.value) == message
    with pytest.raises(tlmp.LimitError):
        tlmp.translate(" & ".join(f"F p{i}" for i in range(8)), max_states=5)


def test_bad_values(example1):
    with pytest.raises(tlmp.Error, match="cost 'fast'"):
        tlmp.plan(example1, "F area1", cost="fast")
    with pytest.raises(tlmp.Error, match="next"):
        tlmp.plan(example1, "X area1")
    with pytest.raises(tlmp.Error):
        tlmp.plan(example1, "F area1", start=(-100.0, -100.0))
    with pytest.raises(tlmp.Error):
        tlmp.simulate(example1, "F area1", sample_dt=0)
    with pytest.raises(tlmp.Error, match="names no region"):
        tlmp.verify(example1, "F nowhere", {"samples": [[0, 1, 1]]})
    with pytest.raises(tlmp.Error):
        tlmp.verify(example1, "F area1", {"samples": []})
    with pytest.raises(tlmp.Error):
        tlmp.parse("F a").evaluate(42)
    with pytest.raises(tlmp.Error):
        tlmp.random_formulas(1, size=0)
