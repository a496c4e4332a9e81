"""Benchmark: one oracle episode's wall time by stage, against the physical floor on this machine.

The floor is what the episode cannot avoid: bare `mj_step` replaying the episode's own actuator
commands (same simulated time, same contacts),
bare `mujoco.Renderer` renders of the same frames (the same scene, camera and look, shadows as the run's) (RGB + depth + segmentation for the prompt, RGB
for the final frame), and the same number of bare mink solves. Prints figures; asserts nothing.

    python3 scripts/bench_episode.py [scene=wipe_table] [seed=0] [repeats=3]
"""

from __future__ import annotations

import sys
import time

import sim2d3d  # noqa: F401  (selects the GL backend before mujoco is imported)
import mink
import mujoco
import numpy as np

from sim2d3d.config import load_config
from sim2d3d.pipeline import EpisodeHooks, make_task_for, run_episode
from sim2d3d.pipeline.observe import build_for


def record_controls(cfg) -> list[np.ndarray]:
    """Runs the episode once, recording the actuator commands of every control step (EpisodeHooks)."""
    ctrls: list[np.ndarray] = []
    run_episode(cfg, hooks=EpisodeHooks([lambda m, d, t: ctrls.append(d.ctrl.copy())]))
    return ctrls


def physics_floor(task, cfg, ctrls: list[np.ndarray]) -> float:
    """Seconds of bare `mj_step` replaying the episode's actuator commands on a fresh build."""
    ep = build_for(task, cfg)
    m, d = ep.model, ep.data
    nsub = int(round(float(cfg.execution.control_dt) / m.opt.timestep))
    t0 = time.perf_counter()
    for u in ctrls:
        d.ctrl[:] = u
        mujoco.mj_step(m, d, nstep=nsub)
    return time.perf_counter() - t0


def ik_floor(task, cfg, n_ik: int) -> float:
    """Seconds of `n_ik` bare mink solves (frame + posture task, joint limits) on the scene model."""
    ep = build_for(task, cfg)
    m, d = ep.model, ep.data
    conf = mink.Configuration(m)
    conf.update(d.qpos)
    task_tcp = mink.FrameTask(ep.robot.tcp_site, "site", position_cost=1.0, orientation_cost=1.0)
    task_tcp.set_target(conf.get_transform_frame_to_world(ep.robot.tcp_site, "site"))
    posture = mink.PostureTask(m, cost=1e-2)
    posture.set_target_from_configuration(conf)
    limits = [mink.ConfigurationLimit(m)]
    t0 = time.perf_counter()
    for _ in range(max(n_ik, 1)):
        v = mink.solve_ik(conf, [task_tcp, posture], 0.02, "daqp", 1e-3, limits=limits)
        conf.integrate_inplace(v, 0.02)
    return time.perf_counter() - t0


def floor_seconds(cfg, ctrls: list[np.ndarray], n_ik: int, width: int, height: int, repeats: int = 1) -> dict:
    """Seconds for the bare work an episode of this size needs (physics and IK: best of `repeats`,
    as the episode itself is the best of its repeats)."""
    task = make_task_for(cfg)
    physics = min(physics_floor(task, cfg, ctrls) for _ in range(max(1, repeats)))
    ik = min(ik_floor(task, cfg, n_ik) for _ in range(max(1, repeats)))

    ep = build_for(task, cfg)  # the episode's scene: its camera, look and robot
    m, d = ep.model, ep.data
    r = mujoco.Renderer(m, height, width)
    r.scene.flags[mujoco.mjtRndFlag.mjRND_SHADOW] = bool(cfg.render.shadows)  # as the episode draws it
    r.update_scene(d, ep.camera)
    r.render()  # warm-up (context, textures)
    t0 = time.perf_counter()
    r.update_scene(d, ep.camera)
    r.render()
    r.enable_depth_rendering()
    r.update_scene(d, ep.camera)
    r.render()
    r.disable_depth_rendering()
    r.enable_segmentation_rendering()
    r.update_scene(d, ep.camera)
    r.render()
    r.disable_segmentation_rendering()
    r.update_scene(d, ep.camera)
    r.render()
    render = time.perf_counter() - t0
    r.close()
    return {"physics": physics, "render": render, "ik": ik}


def parse(argv: list[str]):
    """(repeats, the episode's RunConfig) of a command line (`repeats=N` and RunConfig keys), checked; nothing runs."""
    from sim2d3d.config import ConfigError

    bad = [a for a in argv if "=" not in a]
    if bad:
        raise ConfigError(f"arguments are key=value, got {bad[0]!r}")
    args = dict(a.split("=", 1) for a in argv)
    repeats = args.pop("repeats", "3")
    if not repeats.isdigit() or int(repeats) < 1:
        raise ConfigError(f"repeats: expected an integer >= 1, got {repeats!r}")
    return int(repeats), load_config([f"{k}={v}" for k, v in args.items()] + ["quiet=true"])


def main(argv: list[str]) -> None:
    repeats, cfg = parse(argv)
    run_episode(cfg)  # warm-up: imports, GL context, first compile
    runs = [run_episode(cfg).result for _ in range(repeats)]
    best = min(runs, key=lambda r: r.timings_s["total"])
    t = best.timings_s
    ex = best.execution._asdict() if best.execution else {"n_physics_steps": 0, "n_ik_solves": 0, "sim_time_s": None}
    fl = floor_seconds(cfg, record_controls(cfg), ex["n_ik_solves"], cfg.render.width, cfg.render.height, repeats)
    floor = sum(fl.values())
    stages = {
        "render": t.get("render", 0.0),
        "lift": t.get("lift", 0.0),
        "ik": t.get("ik", 0.0),
        "physics": t.get("physics", 0.0),
        "other": t["total"] - sum(t.get(k, 0.0) for k in ("render", "lift", "ik", "physics")),
    }
    print(f"scene {cfg.scene} seed {cfg.seed}: success={best.success} sim_time={ex['sim_time_s']} s, "
          f"{ex['n_physics_steps']} physics steps, {ex['n_ik_solves']} IK solves (best of {repeats})")
    print(f"{'stage':10s} {'episode [ms]':>13s} {'floor [ms]':>11s} {'ratio':>6s}")
    for k, v in stages.items():
        f = fl.get(k)
        print(f"{k:10s} {1000 * v:13.1f} {('%11.1f' % (1000 * f)) if f is not None else '          -'} "
              f"{('%6.2f' % (v / f)) if f else '     -'}")
    print(f"{'total':10s} {1000 * t['total']:13.1f} {1000 * floor:11.1f} {t['total'] / floor:6.2f}")
    print(f"targets: ratio <= 2.0 -> {'met' if t['total'] <= 2 * floor else 'NOT met'}; "
          f"<= 0.5 s per episode -> {'met' if t['total'] <= 0.5 else 'NOT met'}")
    print("per-stage detail [ms]: " + ", ".join(f"{k} {1000 * v:.1f}" for k, v in t.items()))


if __name__ == "__main__":
    main(sys.argv[1:])
