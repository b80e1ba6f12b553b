"""Prediction models of the model predictive controller (``fracpp.control.Mpc``)."""

__all__: list = []
