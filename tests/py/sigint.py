"""Ctrl-C in the tests: a SIGINT sent to this process while a long C++ call runs."""
import os
import signal
import threading
import time

import pytest


def interrupted_after(seconds, call):
    """Runs call() with a SIGINT sent to this process after `seconds`; returns the elapsed time
    if call() raised KeyboardInterrupt (fails otherwise).

    Python's own SIGINT handler is installed for the call: a process started in the background
    by a non-interactive shell inherits SIGINT ignored, and Python then installs none, so the
    signal would never reach the interpreter (the test would wait out the call's whole budget)."""
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    timer = threading.Timer(seconds, os.kill, (os.getpid(), signal.SIGINT))
    t0 = time.perf_counter()
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            call()
    finally:
        timer.cancel()
        signal.signal(signal.SIGINT, previous)
    return time.perf_counter() - t0
