"""SimReward's disk cache survives any damage: a line cut inside a character or a line, binary garbage, JSON
of another shape, a record without what the reward reads, an empty file; each such line is skipped and
counted, every whole entry kept, and the next write starts a line of its own. A cached record of another
episode (scene, seed or settings) is not a hit."""

import json

import pytest

from sim2d3d.results import EpisodeResult
from sim2d3d.rewards import SimReward
from sim2d3d.rewards.sim_cache import RecordCache, cache_key

from reward_stub import ANSWER, COLS, stubbed


def _record(scene="wipe_table", seed=0, **kw) -> EpisodeResult:
    kw = {"progress": 0.5, "answers": ("caf\u00e9 \u2014 \u4e2d",), "config_hash": "h", **kw}
    return EpisodeResult(scene, seed, **kw)


def _line(key: str, record: EpisodeResult) -> bytes:
    """An entry as the previous version wrote it: UTF-8, non-ASCII characters as they are."""
    return (json.dumps({"key": key, "record": record.to_dict()}, ensure_ascii=False) + "\n").encode("utf-8")


KEYS = [c * 64 for c in "abcdef"]


def test_a_damaged_file_keeps_every_whole_entry_and_counts_the_rest(tmp_path):
    path = tmp_path / "cache.jsonl"
    whole = _line(KEYS[0], _record())
    cut = whole[: whole.index("\u4e2d".encode()) + 1]  # inside the 3-byte character
    wrong = [_record(progress=0.5).to_dict() | {"progress": "abc"}, _record().to_dict() | {"subgoals": [1]},
             _record().to_dict() | {"parse": 5}, _record().to_dict() | {"failure": "error"}, _record().to_dict() | {"seed": "0"},
             _record().to_dict() | {"success": "yes"}, _record().to_dict() | {"progress": None}, {}, {"rounds": [3]}]
    lines = [whole, cut + b"\n", b"\x00\xff\xfe garbage \x80\n", b"[1, 2]\n", b'"text"\n', b"null\n",
             b"[" * 100_000 + b"\n", b'{"key": "short", "record": {}}\n', b"\n", b"   \n",
             *(_line(KEYS[1], _record()).replace(b'"record"', b'"recrd"'),),
             *(json.dumps({"key": KEYS[2], "record": w}).encode() + b"\n" for w in wrong),
             _line(KEYS[3], _record(seed=3)), cut]  # and a cut last line, no newline
    path.write_bytes(b"".join(lines))
    cache = RecordCache(path)
    assert set(cache.records) == {KEYS[0], KEYS[3]}
    assert cache.get(KEYS[0]).answers == ("caf\u00e9 \u2014 \u4e2d",) and cache.get(KEYS[3]).seed == 3
    assert cache.skipped == len(lines) - 2 - 2  # all but the two entries and the two blank lines
    cache.put(KEYS[4], _record(seed=4, instruction="emoji \ud83d"))  # a lone surrogate in a record: still one line
    again = RecordCache(path)
    assert set(again.records) == {KEYS[0], KEYS[3], KEYS[4]} and again.skipped == cache.skipped
    assert again.get(KEYS[4]).instruction == "emoji \ud83d"
    with SimReward(start=False, cache_path=str(path)) as reward:
        assert reward.stats.cache_skipped == cache.skipped and len(reward._cache) == 3
    path.read_bytes()[len(b"".join(lines)):].decode("ascii")  # the new line is ASCII


@pytest.mark.parametrize("content", [b"", b"\n\n", b"\xff" * 10_000, b"\x00" * 10_000 + b"\n"],
                         ids=["empty", "blank_lines", "binary", "nul_line"])
def test_an_empty_or_binary_file_is_an_empty_cache(tmp_path, content):
    path = tmp_path / "cache.jsonl"
    path.write_bytes(content)
    cache = RecordCache(path)
    assert len(cache) == 0 and cache.skipped == (1 if content.strip(b"\n \t") else 0)
    cache.put(KEYS[0], _record())
    assert set(RecordCache(path).records) == {KEYS[0]}


def test_a_cache_path_that_is_a_folder_is_a_clear_error(tmp_path):
    with pytest.raises(ValueError, match="is not a file"):
        RecordCache(tmp_path)
    assert len(RecordCache(tmp_path / "new" / "cache.jsonl")) == 0  # not there yet: created by the first put


def test_cache_key_takes_any_text():
    args = ("wipe_table", 0, "default", "both")
    keys = {cache_key(*args, t, "h") for t in ("a\ud83d", "a\ufffd", "a", "a\udc80")}
    assert len(keys) == 4  # distinct texts, distinct keys; none raises
    assert cache_key(*args, "caf\u00e9", "h") == cache_key(*args, "caf\u00e9", "h")


def test_a_cached_record_of_another_episode_is_not_a_hit(tmp_path):
    """A line whose key is this completion's but whose record is another scene's, seed's or settings'
    (a foreign or hand-edited file) runs the episode instead of scoring that record."""
    path = tmp_path / "cache.jsonl"
    text = ANSWER.format("")
    with SimReward(start=False) as probe:
        st = probe._settings.get(COLS["scene"], COLS["preset"], ())
    key = cache_key(COLS["scene"], 0, COLS["preset"], "both", text, st.settings_hash)
    for foreign in (_record("press_button", 0, success=True), _record(seed=7, success=True),
                    _record(success=True)):  # config_hash "h": other settings
        path.write_bytes(_line(key, foreign.replace(progress=1.0)))
        reward, stub = stubbed(cache_path=str(path))
        with reward:
            assert reward(completions=[text], **COLS) == [reward.config.mix(False, 0.5, 0.0)]
            assert len(stub.jobs) == 1 and reward.stats.cache_hits == 0
    good = _record(success=True, progress=1.0).replace(config_hash=st.settings_hash)
    path.write_bytes(_line(key, good))
    reward, stub = stubbed(cache_path=str(path))
    with reward:
        assert reward(completions=[text], **COLS) == [1.0] and not stub.jobs
