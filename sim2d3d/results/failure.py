"""Why an episode did not run to the end of its plan: one enum for every stage and tool."""

from __future__ import annotations

from enum import Enum


class Failure(str, Enum):
    """Episode failure category. A `str` enum: compares equal to, and serialises as, its value."""

    NONE = "none"  # the plan ran to its end; `success` says whether the task was done
    INVALID_OUTPUT = "invalid_output"  # the answer could not be parsed into a usable box and trace
    UNREACHABLE = "unreachable"  # a target is outside the robot's reach (or a ray misses the table)
    IK_FAILURE = "ik_failure"  # the IK could not produce a valid command for a waypoint
    UNSTABLE = "unstable"  # the simulation became non-finite or MuJoCo raised a warning
    TIMEOUT = "timeout"  # the plan exceeded the task's time budget (or a sweep worker hung)
    MODEL_ERROR = "model_error"  # no answer could be had from the model after its retries
    ERROR = "error"  # a sweep worker crashed (the traceback is in `failure_detail`)

    def __str__(self) -> str:
        return self.value

    @classmethod
    def parse(cls, value: "str | Failure") -> "Failure":
        """The category named `value`; the error names the valid ones."""
        try:
            return cls(value)
        except ValueError:
            raise ValueError(f"failure {value!r} not one of {tuple(f.value for f in cls)}") from None


FAILURES = tuple(f.value for f in Failure)
"""Every category's value, in declaration order (tables list them in this order)."""
