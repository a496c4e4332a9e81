"""Test doubles: policies with a fixed reply (what a model with that reply would give)."""

import json

from sim2d3d.policies import Policy


class FixedAnswer(Policy):
    """Always answers `text`, or `text(request)` when it is callable."""

    name = "fixed"

    def __init__(self, text):
        self.text = text

    def respond(self, requests):
        return [self.text(r) if callable(self.text) else self.text for r in requests]


def default_answer(box, trace) -> str:
    """An answer in the default preset's format ([0,1000) JSON with box and trace)."""
    return "<think>x</think><answer>" + json.dumps({"box": [float(v) for v in box],
                                                     "trace": [[float(a), float(b)] for a, b in trace]}) + "</answer>"
