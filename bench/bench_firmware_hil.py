"""Benchmark: the firmware's timing on the simulated ATmega328P (fracpp-peltier-hil --timing).

Run: ``.venv/bin/python bench/bench_firmware_hil.py [--requests 300]`` after ``make firmware``
(about a minute on a loaded machine; the ELF is ``$FRACPP_FIRMWARE_ELF`` or
``build/firmware/peltier.elf``).

The harness runs ``build/firmware/peltier.elf`` in lockstep, one instruction at a time, and
counts in simulated cycles at 16 MHz (so the numbers do not depend on the host's load):

* the main loop period: cycles between two executions of its ``wdr`` (the loop idles between
  passes until the next interrupt: the 1 kHz tick, a received byte, a transmit slot);
* the UART RX interrupt latency: from the USART's RXC0 flag to the RX vector
  (``USART_RX_vect``; simavr enters it without the chip's fixed 4-cycle response);
* the reply time: from the firmware's read of the request's last byte (its 0x00 delimiter, out
  of UDR0) to the reply's first byte written to UDR0, for every command sent, and for
  SET_AND_READ alone (the wire adds one byte time, 640 cycles, on each side);

together with the flash and static RAM of the ELF (``avr-size``). The host sends ``--requests``
SET_AND_READ (armed, alternating outputs) and as many SAMPLE, one at a time, through
PeltierClient, 1 to 8 ms apart (seeded), while the firmware reads its four MLX90614 every 16 ms
(one every 4 ms, about 12000 cycles each: a request that arrives during a read waits for it).
"""
from __future__ import annotations

import argparse
import os
import subprocess
import time

import numpy as np

from fracpp._core import PeltierClient
from fracpp.lab import hil

F_CPU = 16e6


def sizes(elf):
    """(flash, static RAM) bytes of the ELF, as scripts/build-firmware.sh counts them."""
    out = subprocess.run(["avr-size", elf], capture_output=True, text=True, check=True).stdout
    text, data, bss = (int(v) for v in out.splitlines()[1].split()[:3])
    return text + data, data + bss


def _row(name, t, key):
    n = t.get(f"{key}_n", 0)
    if not n:
        return f"  {name:<34} (none measured)"
    lo, mean, hi = t[f"{key}_min"], t[f"{key}_mean"], t[f"{key}_max"]
    us = 1e6 / F_CPU
    return (f"  {name:<34} n {n:6d}  min {lo:8.0f}  mean {mean:10.1f}  max {hi:8.0f} cycles"
            f"   ({lo * us:.1f} / {mean * us:.1f} / {hi * us:.1f} us)")


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--requests", type=int, default=300)
    p.add_argument("--elf", default=None)
    args = p.parse_args(argv)
    elf = hil.firmware_elf(args.elf)
    flash, ram = sizes(elf)
    t0 = time.perf_counter()
    with hil.HilProcess(elf=elf, lockstep=True, noise=False, timing=True) as h:
        h.sleep(0.05)
        with PeltierClient(h.path, timeout=2.0, retries=5, boot_wait=1.0) as c:
            c.arm()
            rng = np.random.default_rng(1)
            for k in range(args.requests):
                c.set_and_read(60 if k % 2 else -60, 30, 1000)
                c.sample()
                # 1..8 ms between requests: arrivals spread over the 4 ms sensor schedule
                h.sleep(int(rng.integers(1, 9)) * 1e-3)
        t = h.timing()
        sim_ms = h.time_ms()
    wall = time.perf_counter() - t0
    print(f"firmware {os.path.relpath(elf)}: flash {flash} B of 32256 B, static RAM {ram} B of 2048 B")
    print(f"{sim_ms / 1e3:.2f} s of simulated time in {wall:.1f} s wall (16 MHz, lockstep, --timing)")
    print(_row("main loop period (wdr to wdr)", t, "loop_cycles"))
    print(_row("UART RX: RXC0 to the RX vector", t, "rx_latency_cycles"))
    print(_row("reply time, every command", t, "reply_cycles"))
    print(_row("reply time, SET_AND_READ", t, "set_and_read_reply_cycles"))


if __name__ == "__main__":
    main()
