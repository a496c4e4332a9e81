"""One closed-loop episode: scene -> render -> prompt -> policy -> parse -> lift -> skill -> execute -> score.

Every failure on the way is a classified result, never an exception to the user.
"""

from __future__ import annotations

from typing import Any, NamedTuple

import mujoco
import numpy as np

import sim2d3d
from sim2d3d.camera import camera_intrinsics, camera_pose, project
from sim2d3d.execute import ExecConfig, execute
from sim2d3d.lift import CameraView, lift_answer
from sim2d3d.metrics import iou, trace_metrics
from sim2d3d.parsing.coords import canonical_to_pixels
from sim2d3d.policies import ModelError, PolicyRequest, make_policy
from sim2d3d.prompts import get_preset
from sim2d3d.render import SceneRenderer
from sim2d3d.report.video import VideoRecorder
from sim2d3d.skills import get_skill
from sim2d3d.tasks.groundtruth import ground_truth
from sim2d3d.tasks.registry import make_task
from sim2d3d.timing import StageTimer

FAILURES = ("none", "invalid_output", "unreachable", "ik_failure", "unstable", "timeout", "model_error")
"""Episode failure categories (why an episode did not run to the end of its plan)."""


class EpisodeOutput(NamedTuple):
    """The result record (what result.json holds) and the pictures a person looks at."""

    result: dict
    prompt_rgb: np.ndarray
    final_rgb: np.ndarray
    overlay: dict  # pixel-space geometry for report.overlay.draw_overlay
    video: VideoRecorder | None


def _versions() -> dict:
    from importlib.metadata import PackageNotFoundError, version

    try:
        mink_version = version("mink")
    except PackageNotFoundError:  # pragma: no cover
        mink_version = "unknown"
    return {"sim2d3d": sim2d3d.__version__, "mujoco": mujoco.__version__, "mink": mink_version}


def _tolist(x) -> Any:
    return None if x is None else np.asarray(x, float).round(4).tolist()


class Prepared(NamedTuple):
    """An episode up to its prompts: scene, renders, camera, expert ground truth, prompts."""

    task: Any
    episode: Any
    renderer: SceneRenderer
    frames: Any  # RenderOutput(rgb, depth (robot hidden), seg)
    K: np.ndarray
    T_world_cam: np.ndarray
    ground_truth: Any
    preset: Any
    prompts: tuple


def make_task_for(cfg):
    """The task of `cfg.scene`, with the run-level switches (camera jitter) applied."""
    return make_task(cfg.scene, camera_jitter=True) if cfg.camera_jitter else make_task(cfg.scene)


def prepare(cfg, timer: StageTimer | None = None) -> Prepared:
    """Builds the seeded scene, renders it and makes the prompts; the caller closes `renderer`."""
    timer = timer or StageTimer()
    W, H = int(cfg.render.width), int(cfg.render.height)
    task = make_task_for(cfg)
    with timer("build"):
        ep = task.build(int(cfg.seed), cfg.robot.kind, cfg.robot.path)
        renderer = SceneRenderer(ep.model, width=W, height=H, shadows=bool(cfg.render.shadows))
    with timer("render"):
        frames = renderer.render_all(ep.data, ep.camera)
        K = camera_intrinsics(ep.model, ep.camera, W, H)
        T_world_cam = camera_pose(ep.model, ep.data, ep.camera)
    with timer("other"):
        expert = task.expert(ep)
        gt = ground_truth(frames.seg, ep.affordance_geom_ids, expert.trace_world, K, T_world_cam, (W, H))
        if gt is None:
            raise RuntimeError(f"{cfg.scene} seed {cfg.seed}: the affordance object is not visible")
        preset = get_preset(cfg.policy.preset)
        prompts = preset.build(ep.instruction, frames.rgb)
    return Prepared(task, ep, renderer, frames, K, T_world_cam, gt, preset, prompts)


