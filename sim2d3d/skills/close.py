"""Close: grasp the bar handle of an open drawer or door and push it shut along the trace (line or arc).

The pull skill's contract (`skills.pull`) run backwards: the box is the handle, the trace is the
handle-axis path at the grasp height from where the handle is (the part open) to where it ends (the
part closed). The path is `pull_path` of the trace reversed (the opening the close undoes), reversed
back, so a line runs along the drawer's rails and an arc about the door's hinge, and the facing
directions stay the front's outward normal: the gripper approaches the bar from outside the front,
closes its pads on it (`CloseParams`: nearer the bar than a pull's enclosure) and pushes it home,
`push_past_m` beyond the trace's end (the part's stop holds it), then opens wide, backs off
outwards, lifts and retreats as a pull does. The answer's 2D trace thus reads the way
the part moves; only the facing differs from a pull (against the motion, not along it).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sim2d3d.lift.depth import LiftResult
from sim2d3d.skills.base import SkillPlan, register
from sim2d3d.skills.pull import PullParams, PullSkill, fit_circle_xy, handle_top_z, pull_path


@dataclass(frozen=True)
class CloseParams(PullParams):
    """The pull's parameters with five changed, one added, and how far past the trace's end the push goes:
    - the grasp lower on the bar, clear of its top post (a pad on the post hooks it as the gripper
      backs off and drags the part open again);
    - the TCP nearer the bar: the pads close on it, not behind it, where the fingertips would meet the
      front first and push it without ever holding the handle;
    - the gripper opened wide to let go and to approach;
    - a trace bends into an arc sooner: a door closes from 30-45 deg, arcs a pull takes for a line;
    - the handle's top is the 90th percentile height in the box, not the 98th: beside an open door's
      bar the box holds a little of the door's receding face, 1-3 cm higher (within 5 mm at the
      90th, 1 mm on a drawer; dev seeds)."""

    grasp_below_top_m: float = 0.03
    grasp_depth_m: float = 0.008
    approach_opening: float = 1.0
    straight_sagitta_m: float = 0.005
    straight_sagitta_ratio: float = 0.04
    top_percentile: float = 90.0
    push_past_m: float = 0.02  # past the trace's end: the part's stop holds it, an answer a little short still shuts it

    positive = (*PullParams.positive, "push_past_m", "top_percentile")


def _turn(v: np.ndarray, angle: float, about=np.zeros(2)) -> np.ndarray:
    c, s = np.cos(angle), np.sin(angle)
    d = v[:2] - about
    return np.array([about[0] + c * d[0] - s * d[1], about[1] + s * d[0] + c * d[1], *v[2:]])


def close_path(points: np.ndarray, p: CloseParams) -> tuple[np.ndarray, np.ndarray, str]:
    """Handle path (M, 3), unit facing directions (M, 3) (the front's outward normal, against the
    push) and kind ('line', 'arc', 'none') for lifted key points (N, 3) from open to closed, pushed
    on `push_past_m` beyond the last point (along the line, or round the arc)."""
    path, facing, kind = pull_path(np.asarray(points, float)[::-1], p)
    if kind == "none":
        return path, facing, kind
    path, facing = path[::-1].copy(), facing[::-1].copy()
    if kind == "line":
        u = (path[-1] - path[-2]) / max(float(np.linalg.norm(path[-1] - path[-2])), 1e-9)
        return np.vstack([path, path[-1] + p.push_past_m * u]), np.vstack([facing, facing[-1]]), kind
    centre, r = fit_circle_xy(path[:, :2])
    a = np.arctan2(*(path[-2:, :2] - centre).T[::-1])
    turn = float(np.sign(np.angle(np.exp(1j * (a[1] - a[0]))))) * p.push_past_m / r
    return (np.vstack([path, _turn(path[-1], turn, centre)]), np.vstack([facing, _turn(facing[-1], turn)]), kind)


class CloseSkill(PullSkill):
    """The pull's plan on `close_path`; `execution.assist=refined` snaps no box for it (an open drawer
    stands out of the unit as far as its bar does: the snap found the drawer, and the push missed the
    handle), so refined plans as literal does."""

    name = "close"
    params_class = CloseParams
    refine_box_min_height_m = None

    def handle_top(self, lift: LiftResult, p: CloseParams) -> float:
        return handle_top_z(lift, p.top_percentile)

    def plan_with(self, lift: LiftResult, p: CloseParams, robot, shape=None) -> SkillPlan:
        return super().plan_with(lift, p, robot, shape=shape or (lambda pts: close_path(pts, p)))


register(CloseSkill())
