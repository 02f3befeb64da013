#!/usr/bin/env python3
"""The heat maps of a 2-D scan, read by Pillow (a real PNG reader, independent of our encoder):
each of total.png, left.png and right.png is a whole 1000 x 800 RGB PNG; at 300 cells' centres
the commonest colour of the pixels around it is the cell's colour from scan.csv (the palette at
E / the 98th percentile, or its cause's grey) exactly, save where a contour line or the frame
covers them (at most 5%); the colour bar
runs from the palette's first colour at the bottom to its last at the top; the title, the tic
labels and the axis names are drawn (dark pixels in their bands).
usage: check_maps.py DIR  (a scan of at most 250 x 250 points, with scan.csv)"""
import csv
import json
import math
import random
import sys

from PIL import Image

# the layout of src/io/scan_out.c
PL, PR, PT, PB, CL, CR = 80, 856, 50, 728, 876, 914
CAUSE = {"kappa": 0x3B3B3B, "flat": 0xBDBDBD, "cross": 0x8C8C8C, "miss": 0xA6761D, "tangent": 0x7570B3,
         "inflect": 0xE7298A, "straight": 0x1B9E77}


def rgb(c):
    return ((c >> 16) & 255, (c >> 8) & 255, c & 255)


def palette(f):
    at, cols = [0, 0.35, 0.65, 1], [0x2C3E91, 0x3F9FB5, 0xF7F7B0, 0xB2182B]
    if not f > 0:
        f = 0
    f = min(f, 1)
    k = 0 if f <= at[1] else 1 if f <= at[2] else 2
    w = (f - at[k]) / (at[k + 1] - at[k])
    a, b = rgb(cols[k]), rgb(cols[k + 1])
    return tuple(int(math.floor(a[i] + w * (b[i] - a[i]) + 0.5)) for i in range(3))  # lround, >= 0


def dark(im, box):
    x0, y0, x1, y1 = box
    return sum(1 for y in range(y0, y1) for x in range(x0, x1) if max(im.getpixel((x, y))) < 110)


def main():
    d = sys.argv[1]
    meta = json.load(open(f"{d}/scan.json"))
    nx, ny = meta["axes"][0]["n"], meta["axes"][1]["n"]
    assert nx <= 250 and ny <= 250, "a grid the maps do not sample"
    rows = list(csv.DictReader(open(f"{d}/scan.csv")))
    fails = 0
    for name, col in (("total", "E_total"), ("left", "E_left"), ("right", "E_right")):
        path = f"{d}/{name}.png"
        Image.open(path).verify()  # the chunks' CRCs and the zlib stream
        im = Image.open(path).convert("RGB")
        if im.size != (1000, 800):
            print(f"FAIL: {path} is {im.size}, want 1000 x 800"); fails += 1; continue
        feas = sorted(float(r[col]) for r in rows if r["status"] == "ok")
        top = feas[int(0.98 * (len(feas) - 1))] if feas else 0
        random.seed(1)
        cells = [(random.randrange(nx), random.randrange(ny)) for _ in range(300)]
        bad = 0
        for i, j in cells:
            r = rows[i + nx * j]
            want = palette(float(r[col]) / top if top > 0 else 0) if r["status"] == "ok" else rgb(CAUSE.get(r["status"], 0xFF00FF))
            px = PL + int((i + 0.5) * (PR - PL) / nx)
            py = PB - 1 - int((j + 0.5) * (PB - PT) / ny)
            # the commonest colour of the pixels around the centre that lie within the cell (a contour
            # line through it covers a few)
            h = max(0, min(2, int(min((PR - PL) / nx, (PB - PT) / ny)) // 2 - 1))
            block = [im.getpixel((px + a, py + b)) for a in range(-h, h + 1) for b in range(-h, h + 1)]
            bad += max(set(block), key=block.count) != want
        if bad > 15:
            print(f"FAIL: {path}: {bad} of 300 cells not in their colour"); fails += 1
        if top > 0:
            lo, hi = im.getpixel(((CL + CR) // 2, PB - 2)), im.getpixel(((CL + CR) // 2, PT + 1))
            if max(abs(a - b) for a, b in zip(lo, rgb(0x2C3E91))) > 3 or max(abs(a - b) for a, b in zip(hi, rgb(0xB2182B))) > 3:
                print(f"FAIL: {path}: the colour bar runs {lo} to {hi}"); fails += 1
        for what, box in (("title", (0, 5, 1000, 42)), ("x tic labels", (PL, PB + 8, PR, PB + 28)),
                          ("x axis name", (PL, PB + 34, PR, PB + 56)), ("y tic labels", (0, PT, PL - 8, PB)),
                          ("y axis name", (5, PT, 32, PB))):
            if dark(im, box) < 10:
                print(f"FAIL: {path}: no {what} drawn"); fails += 1
    print(f"{3 * 300} cells and 3 maps checked, {fails} failed")
    return 1 if fails else 0


if __name__ == "__main__":
    sys.exit(main())
