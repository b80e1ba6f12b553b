"""Reliability of the platform identification in real time (issue 15): a host that is late.

A real-time run against the emulator at x100 (``make demo``) sees host hiccups of tens of
milliseconds (an fsync of the record took a median 8 ms, p90 32 ms and up to 190 ms on the
loaded build machine): seconds of device time. With a lease of three periods (1.5 s at 0.5 s,
15 ms of wall time) each one let the lease lapse and the device cut the outputs (docs/protocol.md,
"Lease"), so the step that gives K was not a step. Here the lateness is scripted in lockstep
(every 50th wait 3 device s longer: a p90 fsync at x100), so the runs are reproducible.

References: the emulator's true heating-branch element (eq. 5.14, ``true_model()``), and the
device's own record of what it applied (``Sample.applied``, ``lease_expired``).
"""
import numpy as np
import pytest

import fracpp.lab as lab
from fracpp.identify.mimo import fopdt_parameters
from fracpp.lab.board import HOST_MARGIN_S
from fracpp.lab.workflow import _fit_step, true_elements
from mlref import mittag_leffler_series

SPEED, PERIOD, U0 = 100.0, 0.5, -45.0
STALL, EVERY = 3.0, 50          # device s, and every how many waits
STEP_S, BASELINE = 300.0, 4     # the workflow's precondition step; samples at rest before it


def _step(host_margin, seed=3, stall=STALL, every=EVERY):
    """The workflow's step to the operating point on y0 <- u1 through a host ``stall`` device s
    late every ``every``-th wait; returns the channel's data and the true element."""
    # generous link timeouts: a loaded machine can leave the emulator thread unscheduled
    with lab.connect("emulator", speed=SPEED, in_process=True, seed=seed, lockstep=True,
                     timeout=0.5, retries=5) as board:
        board.host_margin = host_margin       # lockstep has none: as a real-time host would
        sleep, calls = board.sleep, [0]

        def late_sleep(seconds):
            calls[0] += 1
            sleep(seconds + (stall / SPEED if calls[0] % every == 0 else 0.0))

        board.sleep = late_sleep
        board.arm()
        ch = board.channel(input=0, output=0, period=PERIOD)
        y0 = float(np.mean([ch.step(0.0) for _ in range(BASELINE)]))
        t_start = ch.time
        ys, times = [], []
        for _ in range(int(STEP_S / PERIOD)):
            ys.append(ch.step(U0))
            times.append(ch.time)
        step = ch.samples[BASELINE:]
        truth = fopdt_parameters(true_elements(board.true_model(), [0], [0])[0, 0])
        lease = board.lease_for(PERIOD)
    return dict(ch=ch, dy=np.asarray(ys) - y0, times=times, t_start=t_start, truth=truth,
                applied=np.array([float(s.applied[0]) for s in step]),
                flags=np.array([bool(s.lease_expired) for s in step]), lease=lease)


@pytest.fixture(scope="module")
def three_periods():
    return _step(0.0)


@pytest.fixture(scope="module")
def with_margin():
    return _step(HOST_MARGIN_S)


@pytest.fixture(scope="module")
def beyond_the_lease():
    # 20 s stalls (0.2 s of wall time at x100): longer than the longest lease (10 s)
    return _step(HOST_MARGIN_S, stall=20.0, every=150)


def _fit(run, device_record=False):
    record = (run["applied"], run["flags"]) if device_record else (None, None)
    fit = _fit_step(run["ch"], run["dy"], run["times"], run["t_start"], U0, *record)
    assert fit.success, fit.message
    return fit


def _K_error(run, device_record=False):
    return _fit(run, device_record).params["K"] / run["truth"]["K"] - 1.0


def test_a_lease_of_three_periods_lapses_at_every_hiccup_and_biases_K(three_periods):
    run = three_periods
    assert run["lease"] == 1500
    # every stall (3 s, twice the lease) shows in the device's record as outputs off
    expired = np.count_nonzero(run["flags"])
    assert expired >= (STEP_S / PERIOD) // EVERY - 1
    assert np.array_equal(run["applied"] == 0.0, run["flags"])
    # the step taken as a step: K biased low, beyond the 3 % target
    assert _K_error(run) < -0.03


def test_the_step_fitted_with_the_applied_input_gives_K_within_3_percent(three_periods):
    assert abs(_K_error(three_periods, device_record=True)) < 0.03


