#!/usr/bin/env python3
"""Times pyNastran's read_bdf(path, xref=False) on the benchmark decks.

    python3 benches/pynastran_read.py [--json] DECK...

Each deck is read once (pyNastran is slow: one run per file), in a fresh Python
process of its own so that the peak RSS (resource.getrusage ru_maxrss) belongs to
that file alone. Only the read_bdf call is timed, not the import. Needs
`pip install pyNastran`.
"""

import json
import os
import resource
import subprocess
import sys
import time


def one(path):
    """Reads `path` in this process and prints one JSON line."""
    import pyNastran
    from pyNastran.bdf.bdf import read_bdf

    t = time.perf_counter()
    model = read_bdf(path, xref=False, debug=None)
    s = time.perf_counter() - t
    rss_kb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss  # kB on Linux
    print(json.dumps({
        "path": path,
        "seconds": round(s, 3),
        "nodes": len(model.nodes),
        "elements": len(model.elements),
        "peak_rss_mb": round(rss_kb * 1024 / 1e6, 1),
        "pynastran": pyNastran.__version__,
        "python": sys.version.split()[0],
    }))


def main():
    args = sys.argv[1:]
    if args[:1] == ["--one"]:
        one(args[1])
        return
    as_json = "--json" in args
    decks = [a for a in args if a != "--json"]
    if not decks:
        sys.exit(__doc__)
    for d in decks:
        out = subprocess.run([sys.executable, os.path.abspath(__file__), "--one", d],
                             check=True, stdout=subprocess.PIPE, text=True).stdout
        r = json.loads(out.strip().splitlines()[-1])
        if as_json:
            print("#json " + json.dumps(r), flush=True)
        else:
            print(f"{d}: pyNastran {r['pynastran']}: {r['seconds']:.2f} s, "
                  f"{r['nodes']} nodes, {r['elements']} elements, peak RSS {r['peak_rss_mb']:.0f} MB",
                  flush=True)


if __name__ == "__main__":
    main()
