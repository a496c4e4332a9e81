"""Policies: where answers come from. Same interface for every source (prompt in, text out)."""

from sim2d3d.policies.base import POLICIES, Answer, ModelError, Policy, PolicyRequest, make_policy

__all__ = ["POLICIES", "Answer", "ModelError", "Policy", "PolicyRequest", "make_policy"]
