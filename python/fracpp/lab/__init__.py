"""The Peltier platform from Python: connect to the board or its emulator over the serial
protocol, run experiments in real time, record everything."""

__all__ = []
