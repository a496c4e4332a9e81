"""SimReward with hostile inputs, no physics (a stub runner stands in for the workers): every completion
shape TRL may pass (lone surrogates, bytes, None, numbers, nested content parts, 200,000 characters) is
a classified row that hashes, caches and logs; bad columns are one clear error; a parser or an episode
that raises costs its row the error reward, not the batch."""

import logging

import pytest

from sim2d3d.results import EpisodeResult, Failure
from sim2d3d.rewards import SimReward, SimRewardConfig
from sim2d3d.rewards.sim_pool import EpisodeRunner, JobOutcome
from sim2d3d.rewards.text import completion_text, utf8_safe
from sim2d3d.sweep.pool import EventKind
from sim2d3d.sweep.store import iter_records

from reward_stub import ANSWER, COLS, CUT, StubRunner, stubbed

HOSTILE = [
    "abc " + CUT, CUT, "\udc80\udcff", [{"role": "assistant", "content": "x" + CUT}],
    [{"role": "assistant", "content": [{"type": "text", "text": CUT}, {"type": "image"}, {"type": "text", "text": None},
                                       {"type": "text", "text": b"\xff\xfe"}, {"type": "text", "text": 3}]}],
    {"role": "assistant", "content": b"\xe2\x82"}, [{"content": None}], [None, 3, [{"type": "text"}]],
    b"\xff bytes", bytearray(b"\x00"), None, 3, 2.5, float("nan"), True, [], {}, "x" * 10_000, "1," * 100_000,
]


def test_completion_text_reads_every_shape_as_utf8_text():
    assert completion_text("a" + CUT + "b") == "a\ufffdb"
    assert completion_text("\ud83d\ude00") == "\U0001F600"  # a whole pair is its character
    assert completion_text(b"caf\xc3\xa9 \xff") == "caf\u00e9 \ufffd"
    parts = [{"type": "text", "text": "a"}, {"type": "image"}, {"type": "text", "text": None}, "b", {"type": "text"}]
    assert completion_text([{"role": "assistant", "content": parts}]) == "ab"
    assert completion_text({"role": "assistant", "content": "x"}) == "x"
    assert [completion_text(v) for v in (None, 3, 2.5, True, object())] == [None] * 5
    for value in HOSTILE:
        text = completion_text(value)
        assert text is None or isinstance(text.encode("utf-8"), bytes)
    assert utf8_safe("plain") == "plain"


def test_every_completion_shape_is_a_classified_row_logged_and_hashed(tmp_path):
    reward, stub = stubbed(log_dir=str(tmp_path), cache_path=str(tmp_path / "cache.jsonl"))
    with reward:
        got = reward(prompts=[None] * len(HOSTILE), completions=HOSTILE, **COLS, extra=[float("nan")] * len(HOSTILE))
        assert got == [reward.config.invalid_reward] * len(HOSTILE)
        assert reward.stats.invalid == len(HOSTILE) and not stub.jobs
    raw = (tmp_path / "episodes.jsonl").read_bytes()
    raw.decode("ascii")  # whole ASCII lines, whatever the text
    records = list(iter_records(tmp_path / "episodes.jsonl"))
    assert sorted(r.run["reward_row"] for r in records) == list(range(len(HOSTILE)))
    for r in records:
        assert all(a is None or isinstance(a.encode("utf-8"), bytes) for a in r.answers)


def test_a_surrogate_in_a_readable_answer_runs_caches_and_logs(tmp_path):
    """A readable answer with a cut escape in its reasoning runs (as its UTF-8-safe text), its record goes to
    the disk cache and the log; a fresh reward reads it back: a hit, no episode."""
    text = ANSWER.format("move the cup " + CUT)
    cache, log_dir = tmp_path / "cache.jsonl", tmp_path / "log"
    reward, stub = stubbed(cache_path=str(cache), log_dir=str(log_dir))
    with reward:
        chat = [{"role": "assistant", "content": [{"type": "text", "text": text}]}]
        got = reward(completions=[text, chat, utf8_safe(text)], **COLS)
        assert got == [reward.config.mix(False, 0.5, 0.0)] * 3 and len(stub.jobs) == 1  # one episode: one text
        assert stub.jobs[0].text == ANSWER.format("move the cup \ufffd")
    again, stub2 = stubbed(cache_path=str(cache))
    with again:
        assert again(completions=[text], **COLS) == got[:1]
        assert not stub2.jobs and again.stats.cache_hits == 1
    records = list(iter_records(log_dir / "episodes.jsonl"))
    assert len(records) == 3 and {r.run["completion_sha"] for r in records} == {records[0].run["completion_sha"]}


