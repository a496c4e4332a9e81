"""The closed loop, stage by stage: observe -> answer -> parse -> lift -> plan -> act -> score.

`run_episode` runs them in sequence (episode.py); `prepare` is the observe stage alone, shared by
sweeps (their prompt phase) and `export`; `EpisodeHooks` lets tools watch a run.
"""

from sim2d3d.pipeline.episode import EpisodeOutput, run_episode
from sim2d3d.pipeline.hooks import EpisodeHooks
from sim2d3d.pipeline.observe import Prepared, make_task_for, prepare
from sim2d3d.pipeline.record import OverlayGeometry
from sim2d3d.pipeline.stages import Answers, Steps, Verdict
from sim2d3d.results import FAILURES

__all__ = ["FAILURES", "Answers", "EpisodeHooks", "EpisodeOutput", "OverlayGeometry", "Prepared", "Steps",
           "Verdict", "make_task_for", "prepare", "run_episode"]
