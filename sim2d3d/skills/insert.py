"""pick_place's insertion descent (mode "insert"): from a hover over the release straight down to it, slowly, or
compliantly, as a robot puts a peg into a tight hole.

The straight descent (insert_round_peg, 8 mm a side to spare) trusts the release point. A tight hole does not
forgive the few mm a peg sits off-centre in a parallel grip (along the finger pads nothing centres it; see
COMPLIANT_NOTE): the peg's edge lands on the lid, the descent goes on, and the weak grip lets the peg pivot
and wedge. The compliant descent (`compliant_radius_m` > 0) is contact-guarded (it stops on the hand force,
`execute.contact.guarded_move`) and, stopped short, probes about the release point (a wiggle,
`execute.contact.wiggle_offsets`: a grid `COMPLIANT_STEP_M` apart out to the radius, first the row across the
fingers, where the peg sits off-centre) until a descent goes through; the later waypoints keep the offset found. `execution.assist=refined`'s guarded descent searches its own wide
pattern (skills.pick_place.INSERT_SEARCH_NOTE) and takes precedence.
"""

from __future__ import annotations

import numpy as np

from sim2d3d.execute.plan import Waypoint

COMPLIANT_STEP_M = 0.0025
"""The fine search's probe spacing [m]: under the square peg's 3.5 mm clearance a side, so a probe lands within
the clearance of any offset inside the radius (COMPLIANT_NOTE)."""

COMPLIANT_NOTE = """Why the square peg needs the compliant descent (insert_square_peg, oracle, dev seeds 5000:5100): the lifted
release point is within 0.9 mm of the hole's centre (mean 0.5 mm), but the peg does not hang where the hand is:
along the finger pads (across the closing axis) nothing centres it, and the grasp centre estimated from the depth
image is off there by up to 1.9 mm (sd 1.0 mm); with the swing in the weak grip, the peg's bottom reached the lid
3.3-4.1 mm off the hole's centre across the closing axis in the three wedged misses (5002, 5094, 5096), against
3.5 mm of clearance a side. The straight descent went on 3 cm after the edge touched: the peg pivoted in the
grip to 43 deg and wedged 7.5 mm deep, 8.5 mm off centre (the band: 2 cm deep). The expert, grasping at the
true centre, wedged the same way on three dev seeds (5052, 5074, 5084: 2-4 mm off with 6-12 deg of swing).
With the compliant descent (dev 5000:5100): oracle 98/100 (95 straight), expert 98/100 (96); insert_peg_in_board
100/100 and 99/100. A uniform spiral 2.5 mm apart first mended two of the three oracle wedges only: on 5096 its
first probes went along the fingers' closing axis and the wrong way across, each pushing the peg further off in the
grip (3.3 -> 6.7 mm, tilting 4 -> 8 deg) until it pivoted without the hand feeling 2.5 N; the wiggle across the
fingers first mends it. The guarded descent starts 2 cm higher than the straight one (`insert_guard_clear_m`, as
refined's): from the straight hover a peg swung lower in the grip touched before the sensor's tare, unseen (expert
97/100, 5052 and 5084 lost). Left: a peg that slipped 1.6 cm in the grip on the carry (5017), a lift that failed (5085)."""


def descent(release: np.ndarray, quat: np.ndarray, z_carry: float, p, guarded: bool, gripper: float) -> list[Waypoint]:
    """The hover over `release` [m] and the slow descent to it (two waypoints, `gripper` held; `p`: the skill's
    PickPlaceParams, not imported here: pick_place imports this module): refined
    (`guarded`): contact-guarded with the wide search, from `insert_guard_clear_m` higher; compliant
    (`p.compliant_radius_m` > 0): guarded from as high, with the fine search; else straight."""
    compliant = p.compliant_radius_m > 0 and not guarded
    hover_m = p.insert_hover_m + (p.insert_guard_clear_m if guarded or compliant else 0.0)
    hover = np.array([release[0], release[1], min(release[2] + hover_m, z_carry)])
    if guarded:
        guard = (p.insert_stop_force_n, p.insert_search_radius_m, 0.0)
    elif compliant:
        guard = (p.insert_stop_force_n, p.compliant_radius_m, COMPLIANT_STEP_M)
    else:
        guard = (0.0, 0.0, 0.0)
    return [Waypoint(hover, quat, gripper, p.descend_speed, 0.3),
            Waypoint(release, quat, gripper, p.insert_speed, 0.2, *guard)]
