"""The bounded evaluator of answer arithmetic (`protocols.arith`) and the linear-time scanners
(`protocols.scan`): hostile answers finish fast in bounded memory, as classified failures, and the
scanners find what the peers' regexes find."""

import json
import random
import re
import resource
import time

import pytest

from sim2d3d.score.files import Row
from sim2d3d.score.protocols import get_protocol
from sim2d3d.score.protocols.arith import Limits, NotLiteral, OverLimit, evaluate
from sim2d3d.score.protocols.flageval import LINE_POINT
from sim2d3d.score.protocols.maniplvm import POINT, extract_trace
from sim2d3d.score.protocols.scan import answer_block, first_list

META = {"original_dataset": "bridge", "original_width": 640, "original_height": 480}
GT_TRACE = [[64, 48], [320, 240], [576, 432]]

HOSTILE = [
    "9**9**9", "(1,)*10**9", "'a'*10**9", "b'a'*10**9", "[[0]*10**5]*10**5", "1<<10**9", "(10**4000)**4",
    "2**4096*2**4096*2**4096*2**4096*2**4096", "[0]*10**5*10**5", "((1,),)*10**6*10**6", "[[0]*999]*999*999",
    "-" * 500 + "1", "~" * 300 + "1", "1+" * 300 + "1", "[" * 150 + "]" * 150, "0x" + "f" * 5000,
    "((2**16000)**2)", "[2**16000]*10**6", "'ab'*500000+'c'*10", "(" + "[0]*99999," * 20 + ")",
    "[" + "9**99999," * 3 + "]", "(-3)**(10**9)", "7**7**7**7",
]


@pytest.mark.parametrize("text", HOSTILE)
def test_hostile_arithmetic_is_over_limit(text):
    with pytest.raises(OverLimit):
        evaluate(text)


def test_hostile_arithmetic_is_fast_and_small():
    rss0 = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    t0 = time.perf_counter()
    for text in HOSTILE + ["[" + "[1, 2]," * 30000 + "]", "10**400", "10.0**400"]:
        try:
            evaluate(text)
        except (OverLimit, OverflowError):
            pass
    assert time.perf_counter() - t0 < 5
    assert resource.getrusage(resource.RUSAGE_SELF).ru_maxrss - rss0 < 500_000  # kB: well under 1 GB


@pytest.mark.parametrize("text, value", [
    ("[[64, 48], [320, 2*120]]", [[64, 48], [320, 240]]),
    ("[(1.5e2, -3), (7 // 2, 7 % 4)]", [(150.0, -3), (3, 3)]),
    ("[[1 << 3, 17 >> 1], [6 & 3, 6 | 1], [6 ^ 3, ~0]]", [[8, 8], [2, 7], [5, -1]]),
    ("10**400 // 10**399", 10), ("2**-2", 0.25), ("'ab' * 3 + 'c'", "abababc"), ("[0] * -5", []),
    ("(1,) * 3 + (2,)", (1, 1, 1, 2)), ("[[0]*2]*2", [[0, 0], [0, 0]]), ("(-1)**(10**4000)", 1),
])
def test_values_are_what_eval_gives(text, value):
    assert evaluate(text) == value == eval(text)  # noqa: S307 (trusted test text)


@pytest.mark.parametrize("text, error", [
    ("1/0", ZeroDivisionError), ("10.0**400", OverflowError), ("[1] + (1,)", TypeError), ("~1.5", TypeError),
    ("__import__('os')", NotLiteral), ("[x, 1]", NotLiteral), ("'%0999999999d' % 1", NotLiteral),
    ("[1 < 2]", NotLiteral), ("[*[1]]", NotLiteral), ("[1,", SyntaxError),
])
def test_errors_are_eval_s_or_classified(text, error):
    with pytest.raises(error):
        evaluate(text)


def test_limits_are_checked_and_bound_each_kind():
    with pytest.raises(ValueError, match="Limits.size"):
        evaluate("1", Limits(size=0))
    small = Limits(chars=50, nodes=10, depth=3, int_bits=64, size=10, work=1000)
    for text, bound in [("1" * 51, "characters"), ("[" + "1," * 10 + "]", "syntax nodes"), ("[[[[1]]]]", "levels"),
                        ("2**64", "bits"), ("[1]*10", "elements"), ("'abcdef'+'abcde'", "elements")]:
        with pytest.raises(OverLimit, match=bound):
            evaluate(text, small)
    with pytest.raises(OverLimit, match="produced"):
        evaluate("(" + "[0]*9*0," * 5 + ")", Limits(work=60))
    assert evaluate("[1]*9", small) == [1] * 9


def _rows(*answers, maker):
    return [Row(i, maker(f"r{i}", a)) for i, a in enumerate(answers, 1)]


def _traj(rid, answer):
    return {"id": rid, "meta_data": META, "trajectory": GT_TRACE, "answer": answer}


def _aff(rid, answer):
    box = {"x": 64, "y": 96, "width": 120, "height": 90}
    return {"id": rid, "meta_data": META, "affordance": box, "answer": answer}


