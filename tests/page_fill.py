#!/usr/bin/env python3
"""page_fill.py PDF [DPI] — how full each page of an A4 report is, read off the rendered pages.

Each page is rendered grey with pdftoppm (default 20 dpi); a pixel row of the text area (from the 20 mm top
margin down to the foot of the text, 62 pt above the page's lower edge: the footer line is not counted)
holds ink when one of its pixels is darker than 235 of 255. Gaps of white rows shorter than 8 mm (line
spacing, the space between a paragraph and the next, between a figure and its caption) count as filled;
longer blank bands are empty. Prints one line per page: PAGE FILL (the filled fraction of the text area,
0..1, two decimals). Exit 2 on a usage error."""
import glob
import os
import subprocess
import sys
import tempfile

PT_TOP, PT_FOOT, PT_PAGE_H = 56.693, 841.890 - 62.0, 841.890
GAP_MM = 8.0


def pgm(path):
    data = open(path, "rb").read()
    magic, w, h, maxv, rest = data.split(None, 4)
    assert magic == b"P5" and int(maxv) == 255
    w, h = int(w), int(h)
    return w, h, rest[-w * h:]


def fill(path, dpi):
    w, h, px = pgm(path)
    scale = h / (PT_PAGE_H / 72.0 * dpi)  # rendered rows per nominal row (1 for A4)
    top = int(PT_TOP / 72.0 * dpi * scale)
    foot = int(PT_FOOT / 72.0 * dpi * scale)
    ink = [min(px[y * w:(y + 1) * w]) < 235 for y in range(top, foot)]
    gap = int(GAP_MM / 25.4 * dpi * scale)
    filled = list(ink)
    last = None
    for i, v in enumerate(ink):
        if v:
            if last is not None and 0 < i - last - 1 < gap:
                for k in range(last + 1, i):
                    filled[k] = True
            last = i
    return sum(filled) / float(len(filled))


def main():
    if len(sys.argv) not in (2, 3):
        sys.stderr.write(__doc__)
        sys.exit(2)
    dpi = int(sys.argv[2]) if len(sys.argv) == 3 else 20
    tmp = tempfile.mkdtemp()
    try:
        subprocess.run(["pdftoppm", "-gray", "-r", str(dpi), sys.argv[1], tmp + "/p"], check=True)
        pages = sorted(glob.glob(tmp + "/p-*.pgm"), key=lambda s: int(s.rsplit("-", 1)[1].split(".")[0]))
        for n, p in enumerate(pages, 1):
            print("%d %.2f" % (n, fill(p, dpi)))
    finally:
        for f in glob.glob(tmp + "/*"):
            os.remove(f)
        os.rmdir(tmp)


main()
