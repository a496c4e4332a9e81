"""Reporting: result.json, prompt/overlay images, episode video, console summary."""
