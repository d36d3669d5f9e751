#!/usr/bin/env bash
# The BDF reading benchmark, seaload against pyNastran, in one run:
#
#   bash benches/run_read_benchmark.sh
#
# 1. builds the benchmark (release profile) and generates the three decks
#    (target/bench-decks/, a 708 x 708 GRID + 707 x 707 CQUAD4 plate in small,
#    large and free field) if they are missing;
# 2. times seaload's read_bdf on each (best of RUNS=3 after a warm-up);
# 3. measures seaload's peak RSS on each with /usr/bin/time -v and `--once`;
# 4. times pyNastran's read_bdf(xref=False) on each (one run per file, a fresh
#    Python process per file, peak RSS from getrusage);
# 5. prints a markdown table (also written to target/bench-results/read_bdf.md).
#
# Every process is pinned to one core (CORE, default 1) with taskset when it is
# there. Env: RUNS (default 3), GRID (default 708), CORE, SKIP_PYNASTRAN=1.
set -euo pipefail
cd "$(dirname "$0")/.."

RUNS=${RUNS:-3}
GRID=${GRID:-708}
CORE=${CORE:-1}
OUT=target/bench-results
mkdir -p "$OUT"

PIN=()
if command -v taskset >/dev/null; then PIN=(taskset -c "$CORE"); fi
if [ ! -x /usr/bin/time ]; then
    echo "/usr/bin/time is missing: apt-get install -y time" >&2
    exit 1
fi

echo "== building (cargo bench --no-run, release profile)" >&2
BIN=$(cargo bench --bench read_bdf --no-run --message-format=json 2>/dev/null |
    python3 -c 'import sys, json
for l in sys.stdin:
    m = json.loads(l)
    if m.get("reason") == "compiler-artifact" and m.get("executable") and m["target"]["name"] == "read_bdf":
        print(m["executable"])' | tail -1)
[ -x "$BIN" ] || { echo "could not build the read_bdf bench" >&2; exit 1; }

echo "== generating decks (if missing)" >&2
mapfile -t DECKS < <("$BIN" --grid "$GRID" --gen-only | awk '{print $2}')

echo "== seaload: read_bdf, best of $RUNS" >&2
"${PIN[@]}" "$BIN" --grid "$GRID" --runs "$RUNS" --json | tee "$OUT/seaload_time.txt" >&2

echo "== seaload: peak RSS (/usr/bin/time -v, --once)" >&2
: >"$OUT/seaload_rss.txt"
for d in "${DECKS[@]}"; do
    kb=$( { "${PIN[@]}" /usr/bin/time -v "$BIN" --once "$d" >&2; } 2>&1 | awk -F: '/Maximum resident set size/ {gsub(/ /, "", $2); print $2}')
    echo "$d $kb" | tee -a "$OUT/seaload_rss.txt" >&2
done

: >"$OUT/pynastran.txt"
if [ "${SKIP_PYNASTRAN:-0}" != 1 ]; then
    echo "== pyNastran: read_bdf(xref=False), one run per file" >&2
    "${PIN[@]}" python3 benches/pynastran_read.py --json "${DECKS[@]}" | tee "$OUT/pynastran.txt" >&2
fi

python3 - "$OUT" <<'EOF' | tee "$OUT/read_bdf.md"
import json, sys
out = sys.argv[1]
rust = {}
for l in open(f"{out}/seaload_time.txt"):
    if l.startswith("#json "):
        r = json.loads(l[6:]); rust[r["path"]] = r
rss = {}
for l in open(f"{out}/seaload_rss.txt"):
    p, kb = l.split()
    rss[p] = int(kb) * 1024
py = {}
for l in open(f"{out}/pynastran.txt"):
    if l.startswith("#json "):
        r = json.loads(l[6:]); py[r["path"]] = r
ver = next(iter(py.values()))["pynastran"] if py else "-"
print(f"| format | file MB | lines | seaload s | MB/s | pyNastran {ver} s | ratio | seaload peak RSS MB | RSS / file | pyNastran peak RSS MB |")
print("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
for p, r in rust.items():
    mb = r["bytes"] / 1e6
    q = py.get(p)
    pys = f"{q['seconds']:.1f}" if q else "-"
    ratio = f"{q['seconds'] / r['best_s']:.0f}x" if q and r["best_s"] > 0 else "-"
    pyrss = f"{q['peak_rss_mb']:.0f}" if q else "-"
    m = rss.get(p, 0)
    print(f"| {r['format']} | {mb:.1f} | {r['lines']:,} | {r['best_s']:.3f} | {r['mb_s']:.0f} | {pys} | {ratio} | "
          f"{m / 1e6:.0f} | {m / r['bytes']:.2f} | {pyrss} |")
EOF