def test_a_lease_with_the_host_margin_covers_the_hiccups(with_margin):
    run = with_margin
    assert run["lease"] == pytest.approx(min(1000 * HOST_MARGIN_S * SPEED, 10000))
    assert run["lease"] > 1000 * STALL
    assert not np.any(run["flags"]) and np.all(run["applied"] == U0)
    assert abs(_K_error(run)) < 0.03


def test_a_stall_beyond_the_lease_is_fitted_with_the_applied_input_and_without_the_gap(
        beyond_the_lease):
    run = beyond_the_lease
    # outputs off from the lease's end to the next command: the device's record says so
    assert 3 <= np.count_nonzero(run["flags"]) and np.array_equal(run["applied"] == 0.0,
                                                                   run["flags"])
    fit = _fit(run, device_record=True)
    truth = run["truth"]
    assert abs(fit.params["K"] / truth["K"] - 1.0) < 0.03
    assert abs(fit.params["T"] / truth["T"] - 1.0) < 0.10
    assert abs(fit.params["alpha"] - truth["alpha"]) < 0.05


def _ml_step(t, K, T, alpha):
    """Unit-step response K (1 - E_alpha(-t^alpha / T)) of K / (T s^alpha + 1), the
    Mittag-Leffler function by its series in mpmath (|z| <= 11 here: the terms peak near 1e9)."""
    return np.array([float(K * (1 - mittag_leffler_series(-(x ** alpha) / T, alpha)))
                     if x > 0 else 0.0 for x in t])


def test_a_staircase_is_fitted_with_the_input_it_commanded():
    # a weak element's record: 300 s at u0 = -45, then 300 s at the relays' -130 (platform_
    # element with `swing`), here at dt = 1 s; sample k at (k + 1) dt ends the period its input
    # was commanded for
    K, T, alpha, dt, n = -0.035, 15.9, 0.8, 1.0, 300
    step = _ml_step(dt * np.arange(1, 2 * n + 1), K, T, alpha)
    ys = -45.0 * step + (-85.0) * np.r_[np.zeros(n), step[:n]]
    cmd = np.r_[np.full(n, -45.0), np.full(n, -130.0)]
    src = type("Source", (), {"dt": dt})()
    fit = _fit_step(src, ys, [None] * ys.size, None, cmd)
    assert fit.success, fit.message
    assert fit.params["K"] == pytest.approx(K, rel=2e-3)
    assert fit.params["T"] == pytest.approx(T, rel=1e-2)
    assert fit.params["alpha"] == pytest.approx(alpha, abs=5e-3)
    # the same record taken as one step to -45 is a wrong model: K 2.9 times too large
    wrong = _fit_step(src, ys, [None] * ys.size, None, -45.0)
    assert not (wrong.success and abs(wrong.params["K"] / K - 1) < 0.5)


@pytest.mark.parametrize("inp, K, T", [(1, -0.035, 15.9), (0, -0.158, 15.7)])
def test_a_weak_element_gets_the_relay_amplitude_of_the_swing(inp, K, T):
    """y1 <- u2 (|K| 0.035, eq. 5.14) through the lockstep emulator: |K| 30 counts is 1 degC,
    below DEFAULT_RELAY's swing of 4 degC, so its relays run with 4 / |K| counts (at most what
    fits above -250 with the top level -5 kept) around the lower point; the diagonal y1 <- u1
    (|K| 30 = 4.7 degC) keeps 30 counts around -45. Both against eq. 5.14's element."""
    from fracpp.lab.workflow import DEFAULT_RELAY, platform_element

    with lab.connect("emulator", speed=SPEED, in_process=True, seed=4, lockstep=True) as board:
        board.arm()
        ch = board.channel(input=inp, output=0, period=PERIOD)
        e = platform_element(ch, 0, inp, **DEFAULT_RELAY)
    assert e.success, e.message
    if inp == 1:
        assert 110 <= e.amplitude <= 117.5
        assert e.operating_point == -5.0 - 10.0 - e.amplitude
    else:
        assert e.amplitude == 30.0 and e.operating_point == -45.0
    relays = e.experiments[:3]
    assert [x.u0 for x in relays] == [e.operating_point] * 3
    assert [x.relay.amplitude for x in relays] == [e.amplitude] * 3
    p = fopdt_parameters(e.model)
    assert p["K"] == pytest.approx(K, rel=0.03)
    assert p["T"] == pytest.approx(T, rel=0.10)
    assert abs(p["alpha"] - 0.8) <= 0.05
