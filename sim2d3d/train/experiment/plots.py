"""Learning curves with matplotlib: SFT loss, GRPO reward (the weighted sum and each function), and
val success / IoU per saved checkpoint, vs step."""

from __future__ import annotations

from pathlib import Path

from sim2d3d.train.experiment.arms import ARMS, loss_curve, reward_curve


def write_plots(ctx, curves: dict) -> dict:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out = ctx.out / "plots"
    out.mkdir(parents=True, exist_ok=True)
    files = {}
    fig, ax = plt.subplots(figsize=(6, 4))
    for a in ARMS:
        if a.kind == "sft" and loss_curve(ctx, a.name):
            steps, losses = zip(*loss_curve(ctx, a.name))
            ax.plot(steps, losses, label=a.label)
    ax.set(xlabel="step", ylabel="SFT loss", yscale="log", title="SFT training loss")
    ax.legend()
    files["sft_loss"] = _save(fig, out / "sft_loss.png")
    fig, axes = plt.subplots(1, 3, figsize=(14, 4), sharey=False)
    for ax, a in zip(axes, [a for a in ARMS if a.kind == "grpo"]):
        log = reward_curve(ctx, a.name)
        for key in sorted({k for e in log for k in e if k != "step"}):
            pts = [(e["step"], e[key]) for e in log if key in e]
            ax.plot(*zip(*pts), marker=".", label=key.replace("rewards/", "").replace("/mean", ""))
        ax.set(xlabel="step", ylabel="mean reward", title=a.label)
        ax.legend(fontsize=7)
    files["grpo_reward"] = _save(fig, out / "grpo_reward.png")
    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    for key, ax in zip(("success_rate", "iou"), axes):
        for a in ARMS:
            start = int(ctx.s.sft_steps) if a.kind == "grpo" else 0  # GRPO goes on from arm 2's last step
            pts = [(start + r["step"], r[key]) for r in curves.get(a.name, [])]
            if pts:
                ax.plot(*zip(*pts), marker="o", label=a.label)
        ax.set(xlabel="training step (GRPO arms after arm 2's SFT steps)", ylabel=f"val {key}",
               title=f"val {key} vs step")
        ax.legend(fontsize=7)
    files["val_curves"] = _save(fig, out / "val_curves.png")
    return files


def _save(fig, path: Path) -> str:
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    import matplotlib.pyplot as plt

    plt.close(fig)
    return str(path)
