#!/usr/bin/env python3
"""Checks a --preview picture with a PNG reader of its own (zlib and
struct only, independent of quatrot and of stb).

usage: png_check.py FILE.png WIDTH HEIGHT [--same]

Reads the PNG (signature, IHDR, every IDAT, the five scanline filters),
checks its size, finds the rows of the picture's grid (full-width rows of
one grey) that part the caption from the views and the "before" views
from the "after" ones, and compares the two rows of views: the pixels
drawn in the pose's colours (bluish before, orange after) must differ,
the asset having turned (with --same they must be the same: the identity).
It also looks for pixels of the three axis colours: red, green and blue.
Prints one line saying what it found; exits 1 on the first problem.
"""

import struct
import sys
import zlib


def fail(msg):
    print("FAIL", msg)
    sys.exit(1)


def read_png(path):
    data = open(path, "rb").read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        fail("%s: no PNG signature" % path)
    pos, chunks = 8, []
    while pos < len(data):
        n, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + n]
        crc = struct.unpack(">I", data[pos + 8 + n:pos + 12 + n])[0]
        if zlib.crc32(kind + body) & 0xffffffff != crc:
            fail("%s: bad CRC in %s" % (path, kind))
        chunks.append((kind, body))
        pos += 12 + n
    if chunks[0][0] != b"IHDR" or chunks[-1][0] != b"IEND":
        fail("%s: chunks do not start with IHDR and end with IEND" % path)
    w, h, depth, colour, _, _, interlace = struct.unpack(">IIBBBBB",
                                                         chunks[0][1])
    if depth != 8 or colour != 2 or interlace != 0:
        fail("%s: not 8-bit RGB without interlace" % path)
    raw = zlib.decompress(b"".join(b for k, b in chunks if k == b"IDAT"))
    stride = 3 * w
    rows, prev = [], bytearray(stride)
    for y in range(h):
        f = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for x in range(stride):
            a = line[x - 3] if x >= 3 else 0
            b = prev[x]
            c = prev[x - 3] if x >= 3 else 0
            if f == 1:
                line[x] = (line[x] + a) & 255
            elif f == 2:
                line[x] = (line[x] + b) & 255
            elif f == 3:
                line[x] = (line[x] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                pred = a if pa <= pb and pa <= pc else b if pb <= pc else c
                line[x] = (line[x] + pred) & 255
            elif f != 0:
                fail("%s: unknown filter %d" % (path, f))
        rows.append([tuple(line[3 * x:3 * x + 3]) for x in range(w)])
        prev = line
    return w, h, rows


def pose(p):
    """Whether pixel p is drawn in a pose's colour: bluish (before) or
    orange (after), shaded."""
    r, g, b = p
    return (b > g > r and b - r > 30 and b <= 200) or \
        (r > g > b and r - b > 50)


def main():
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    same = "--same" in sys.argv
    path, want_w, want_h = args[0], int(args[1]), int(args[2])
    w, h, rows = read_png(path)
    if (w, h) != (want_w, want_h):
        fail("%s: %dx%d, expected %dx%d" % (path, w, h, want_w, want_h))
    rules = [y for y in range(h) if len(set(rows[y])) == 1 and
             rows[y][0][0] == rows[y][0][1] == rows[y][0][2] and
             rows[y][0] not in ((255, 255, 255), (250, 250, 250))]
    if len(rules) != 2:
        fail("%s: %d grid rows, expected 2" % (path, len(rules)))
    top, mid = rules
    n = min(mid - top, h - mid)
    before = [[pose(p) for p in rows[top + i]] for i in range(n)]
    after = [[pose(p) for p in rows[mid + i]] for i in range(n)]
    drawn = sum(map(sum, before))
    if drawn == 0:
        fail("%s: nothing drawn before" % path)
    if (before == after) != same:
        fail("%s: the before and after views are %s" %
             (path, "the same" if before == after else "different"))
    axes = []
    for name, test in (("red", lambda r, g, b: r >= 150 and g <= 80 and b <= 80),
                       ("green", lambda r, g, b: g >= 120 and r <= 80 and b <= 80),
                       ("blue", lambda r, g, b: b >= 180 and r <= 100 and g <= 100)):
        if not any(test(*p) for row in rows for p in row):
            fail("%s: no %s pixel" % (path, name))
        axes.append(name)
    print("%s: %dx%d PNG, views %s, axes in %s" %
          (path, w, h, "alike" if same else "differ",
           " ".join(axes)))


main()
