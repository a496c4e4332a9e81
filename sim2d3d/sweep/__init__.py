"""Batch success-rate sweeps: scenes x seeds x swept settings, parallel, resumable, optionally on Ray.

`python -m sim2d3d.sweep scenes=all seeds=0:50 policy.noise_px=[0,5,10,20,40] workers=2 out=DIR`
writes DIR/episodes.jsonl (one record per episode, appended as each finishes), summary.csv /
summary.md / correlations.csv and plots; rerunning the command resumes.
"""

from sim2d3d.sweep.config import EpisodeSpec, SweepConfig, SweepPlan, episode_key, make_plan, parse_seeds
from sim2d3d.sweep.runner import SweepResult, run_sweep
from sim2d3d.sweep.stats import point_biserial, spearman, wilson_interval

__all__ = ["EpisodeSpec", "SweepConfig", "SweepPlan", "SweepResult", "episode_key", "make_plan", "parse_seeds",
           "point_biserial", "run_sweep", "spearman", "wilson_interval"]