def test_flageval_hostile_answers_are_failed_answers_fast():
    in_a_list = [h for h in HOSTILE if "]" not in h] + ["((0,)*10**5,)*10**5"]  # the peer's list holds no ']'
    answers = [f"<answer>[[{h}, 1], [2, 3]]</answer>" for h in in_a_list] + ["[[1, 2]]" * 100_000]
    t0 = time.perf_counter()
    out = get_protocol("flageval_sharerobot").evaluate(_rows(*answers, maker=_traj))
    assert time.perf_counter() - t0 < 10
    assert [r.status for r in out.rows] == ["unparsed"] * len(answers)
    assert all("evaluator's bounds" in r.note and r.values["dfd"] is not None for r in out.rows)
    assert out.headline["trajectory"]["n"] == len(answers)  # averaged in as the point (0, 0)
    long_gt = dict(_traj("gt", "[[0.1, 0.1]]"), trajectory=[[1, 1]] * 40_000)
    assert "ground truth past" in get_protocol("flageval_sharerobot").evaluate([Row(1, long_gt)]).rows[0].note
    aff = get_protocol("flageval_sharerobot").evaluate(_rows("[64, 96, 184, 186]" + " " * 300_000, maker=_aff))
    assert aff.rows[0].status == "skipped" and "evaluator's bounds" in aff.rows[0].note


def test_flageval_in_bound_arithmetic_still_reads():
    out = get_protocol("flageval_sharerobot").evaluate(_rows("see [[2*32, 48], [320, 2**4*15], [576, 432]]",
                                                             maker=_traj))
    assert out.rows[0].status == "ok" and out.rows[0].values["dfd"] == pytest.approx(0.0)


def test_flageval_long_traces_are_skipped_as_the_peer_does():
    answer = json.dumps([[i % 640, i % 480] for i in range(300)])
    rows = [Row(1, dict(_traj("long", answer), trajectory=[[i % 640, i % 480] for i in range(1000)])),
            Row(2, dict(_traj("fits", answer), trajectory=[[i % 640, i % 480] for i in range(800)]))]
    t0 = time.perf_counter()
    out = get_protocol("flageval_sharerobot").evaluate(rows)
    assert time.perf_counter() - t0 < 10
    assert out.rows[0].status == "skipped" and "RecursionError" in out.rows[0].note  # 300 x 1000 > MAX_PAIRS
    assert out.rows[1].status == "ok" and "recursion limit" in out.rows[1].note  # 300 x 800: scored, noted


# --- the scanners against the regexes they replace ---

PEER_FIRST_LIST = re.compile(r"\[\s*\[[^\]]+\](?:\s*,\s*\[[^\]]+\])*\s*\]")
PEER_ANSWER = re.compile(r"<answer>(.*?)</answer>", re.DOTALL)
PEER_LINE_POINT = re.compile(r"\[([-+]?\d*\.?\d+)\s*,\s*([-+]?\d*\.?\d+)\]")
PEER_POINT = re.compile(r"\[\s*(-?\d*\.?\d+(?:e[-+]?\d+)?)\s*,\s*(-?\d*\.?\d+(?:e[-+]?\d+)?)\s*\]")


def _random_texts(alphabet, n=4000, seed=0):
    rng = random.Random(seed)
    return [rng.choice(["", "[[1, 2], [3, 4]]"]) + "".join(rng.choice(alphabet) for _ in range(rng.randint(0, 30)))
            for _ in range(n)]


def test_scanners_find_what_the_regexes_find():
    for text in _random_texts(["[", "]", ",", " ", "\n", "\xa0", "\x1c", "1", "x", "[1]", "[[", "]]", ", ["]):
        found = PEER_FIRST_LIST.search(text)
        assert first_list(text) == (found.group(0) if found else None), repr(text)
    for text in _random_texts(["<answer>", "</answer>", "<answer", "x", "\n", ">"]):
        found = PEER_ANSWER.search(text)
        assert answer_block(text) == (found.group(1) if found else None), repr(text)
    for text in _random_texts(["[", "]", ",", " ", "1", "2", ".", "-", "+", "e", "\u0663"]):
        assert [m.groups() for m in LINE_POINT.finditer(text)] == [m.groups() for m in PEER_LINE_POINT.finditer(text)]
        assert POINT.findall(text) == PEER_POINT.findall(text), repr(text)


def test_scanners_are_linear_on_hostile_text():
    n = 100_000
    t0 = time.perf_counter()
    assert first_list("[[1]," * n + "x") is None and first_list("[" * n) is None and first_list("[[1" * n) is None
    assert answer_block("<answer>" * n) is None
    assert LINE_POINT.search("[" + "1" * n) is None and LINE_POINT.search("[1," + "1" * n) is None
    assert POINT.search("[" + "1" * n) is None and POINT.search("[1, " + "1" * n) is None
    assert extract_trace("<answer>" + "[1, " + "1" * n) is None
    assert time.perf_counter() - t0 < 5
