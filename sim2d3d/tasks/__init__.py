"""Tasks: seeded scenes with a privileged expert, ground truth and a success predicate."""

from sim2d3d.tasks.base import TABLE_TOP_Z, Draw, Episode, Expert, Outcome, Placed, Task, TaskConfig, TaskState, rng_for

__all__ = ["TABLE_TOP_Z", "Draw", "Episode", "Expert", "Outcome", "Placed", "Task", "TaskConfig", "TaskState", "rng_for"]
