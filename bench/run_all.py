"""Run every benchmark under bench/ in turn (``make bench``); each prints its own table.

A script that ends with a non-zero exit status (bench_fuzz.py on a finding) does not stop the
others; run_all then exits non-zero and names it.
"""
import pathlib
import runpy
import sys

here = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(here))  # the scripts' shared helpers (_timing)
failed = []
for script in sorted(here.glob("bench_*.py")):
    print(f"\n===== {script.name} =====", flush=True)
    sys.argv = [str(script)]
    try:
        runpy.run_path(str(script), run_name="__main__")
    except SystemExit as stop:
        if stop.code not in (None, 0):
            failed.append(f"{script.name} (exit {stop.code})")
if failed:
    print("\nfailed: " + ", ".join(failed), file=sys.stderr)
    sys.exit(1)
