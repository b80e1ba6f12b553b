"""Benchmark: relay frequency points through a host that runs late, on the device clock versus
on the nominal grid.

Run: ``.venv/bin/python bench/bench_lab_late_host.py`` (about half a minute).

The in-process emulator runs in lockstep, so the host's lateness is exactly the one scripted
here and every row is reproducible: on time; every 17th wait three times too long (a missed
period and a re-anchored grid); every 5th wait twice too long; each wait up to 40 % too long at
random. For each, the FO-integrator relay (alpha = 1.2) and the relay with hysteresis on element
y0 <- u1 around u0 = -45 (heating branch, eq. 5.14): |G| and arg G against the true element at
the measured frequency (with the emulated sensor's filter and read latency), analysed on the channel's device times (fracpp's default) and, for
comparison, on the nominal grid k dt (a source without ``time``).
"""
from __future__ import annotations

import numpy as np

import fracpp.lab as lab
from fracpp.identify import Relay, relay_experiment
from fracpp.lab.workflow import sensed_response, true_elements


class NominalGrid:
    """The channel without its ``time``: the experiment then assumes samples k dt."""

    def __init__(self, channel):
        self.channel, self.dt = channel, channel.dt

    def step(self, u):
        return self.channel.step(u)


def lateness(kind, seed=0):
    rng = np.random.default_rng(seed)
    calls = [0]

    def factor():
        calls[0] += 1
        if kind == "every 17th x3":
            return 3.0 if calls[0] % 17 == 0 else 1.0
        if kind == "every 5th x2":
            return 2.0 if calls[0] % 5 == 0 else 1.0
        if kind == "random +0-40 %":
            return 1.0 + 0.4 * rng.random()
        return 1.0

    return factor


def run(kind, relay, timed):
    with lab.connect("emulator", speed=60, in_process=True, seed=4, lockstep=True) as board:
        late = lateness(kind)
        sleep = board.sleep
        board.sleep = lambda s: sleep(s * late())
        board.arm()
        ch = board.channel(input=0, output=0, period=0.5)
        ch.start(-45.0)
        for _ in range(200):
            ch.step(-45.0)
        r = relay_experiment(ch if timed else NominalGrid(ch), relay, u0=-45.0, sign="auto",
                             t_max=600.0)
        model = board.true_model()
    if not r.success:
        return None, None, ch.overruns, r.message
    # the element as the sensor sees it: times its first-order filter and its read latency
    g = sensed_response(true_elements(model, [0], [0])[0, 0], model["sensor"], r.omega)
    return (abs(r.G) / abs(g) - 1, np.degrees(np.angle(r.G / g)), ch.overruns, "")


def main():
    relays = (("FO integrator 1.2", Relay("fo_integrator", amplitude=30.0, alpha=1.2, hysteresis=0.3)),
              ("hysteresis", Relay("hysteresis", amplitude=30.0, hysteresis=0.3)))
    kinds = ("on time", "every 17th x3", "every 5th x2", "random +0-40 %")
    print(f"{'host':<16} {'relay':<18} {'overruns':>8} | {'device clock':>22} | {'nominal grid':>22}")
    print(f"{'':<16} {'':<18} {'':>8} | {'|G| err':>10} {'arg err':>11} | {'|G| err':>10} {'arg err':>11}")
    for kind in kinds:
        for name, relay in relays:
            cells = []
            overruns = 0
            for timed in (True, False):
                m, p, overruns_k, msg = run(kind, relay, timed)
                overruns = max(overruns, overruns_k)
                cells.append(f"{'failed':>22}" if m is None else f"{100 * m:>9.2f}% {p:>9.2f}deg")
            print(f"{kind:<16} {name:<18} {overruns:>8} | {cells[0]} | {cells[1]}")
    print("\nReference: the true element times the emulated sensor's filter 1/(tau s + 1) and "
          "read latency e^{-l s} (true_model()['sensor']).")


if __name__ == "__main__":
    main()
