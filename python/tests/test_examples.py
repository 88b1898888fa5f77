"""docs/examples run as written (the sweep over the whole library is left to docs/python.md's command:
it takes minutes)."""
import os
import subprocess
import sys

from conftest import run_cli

EXAMPLES = os.path.join(os.path.dirname(__file__), "..", "..", "docs", "examples")


def run_example(name, *args):
    p = subprocess.run([sys.executable, os.path.join(EXAMPLES, name), *args], capture_output=True, text=True,
                       timeout=300, env=os.environ)
    assert p.returncode == 0, p.stderr
    return p.stdout


def test_trail_example_runs_the_task_and_writes_the_plot(tmp_path):
    png = tmp_path / "trail.png"
    out = run_example("trail.py", str(png))
    assert out.startswith("insert: success")
    assert png.stat().st_size > 10000


def test_runlog_example_reads_a_cli_log(tmp_path):
    log = tmp_path / "run.jsonl"
    code, _, err = run_cli("run", "peg-in-hole", "--seed", "2", "--log", str(log))
    assert code == 0, err
    png = tmp_path / "runlog.png"
    out = run_example("runlog.py", str(log), str(png))
    lines = [line for line in open(log) if line.strip()]
    assert lines[0].startswith('{"header":')  # the run's profile, skipped by the reader
    n = len(lines) - 1
    assert out.startswith(f"{n} cycles; outcomes:")
    assert "'success': 1" in out
    assert png.stat().st_size > 10000
