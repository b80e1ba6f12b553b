"""Placeholder for the linearize part of issue 14."""
__all__: list[str] = []
