"""Ordered subgoals: the stages of a task (reached, grasped, lifted, ...), so a record says where it failed.

A task declares them once, in order, as its class attribute `subgoals`, a tuple of
`Subgoal(name, holds)` where `holds(task, episode) -> bool` reads the current simulation state and
the task's typed state. The episode latches them in order (`advance`, after every control step and
when it is scored): the next subgoal counts once it holds at a step at or after the one at which
its predecessor was reached, so `released` means let go after `placed`, and a record's subgoals are
True up to the first one never reached. They describe the episode; `success` stays the task's
predicate on the final state (an object placed, then knocked out, has `placed` but no success).
An episode's `progress` derives from them (`subgoal_progress`): success is the stage after the last.

The predicates below are the shared sim-state tests (contacts, the TCP, body heights); the
`pick_place_subgoals` / `handle_subgoals` factories give the common sequences from a scene's own
tests of its goal, and a multi-step task chains them with a `prefix` per step (`carry_subgoals`
when the step may carry any of several objects).
"""

from __future__ import annotations

import math
import weakref
from typing import Any, Callable, Hashable, NamedTuple, Sequence

import numpy as np

from sim2d3d.tasks.contacts import contact_geoms

REACH_MARGIN_M = 0.02
"""`reached`: the TCP within the body's bounding sphere plus this margin [m]."""
LIFT_M = 0.02
"""`lifted`: the body at least this high above its resting height [m]."""


class Subgoal(NamedTuple):
    """One stage of a task: its name (a result.json key) and its test on the current state."""

    name: str
    holds: Callable[[Any, Any], bool]  # (task, episode) -> bool


def check_subgoals(subgoals) -> None:
    """Raises TypeError / ValueError unless `subgoals` is a tuple of `Subgoal`s with distinct identifier names."""
    if not isinstance(subgoals, tuple) or not all(isinstance(g, Subgoal) for g in subgoals):
        raise TypeError(f"subgoals must be a tuple of Subgoal, got {subgoals!r}")
    names = [g.name for g in subgoals]
    bad = [n for n in names if not (isinstance(n, str) and n.isidentifier())]
    if bad or len(set(names)) != len(names):
        raise ValueError(f"subgoal names must be distinct identifiers, got {names}")
    if not all(callable(g.holds) for g in subgoals):
        raise TypeError("each Subgoal.holds must be callable (task, episode) -> bool")


def advance(subgoals: Sequence[Subgoal], task, episode) -> int:
    """Latches the next subgoals that hold now, in order; returns how many are reached so far."""
    while episode.subgoals_reached < len(subgoals) and subgoals[episode.subgoals_reached].holds(task, episode):
        episode.subgoals_reached += 1
    return episode.subgoals_reached


def as_flags(subgoals: Sequence[Subgoal], n_reached: int) -> dict[str, bool]:
    """{name: reached} in the declared order."""
    return {g.name: i < n_reached for i, g in enumerate(subgoals)}


def subgoal_progress(n_reached: int, n: int, success: bool) -> float:
    """An episode's progress in [0, 1]: 1 when the task succeeded, else `n_reached / (n + 1)`.

    The `n` ordered subgoals are the stages before the task's success, which counts as the last one,
    so progress is 1 exactly on success and grows with each subgoal reached, the same in every scene.
    """
    if not 0 <= n_reached <= n:
        raise ValueError(f"subgoal_progress: n_reached must be in [0, n={n}], got {n_reached}")
    return 1.0 if success else n_reached / (n + 1)


# --- shared sim-state tests --------------------------------------------------------------------------


_IDS: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()
"""Per compiled model, the ids the tests below look up by name (fixed once compiled; tests run every step)."""


def _memo(model, key: Hashable, make: Callable[[], Any]):
    ids = _IDS.get(model)
    if ids is None:
        ids = _IDS[model] = {}
    if key not in ids:
        ids[key] = make()
    return ids[key]


def body_id(episode, body: str | int) -> int:
    if isinstance(body, (int, np.integer)):
        return int(body)
    return _memo(episode.model, ("body", body), lambda: int(episode.model.body(body).id))


def tcp_position(episode) -> np.ndarray:
    """The TCP site's world position [m]."""
    site = episode.robot.tcp_site
    return episode.data.site_xpos[_memo(episode.model, ("site", site), lambda: episode.model.site(site).id)]


def tcp_near_geoms(episode, geom_ids: Sequence[int], margin_m: float = REACH_MARGIN_M) -> bool:
    """The TCP within `margin_m` of the bounding sphere of any of `geom_ids`."""
    m, d, tcp = episode.model, episode.data, tcp_position(episode)
    for g in geom_ids:
        dp = tcp - d.geom_xpos[g]
        if math.sqrt(dp.dot(dp)) <= m.geom_rbound[g] + margin_m:  # np.linalg.norm, bitwise
            return True
    return False


def body_geoms(episode, body: str | int) -> tuple[int, ...]:
    """The colliding geoms of `body`."""
    m = episode.model

    def find() -> tuple[int, ...]:
        b = body_id(episode, body)
        return tuple(int(g) for g in np.flatnonzero((m.geom_bodyid == b) & ((m.geom_contype | m.geom_conaffinity) > 0)))

    return _memo(m, ("geoms", body), find)


