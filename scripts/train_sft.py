"""Supervised fine-tuning of a Qwen2.5-VL-style checkpoint on a dataset's oracle answers (TRL's SFTTrainer).

    python -m sim2d3d.dataset scenes=all seeds=0:1000 preset=default out=data/train
    python scripts/train_sft.py model=Qwen/Qwen2.5-VL-3B-Instruct dataset=data/train steps=1000 lr=1e-5 out=ckpt/sft

Writes the checkpoint (model, processor) to out=, with train_log.jsonl (TRL's log) and
train_summary.json. Needs the hf and train extras.
"""

import sys

from sim2d3d.train.cli import main, parse as parse_settings
from sim2d3d.train.sft import SFTSettings, train_sft

REQUIRED = ("model", "dataset")


def parse(argv):
    """The SFTSettings of a command line, checked, nothing loaded or trained (what main runs)."""
    return parse_settings([a for a in argv if a not in ("-h", "--help")], SFTSettings, REQUIRED)


if __name__ == "__main__":
    sys.exit(main(None, SFTSettings, train_sft, __doc__, REQUIRED))
