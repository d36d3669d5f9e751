"""Ctrl-C during a run: KeyboardInterrupt in the caller, the run stopped within the stage
it was in (here in the middle of the main time-domain run, so that its time series is
never written), the files written so far whole (summary.json valid and naming the
stage), no temporary left behind."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import textwrap


def test_sigint_stops_the_run_within_the_stage(tmp_path):
    out = tmp_path / "out"
    script = textwrap.dedent(
        f"""
        import sys, seaload
        sys.path.insert(0, {str(os.path.dirname(__file__))!r})
        from conftest import BARGE
        # 200 s of simulation: the main run takes seconds, time to interrupt it
        config = seaload.Config(**dict(BARGE, simulation={{"duration": 200.0, "dt": 0.1}}))
        told = False
        def ready(event):
            global told
            if not told and event["event"] == "progress" and event["stage"] == "timedomain":
                told = True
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
    p.send_signal(signal.SIGINT)
    stdout, stderr = p.communicate(timeout=300)
    assert p.returncode == 3, (stdout, stderr)
    assert "cancelled at stage timedomain" in stdout, stdout
    summary = json.loads((out / "summary.json").read_text())
    assert summary["status"]["failed_stage"] == "timedomain", summary["status"]
    assert "cancelled" in summary["status"]["message"]
    # stopped inside the main run: its series (written when it ends) is not there
    assert not (out / "timeseries.csv").exists()
    assert (out / "hydro.json").is_file() and json.loads((out / "hydro.json").read_text())
    assert not [f for f in out.rglob("*") if f.name.endswith(".tmp")]
