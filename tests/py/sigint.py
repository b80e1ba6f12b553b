"""Ctrl-C in the tests: a SIGINT sent to this process while a long C++ call runs."""
import os
import signal
import threading
import time

import pytest


def interrupted_after(seconds, call):
    """Runs call() with a SIGINT sent to this process after `seconds`; returns the elapsed time
    if call() raised KeyboardInterrupt (fails otherwise)."""
    timer = threading.Timer(seconds, os.kill, (os.getpid(), signal.SIGINT))
    t0 = time.perf_counter()
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            call()
    finally:
        timer.cancel()
    return time.perf_counter() - t0
