"""Placeholder for the ilc part of issue 14."""
__all__: list[str] = []
