"""Placeholder for the esc part of issue 14."""
__all__: list[str] = []
