"""Extremum seeking control (dissertation sec. 4.4) and the plasma impedance-matching case of
sec. 5.7, running sample by sample in C++ (``fracpp::control::SlidingModeEsc``, ``SinusoidalEsc``,
``PlasmaMatchingCase``).

>>> import fracpp.control as fc
>>> esc = fc.SlidingModeEsc(dt=1e-3, q=0.5, gamma0=0.5, gamma2=2.0, k_r2=1.0, y_r0=6.0)
>>> r = fc.run_esc(lambda u: 5.0 - (u - 3.0) ** 2, esc, duration=20.0)
>>> t, u, y = r
"""
import math

from .. import _core
from .._validate import matrix, real, vector

__all__ = ["SlidingModeEsc", "SinusoidalEsc", "HeldFractionalIntegral", "EscResponse", "run_esc",
           "PlasmaCaseOptions", "PlasmaMatchingCase", "PlasmaEscResult", "MatchingOptimum",
           "plasma_impedance", "matching_input_impedance", "matching_load_power", "matching_reflection",
           "optimal_capacitance", "plasma_power_sweep", "run_plasma_esc"]

SlidingModeEsc = _core.SlidingModeEsc
SinusoidalEsc = _core.SinusoidalEsc
HeldFractionalIntegral = _core.HeldFractionalIntegral
EscResponse = _core.EscResponse
PlasmaCaseOptions = _core.PlasmaCaseOptions
PlasmaMatchingCase = _core.PlasmaMatchingCase
PlasmaEscResult = _core.PlasmaEscResult
MatchingOptimum = _core.MatchingOptimum
plasma_impedance = _core.plasma_impedance
matching_input_impedance = _core.matching_input_impedance
matching_load_power = _core.matching_load_power
matching_reflection = _core.matching_reflection
optimal_capacitance = _core.optimal_capacitance

_BLOCKS = (_core.SlidingModeEsc, _core.SinusoidalEsc)


def _block(esc):
    if not isinstance(esc, _BLOCKS):
        raise ValueError(f"esc must be a SlidingModeEsc or a SinusoidalEsc, got {type(esc).__name__}")
    return esc


def run_esc(process, esc, duration):
    """Drive a process with an extremum seeking block.

    Parameters
    ----------
    process : callable or object
        Either a static map ``y = process(u)`` or a live source with ``dt`` (equal to the block's)
        and ``step(u) -> y`` (a plant, an emulator, :class:`PlasmaMatchingCase`).
    esc : SlidingModeEsc or SinusoidalEsc
        The block; it is reset first, its initial output is the first input.
    duration : float
        Seconds to run (``round(duration / esc.dt)`` samples, at least one).

    Returns
    -------
    EscResponse
        ``time``, ``inputs`` (u), ``outputs`` (y), ``success``, ``message``; unpacks as
        ``t, u, y``. A non-finite process output ends the run with ``success = False``.

    Examples
    --------
    >>> esc = SinusoidalEsc(dt=0.01, a=0.1, omega=20.0, omega_h=1.0, omega_l=10.0, k=5.0)
    >>> t, u, y = run_esc(lambda u: 1.0 - (u - 2.0) ** 2, esc, 30.0)
    """
    esc = _block(esc)
    duration = real(duration, "duration", finite=True)
    if duration <= 0.0:
        raise ValueError(f"duration must be > 0, got {duration}")
    if hasattr(process, "step") and hasattr(process, "dt"):
        if not math.isclose(float(process.dt), esc.dt, rel_tol=1e-9):
            raise ValueError(f"the process's dt ({process.dt}) must equal the block's dt ({esc.dt})")
        fn = process.step
    elif callable(process):
        fn = process
    else:
        raise ValueError("process must be a callable y = h(u) or an object with dt and step(u)")
    steps = max(1, int(round(duration / esc.dt)))
    return _core.run_esc(lambda u: float(fn(u)), esc, steps)


def run_plasma_esc(esc, duration, options=None):
    """Closed loop of the plasma impedance-matching case (sec. 5.7) and an ESC, in one C++ call.

    Parameters
    ----------
    esc : SlidingModeEsc or SinusoidalEsc
        Its ``dt`` must equal the case's (default 0.01 s); its output is the capacitor command (pF).
    duration : float
        Seconds.
    options : PlasmaCaseOptions, optional
        The case (recipe drift, actuator of eq. 5.28, seed); default ``PlasmaCaseOptions()``.

    Returns
    -------
    PlasmaEscResult
        time, command, capacitance (pF), load_power, reflected_power (W), reflection (|Gamma|),
        the moving optimum (optimum_power, optimum_capacitance) and the recipe of each sample.
    """
    esc = _block(esc)
    options = PlasmaCaseOptions() if options is None else options
    if not isinstance(options, PlasmaCaseOptions):
        raise ValueError(f"options must be a PlasmaCaseOptions, got {type(options).__name__}")
    return _core.run_plasma_esc(options, esc, real(duration, "duration", finite=True))


def plasma_power_sweep(capacitance, recipes, options=None):
    """Load power versus capacitance for several recipes (dissertation fig. 5.47).

    Parameters
    ----------
    capacitance : array_like
        Capacitances (pF, > 0).
    recipes : array_like, shape (n, 3)
        Rows of (temperature deg C, pressure mTorr, gas flow sccm).
    options : PlasmaCaseOptions, optional
        The plasma model and network.

    Returns
    -------
    ndarray, shape (n, len(capacitance))
        Load power (W).
    """
    options = PlasmaCaseOptions() if options is None else options
    c = vector(capacitance, "capacitance", finite=True)
    r = matrix(recipes, "recipes", cols=3)
    return _core.plasma_power_sweep(options, r, c)
