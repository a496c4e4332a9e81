"""A stand-in for SimReward's simulation workers, so the reward's input side runs without physics."""

from sim2d3d.results import EpisodeResult
from sim2d3d.rewards import SimReward
from sim2d3d.rewards.sim_pool import JobOutcome

COLS = {"scene": "wipe_table", "seed": 0, "preset": "default"}
ANSWER = ('<think>{}</think><answer>{{"box": [100, 100, 300, 300], '
          '"trace": [[200, 200], [250, 250], [300, 300], [350, 350]]}}</answer>')
CUT = "\ud83d"  # a cut "\\ud83d" escape: half of an emoji


class StubRunner:
    """Stands in for the workers: every job succeeds with progress 0.5 (or `outcome(job)`); counts them."""

    def __init__(self, outcome=None):
        self.jobs, self.outcome = [], outcome

    def run(self, jobs):
        self.jobs += jobs
        return {j.cache_key: (self.outcome or self.ok)(j) for j in jobs}

    @staticmethod
    def ok(job):
        record = EpisodeResult(job.spec.scene, job.spec.seed, progress=0.5, answers=(job.text,), key=job.spec.key,
                               config_hash=job.config_hash)
        return JobOutcome(record, "ok")


def stubbed(**settings) -> tuple[SimReward, StubRunner]:
    reward = SimReward(start=False, **settings)
    reward._runner.run = (stub := StubRunner()).run
    return reward, stub
