"""Ctrl-C during a run: KeyboardInterrupt in the caller, the files written so far whole
(summary.json valid and naming the stage), no temporary left behind."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import textwrap
import time


def test_sigint_stops_the_run_cleanly(tmp_path):
    out = tmp_path / "out"
    script = textwrap.dedent(
        f"""
        import sys, seaload
        sys.path.insert(0, {str(os.path.dirname(__file__))!r})
        from conftest import BARGE
        config = seaload.Config(**BARGE)
        def ready(event):
            if event["event"] == "stage_started" and event["stage"] == "mesh":
                print("running", flush=True)
        try:
            seaload.run(config, output_dir={str(out)!r}, progress=ready, cache=False)
        except KeyboardInterrupt as e:
            print("interrupted:", e, flush=True)
            sys.exit(3)
        print("finished", flush=True)
        """
    )
    p = subprocess.Popen(
        [sys.executable, "-c", script], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True
    )
    line = p.stdout.readline()
    assert line.strip() == "running", p.stderr.read()
    time.sleep(0.3)
    p.send_signal(signal.SIGINT)
    stdout, stderr = p.communicate(timeout=120)
    assert p.returncode == 3, (stdout, stderr)
    assert "interrupted:" in stdout and "cancelled" in stdout
    summary = json.loads((out / "summary.json").read_text())
    status = summary["status"]
    assert "failed" in json.dumps(status) and "cancelled" in json.dumps(status)
    assert not [f for f in out.rglob("*") if f.name.endswith(".tmp")]
    # the run stopped before the decks
    assert not (out / "loads.bdf").exists()
