"""Fingerprints of the larger files of a `seaload run` output folder, for
tests/run_cli.rs (`run_writes_the_outputs_of_the_reference_run`).

A fingerprint is what a file's text is made of: its line count, the FNV-1a hash of its
non-numeric tokens in order, the count of its numbers and the sum of their magnitudes.
Tokens are the runs of characters between whitespace and the separators below; a number
is a token that matches NUMBER. In a Nastran deck (`.bdf`) the bulk data's fields are
first cut apart at their columns (8 characters, 16 in large-field cards), so that two
numbers that fill their fields and abut (`3.37E-16-9.99E-1`) are two numbers, not one
word whose round-off digits would change the hash. The Rust test computes the same.

    python3 fingerprint.py OUTPUT_DIR > fingerprints.json
"""
import json
import re
import sys

SEPARATORS = set(' \t\r\n,"<>=()[]{}:;')
# a decimal number, its exponent with E or, as Nastran writes it, with the sign alone
# (`1.25-3`)
NUMBER = re.compile(r"^([+-]?(?:\d+\.?\d*|\.\d+))(?:[eE]([+-]?\d+)|([+-]\d+))?$")
FILES = [
    "hull.vtu",
    "loads.bdf",
    "loads.inp",
    "timeseries-hydro-nonlinear.csv",
    "timeseries-struct-linear.csv",
    "transfer-projection.vtu",
]


def tokens(text):
    cur = []
    for ch in text:
        if ch in SEPARATORS:
            if cur:
                yield "".join(cur)
                cur = []
        else:
            cur.append(ch)
    if cur:
        yield "".join(cur)


def bdf_fields(text):
    """The deck with its bulk data's fields separated by a space (module docs)."""
    out = []
    bulk = False
    for line in text.split("\n"):
        if not bulk or line.startswith("$"):
            bulk = bulk or line.strip().upper() == "BEGIN BULK"
            out.append(line)
            continue
        width = 16 if "*" in line[:8] else 8
        fields = [line[:8]] + [line[i:i + width] for i in range(8, len(line), width)]
        out.append(" ".join(fields))
    return "\n".join(out)


def fingerprint(text):
    h = 0xCBF29CE484222325
    count = 0
    total = 0.0
    for t in tokens(text):
        m = NUMBER.match(t)
        if m:
            exponent = m.group(2) or m.group(3) or "0"
            count += 1
            total += abs(float(m.group(1)) * 10.0 ** int(exponent))
        else:
            for b in (t + "\n").encode():
                h ^= b
                h = (h * 0x100000001B3) & 0xFFFFFFFFFFFFFFFF
    return {
        "lines": text.count("\n"),
        "text_fnv1a": "%016x" % h,
        "numbers": count,
        "abs_sum": total,
    }


def main(folder):
    out = {}
    for name in FILES:
        with open(f"{folder}/{name}", encoding="utf-8") as f:
            text = f.read()
        out[name] = fingerprint(bdf_fields(text) if name.endswith(".bdf") else text)
    json.dump(out, sys.stdout, indent=2, sort_keys=True)
    print()


if __name__ == "__main__":
    main(sys.argv[1])