def run_episode(cfg, policy=None, config_dict: dict | None = None) -> EpisodeOutput:
    """Runs one episode of `cfg` (a RunConfig); `policy` may be shared across episodes."""
    timer = StageTimer()
    W, H = int(cfg.render.width), int(cfg.render.height)
    task, ep, renderer, frames, K, T_world_cam, gt, preset, prompts = prepare(cfg, timer)
    model, data = ep.model, ep.data
    with timer("other"):
        policy = policy or make_policy(cfg.policy)
    with timer("policy"):
        key = f"{cfg.scene}/{int(cfg.seed)}"
        answers = policy.respond([PolicyRequest(p, gt, key, int(cfg.seed)) for p in prompts])
        errors = [a for a in answers if isinstance(a, ModelError)]
        answers = [None if isinstance(a, ModelError) else a for a in answers]
    with timer("parse"):
        answer = preset.parse(answers, (W, H), **getattr(policy, "parse_options", {}))
    metrics = {"iou": float(iou(answer.box, gt.box)) if answer.box is not None else 0.0}
    metrics.update(trace_metrics(answer.trace, gt.trace, (W, H)) if answer.trace is not None else {})

    failure, detail = "none", ""
    lift = splan = exec_res = None
    if errors:  # no answer could be had: not the model's fault as an answer, not executed
        failure, detail = "model_error", "; ".join(str(e) for e in errors)
    elif answer.failure != "none" or answer.box is None or answer.trace is None:
        failure, detail = "invalid_output", answer.failure if answer.failure != "none" else "missing box or trace"
    else:
        with timer("lift"):
            view = CameraView(frames.depth, K, T_world_cam)
            lift = lift_answer(view, answer.box, answer.trace)
            splan = get_skill(task.skill).plan(lift, task.skill_params(ep), ep.robot)
        if splan.failure != "none":
            failure, detail = splan.failure, ",".join(splan.flags)
    video = VideoRecorder(int(cfg.video_fps)) if cfg.video else None
    if failure == "none":
        exec_cfg = ExecConfig(control_dt=float(cfg.execution.control_dt), reach_tol=float(cfg.execution.reach_tol_m),
                              max_time=float(task.horizon_s))

        def on_step(m, d, t):
            task.on_control_step(ep)
            if video is not None and video.due(d.time):
                video.add(renderer.rgb(d, ep.camera))

        t_exec = StageTimer()
        with t_exec("exec"):
            exec_res = execute(model, data, splan.plan, ep.robot, exec_cfg, on_control_step=on_step)
        timer.add("ik", exec_res.time_ik_s)
        timer.add("physics", exec_res.time_physics_s)
        timer.add("other", max(t_exec.total - exec_res.time_ik_s - exec_res.time_physics_s, 0.0))
        if exec_res.status != "ok":
            failure, detail = exec_res.status, f"waypoint {exec_res.failed_waypoint}"
    with timer("other"):
        outcome = task.evaluate(ep)
    with timer("render"):
        final_rgb = renderer.rgb(data, ep.camera)
    renderer.close()

    exec_px = project(exec_res.tcp_path, K, T_world_cam)[0] if exec_res is not None and len(exec_res.tcp_path) else None
    result = {
        "scene": cfg.scene,
        "seed": int(cfg.seed),
        "instruction": ep.instruction,
        "attributes": ep.attributes,
        "success": bool(outcome.success) and failure == "none",
        "progress": round(float(outcome.progress), 6),
        "failure": failure,
        "failure_detail": detail,
        "metrics": {k: (None if v is None else round(float(v), 4)) for k, v in metrics.items()},
        "tracking_error_mean_m": None if exec_res is None else round(float(exec_res.tracking_error_mean), 6),
        "tracking_error_max_m": None if exec_res is None else round(float(exec_res.tracking_error_max), 6),
        "ik_converged_fraction": None if exec_res is None else round(float(exec_res.ik_converged_fraction), 6),
        "parse": {"failure": answer.failure, "failures": list(answer.failures), "convention": answer.convention},
        "lift_flags": list(lift.flags) if lift is not None else [],
        "skill_flags": list(splan.flags) if splan is not None else [],
        "answers": list(answers),
        "ground_truth": {"box": _tolist(gt.box), "trace": _tolist(gt.trace), "convention": "norm1000"},
        "prediction": {"box": _tolist(answer.box), "trace": _tolist(answer.trace)},
        "outcome": outcome.details,
        "execution": None if exec_res is None else {
            "status": exec_res.status,
            "sim_time_s": round(float(exec_res.sim_time), 4),
            "n_ik_solves": int(exec_res.n_ik_solves),
            "n_physics_steps": int(exec_res.n_physics_steps),
        },
        "image_size": [W, H],
        "versions": _versions(),
        "config": config_dict or {},
        "timings_s": {k: round(v, 4) for k, v in timer.seconds.items()} | {"total": round(timer.total, 4)},
    }
    overlay = {
        "gt_box_px": canonical_to_pixels(gt.box.reshape(2, 2), (W, H)).ravel(),
        "gt_trace_px": canonical_to_pixels(gt.trace, (W, H)),
        "pred_box_px": None if answer.box is None else canonical_to_pixels(np.asarray(answer.box).reshape(2, 2), (W, H)).ravel(),
        "pred_trace_px": None if answer.trace is None else canonical_to_pixels(answer.trace, (W, H)),
        "exec_path_px": exec_px,
    }
    return EpisodeOutput(result, frames.rgb, final_rgb, overlay, video)