def test_columns_that_cannot_be_read_are_one_clear_error():
    with SimReward(start=False) as reward:
        with pytest.raises(TypeError, match="completions must be a list"):
            reward(completions="abc", **COLS)  # never three completions "a", "b", "c"
        with pytest.raises(TypeError, match="completions must be a list"):
            reward(completions=b"abc", **COLS)
        with pytest.raises(ValueError, match="'seed' must hold integers"):
            reward(completions=["x"], **{**COLS, "seed": "\u00b2"})  # a digit int() cannot read
        with pytest.raises(ValueError, match="'seed' must hold integers"):
            reward(completions=["x"], **{**COLS, "seed": float("nan")})
        with pytest.raises(ValueError, match="'preset' must hold text"):
            reward(completions=["x"], **{**COLS, "preset": [None]})
        with pytest.raises(ValueError, match="'scene' has 3 rows for 2"):
            reward(completions=["x", "y"], **{**COLS, "scene": ["wipe_table"] * 3})
        with pytest.raises(ValueError, match="not one of"):  # an unknown scene, its message UTF-8-safe
            reward(completions=["x"], **{**COLS, "scene": "wipe" + CUT})
        with pytest.raises(ValueError, match="not a key"):  # keys of mixed types: no sort error
            reward(completions=["x"], **COLS, overrides=[{"a": float("nan"), 1: (1, 2)}])
        assert reward(completions=["x"], **{**COLS, "scene": b"wipe_table"}) == [reward.config.invalid_reward]
        assert reward(completions=[], **COLS) == []


def test_a_parser_that_raises_costs_its_row_the_error_reward(monkeypatch, caplog):
    import sim2d3d.rewards.sim as sim

    real = sim.parse_failure

    def parse_failure(text, *a):
        if text == "boom":
            raise RuntimeError("")  # no message: the log line still reads
        return real(text, *a)

    monkeypatch.setattr(sim, "parse_failure", parse_failure)
    reward, stub = stubbed(error_reward=-0.25)
    with reward, caplog.at_level(logging.WARNING, logger="sim2d3d.rewards.sim"):
        assert reward(completions=["boom", "garbage"], **COLS) == [-0.25, -1.0]
        assert reward.stats.errors == 1 and not stub.jobs
    assert any("parser raised" in r.getMessage() for r in caplog.records)


def test_an_episode_that_raises_with_no_message_gets_the_error_reward(caplog):
    def raised(job):
        record = EpisodeResult(job.spec.scene, job.spec.seed, failure=Failure.ERROR, failure_detail="")
        return JobOutcome(record, "ok")

    reward = SimReward(start=False, error_reward=-0.5)
    reward._runner.run = StubRunner(raised).run
    with reward, caplog.at_level(logging.WARNING, logger="sim2d3d.rewards.sim"):
        assert reward(completions=[ANSWER.format("")], **COLS) == [-0.5]
    # a worker event whose error has no message (str(e) == "") is a log line too, not an IndexError
    ev = type("Ev", (), {"kind": EventKind.ERROR.value, "value": RuntimeError(), "worker": "w0",
                         "job": type("J", (), {"spec": type("S", (), {"scene": "s", "seed": 0})(), "asks": "both"})()})()
    assert EpisodeRunner._outcome(ev).record is None


def test_a_cut_last_line_of_the_log_does_not_swallow_the_next_call(tmp_path):
    log_file = tmp_path / "episodes.jsonl"
    log_file.write_bytes(b'{"scene": "wipe_table", "key": "cut-mid-w')  # a writer killed mid-line
    with SimReward(start=False, log_dir=str(tmp_path)) as reward:
        reward(completions=["garbage", "more garbage"], **COLS)
    records = list(iter_records(log_file))
    assert sorted(r.run["reward_row"] for r in records) == [0, 1]


def test_a_log_dir_or_cache_path_of_the_wrong_kind_is_a_clear_error(tmp_path):
    (tmp_path / "file").write_text("x")
    with pytest.raises(ValueError, match="is a file, not a folder"):
        SimReward(start=False, log_dir=str(tmp_path / "file"))
    with pytest.raises(ValueError, match="is not a file"):
        SimReward(start=False, cache_path=str(tmp_path))
    assert (tmp_path / "file").read_text() == "x"


@pytest.mark.parametrize("setting", [{"cache_path": 123}, {"cache_path": ""}, {"log_dir": ["x"]}, {"log_dir": "a\0b"},
                                     {"ray_num_cpus": "2"}, {"ray_address": 3}, {"workers": 10**9}, {"workers": 1.5}],
                         ids=lambda s: next(iter(s)))
def test_every_setting_is_type_checked_and_named(setting):
    name = next(iter(setting))
    with pytest.raises(ValueError, match=f"SimRewardConfig.{name} must be"):
        SimRewardConfig(**setting)


def test_a_path_setting_may_be_a_path_object(tmp_path):
    assert SimRewardConfig(log_dir=tmp_path, cache_path=tmp_path / "c.jsonl").log_dir == str(tmp_path)


def test_an_empty_cell_in_an_optional_column_is_not_given():
    """A table's empty cell (NaN, as pandas gives it) or None in `asks` / `overrides` is the default; in a
    required column it is an error naming the column."""
    reward, stub = stubbed()
    with reward:
        text = ANSWER.format("")
        got = reward(completions=[text, text, text], **COLS, asks=[float("nan"), None, "both"],
                     overrides=[float("nan"), None, []])
        assert got == [reward.config.mix(False, 0.5, 0.0)] * 3 and len(stub.jobs) == 1  # one episode: the same
        with pytest.raises(ValueError, match="'scene' must hold text"):
            reward(completions=[text], **{**COLS, "scene": float("nan")})
