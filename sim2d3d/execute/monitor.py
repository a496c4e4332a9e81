"""Reach/stall monitor: when holding a waypoint may stop.

While the executor holds a waypoint it feeds, every control step, the IK's error to its target and
the physical TCP's error. The hold ends when both are within tolerance ("reached"), or when the IK
error is out of tolerance and has not improved by `min_improvement` for `stall_steps` steps in a
row ("stalled": the IK is stuck, e.g. at a joint limit; the executor then calls the waypoint
unreachable). While the IK is within tolerance but the physical TCP lags, it keeps holding.
"""

from __future__ import annotations

import enum
import math


class Hold(enum.Enum):
    HOLD = "hold"  # keep holding
    REACHED = "reached"  # IK and physical TCP within tolerance
    STALLED = "stalled"  # IK out of tolerance and not improving


class ReachMonitor:
    """Reach/stall decisions for one waypoint (a fresh monitor per waypoint).

    reach_tol [m], ori_tol [rad]: tolerances of both the IK and the physical TCP.
    stall_steps: consecutive non-improving IK steps that count as a stall.
    ori_weight [m/rad]: weight of the orientation error in the IK progress measure
        pos_err + ori_weight * ori_err, which must drop by `min_improvement` [m] to count.
    """

    def __init__(
        self,
        reach_tol: float,
        ori_tol: float,
        stall_steps: int,
        *,
        ori_weight: float = 0.1,
        min_improvement: float = 1e-4,
    ):
        if not (reach_tol >= 0 and ori_tol >= 0 and stall_steps >= 1):
            raise ValueError(f"need reach_tol, ori_tol >= 0 and stall_steps >= 1, got {reach_tol}, {ori_tol}, {stall_steps}")
        self.reach_tol, self.ori_tol, self.stall_steps = reach_tol, ori_tol, int(stall_steps)
        self.ori_weight, self.min_improvement = ori_weight, min_improvement
        self.best = math.inf  # best IK progress measure so far [m]
        self.stall = 0  # consecutive IK steps without improvement

    def within(self, pos_err: float, ori_err: float) -> bool:
        return pos_err <= self.reach_tol and ori_err <= self.ori_tol

    def update(self, ik_pos_err: float, ik_ori_err: float, tcp_pos_err: float, tcp_ori_err: float) -> Hold:
        """Decision after one control step of holding (errors in [m] and [rad])."""
        if self.within(ik_pos_err, ik_ori_err):
            return Hold.REACHED if self.within(tcp_pos_err, tcp_ori_err) else Hold.HOLD
        metric = ik_pos_err + self.ori_weight * ik_ori_err
        if metric < self.best - self.min_improvement:
            self.best, self.stall = metric, 0
        else:
            self.stall += 1
        return Hold.STALLED if self.stall >= self.stall_steps else Hold.HOLD
