"""Run every benchmark under bench/ in turn (``make bench``); each prints its own table."""
import pathlib
import runpy
import sys

here = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(here))  # the scripts' shared helpers (_timing)
for script in sorted(here.glob("bench_*.py")):
    print(f"\n===== {script.name} =====", flush=True)
    sys.argv = [str(script)]
    runpy.run_path(str(script), run_name="__main__")
