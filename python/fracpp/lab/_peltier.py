"""The Peltier host API of ``fracpp._core`` (C++ client, emulator, typed errors), re-exported.

When the extension was built without the Peltier host bindings the exception hierarchy still
exists here (so ``except PeltierFaultError`` always works) and the client/emulator names raise a
clear error on use.
"""
from __future__ import annotations

from .. import _core

__all__ = ["PeltierClient", "PeltierSample", "PeltierEmulator", "PeltierError",
           "PeltierTimeoutError", "PeltierCrcError", "PeltierVersionError", "PeltierStatusError",
           "PeltierFaultError", "HAVE_HOST"]

HAVE_HOST = hasattr(_core, "PeltierClient")


class _Missing:
    def __init__(self, name):
        self._name = name

    def __call__(self, *args, **kwargs):
        raise RuntimeError(f"{self._name} is not available: fracpp._core was built without the "
                           "Peltier host bindings")


if hasattr(_core, "PeltierError"):
    from .._core import (PeltierCrcError, PeltierError, PeltierFaultError,  # noqa: F401
                         PeltierStatusError, PeltierTimeoutError, PeltierVersionError)
else:
    class PeltierError(RuntimeError):
        """A Peltier link or device error."""

    class PeltierTimeoutError(PeltierError):
        pass

    class PeltierCrcError(PeltierError):
        pass

    class PeltierVersionError(PeltierError):
        pass

    class PeltierStatusError(PeltierError):
        status = 0

    class PeltierFaultError(PeltierError):
        fault_bits = 0

PeltierClient = getattr(_core, "PeltierClient", None) or _Missing("PeltierClient")
PeltierSample = getattr(_core, "PeltierSample", None) or _Missing("PeltierSample")
PeltierEmulator = getattr(_core, "PeltierEmulator", None) or _Missing("PeltierEmulator")
