"""Training on the scenes' datasets with TRL (the ``train`` extra: trl, datasets; plus ``hf``).

- :mod:`~sim2d3d.train.data`: a ``python -m sim2d3d.dataset format=hf`` folder as TRL rows;
- :mod:`~sim2d3d.train.sft`: supervised fine-tuning on the oracle's answers (``scripts/train_sft.py``);
- :mod:`~sim2d3d.train.grpo`: GRPO with the simulation-verified reward and the open-loop rewards as
  separate reward functions (``scripts/train_grpo.py``);
- :mod:`~sim2d3d.train.result`: what both return (:class:`TrainResult`);
- :mod:`~sim2d3d.train.cli`: the scripts' typed ``key=value`` command lines.

torch is imported the hf policy's way (:func:`sim2d3d.policies.hf.import_torch`, the triton / Mesa
LLVM clash), so training may start after rendering in the same process.
"""
