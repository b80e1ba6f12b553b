"""Fractional-order model predictive control (dissertation sec. 4.3)."""

__all__: list = []
