"""Does the simulator reward teach? The RLVR experiment of issue 26, end to end on CPU.

``python -m sim2d3d.train.experiment out=DIR profile=smoke|full [key=value ...]`` builds a
Qwen2.5-VL-architecture model from random init, makes the train / val / test / out-of-domain sets
with ``python -m sim2d3d.dataset``, trains the five arms (SFT on all rows; SFT on half; half + GRPO
with the open-loop rewards, with SimReward + format, with both), evaluates the untrained floor, every
arm and the oracle ceiling with the same ``python -m sim2d3d.sweep``, compares arms 2-5 with
``python -m sim2d3d.compare``, and writes ``results.md`` / ``results.csv``, ``curves.csv`` and
``plots/``. Every stage writes a done-marker (``stages/<name>.json``): a rerun skips finished stages,
and an interrupted one resumes (sets and sweeps their episodes, SFT and GRPO their last checkpoint).

- :mod:`~sim2d3d.train.experiment.settings`: keys and the ``smoke`` / ``full`` profiles;
- :mod:`~sim2d3d.train.experiment.stages`: the done-markers and the resumable loop;
- :mod:`~sim2d3d.train.experiment.data`: the model and the sets;
- :mod:`~sim2d3d.train.experiment.arms`: the five arms;
- :mod:`~sim2d3d.train.experiment.evaluate`: the sweeps, the val curves, the comparison;
- :mod:`~sim2d3d.train.experiment.table`, :mod:`~sim2d3d.train.experiment.plots`: what it writes;
- :mod:`~sim2d3d.train.experiment.run`: the stages in order and the manifest.
"""
