"""A Qwen2.5-VL checkpoint folder with random weights (the hub's file layout), built here.

No pretrained weights can be downloaded on these machines, so the tests and the RLVR experiment
(:mod:`sim2d3d.train.experiment`) start from random initialisation: a byte-level BPE trained on the
prompt presets' text and the numbers 0-999, Qwen's special tokens, Qwen2.5-VL-*-Instruct's chat
template, and a config small enough for CPU training. ``policy=hf`` and the training scripts load the
folder like a hub checkpoint (see shared/reference/tiny_qwen_offline.md for the config's constraints).
"""

from __future__ import annotations

import json
from pathlib import Path

# Qwen's special tokens, in Qwen's order (their ids follow the BPE vocabulary).
SPECIAL_TOKENS = [
    "<|endoftext|>", "<|im_start|>", "<|im_end|>", "<|object_ref_start|>", "<|object_ref_end|>",
    "<|box_start|>", "<|box_end|>", "<|quad_start|>", "<|quad_end|>", "<|vision_start|>",
    "<|vision_end|>", "<|vision_pad|>", "<|image_pad|>", "<|video_pad|>",
]

# Qwen2.5-VL-*-Instruct's chat template (chat_template.json on the hub).
CHAT_TEMPLATE = (
    "{% set image_count = namespace(value=0) %}{% set video_count = namespace(value=0) %}"
    "{% for message in messages %}{% if loop.first and message['role'] != 'system' %}"
    "<|im_start|>system\nYou are a helpful assistant.<|im_end|>\n{% endif %}"
    "<|im_start|>{{ message['role'] }}\n{% if message['content'] is string %}{{ message['content'] }}<|im_end|>\n"
    "{% else %}{% for content in message['content'] %}"
    "{% if content['type'] == 'image' or 'image' in content or 'image_url' in content %}"
    "{% set image_count.value = image_count.value + 1 %}{% if add_vision_id %}Picture {{ image_count.value }}: {% endif %}"
    "<|vision_start|><|image_pad|><|vision_end|>"
    "{% elif content['type'] == 'video' or 'video' in content %}{% set video_count.value = video_count.value + 1 %}"
    "{% if add_vision_id %}Video {{ video_count.value }}: {% endif %}<|vision_start|><|video_pad|><|vision_end|>"
    "{% elif 'text' in content %}{{ content['text'] }}{% endif %}{% endfor %}<|im_end|>\n{% endif %}{% endfor %}"
    "{% if add_generation_prompt %}<|im_start|>assistant\n{% endif %}"
)

PREPROCESSOR = {
    "min_pixels": 3136, "max_pixels": 12845056, "patch_size": 14, "temporal_patch_size": 2, "merge_size": 2,
    "image_mean": [0.48145466, 0.4578275, 0.40821073], "image_std": [0.26862954, 0.26130258, 0.27577711],
    "image_processor_type": "Qwen2VLImageProcessor", "processor_class": "Qwen2_5_VLProcessor",
}


def _corpus() -> list[str]:
    from sim2d3d.prompts.presets import PRESETS

    texts = [t for p in PRESETS.values() for t in p.templates]
    texts += ['<think>x</think><answer>{"box": [1, 2, 3, 4], "trace": [[5, 6], [7, 8], [9, 0]]}</answer>',
              '```json\n[{"bbox_2d": [10, 20, 30, 40], "label": "sponge"}]\n```', "wipe the stain off the table"]
    return texts * 4 + [str(i) for i in range(1000)]


