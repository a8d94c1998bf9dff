#!/usr/bin/env python3
"""include_use.py — which symbols of each project header a file actually uses (a developer's tool, not a test).

For every header include/rbs/*.h, src/include/rbs/*.h and src/*/*_priv.h, the names it declares (ctags: macros, enumerators,
typedefs, struct/enum tags, prototypes, variables). For every file (src/*/*.c, the headers themselves,
tests/*.c, doc/example.c), its direct #include "rbs/..."/"..._priv.h" lines and the identifiers it uses
(comments and string literals removed). Prints, per file:
  unused  H      H is included directly but none of H's own names is used (a candidate to drop: check that
                 nothing the file needs is reachable only through H)
  needs   H: n1 n2 ...   names of H used while H is not included directly (reached through another header)
Usage: tests/include_use.py [ROOT] [--only PATTERN]   (PATTERN: substring of the file paths to report)
       tests/include_use.py [ROOT] --users H           the files including rbs/H directly, each with the names
                                                       of H it uses
"""
import glob
import os
import re
import subprocess
import sys

args = sys.argv[1:]
only = None
users = None
if "--only" in args:
    i = args.index("--only"); only = args[i + 1]; del args[i:i + 2]
if "--users" in args:
    i = args.index("--users"); users = args[i + 1]; del args[i:i + 2]
root = args[0] if args else os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
os.chdir(root)

headers = sorted(glob.glob("include/rbs/*.h") + glob.glob("src/include/rbs/*.h") + glob.glob("src/*/*.h"))


def hkey(path):
    """the name an #include line gives: rbs/X.h for public headers, X.h for private ones beside their .c"""
    return "rbs/" + os.path.basename(path) if "include/rbs/" in path else os.path.basename(path)


def symbols(path):
    out = subprocess.run(["ctags", "-x", "--c-kinds=+px-m", "--language-force=C", path], capture_output=True,
                         text=True, check=True).stdout
    guard = None
    names = set()
    for line in out.splitlines():
        parts = line.split()
        if len(parts) < 2 or parts[0].startswith("__anon"):
            continue
        if parts[1] == "macro" and parts[0].endswith("_H"):
            guard = parts[0]
            continue
        names.add(parts[0])
    return names


STRIP = re.compile(r'//[^\n]*|/\*.*?\*/|"(?:\\.|[^"\\])*"|\'(?:\\.|[^\'\\])*\'', re.S)
INC = re.compile(r'^\s*#\s*include\s*[<"]([^">]+)[">]', re.M)
IDENT = re.compile(r"\b[A-Za-z_][A-Za-z0-9_]*\b")


def read(path):
    with open(path, encoding="utf-8", errors="replace") as f:
        return f.read()


SYM = {hkey(h): symbols(h) for h in headers}
PATH = {hkey(h): h for h in headers}


def includes(text):
    return [i for i in INC.findall(text) if i in SYM]


def used(text):
    body = STRIP.sub(" ", INC.sub(" ", text))
    return set(IDENT.findall(body))


files = sorted(glob.glob("src/*/*.c") + headers + glob.glob("tests/*.c") + glob.glob("doc/*.c"))
if users:
    key = users if users in SYM else "rbs/" + users
    for f in files:
        t = read(f)
        if key in includes(t):
            u = sorted(used(t) & SYM[key])
            print(f"{f}: {len(u)} {' '.join(u)}")
    sys.exit(0)

for f in files:
    if only and only not in f:
        continue
    t = read(f)
    inc = includes(t)
    ids = used(t)
    own = hkey(f) if f in headers else None
    # a .c file's own header (same base name) is always kept
    base = os.path.splitext(os.path.basename(f))[0] + ".h"
    lines = []
    for h in inc:
        if os.path.basename(h) == base and f.endswith(".c"):
            continue
        if not (ids & SYM[h]):
            lines.append(f"  unused  {h}")
    for h, s in sorted(SYM.items()):
        if h in inc or h == own:
            continue
        u = sorted(ids & s)
        if u:
            lines.append(f"  needs   {h}: {' '.join(u[:8])}{' ...' if len(u) > 8 else ''}")
    if lines:
        print(f)
        print("\n".join(lines))
