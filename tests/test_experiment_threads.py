"""The experiment's torch thread counts: an SFT arm trains on every core by default (nothing simulates
beside it), the rest of a run keeps `torch_threads`, and neither leaks out of the block that set it."""

import os

import pytest

from tiny_qwen import require_hf

require_hf()

from sim2d3d.config import ConfigError  # noqa: E402
from sim2d3d.train.experiment.__main__ import parse  # noqa: E402
from sim2d3d.train.experiment.settings import identity  # noqa: E402
from sim2d3d.train.experiment.stages import torch_threads  # noqa: E402


def test_the_block_sets_the_count_and_restores_it_even_on_an_error():
    import torch

    before = torch.get_num_threads()
    with torch_threads(1):
        assert torch.get_num_threads() == 1
        with torch_threads(0):  # 0: every core this process may use
            assert torch.get_num_threads() == len(os.sched_getaffinity(0))
        assert torch.get_num_threads() == 1
    assert torch.get_num_threads() == before
    with pytest.raises(RuntimeError), torch_threads(1):
        raise RuntimeError("a stage failed")
    assert torch.get_num_threads() == before


def test_sft_threads_is_checked_and_not_part_of_the_experiments_identity(tmp_path):
    with pytest.raises(ConfigError, match="sft_threads"):
        parse([f"out={tmp_path / 'x'}", "sft_threads=-1"])
    one, all_cores = (parse([f"out={tmp_path / 'x'}", f"sft_threads={n}"]) for n in (1, 0))
    assert one.sft_threads == 1 and all_cores.sft_threads == 0
    assert identity(one) == identity(all_cores)  # a rerun on another machine resumes the same experiment
