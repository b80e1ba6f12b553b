"""libFuzzer on the Peltier frame decoder (with the device core) and the transfer-function parser.

Runs each fuzz target of tests/fuzz, built by ``make fuzz`` in build/sanitize (clang with
-fsanitize=fuzzer,address,undefined), for a fixed time budget and reports executions, speed,
coverage (edges at the start from the seeds and at the end) and findings (crashes, sanitizer
reports, leaks, inputs slower than the per-input timeout, out-of-memory). The seed corpus is
generated here from valid frames made by the encoder (``fracpp._core.encode_frame``) and from
transfer-function strings, under build/fuzz/ (not committed); each run starts from the seeds
alone, so runs are comparable.

    python bench/bench_fuzz.py [--build build/sanitize] [--seconds 60] [--target NAME ...]

Exits non-zero when a target reports a finding; the input that caused it is kept under
build/fuzz/<target>/artifacts/ (replay: ``build/sanitize/tests/fuzz/<target> <file>``).
"""
from __future__ import annotations

import argparse
import os
import pathlib
import re
import shutil
import struct
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent

# MsgType values of cpp/include/fracpp/peltier/protocol.hpp
HELLO, ARM, DISARM, SET_OUT, SET_AND_READ, SAMPLE, STREAM, SET_CONFIG, CLEAR_FAULT = range(1, 10)
BOOT, FAULT, STREAM_SAMPLE = 0x40, 0x41, 0x42
REPLY = 0x80


def _set_out(u1, u2, lease_ms):
    return struct.pack("<hhH", u1, u2, lease_ms)


def _config(limit=255, slew=0, t_max=17000, t_min=13000, lease_min=50, lease_max=5000,
            stale=1000):
    return struct.pack("<BBHHHHH", limit, slew, t_max, t_min, lease_min, lease_max, stale)


def peltier_seeds():
    """Valid frames (each alone) and command sessions (frames in a row), as bytes."""
    from fracpp import _core

    def frame(type_, seq, payload=b""):
        return _core.encode_frame(type_, seq, payload)

    singles = [
        frame(HELLO, 1), frame(ARM, 2), frame(DISARM, 3), frame(SAMPLE, 4),
        frame(SET_OUT, 5, _set_out(100, -100, 500)), frame(SET_OUT, 6, _set_out(255, 255, 65535)),
        frame(SET_AND_READ, 7, _set_out(-255, 0, 200)), frame(STREAM, 8, struct.pack("<H", 20)),
        frame(STREAM, 9, struct.pack("<H", 0)), frame(SET_CONFIG, 10, _config()),
        frame(SET_CONFIG, 11, _config(limit=80, slew=2, stale=200)), frame(CLEAR_FAULT, 12),
        frame(0x7F, 13), frame(HELLO, 14, b"\x00" * 59),
        _core.encode_frame(HELLO, 15, b"", version=2),
        frame(BOOT | REPLY, 0, b"\x01\x00\x01\x00\x00"), frame(STREAM_SAMPLE, 1, bytes(range(40))),
    ]
    # clock bytes 0xE0-0xFF between frames advance the fuzz board's clock (see the target)
    sessions = [
        frame(HELLO, 1) + frame(ARM, 2) + frame(SET_AND_READ, 3, _set_out(200, -50, 300))
        + b"\xff\xff" + frame(SET_AND_READ, 4, _set_out(200, -50, 300)) + b"\xff" * 20,
        frame(SET_CONFIG, 1, _config(limit=100, slew=1)) + frame(ARM, 2)
        + frame(STREAM, 3, struct.pack("<H", 10)) + b"\xfa" * 10 + frame(DISARM, 4),
        frame(ARM, 1) + frame(SET_OUT, 2, _set_out(50, 50, 100)) + b"\xdf" * 30 + b"\xff" * 5
        + frame(CLEAR_FAULT, 3) + frame(SAMPLE, 4),
        frame(ARM, 1) + b"\xde" + b"\xff" * 40 + frame(SAMPLE, 2) + b"\xde" + frame(CLEAR_FAULT, 3),
        frame(SET_AND_READ, 9, _set_out(20, 20, 1000)) * 2,
    ]
    return singles + sessions


def parser_seeds():
    """Transfer-function strings as the README and the tests write them."""
    texts = [
        "1/(s+1)", "12.8*exp(-s)/(16.7*s^0.5 + 1)", "-18.9*exp(-3s)/(21s+1)",
        "1/(s^0.999 + s^0.001 + 1)", "(s^1.5 + 2 s^0.5 + 1)/(s**2.2 + 3*s + 4)",
        "2.5e-3 * s^-0.5", "exp(-0.1*s) * (s + 1)^3 / (s^2 + 0.2 s + 1)", "((s))", "-s",
        "1e300/(s^1000 + 1)", "3*(s+1)*(s+2)/((s+3)*(s+4)*(s+5))", "s^0.5/(s^0.5+1)^2",
    ]
    return [t.encode() for t in texts]


