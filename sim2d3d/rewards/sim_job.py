"""What a simulation worker runs for :class:`sim2d3d.rewards.SimReward`: one completion, one episode.

A :class:`RewardJob` is an episode spec (scene, seed, the run overrides; see
:mod:`sim2d3d.sweep.config`) and one completion text. The worker runs the pipeline's episode
(`sweep.stages.episode_with`, so guards, timings and sweep fields are the sweep's) with a
:class:`CompletionPolicy`: the completion answers the call(s) it was written for (`asks`); a two-call
preset's other call (box or trace) is answered by the oracle, i.e. the ground truth, so the reward
measures what this completion does. With `reuse_scene`, a worker renders each (scene, seed,
settings) once (:class:`SceneCache`): later completions of that prompt get a fresh build of the
episode and the first one's renders, prompts and ground truth, which the run only reads (records
identical to a fresh prepare: checked by the tests; only depth and segmentation are rendered, without
anti-aliasing, which leaves them as they are: the completion is the answer, no one looks at the prompt
image, an all-black one); those builds copy the model the scene compiled
(`tasks.compiled.ModelCache`) instead of compiling it again. Importing this module registers the job with
the sweep's workers (it is in the pool's `imports`).
"""

from __future__ import annotations

from collections import OrderedDict
from dataclasses import dataclass
from typing import ClassVar

from sim2d3d.sweep import stages
from sim2d3d.sweep.config import EpisodeSpec
from sim2d3d.sweep.jobs import EpisodeDone


@dataclass(frozen=True)
class RewardJob:
    """One completion to run in its episode; `cache_key` ties the result back to the request."""

    spec: EpisodeSpec
    config_hash: str  # the sim settings' hash, written into the record
    text: str
    asks: str  # "both", or the call of a two-call preset the text answers ("box" / "trace")
    cache_key: str
    reuse_scene: bool = True
    stage: ClassVar[str] = "reward"


class CompletionPolicy:
    """Answers the asked call(s) with the completion and any other call with the oracle's answer."""

    name = "completion"
    parse_options: dict = {}

    def __init__(self, text: str, asks: str):
        self.text, self.asks = text, asks
        self._oracle = None

    def _other(self, request):
        if self._oracle is None:
            from sim2d3d.config.sections import OracleConfig
            from sim2d3d.policies.oracle import OraclePolicy

            self._oracle = OraclePolicy(OracleConfig())
        return self._oracle.respond([request])[0]

    def respond(self, requests):
        return [self.text if self.asks in ("both", r.prompt.asks) else self._other(r) for r in requests]

    def close(self):
        pass


class SceneCache:
    """This worker's observe stages by episode (scene, seed, settings), the `size` most recent."""

    def __init__(self, size: int = 16):
        from sim2d3d.tasks.compiled import ModelCache

        self.size = size
        self.items: OrderedDict = OrderedDict()
        self.models = ModelCache(size)

    def prepared(self, key, cfg):
        """The observe stage of `cfg` with a fresh task and episode (the run changes those)."""
        from sim2d3d.pipeline import prepare
        from sim2d3d.pipeline.observe import make_task_for

        pristine = self.items.pop(key, None)
        if pristine is None:
            pristine = fresh = prepare(cfg, msaa=0, colour=False)  # depth and segmentation, no prompt image
            pristine.renderer.close()  # no pictures are drawn after the prompt's
        else:
            task = make_task_for(cfg)
            episode = task.build(int(cfg.seed), cfg.robot.kind, cfg.robot.path, models=self.models,
                                 style=cfg.render.style)
            fresh = pristine._replace(task=task, episode=episode)
        self.items[key] = pristine
        while len(self.items) > self.size:
            self.items.popitem(last=False)
        return fresh


SCENES = SceneCache()


def run_reward_job(job: RewardJob) -> EpisodeDone:
    """The episode of `job.spec` answered with `job.text` (the record says so in `run`)."""
    spec = job.spec

    def prepared_for(cfg):
        # a cached scene's renderer is closed after its prompt: later rounds (rounds > 1) render afresh
        reuse = job.reuse_scene and not (spec.sample or bool(cfg.video) or int(getattr(cfg, "rounds", 1)) > 1)
        return SCENES.prepared(spec.overrides, cfg) if reuse else None

    done = stages.episode_with(spec, job.config_hash, lambda cfg: CompletionPolicy(job.text, job.asks), prepared_for)
    run = {**done.record.run, "reward_asks": job.asks}
    return EpisodeDone(done.record.replace(run=run), done.files)


stages.register_stage(RewardJob, run_reward_job)
