"""The outside C++ consumer (examples/cpp, built against the installed fracpp::fracpp package by
``make test-cpp``): its printed Wood-Berry results against closed forms computed here."""
import os
import pathlib
import subprocess

import numpy as np
import pytest
from scipy import signal

ROOT = pathlib.Path(__file__).resolve().parents[2]
CONSUMER = pathlib.Path(os.environ.get("FRACPP_CONSUMER", ROOT / "build" / "example" / "fracpp_consumer"))

# Wood-Berry column (dissertation section 5.4): gains, time constants, delays.
K = np.array([[12.8, -18.9], [6.6, -19.4]])
T = np.array([[16.7, 21.0], [10.9, 14.4]])
L = np.array([[1.0, 3.0], [7.0, 3.0]])


@pytest.fixture(scope="module")
def printed():
    if not CONSUMER.exists():
        pytest.fail(f"{CONSUMER} is not built: run `make test-cpp` first (make test does)")
    out = subprocess.run([str(CONSUMER)], check=True, capture_output=True, text=True, timeout=60).stdout
    rows = {}
    for line in out.splitlines():
        key, *values = line.split()
        if key in ("rga", "u", "loop1"):
            rows.setdefault(key, []).append([float(v) for v in values])
    return {k: np.array(v) for k, v in rows.items()}


def test_static_rga_is_the_closed_form(printed):
    lam11 = 1.0 / (1.0 - K[0, 1] * K[1, 0] / (K[0, 0] * K[1, 1]))
    assert lam11 == pytest.approx(2.0094, abs=5e-5)  # the published value
    np.testing.assert_allclose(printed["rga"][0], [lam11, 1 - lam11, 1 - lam11, lam11], rtol=1e-9)


def test_realized_decoupler_is_the_tustin_image_of_eq_4_14(printed):
    # D11 = exp(-v(L22 - L21) s) = 1 and D21 = -P21 / P22 exp(-(L21 - L22) s) (eqs. 4.14, 4.20):
    # (K21 / -K22) (T22 s + 1) / (T21 s + 1), delayed by 4 s = 40 samples. The block maps it by
    # Tustin prewarped at omega_0 = sqrt(omega_b omega_h), omega_b = 1e-3, omega_h = 0.1 pi / Ts.
    Ts = 0.1
    w0 = np.sqrt(1e-3 * 0.1 * np.pi / Ts)
    fs = w0 / (2.0 * np.tan(w0 * Ts / 2.0))  # scipy's bilinear uses s = 2 fs (z - 1) / (z + 1)
    b, a = signal.bilinear([-K[1, 0] / K[1, 1] * T[1, 1], -K[1, 0] / K[1, 1]], [T[1, 0], 1.0], fs=fs)
    n = 401
    step = np.ones(n)
    delay = int(round((L[1, 0] - L[1, 1]) / Ts))
    u2 = signal.lfilter(b, a, np.concatenate((np.zeros(delay), step))[:n])
    t, u1_printed, u2_printed = printed["u"].T
    k = np.rint(t / Ts).astype(int)
    np.testing.assert_allclose(u1_printed, 1.0, atol=1e-12)
    np.testing.assert_allclose(u2_printed, u2[k], rtol=1e-9, atol=1e-12)


def test_first_decoupled_loop_is_the_closed_form_of_eq_4_15(printed):
    # (P D)[0, 0] = P11 - P12 P21 / P22 (D11 = 1): a first-order lag minus a lead-lag pair.
    t, y = printed["loop1"].T
    c = K[0, 1] * K[1, 0] / K[1, 1]                       # gain of P12 P21 / P22
    # (T22 s + 1) / ((T12 s + 1)(T21 s + 1)) = A / (T12 s + 1) + B / (T21 s + 1)
    A = (1 - T[1, 1] / T[0, 1]) / (1 - T[1, 0] / T[0, 1])
    B = (1 - T[1, 1] / T[1, 0]) / (1 - T[0, 1] / T[1, 0])
    d1 = np.clip(t - L[0, 0], 0, None)
    d2 = np.clip(t - (L[0, 1] + L[1, 0] - L[1, 1]), 0, None)
    expected = (K[0, 0] * (1 - np.exp(-d1 / T[0, 0]))
                - c * (A * (1 - np.exp(-d2 / T[0, 1])) + B * (1 - np.exp(-d2 / T[1, 0]))))
    np.testing.assert_allclose(y, expected, rtol=1e-8, atol=1e-9)
