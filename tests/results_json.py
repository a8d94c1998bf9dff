#!/usr/bin/env python3
"""results_json.py — look at and edit results.json in the tests (the file is one line of JSON, so line
tools such as awk cannot cut objects out of it any more).

  results_json.py strip-timings FILE       FILE without its top-level "timings" object
  results_json.py mask-timings FILE        FILE without the timing fields (wall_seconds, cpu_seconds,
                                           threads, ranks, finish_seconds, rank_busy_seconds,
                                           rank_cpu_seconds, table_cache) of "timings" and of each
                                           method's entry in it; rhs_evals and lyapunov_evaluations stay
                                           (they are deterministic)
  results_json.py get FILE PATH            the value at PATH (dots and [i]: methods.vp.events.critical_speed)
                                           as JSON; a missing path prints nothing and exits 1
  results_json.py set FILE PATH VALUE      FILE with the value at PATH replaced by VALUE (JSON text)
  results_json.py inline FILE [--compact]  FILE in the inline form: the sidecar it names (beside it) read
                                           back into the arrays (NaN -> null), no "sidecar" object (the
                                           form of the fuzz corpus seeds); --compact: no whitespace

The output of strip-timings, mask-timings and set is canonical: the keys in the file's order, one key per
line (indent 1), each number printed as the shortest text that reads back to the same double (Python's
repr), so two outputs are equal byte for byte exactly when the records are equal. The sidecar results.bin
is named in the record with its SHA-256, so equal records mean equal sidecars too (the tests also cmp
them). Standard output; exit 2 on a usage error.
"""
import json
import math
import os
import re
import struct
import sys

# table_cache: the VP table cache's builds and hits depend on which thread or rank built a table first
TIMING_KEYS = ("wall_seconds", "cpu_seconds", "threads", "ranks", "finish_seconds", "rank_busy_seconds",
               "rank_cpu_seconds", "table_cache")


def load(path):
    with open(path, "rb") as f:
        return json.loads(f.read().decode("ascii"))


def dump(d):
    sys.stdout.write(json.dumps(d, indent=1, ensure_ascii=True, allow_nan=False) + "\n")


ROWS = {"poincare": 8, "data": 8}  # arrays of rows of RBS_NPC numbers; the spectra are flat


def inline(d, path):
    sc = d.pop("sidecar", None)
    if sc is None:
        return d
    with open(os.path.join(os.path.dirname(path), sc["file"]), "rb") as f:
        b = f.read()
    assert len(b) == sc["bytes"], "sidecar length differs from the record"

    def walk(x):
        if isinstance(x, dict):
            for k, v in x.items():
                if isinstance(v, dict) and set(v) == {"offset", "count"}:
                    vals = struct.unpack_from("<%dd" % v["count"], b, v["offset"])
                    vals = [None if math.isnan(q) else q for q in vals]
                    w = ROWS.get(k)
                    x[k] = [vals[i:i + w] for i in range(0, len(vals), w)] if w else vals
                else:
                    walk(v)
        elif isinstance(x, list):
            for v in x:
                walk(v)
    walk(d)
    return d


def steps(path):
    out = []
    for part in path.split("."):
        m = re.fullmatch(r"([^\[\]]+)((?:\[\d+\])*)", part)
        if not m:
            raise SystemExit("results_json.py: bad path component %r" % part)
        out.append(m.group(1))
        out.extend(int(i) for i in re.findall(r"\[(\d+)\]", m.group(2)))
    return out


def main(argv):
    if len(argv) < 3:
        sys.stderr.write(__doc__)
        return 2
    cmd, path = argv[1], argv[2]
    d = load(path)
    if cmd == "strip-timings" and len(argv) == 3:
        d.pop("timings", None)
        dump(d)
    elif cmd == "mask-timings" and len(argv) == 3:
        def mask(t):  # the timing fields at every depth of "timings" (e.g. timings.<method>.floquet)
            for k in TIMING_KEYS:
                t.pop(k, None)
            for v in t.values():
                if isinstance(v, dict):
                    mask(v)
        mask(d.get("timings", {}))
        dump(d)
    elif cmd == "inline" and len(argv) in (3, 4):
        d = inline(d, path)
        if len(argv) == 4 and argv[3] == "--compact":
            sys.stdout.write(json.dumps(d, separators=(",", ":"), ensure_ascii=True, allow_nan=False) + "\n")
        else:
            dump(d)
    elif cmd in ("get", "set") and len(argv) == (4 if cmd == "get" else 5):
        st = steps(argv[3])
        x = d
        try:
            for s in st[:-1]:
                x = x[s]
            if cmd == "get":
                sys.stdout.write(json.dumps(x[st[-1]]) + "\n")
                return 0
            x[st[-1]] = json.loads(argv[4])
        except (KeyError, IndexError, TypeError):
            return 1
        dump(d)
    else:
        sys.stderr.write(__doc__)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
