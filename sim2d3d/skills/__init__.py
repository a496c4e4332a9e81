"""Skills: turn a lifted answer into a TCP plan. One skill per manipulation primitive."""

from sim2d3d.skills.base import SKILLS, Skill, SkillParams, SkillPlan, get_skill

__all__ = ["SKILLS", "Skill", "SkillParams", "SkillPlan", "get_skill"]
