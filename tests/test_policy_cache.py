"""Response cache: a second identical run makes no model call; any generation setting change misses."""

import json

import pytest

from sim2d3d.config import ModelPolicyConfig, load_config, to_dict
from sim2d3d.pipeline import run_episode
from sim2d3d.policies import ModelError
from sim2d3d.policies.base import register
from sim2d3d.policies.model import ModelPolicy

ANSWER = '<think>x</think><answer>{"box": [400, 500, 600, 700], "trace": [[450, 600], [500, 620], [550, 600]]}</answer>'


@register("test_counting", config=ModelPolicyConfig)  # a plugin adapter with the shared model section
class Counting(ModelPolicy):
    """A model adapter whose 'model' counts its calls."""

    def __init__(self, cfg, answer=ANSWER):
        super().__init__(cfg)
        self.answer, self.calls = answer, 0

    def generate(self, prompts, seeds):
        self.calls += len(prompts)
        return [self.answer(p) if callable(self.answer) else self.answer for p in prompts]


def _cfg(tmp_path, *extra):
    return load_config(["seed=1", "policy=test_counting", "policy.model=fake-model", f"policy.cache_dir={tmp_path / 'cache'}", *extra])


def _run(cfg, **kw):
    pol = Counting(cfg.policy, **kw)
    return run_episode(cfg, policy=pol, config_dict=to_dict(cfg)).result.to_dict(), pol


def test_second_identical_run_makes_no_model_call(tmp_path):
    r1, p1 = _run(_cfg(tmp_path))
    r2, p2 = _run(_cfg(tmp_path))
    assert p1.calls == 1 and p1.stats["model_calls"] == 1 and p1.stats["cache_hits"] == 0
    assert p2.calls == 0 and p2.stats["model_calls"] == 0 and p2.stats["cache_hits"] == 1
    assert r1["answers"] == r2["answers"] == [ANSWER] and r1["metrics"] == r2["metrics"]


@pytest.mark.parametrize("change", ["policy.max_new_tokens=64", "policy.model=other", "policy.temperature=0.5"])
def test_a_changed_generation_setting_misses(tmp_path, requests, change):
    _ask(tmp_path, requests, "policy.cache=on")
    _, p = _ask(tmp_path, requests, "policy.cache=on")
    assert p.calls == 0
    _, p = _ask(tmp_path, requests, "policy.cache=on", change)
    assert p.calls == 2 and p.stats["cache_hits"] == 0


@pytest.mark.parametrize("change", ["policy.preset=maniplvm_r1", "render.width=320"])
def test_a_changed_prompt_misses(tmp_path, change):
    _run(_cfg(tmp_path))
    _, p = _run(_cfg(tmp_path, change))
    assert p.calls >= 1 and p.stats["cache_hits"] == 0


@pytest.fixture(scope="module")
def requests():
    from sim2d3d.export import episode_config, episode_prompts

    return [r for s in (0, 1) for r in episode_prompts(episode_config(load_config([]), "wipe_table", s))]


def _ask(tmp_path, requests, *extra, answer=ANSWER):
    pol = Counting(_cfg(tmp_path, *extra).policy, answer=answer)
    return pol.respond(requests), pol


def test_sampling_is_not_cached_by_default_but_can_be(tmp_path, requests):
    for _ in range(2):
        _, p = _ask(tmp_path, requests, "policy.temperature=0.7")
        assert p.cache is None and p.calls == 2
    _ask(tmp_path, requests, "policy.temperature=0.7", "policy.cache=on")
    _, p = _ask(tmp_path, requests, "policy.temperature=0.7", "policy.cache=on")
    assert p.calls == 0
    _, p = _ask(tmp_path, requests, "policy.temperature=0.7", "policy.cache=on", "policy.sample_seed=3")
    assert p.calls == 2  # another sampling seed is another answer


def test_cache_off_and_errors_are_not_cached(tmp_path, requests):
    _ask(tmp_path, requests)
    _, p = _ask(tmp_path, requests, "policy.cache=off")
    assert p.cache is None and p.calls == 2
    err = ModelError("http_503", "overloaded")
    got, p = _ask(tmp_path / "b", requests, answer=lambda prompt: err)
    assert got == [err, err] and p.stats["errors"] == 2
    got, p = _ask(tmp_path / "b", requests)
    assert p.calls == 2 and got == [ANSWER, ANSWER]
    with pytest.raises(ValueError, match="policy.cache"):
        Counting(_cfg(tmp_path, "policy.cache=sometimes").policy)


def test_cache_files_hold_only_the_answer(tmp_path, requests):
    _ask(tmp_path, requests[:1])
    files = list((tmp_path / "cache").glob("*/*.json"))
    assert len(files) == 1
    rec = json.loads(files[0].read_text())
    assert rec["answer"] == ANSWER and set(rec) == {"answer", "meta", "created"}
