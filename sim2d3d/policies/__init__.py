"""Policies: where answers come from. Same interface for every source (prompt in, text out)."""

from sim2d3d.policies.base import (POLICIES, Answer, ModelError, Policy, PolicyRequest, PolicyTraits, make_policy,
                                   policy_class, policy_traits)

__all__ = ["POLICIES", "Answer", "ModelError", "Policy", "PolicyRequest", "PolicyTraits", "make_policy", "policy_class",
           "policy_traits"]