def build_random_qwen(out: Path, seed: int = 0, *, hidden: int = 64, layers: int = 2, vocab: int = 600,
                      max_pixels: int = PREPROCESSOR["max_pixels"], vision_hidden: int = 32, vision_depth: int = 2) -> Path:
    """Writes a random Qwen2.5-VL checkpoint with the hub's file layout into `out`: ~0.2 M parameters
    by default; `hidden` (text width, a multiple of 16), `layers`, `vocab` (BPE size), the image
    processor's `max_pixels` (the image is resized to at most that many pixels) and the vision tower's
    `vision_hidden` (a multiple of 8) and `vision_depth` make a larger or faster one."""
    check_size(hidden, layers, vocab, max_pixels, vision_hidden, vision_depth)
    from sim2d3d.policies.hf import import_torch

    import_torch()  # the same guard as the hf policy (triton vs Mesa's LLVM, see there)
    import torch
    from tokenizers import Tokenizer, decoders, models, pre_tokenizers, trainers
    from transformers import AutoConfig, AutoModelForImageTextToText, Qwen2TokenizerFast

    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    # 1. tokenizer: byte-level BPE trained here, Qwen's special tokens added after construction
    bpe = Tokenizer(models.BPE())
    bpe.pre_tokenizer = pre_tokenizers.ByteLevel(add_prefix_space=False)
    bpe.decoder = decoders.ByteLevel()
    bpe.train_from_iterator(_corpus(), trainers.BpeTrainer(vocab_size=vocab, initial_alphabet=pre_tokenizers.ByteLevel.alphabet(),
                                                          show_progress=False))
    model_json = json.loads(bpe.to_str())["model"]
    merges = [tuple(m.split(" ")) if isinstance(m, str) else tuple(m) for m in model_json["merges"]]
    tok = Qwen2TokenizerFast(vocab=model_json["vocab"], merges=merges)
    tok.add_special_tokens({"additional_special_tokens": SPECIAL_TOKENS})
    tok.eos_token = "<|im_end|>"
    tok.pad_token = "<|endoftext|>"
    tok.padding_side = "left"
    tok.save_pretrained(out)
    (out / "vocab.json").write_text(json.dumps(model_json["vocab"], ensure_ascii=False))
    (out / "merges.txt").write_text("#version: 0.2\n" + "".join(f"{a} {b}\n" for a, b in merges))
    ids = {t: tok.convert_tokens_to_ids(t) for t in SPECIAL_TOKENS}
    # 2. config: flat hub style, text fields at the top, vision_config nested
    config = {
        "architectures": ["Qwen2_5_VLForConditionalGeneration"], "model_type": "qwen2_5_vl",
        "hidden_size": hidden, "intermediate_size": 2 * hidden, "num_hidden_layers": layers, "num_attention_heads": 4,
        "num_key_value_heads": 2, "hidden_act": "silu", "max_position_embeddings": 8192, "max_window_layers": layers,
        "rms_norm_eps": 1e-6, "rope_theta": 1000000.0, "sliding_window": 8192, "use_sliding_window": False,
        "tie_word_embeddings": True, "torch_dtype": "float32", "use_cache": True, "attention_dropout": 0.0,
        "vocab_size": len(tok) + 6, "rope_scaling": {"type": "mrope", "mrope_section": _mrope_section(hidden // 4)},
        "bos_token_id": ids["<|endoftext|>"], "eos_token_id": ids["<|im_end|>"], "pad_token_id": ids["<|endoftext|>"],
        "image_token_id": ids["<|image_pad|>"], "video_token_id": ids["<|video_pad|>"],
        "vision_start_token_id": ids["<|vision_start|>"], "vision_end_token_id": ids["<|vision_end|>"],
        "vision_token_id": ids["<|vision_pad|>"],
        "vision_config": {
            "depth": vision_depth, "hidden_act": "silu", "hidden_size": vision_hidden,
            "intermediate_size": 2 * vision_hidden, "num_heads": 2,
            "in_chans": 3, "out_hidden_size": hidden, "patch_size": 14, "spatial_merge_size": 2, "spatial_patch_size": 14,
            "temporal_patch_size": 2, "window_size": 112, "fullatt_block_indexes": [vision_depth - 1], "tokens_per_second": 2,
        },
    }
    (out / "config.json").write_text(json.dumps(config, indent=2))
    # 3. random weights, sharded with an index like the hub's multi-file checkpoints
    torch.manual_seed(seed)
    model = AutoModelForImageTextToText.from_config(AutoConfig.from_pretrained(out))
    model.save_pretrained(out, max_shard_size="500KB")
    (out / "config.json").write_text(json.dumps(config, indent=2))  # keep the hub's flat layout
    (out / "generation_config.json").write_text(json.dumps(
        {"bos_token_id": config["bos_token_id"], "eos_token_id": [ids["<|im_end|>"], ids["<|endoftext|>"]],
         "pad_token_id": config["pad_token_id"], "do_sample": True, "temperature": 0.1, "top_k": 1, "top_p": 0.001,
         "repetition_penalty": 1.05}, indent=2))
    (out / "preprocessor_config.json").write_text(json.dumps(dict(PREPROCESSOR, max_pixels=int(max_pixels)), indent=2))
    (out / "chat_template.json").write_text(json.dumps({"chat_template": CHAT_TEMPLATE}, indent=2))
    (out / "chat_template.jinja").unlink(missing_ok=True)  # the hub's Qwen2.5-VL folders hold chat_template.json
    return out


def _mrope_section(head_dim: int) -> list[int]:
    """Temporal, height, width rotary sections summing to head_dim / 2 ([2, 3, 3] for head_dim 16)."""
    half = head_dim // 2
    t = half // 4
    return [t, (half - t) // 2, half - t - (half - t) // 2]


def check_size(hidden: int, layers: int, vocab: int, max_pixels: int, vision_hidden: int, vision_depth: int) -> None:
    """The sizes a Qwen2.5-VL config accepts (4 text heads with mrope, 2 vision heads), or a ValueError."""
    if hidden < 16 or hidden % 16:
        raise ValueError(f"hidden must be a multiple of 16 (4 heads, mrope), got {hidden}")
    if vision_hidden < 8 or vision_hidden % 8:
        raise ValueError(f"vision_hidden must be a multiple of 8 (2 heads, rotary), got {vision_hidden}")
    for name, value, low in (("layers", layers, 1), ("vision_depth", vision_depth, 1), ("vocab", vocab, 300),
                             ("max_pixels", max_pixels, PREPROCESSOR["min_pixels"])):
        if int(value) < low:
            raise ValueError(f"{name} must be >= {low}, got {value}")


def parameter_count(model_dir: str | Path) -> int:
    """Parameters stored in a checkpoint folder's safetensors files (tied weights counted once)."""
    from safetensors import safe_open

    n = 0
    for f in sorted(Path(model_dir).glob("*.safetensors")):
        with safe_open(str(f), "pt") as st:
            for key in st.keys():
                shape = st.get_slice(key).get_shape()
                count = 1
                for d in shape:
                    count *= int(d)
                n += count
    return n
