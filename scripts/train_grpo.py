"""GRPO on a Qwen2.5-VL-style checkpoint with the simulation-verified reward (TRL's GRPOTrainer).

    python -m sim2d3d.dataset scenes=all seeds=0:1000 preset=default out=data/train
    python scripts/train_grpo.py model=ckpt/sft dataset=data/train steps=500 out=ckpt/grpo \\
        sim=1 format=0.5 path=0.5 num_generations=8 beta=0.04 lr=1e-6 max_completion_length=256

Rewards (weights; 0 leaves one out): sim (sim2d3d.rewards.SimReward: success and progress of the
answer executed in its scene and seed), format, path, affordance, endpoint, trajectory (the open-loop
rewards of sim2d3d.rewards.trl); TRL logs each. Writes the checkpoint, train_log.jsonl (TRL's log),
sim_steps.jsonl (per step: wall time, simulator wait), sim_log/episodes.jsonl (every episode) and
train_summary.json to out=. Needs the hf and train extras (vLLM for use_vllm=true).
"""

import sys

from sim2d3d.train.cli import main, parse as parse_settings
from sim2d3d.train.grpo import GRPOSettings, train_grpo

REQUIRED = ("model", "dataset")


def parse(argv):
    """The GRPOSettings of a command line, checked, nothing loaded or trained (what main runs)."""
    return parse_settings([a for a in argv if a not in ("-h", "--help")], GRPOSettings, REQUIRED)


if __name__ == "__main__":
    sys.exit(main(None, GRPOSettings, train_grpo, __doc__, REQUIRED))
