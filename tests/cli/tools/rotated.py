#!/usr/bin/env python3
"""Independent check of one rotated OBJ or PLY file, for the CLI cases.

usage: rotated.py INPUT OUTPUT -r AXIS:DEGREES [-p X,Y,Z]

Reads both files here (OBJ v/vn lines; PLY ascii, binary_little_endian and
binary_big_endian, any scalar types), computes R from the axis and angle
with numpy (quarter-turns snapped to their exact signed permutation) and
checks every position against R (v - p) + p and every normal against R n:
exactly for integer and quarter-turn results, else within 1 ulp of the
vector's norm (float32) or 3 ulp (double), as DESIGN.md 4 promises.  Prints
"rotated as expected" and exits 0, or names the first mismatch and exits 1.
Nothing of quatrot is used.
"""

import math
import struct
import sys

import numpy as np

AXES = {"x": (1, 0, 0), "y": (0, 1, 0), "z": (0, 0, 1),
        "-x": (-1, 0, 0), "-y": (0, -1, 0), "-z": (0, 0, -1)}
PLY_TYPES = {"char": "b", "int8": "b", "uchar": "B", "uint8": "B", "short": "h",
             "int16": "h", "ushort": "H", "uint16": "H", "int": "i", "int32": "i",
             "uint": "I", "uint32": "I", "float": "f", "float32": "f",
             "double": "d", "float64": "d"}


def matrix(spec):
    """R of AXIS:DEGREES by Rodrigues' formula, quarter-turns made exact."""
    axis, _, deg = spec.rpartition(":")
    u = np.array(AXES[axis] if axis in AXES else [float(c) for c in axis.split(",")], dtype=float)
    u = u / np.linalg.norm(u)
    t = math.radians(float(deg))
    k = np.array([[0, -u[2], u[1]], [u[2], 0, -u[0]], [-u[1], u[0], 0]])
    r = np.eye(3) + math.sin(t) * k + (1 - math.cos(t)) * (k @ k)
    snapped = np.round(r)
    if np.abs(r - snapped).max() < 1e-12:
        return snapped + 0.0, True
    return r, False


def read_obj(data):
    """(positions, normals) as float64 arrays, each with its storage kind."""
    pos, nrm = [], []
    for line in data.decode().splitlines():
        f = line.split()
        if f[:1] == ["v"]:
            pos.append([float(x) for x in f[1:4]])
        elif f[:1] == ["vn"]:
            nrm.append([float(x) for x in f[1:4]])
    # text: every token read back as float32 unless it needs double
    return (np.array(pos), "f"), (np.array(nrm).reshape(-1, 3), "f")


def read_ply(data):
    end = data.index(b"end_header") + len(b"end_header")
    end = data.index(b"\n", end) + 1
    header = data[:end].decode().splitlines()
    fmt = header[1].split()[1]
    elements = []
    for line in header:
        w = line.split()
        if w[:1] == ["element"]:
            elements.append((w[1], int(w[2]), []))
        elif w[:1] == ["property"]:
            elements[-1][2].append((w[-1], w[1:-1]))
    body = data[end:]
    order = "<" if fmt == "binary_little_endian" else ">"
    tokens = body.split() if fmt == "ascii" else None
    pos = at = 0
    vertex = None
    for name, count, props in elements:
        rows = []
        for _ in range(count):
            row = {}
            for pname, ptype in props:
                if ptype[0] == "list":
                    if tokens is not None:
                        n = int(tokens[at])
                        at += 1 + n
                    else:
                        c = order + PLY_TYPES[ptype[1]]
                        n = struct.unpack_from(c, body, pos)[0]
                        pos += struct.calcsize(c) + n * struct.calcsize(order + PLY_TYPES[ptype[2]])
                    continue
                code = PLY_TYPES[ptype[0]]
                if tokens is not None:
                    row[pname] = (float(tokens[at]), code)
                    at += 1
                else:
                    row[pname] = (struct.unpack_from(order + code, body, pos)[0], code)
                    pos += struct.calcsize(code)
            rows.append(row)
        if name == "vertex":
            vertex = rows

    def group(names):
        if not vertex or names[0] not in vertex[0]:
            return np.zeros((0, 3)), "f"
        return (np.array([[r[n][0] for n in names] for r in vertex], dtype=float),
                vertex[0][names[0]][1])
    return group(("x", "y", "z")), group(("nx", "ny", "nz"))


def compare(what, a, b, want, exact):
    (x, code), (y, _) = a, b
    if x.shape != y.shape:
        return f"{what}: {len(x)} in the input, {len(y)} in the output"
    if exact or code not in ("f", "d"):
        tol = np.zeros(len(x))
    elif code == "f":
        tol = np.spacing(np.maximum(np.linalg.norm(x, axis=1), np.linalg.norm(want, axis=1))
                         .astype(np.float32)).astype(float)
    else:
        tol = 3 * np.spacing(np.maximum(np.linalg.norm(x, axis=1), np.linalg.norm(want, axis=1)))
    err = np.abs(y - want).max(axis=1) if len(x) else np.zeros(0)
    bad = np.nonzero(err > tol)[0]
    if len(bad):
        v = bad[0]
        return f"{what} {v}: expected {want[v].tolist()}, got {y[v].tolist()}"
    return None


if __name__ == "__main__":
    args = sys.argv[1:]
    src, dst = args[0], args[1]
    R, exact = matrix(args[args.index("-r") + 1])
    c = np.array([float(v) for v in args[args.index("-p") + 1].split(",")]) if "-p" in args else np.zeros(3)
    read = read_obj if src.endswith(".obj") else read_ply
    (pa, na), (pb, nb) = (read(open(f, "rb").read()) for f in (src, dst))
    problems = [compare("position", pa, pb, (pa[0] - c) @ R.T + c, exact),
                compare("normal", na, nb, na[0] @ R.T, exact)]
    problems = [p for p in problems if p]
    print(problems[0] if problems else "rotated as expected")
    sys.exit(1 if problems else 0)
