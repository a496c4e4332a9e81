"""The episode result record and its vocabulary: failure categories and episode ids.

`parts` (parse, geometry, execution, objects in view) is below both `record` (`EpisodeResult`) and `round`
(`RoundResult`); `record` holds `round`s, never the other way.
"""

from sim2d3d.results.episode_id import EpisodeId
from sim2d3d.results.failure import FAILURES, Failure
from sim2d3d.results.jsonsafe import json_safe, round_finite
from sim2d3d.results.parts import ObjectInView
from sim2d3d.results.record import EXPERT_PLAN, SCHEMA, EpisodeResult, ExecutionInfo, Geometry2D, ParseInfo
from sim2d3d.results.round import RoundResult

__all__ = ["EXPERT_PLAN", "FAILURES", "SCHEMA", "EpisodeId", "EpisodeResult", "ExecutionInfo", "Failure", "Geometry2D",
           "ObjectInView", "ParseInfo", "RoundResult", "json_safe", "round_finite"]