def tcp_near_body(episode, body: str | int, margin_m: float = REACH_MARGIN_M) -> bool:
    return tcp_near_geoms(episode, body_geoms(episode, body), margin_m)


def _contact_bodies(episode, geom_ids: Sequence[int]) -> set[int]:
    """Bodies in contact with any of `geom_ids` now."""
    m, d, ids = episode.model, episode.data, set(geom_ids)
    out: set[int] = set()
    body = m.geom_bodyid
    for g1, g2 in contact_geoms(d):
        if g1 in ids or g2 in ids:
            out.add(int(body[g2 if g1 in ids else g1]))
    return out


def robot_touches_geoms(episode, geom_ids: Sequence[int]) -> bool:
    """Any of `geom_ids` touches the robot's kinematic tree."""
    m = episode.model
    root = m.body(episode.robot.root_body).rootid[0]
    return any(m.body_rootid[b] == root for b in _contact_bodies(episode, geom_ids))


def fingers_hold(episode, body: str | int) -> bool:
    """Both fingers touch `body` (a grasp, not a nudge)."""
    m = episode.model
    fingers = [int(m.jnt_bodyid[m.joint(j).id]) for j in episode.robot.finger_joints]
    touching = _contact_bodies(episode, body_geoms(episode, body))
    return all(f in touching for f in fingers)


def released(episode, body: str | int) -> bool:
    """`body` touches no part of the robot."""
    return not robot_touches_geoms(episode, body_geoms(episode, body))


def lifted(episode, body: str | int, rest_z: float, lift_m: float = LIFT_M) -> bool:
    """`body`'s origin at least `lift_m` above its resting height `rest_z` [m]."""
    return float(episode.data.xpos[body_id(episode, body)][2]) >= rest_z + lift_m


# --- common sequences ------------------------------------------------------------------------------

Test = Callable[[Any, Any], bool]
BodyTest = Callable[[Any, Any, str], bool]  # (task, episode, body) -> bool
Bodies = Callable[[Any, Any], Sequence[str]]  # (task, episode) -> body names


def carry_subgoals(carried: Bodies, rest_z: Callable[[Any, Any, str], float], over_goal: BodyTest, placed: Test,
                   placed_bodies: Bodies, *, over_name: str = "transported", placed_name: str = "placed",
                   prefix: str = "") -> tuple[Subgoal, ...]:
    """reached, grasped, lifted, `over_name`, `placed_name`, released (each name after `prefix`) for
    whichever of the bodies still to be carried, `carried(task, episode)`, the robot takes.

    rest_z(task, episode, body): a body's resting height [m]; over_goal(task, episode, body): it is
    carried over the goal; placed(task, episode): the step's goal holds; released: then none of
    `placed_bodies(task, episode)` touches the robot. A multi-step task chains one sequence per step.
    """
    def any_of(test):
        return lambda t, ep: any(test(t, ep, b) for b in carried(t, ep))

    return (
        Subgoal(f"{prefix}reached", any_of(lambda t, ep, b: tcp_near_body(ep, b))),
        Subgoal(f"{prefix}grasped", any_of(lambda t, ep, b: fingers_hold(ep, b))),
        Subgoal(f"{prefix}lifted", any_of(lambda t, ep, b: lifted(ep, b, rest_z(t, ep, b)))),
        Subgoal(f"{prefix}{over_name}", any_of(over_goal)),
        Subgoal(f"{prefix}{placed_name}", placed),
        Subgoal(f"{prefix}released", lambda t, ep: all(released(ep, b) for b in placed_bodies(t, ep))),
    )


def pick_place_subgoals(body: str | Callable[[Any], str], rest_z: Callable[[Any, Any], float], over_goal: Test, placed: Test,
                        *, over_name: str = "transported", placed_name: str = "placed",
                        prefix: str = "") -> tuple[Subgoal, ...]:
    """reached, grasped, lifted, `over_name` (carried over the goal), `placed_name`, released.

    body: the object's body name (or body(task) -> it: a sequence step's renamed body); rest_z(task,
    episode): its resting height [m]; over_goal and
    placed: the scene's tests (task, episode) -> bool of being over the goal and of being placed;
    prefix: before every name (a step of a multi-step task).
    """
    one = (lambda t, ep: (body(t),)) if callable(body) else (lambda t, ep: (body,))
    return carry_subgoals(one, lambda t, ep, b: rest_z(t, ep), lambda t, ep, b: over_goal(t, ep), placed, one,
                          over_name=over_name, placed_name=placed_name, prefix=prefix)


def handle_subgoals(opened: Test) -> tuple[Subgoal, ...]:
    """reached, handle_grasped, opened_half, opened: for a handle that is the episode's affordance.

    opened(task, episode): the opening over its success threshold (>= 1: opened).
    """
    return (
        Subgoal("reached", lambda t, ep: tcp_near_geoms(ep, ep.affordance_geom_ids)),
        Subgoal("handle_grasped", lambda t, ep: robot_touches_geoms(ep, ep.affordance_geom_ids)),
        Subgoal("opened_half", lambda t, ep: opened(t, ep) >= 0.5),
        Subgoal("opened", lambda t, ep: opened(t, ep) >= 1.0),
    )