TARGETS = {
    "peltier_decoder_fuzz": dict(seeds=peltier_seeds, max_len=512),
    "fotf_parse_fuzz": dict(seeds=parser_seeds, max_len=256),
}

_COV = re.compile(r"#(\d+)\s+(INITED|DONE)\s+cov: (\d+) ft: (\d+) corp: (\d+)/")
_STAT = re.compile(r"stat::(\w+):\s+(\d+)")


def run_target(name, binary, seconds, work):
    spec = TARGETS[name]
    folder = work / name
    shutil.rmtree(folder, ignore_errors=True)
    seeds, corpus, artifacts = folder / "seeds", folder / "corpus", folder / "artifacts"
    for d in (seeds, corpus, artifacts):
        d.mkdir(parents=True)
    blobs = spec["seeds"]()
    for k, blob in enumerate(blobs):
        (seeds / f"seed-{k:03d}").write_bytes(blob)
    env = dict(os.environ)
    env.setdefault("ASAN_OPTIONS", "detect_leaks=1:detect_stack_use_after_return=1")
    env.setdefault("UBSAN_OPTIONS", "print_stacktrace=1:halt_on_error=1")
    cmd = [str(binary), f"-max_total_time={seconds}", "-timeout=10", "-rss_limit_mb=2048",
           f"-max_len={spec['max_len']}", "-print_final_stats=1",
           f"-artifact_prefix={artifacts}/", str(corpus), str(seeds)]
    proc = subprocess.run(cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                          text=True, errors="replace", timeout=seconds + 300)
    log = proc.stdout
    (folder / "fuzz.log").write_text(log)
    cov = {m.group(2): m for m in _COV.finditer(log)}
    stats = {k: int(v) for k, v in _STAT.findall(log)}
    found = sorted(p.name for p in artifacts.iterdir())
    return dict(name=name, seeds=len(blobs), rc=proc.returncode,
                runs=stats.get("number_of_executed_units"),
                per_s=stats.get("average_exec_per_sec"),
                cov0=int(cov["INITED"].group(3)) if "INITED" in cov else None,
                cov1=int(cov["DONE"].group(3)) if "DONE" in cov else None,
                ft=int(cov["DONE"].group(4)) if "DONE" in cov else None,
                corpus=int(cov["DONE"].group(5)) if "DONE" in cov else None,
                rss=stats.get("peak_rss_mb"), findings=found, log=folder / "fuzz.log")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--build", default=str(ROOT / "build" / "sanitize"),
                    help="the build tree with the fuzz targets (default: build/sanitize)")
    ap.add_argument("--seconds", type=int, default=int(os.environ.get("FUZZ_SECONDS", "60")),
                    help="time budget per target in seconds (default: $FUZZ_SECONDS or 60)")
    ap.add_argument("--target", action="append", choices=sorted(TARGETS),
                    help="run only this target (repeatable; default: all)")
    args = ap.parse_args(argv)
    if args.seconds <= 0:
        ap.error(f"--seconds must be > 0, got {args.seconds}")
    build = pathlib.Path(args.build)
    names = args.target or list(TARGETS)
    missing = [n for n in names if not (build / "tests" / "fuzz" / n).exists()]
    if missing:
        print(f"bench_fuzz: {', '.join(missing)} not built in {build}: run `make fuzz` "
              "(clang, libFuzzer)", file=sys.stderr)
        return 2
    work = ROOT / "build" / "fuzz"
    print(f"libFuzzer, {args.seconds} s per target, ASan + UBSan, seeds from the encoder; "
          f"load average {os.getloadavg()[0]:.1f}")
    print(f"{'target':22s} {'seeds':>5s} {'executions':>11s} {'exec/s':>8s} {'cov seeds':>9s} "
          f"{'cov end':>8s} {'features':>8s} {'corpus':>6s} {'RSS MB':>6s}  findings")
    bad = 0
    for name in names:
        r = run_target(name, build / "tests" / "fuzz" / name, args.seconds, work)
        verdict = "none" if not r["findings"] and r["rc"] == 0 else \
            f"{', '.join(r['findings']) or 'exit ' + str(r['rc'])} (log {r['log']})"
        bad += verdict != "none"
        print(f"{name:22s} {r['seeds']:5d} {r['runs'] or 0:11d} {r['per_s'] or 0:8d} "
              f"{r['cov0'] or 0:9d} {r['cov1'] or 0:8d} {r['ft'] or 0:8d} {r['corpus'] or 0:6d} "
              f"{r['rss'] or 0:6d}  {verdict}", flush=True)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
