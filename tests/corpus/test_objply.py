"""Tests of the corpus checker itself: its readers, its reference and its
comparisons must accept correct output and must report damaged output.

Run with `python3 tests/corpus/check.py --self-test` or
`python3 -m unittest discover -s tests/corpus -p test_objply.py`.
Needs no quatrot binary: a correct result is produced here by a small
reference writer, then damaged one byte at a time.
"""

from __future__ import annotations

import contextlib
import io
import os
import stat
import struct
import sys
import tempfile
import textwrap
import unittest

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.dont_write_bytecode = True

import check  # noqa: E402
import objply  # noqa: E402
from objply import ReadError  # noqa: E402

# --------------------------------------------------------------------------
# A reference writer: what a correct quatrot writes for one of the checker's
# rotations.  Used to prove the comparisons accept correct output.


def _shortest(value: float, stype: str) -> bytes:
    if value == 0:
        return b"0"
    if stype == "float32":
        return np.format_float_positional(np.float32(value), unique=True,
                                          trim="-").encode()
    return repr(float(value)).encode()


def write_reference(data: bytes, mesh: objply.Mesh, rot: check.Rotation) -> bytes:
    """data with every coordinate replaced by its correctly rotated value."""
    replace = []                                     # (start, end, bytes)
    order = "<" if mesh.fmt == "binary_little_endian" else ">"
    codes = {"float32": "f", "float64": "d", "int8": "b", "uint8": "B",
             "int16": "h", "uint16": "H", "int32": "i", "uint32": "I"}
    quarter = np.allclose(np.rint(rot.m64), rot.m64, atol=1e-12)
    for v in mesh.vecs:
        if quarter:
            perm = rot.signed_permutation()
            for (src, sign), f in zip(perm, v.fields):
                s = v.fields[src]
                if mesh.text:
                    tok = s.token if sign > 0 else check.negate_token(s.token)
                    replace.append((f.start, f.end, tok))
                else:
                    # A zero keeps its sign bit; other values are negated.
                    value = s.value if s.value == 0 else sign * s.value
                    replace.append((f.start, f.end, struct.pack(
                        order + codes[f.stype], value)))
            continue
        wide = v.fields[0].stype == "float64"
        m = rot.mld if wide else rot.m64
        dtype = np.longdouble if wide else np.float64
        p = np.array([f.value for f in v.fields], dtype=dtype)
        c = np.array(rot.pivot if v.kind == "position" else (0, 0, 0), dtype)
        out = m @ (p - c) + c
        for f, value in zip(v.fields, out):
            value = (float(np.float32(value)) if f.stype == "float32"
                     else float(value)) + 0.0        # -0 -> 0
            if mesh.text:
                replace.append((f.start, f.end, _shortest(value, f.stype)))
            else:
                replace.append((f.start, f.end,
                                struct.pack(order + codes[f.stype], value)))
    out = bytearray(data)
    for start, end, new in sorted(replace, reverse=True):
        out[start:end] = new
    return bytes(out)


def compare_all(data: bytes, rot: check.Rotation, output: bytes,
                name: str = "x.obj") -> list[str]:
    """The checker's comparison of one output (as check_valid does it)."""
    mesh = objply.read(name, data)
    ext = os.path.splitext(name)[1]
    if rot in (check.IDENTITY, check.FOUR_QUARTERS):
        return check.compare_identical(data, output)
    if rot is check.QUARTER:
        return check._compare_output(data, mesh, output, ext,
                                     lambda a, b: check.compare_quarter(a, b, rot))
    return check._compare_output(data, mesh, output, ext,
                                 lambda a, b: check.compare_rotated(a, b, rot))


# --------------------------------------------------------------------------
# Sample files

OBJ = (b"# sample\r\nmtllib a.mtl\r\n"
       b"v 1.5 -2.25 3.000000 1.0 0.5 0.5 0.5\r\n"
       b"v\t0.1\t0.2 \\\r\n 0.3\r\n"                 # tabs, continuation
       b"vt 0.5 0.5\r\n"
       b"vn 0 0 -1\r\n"
       b"vn -0.000000 1.000000 -0.000000\r\n"
       b"v 0.1234567890123 2 3\r\n"                  # > 9 digits: double
       b"f 1/1/1 2/1/1 3/1/2\r\n"
       b"v 4 5 6")                                   # no final newline

TYPES = ["char", "uchar", "short", "ushort", "int", "uint", "float", "double",
         "int8", "uint8", "int16", "uint16", "int32", "uint32", "float32",
         "float64"]


def make_ply(fmt: str, eol: bytes = b"\n", xyz: str = "float",
             nxyz: str = "double", body_first: bytes = b"") -> bytes:
    """A PLY with every scalar type as extra vertex properties and lists."""
    header = [b"ply", b"format " + fmt.encode() + b" 1.0", b"",
              b"  comment blank line above, leading blanks here  ",
              b"element vertex 2"]
    header += [b"property " + xyz.encode() + b" " + n for n in (b"x", b"y", b"z")]
    header += [f"property {t} extra_{t}".encode() for t in TYPES]
    header += [b"property list uchar int ring"]
    header += [b"property " + nxyz.encode() + b" " + n for n in
               (b"nx", b"ny", b"nz")]
    header += [b"element face 1", b"property list uint8 uint32 vertex_indices",
               b"property float quality", b"end_header"]
    head = eol.join(header) + eol
    values = {"char": -5, "uchar": 200, "short": -300, "ushort": 60000,
              "int": -70000, "uint": 4000000000, "float": 0.25,
              "double": -1.0e-300}
    alias = dict(zip(TYPES[8:], TYPES[:8]))
    vertices = [((1.5, -2.0, 0.75), (0.0, -1.0, 0.0)),
                ((-0.0, 3.0, -4.5), (0.6, 0.0, -0.8))]
    if objply.PLY_TYPES[xyz] in objply.INT_RANGE:
        vertices = [((1, 2, 0), n) for _, n in vertices[:1]] + \
                   [((0, 3, 4), n) for _, n in vertices[1:]]
    if fmt == "ascii":
        rows = []
        for (p, n) in vertices:
            row = [repr(c) for c in p]
            row += [repr(values[alias.get(t, t)]) for t in TYPES]
            row += ["3", "7", "8", "9"] + [repr(c) for c in n]
            rows.append(" ".join(row))
        rows.append("3 0 1 1 0.5")
        return head + ("\n".join(rows) + "\n").encode()
    order = "<" if fmt == "binary_little_endian" else ">"
    code = {"char": "b", "uchar": "B", "short": "h", "ushort": "H", "int": "i",
            "uint": "I", "float": "f", "double": "d"}
    code.update({a: code[t] for a, t in alias.items()})
    body = bytearray(body_first)
    for (p, n) in vertices:
        body += struct.pack(order + code[xyz] * 3, *p)
        for t in TYPES:
            body += struct.pack(order + code[t], values[alias.get(t, t)])
        body += struct.pack(order + "B3i", 3, 7, 8, 9)
        body += struct.pack(order + code[nxyz] * 3, *n)
    body += struct.pack(order + "B3If", 3, 0, 1, 1, 0.5)
    return head + bytes(body)


# --------------------------------------------------------------------------


class TestNumbers(unittest.TestCase):
    def test_decimal_grammar(self):
        for good in (b"1", b"-1.", b"+.5", b"1e5", b"2.E-1", b"0.000"):
            self.assertTrue(objply.is_decimal(good), good)
        for bad in (b"3.1+e2", b"inf", b"nan", b"0x1p3", b"1_0", b"", b".",
                    b"1e", b"--1", b"1.0f"):
            self.assertFalse(objply.is_decimal(bad), bad)

    def test_digits(self):
        self.assertEqual(objply.significant_digits(b"0.001250"), 4)
        self.assertEqual(objply.significant_digits(b"-1.000000"), 7)
        self.assertEqual(objply.significant_digits(b"0.123456789"), 9)
        self.assertEqual(objply.significant_digits(b"0.1234567890"), 10)
        self.assertEqual(objply.shortest_digits(b"1e+20"), 1)
        self.assertEqual(objply.shortest_digits(b"100000000000000000000"), 1)
        self.assertEqual(objply.shortest_digits(b"-0.0012500"), 3)

    def test_float32_double_rounding(self):
        # Just above the midpoint between 1 and the next float32: the double
        # nearest is the midpoint itself, which would round (ties to even)
        # down to 1; the exact value rounds up.
        token = b"1.000000059604644775390625000000000001"
        self.assertEqual(objply.parse_float32(token), 1 + 2.0**-23)
        self.assertEqual(objply.parse_float32(b"1.000000059604644775390625"),
                         1.0)                          # exact tie: even
        with self.assertRaises(ValueError):
            objply.parse_float32(b"1e39")              # beyond float range


class TestObjReader(unittest.TestCase):
    def test_spans_values_types(self):
        mesh = objply.read_obj(OBJ)
        self.assertEqual([v.kind for v in mesh.vecs],
                         ["position", "position", "normal", "normal",
                          "position", "position"])
        for v in mesh.vecs:
            for f in v.fields:
                self.assertEqual(OBJ[f.start:f.end], f.token)
        self.assertEqual([f.token for f in mesh.vecs[1].fields],
                         [b"0.1", b"0.2", b"0.3"])
        self.assertEqual(mesh.vecs[1].fields[0].value, float(np.float32(0.1)))
        self.assertEqual(mesh.vecs[4].fields[0].stype, "float64")
        self.assertEqual(mesh.vecs[4].fields[0].value, 0.1234567890123)
        self.assertEqual(mesh.vecs[0].fields[2].stype, "float32")
        self.assertEqual(mesh.vecs[5].where, "line 11")
        gaps = mesh.gaps(OBJ)
        self.assertEqual(len(gaps), 3 * len(mesh.vecs) + 1)
        self.assertIn(b" 1.0 0.5 0.5 0.5\r\nv\t", gaps[3])

    def test_line_ends(self):
        for eol in (b"\n", b"\r\n", b"\r"):
            mesh = objply.read_obj(b"v 1 2 3" + eol + b"vn 0 1 0" + eol)
            self.assertEqual(len(mesh.vecs), 2, eol)
        mesh = objply.read_obj(b"v 1 2\\\n3\n")        # continuation splits
        self.assertEqual([f.token for f in mesh.vecs[0].fields],
                         [b"1", b"2", b"3"])
        self.assertEqual(objply.read_obj(b"# v 1 2 3\nvt 1 2 3\n").vecs, [])

    def test_refusals(self):
        for bad, what in ((b"v 1 2\n", "three numbers"),
                          (b"v 1 2 3.1+e2\n", "not a number"),
                          (b"vn 1 nan 0\n", "not a number"),
                          (b"v 1 1e999 0\n", "out of double range")):
            with self.assertRaises(ReadError) as cm:
                objply.read_obj(bad)
            self.assertIn(what, str(cm.exception))


class TestPlyReader(unittest.TestCase):
    def check_sample(self, data, fmt):
        mesh = objply.read_ply(data)
        self.assertEqual(mesh.fmt, fmt)
        self.assertEqual(len(mesh.vecs), 4)
        p0, n0, p1, n1 = mesh.vecs
        self.assertEqual([f.value for f in p0.fields], [1.5, -2.0, 0.75])
        self.assertEqual([f.value for f in n1.fields], [0.6, 0.0, -0.8])
        self.assertEqual(p1.fields[0].stype, "float32")
        self.assertEqual(n0.fields[0].stype, "float64")
        if fmt == "ascii":
            for v in mesh.vecs:
                for f in v.fields:
                    self.assertEqual(data[f.start:f.end], f.token)
        else:
            order = "<" if fmt == "binary_little_endian" else ">"
            for v in mesh.vecs:
                for f in v.fields:
                    code = "f" if f.stype == "float32" else "d"
                    self.assertEqual(struct.unpack(order + code,
                                                   data[f.start:f.end])[0],
                                     f.value)
        return mesh

    def test_formats_types_line_ends(self):
        for fmt in ("ascii", "binary_little_endian", "binary_big_endian"):
            for eol in (b"\n", b"\r\n", b"\r"):
                with self.subTest(fmt=fmt, eol=eol):
                    self.check_sample(make_ply(fmt, eol), fmt)

    def test_body_starting_with_newline_byte(self):
        # A lone-CR header whose binary body starts with 0x0A: that byte is
        # the first byte of x, not the LF of a CRLF.  An LF header ending in
        # "end_header\r\n": the CR LF pair ends the header.
        x_bytes = b"\x0a\x00\xc0\x3f"                # a float near 1.5
        x = struct.unpack("<f", x_bytes)[0]
        data = make_ply("binary_little_endian", b"\r", nxyz="float")
        body = data.index(b"end_header\r") + len(b"end_header\r")
        data = data[:body] + x_bytes + data[body + 4:]
        mesh = objply.read_ply(data)
        self.assertEqual(mesh.vecs[0].fields[0].start, body)
        self.assertEqual(mesh.vecs[0].fields[0].value, x)
        crlf_end = make_ply("binary_little_endian").replace(
            b"end_header\n", b"end_header\r\n")
        mesh = self.check_sample(crlf_end, "binary_little_endian")
        self.assertEqual(mesh.vecs[0].fields[0].start,
                         crlf_end.index(b"end_header\r\n") + 12)

    def test_integer_coordinates(self):
        mesh = objply.read_ply(make_ply("binary_big_endian", xyz="short"))
        self.assertTrue(mesh.is_integer_typed())
        self.assertEqual(mesh.vecs[2].fields[2].value, 4)
        self.assertEqual(mesh.vecs[2].fields[2].stype, "int16")

    def test_refusals(self):
        good = make_ply("binary_little_endian")
        cases = {
            "bytes after": good + b"\0",
            "short of the declared": good[:-3],
            "duplicate property": good.replace(b"extra_int8", b"extra_char"),
            "bad property": good.replace(b"property float x", b"property flt x"),
            "`element` before `format`": good.replace(
                b"format binary_little_endian 1.0\n", b"").replace(
                b"end_header", b"format binary_little_endian 1.0\nend_header"),
            "not a PLY": b"PLY\n" + good[4:],
            "is not an integer": make_ply("ascii").replace(b" 200 ", b" 2.5 "),
            "does not fit": make_ply("ascii").replace(b" 200 ", b" 256 "),
            "tokens after": make_ply("ascii") + b"1\n",
            "non-finite": make_ply("binary_little_endian", xyz="float").replace(
                struct.pack("<f", 1.5), struct.pack("<f", float("inf")), 1),
        }
        for what, data in cases.items():
            with self.subTest(what):
                with self.assertRaises(ReadError) as cm:
                    objply.read_ply(data)
                self.assertIn(what, str(cm.exception))

    def test_unknown_header_keyword(self):
        # Kept with a warning, as quatrot does; the needed lines stay strict.
        good = make_ply("binary_little_endian")
        head = objply.read_ply_header(good.replace(b"comment", b"remark"))
        self.assertEqual(len(head.warnings), 1)
        self.assertIn("unknown keyword 'remark'", head.warnings[0])

    def test_partial_group(self):
        data = b"ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\n" \
               b"property float z\nend_header\n"
        mesh = objply.read_ply(data)
        self.assertEqual(mesh.vecs, [])
        self.assertEqual(len(mesh.partial), 1)


class TestReference(unittest.TestCase):
    def test_matrices(self):
        # z:90 takes x to y (right-hand rule); the general rotation is
        # orthonormal with det +1 in both precisions.
        z90 = check.Rotation("z", [], (0, 0, 1), 90.0)
        self.assertTrue(np.allclose(z90.m64 @ [1, 0, 0], [0, 1, 0]))
        for m in (check.GENERAL.m64, check.GENERAL.mld):
            self.assertLess(float(np.max(np.abs(m @ m.T - np.eye(3)))), 1e-15)
            self.assertAlmostEqual(float(np.linalg.det(m.astype(float))), 1)
        self.assertEqual(check.QUARTER.signed_permutation(),
                         [(0, 1), (2, -1), (1, 1)])
        self.assertLess(float(np.max(np.abs(check.GENERAL.mld.astype(float)
                                            - check.GENERAL.m64))), 1e-16)

    def test_negate_token(self):
        self.assertEqual(check.negate_token(b"1.5"), b"-1.5")
        self.assertEqual(check.negate_token(b"-1.5"), b"1.5")
        self.assertEqual(check.negate_token(b"+1.5"), b"-1.5")
        # A zero keeps its text, so four quarter-turns restore it.
        self.assertEqual(check.negate_token(b"-0.000"), b"-0.000")
        self.assertEqual(check.negate_token(b"0"), b"0")


class TestComparisons(unittest.TestCase):
    """Correct output passes; one damaged byte is reported."""

    SAMPLES = {"x.obj": OBJ,
               "a.ply": make_ply("ascii"),
               "le.ply": make_ply("binary_little_endian"),
               "be.ply": make_ply("binary_big_endian", b"\r\n")}

    def test_reference_output_passes(self):
        for name, data in self.SAMPLES.items():
            mesh = objply.read(name, data)
            for rot in (check.GENERAL, check.PIVOT, check.QUARTER):
                with self.subTest(name=name, rot=rot.name):
                    out = write_reference(data, mesh, rot)
                    self.assertNotEqual(out, data)
                    self.assertEqual(compare_all(data, rot, out, name), [])
            self.assertEqual(compare_all(data, check.IDENTITY, data, name), [])

    def test_damaged_coordinate_is_reported(self):
        for name, data in self.SAMPLES.items():
            mesh = objply.read(name, data)
            for rot in (check.GENERAL, check.PIVOT, check.QUARTER):
                out = bytearray(write_reference(data, mesh, rot))
                out_mesh = objply.read(name, bytes(out))
                f = out_mesh.vecs[1].fields[0]
                if out_mesh.text:      # a different leading digit
                    i = f.start + (out[f.start] in b"+-")
                    out[i] = ord("7") if out[i] != ord("7") else ord("3")
                else:                  # the byte holding the exponent
                    i = f.start if out_mesh.fmt.endswith("big_endian") \
                        else f.end - 1
                    out[i] ^= 0x40
                with self.subTest(name=name, rot=rot.name):
                    problems = compare_all(data, rot, bytes(out), name)
                    self.assertTrue(problems)
                    self.assertIn(out_mesh.vecs[1].where.split(" (")[0],
                                  problems[0])

    def test_damaged_other_byte_is_reported(self):
        for name, data in self.SAMPLES.items():
            mesh = objply.read(name, data)
            for rot in (check.IDENTITY, check.GENERAL, check.QUARTER):
                out = bytearray(write_reference(data, mesh, rot)
                                if rot is not check.IDENTITY else data)
                # The face record: the last index of the first face.
                if name.endswith(".obj"):
                    i = out.index(b"f 1/1/1 2/1/1 3/1/2") + 14
                    out[i] = ord("9")
                elif mesh.text:
                    i = out.rindex(b"3 0 1 1") + 6
                    out[i] = ord("2")
                else:
                    i = len(out) - 5       # last byte of the last index
                    out[i] ^= 0x01
                with self.subTest(name=name, rot=rot.name):
                    problems = compare_all(data, rot, bytes(out), name)
                    self.assertTrue(problems)
                    self.assertRegex(problems[0], "differ")

    def test_format_rules(self):
        data = b"v 0.5 1 -2\nvn 1 0 -0\nf 1 1 1\n"
        mesh = objply.read_obj(data)
        good = write_reference(data, mesh, check.GENERAL)
        self.assertEqual(compare_all(data, check.GENERAL, good), [])
        # Not the shortest form: extra trailing digits.
        tok = objply.read_obj(good).vecs[0].fields[0].token
        longer = good.replace(tok, tok + b"0001", 1)
        self.assertRegex(" ".join(compare_all(data, check.GENERAL, longer)),
                         "shortest|off by")
        # A zero token keeps its text, negated or not: the input's "-0"
        # stays, and an unsigned zero never gains a sign.
        quarter = write_reference(data, mesh, check.QUARTER)
        self.assertIn(b"vn 1 -0 0\n", quarter)
        self.assertEqual(compare_all(data, check.QUARTER, quarter), [])
        minus = quarter.replace(b"vn 1 -0 0", b"vn 1 -0 -0")
        self.assertRegex(compare_all(data, check.QUARTER, minus)[0],
                         r"normal z = -0, expected exactly 0")
        # A sign error in a quarter turn.
        flipped = quarter.replace(b"v 0.5 2 1", b"v 0.5 -2 1")
        self.assertTrue(compare_all(data, check.QUARTER, flipped))
        # -0 in a general rotation's output.
        z = b"v 0 0 0\nf 1 1 1\n"
        self.assertEqual(compare_all(z, check.GENERAL, z), [])
        self.assertRegex(compare_all(z, check.GENERAL,
                                     b"v -0 0 0\nf 1 1 1\n")[0], "-0 written")

    def test_double_tolerance(self):
        # 2 ulp passes, 3 ulp fails, for double storage: the tolerance is
        # 2 ulp of |n| (tighter than DESIGN.md's 3, which the product meets),
        # and this component, of magnitude in [0.5, 1), is itself rounded
        # to a quarter of that ulp at most.
        data = make_ply("binary_little_endian", nxyz="double")
        mesh = objply.read_ply(data)
        out = bytearray(write_reference(data, mesh, check.GENERAL))
        f = mesh.vecs[3].fields[2]                     # a double normal
        value = struct.unpack_from("<d", out, f.start)[0]
        scale = 1.0                                    # |n| = 1
        for ulps, ok in ((2, True), (3, False)):
            damaged = bytearray(out)
            struct.pack_into("<d", damaged, f.start,
                             value + ulps * np.spacing(scale))
            with self.subTest(ulps=ulps):
                problems = compare_all(data, check.GENERAL, bytes(damaged),
                                       "le.ply")
                self.assertEqual(problems == [], ok, problems)


# --------------------------------------------------------------------------
# The whole harness against stand-in binaries.

FAKE = textwrap.dedent("""\
    #!{python}
    # A stand-in for quatrot: mode "cp" copies the input; mode "ref" does what
    # DESIGN.md asks, using the checker's reader and reference writer, and
    # says a --verify passed.
    import sys
    sys.path[:0] = [{here!r}]
    import check, objply, test_objply
    args = sys.argv[1:]
    verify = "--verify" in args
    if verify:
        args.remove("--verify")
    out = args[args.index("-o") + 1]
    path = args[-1]
    data = open(path, "rb").read()
    if {mode!r} == "cp":
        open(out, "wb").write(data)
        sys.exit(0)
    try:
        mesh = objply.read(path, data)
    except objply.ReadError as e:
        sys.exit(print(f"quatrot: {{path}}: {{e}}", file=sys.stderr) or 1)
    rot = {{tuple(r.args): r for r in (check.IDENTITY, check.FOUR_QUARTERS,
            check.GENERAL, check.PIVOT, check.QUARTER)}}[tuple(args[:-3])]
    if rot in (check.IDENTITY, check.FOUR_QUARTERS):
        result = data
    elif rot is check.QUARTER and check.quarter_out_of_range(mesh, rot):
        sys.exit(print(f"quatrot: {{path}}: out of range", file=sys.stderr) or 3)
    elif rot is not check.QUARTER and mesh.is_integer_typed():
        sys.exit(print(f"quatrot: {{path}}: integer", file=sys.stderr) or 3)
    else:
        result = test_objply.write_reference(data, mesh, rot)
    open(out, "wb").write(result)
    if verify:
        print(f"verify {{out}}: ...; every other byte as in the input; passed")
    """)


class TestHarness(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        root = self.tmp.name
        self.corpus = os.path.join(root, "corpus")
        for rel, data in {
            "obj/a/x.obj": OBJ,
            "ply/b/le.ply": make_ply("binary_little_endian"),
            "ply/b/a.ply": make_ply("ascii", b"\r"),
            "ply/b/int.ply": make_ply("binary_big_endian", xyz="ushort"),
            "obj/a/x.mtl": b"newmtl a\n",              # not checked
            "bad/obj/nan.obj": b"v nan 0 0\n",
            "bad/ply/short.ply": make_ply("binary_little_endian")[:-1],
        }.items():
            path = os.path.join(self.corpus, rel)
            os.makedirs(os.path.dirname(path), exist_ok=True)
            with open(path, "wb") as fh:
                fh.write(data)

    def tearDown(self):
        self.tmp.cleanup()

    def fake(self, mode):
        path = os.path.join(self.tmp.name, f"quatrot-{mode}")
        with open(path, "w") as fh:
            fh.write(FAKE.format(python=sys.executable, here=HERE, mode=mode))
        os.chmod(path, stat.S_IRWXU)
        return path

    def run_check(self, *argv):
        buf = io.StringIO()
        with contextlib.redirect_stdout(buf):
            rc = check.main(list(argv))
        return rc, buf.getvalue().splitlines()

    def test_correct_binary_passes(self):
        rc, lines = self.run_check(self.fake("ref"), "--corpus", self.corpus,
                                   "--refusals", os.devnull)
        self.assertEqual(rc, 0, lines)
        self.assertEqual(lines[-1], "corpus: 6 passed, 0 failed")

    def test_copying_binary_fails(self):
        rc, lines = self.run_check(self.fake("cp"), "--corpus", self.corpus,
                                   "--refusals", os.devnull)
        self.assertEqual(rc, 1)
        self.assertEqual(lines[-1], "corpus: 0 passed, 6 failed")
        text = "\n".join(lines)
        self.assertIn("FAIL obj/a/x.obj: general: line 3: position x = 1.5",
                      text)
        self.assertIn("FAIL bad/obj/nan.obj: must be refused, but identity: "
                      "exit 0, expected 1", text)
        self.assertIn("integer-typed): exit 0, expected 3", text)

    def test_expected_refusal(self):
        listing = os.path.join(self.tmp.name, "refusals.txt")
        with open(listing, "w") as fh:
            fh.write("# comment\nobj/a/x.obj: made up for the test\n")
        rc, lines = self.run_check(self.fake("ref"), "--corpus", self.corpus,
                                   "--refusals", listing)
        self.assertEqual(rc, 1)
        self.assertIn("FAIL obj/a/x.obj: expected refusal (made up for the "
                      "test), but identity: exit 0, expected 1", lines[0])

    def test_missing_corpus(self):
        rc, lines = self.run_check("/bin/true", "--corpus",
                                   os.path.join(self.tmp.name, "none"))
        self.assertEqual(rc, 0)
        self.assertEqual(lines, [f"corpus: {self.tmp.name}/none not found, "
                                 f"skipping corpus checks"])


if __name__ == "__main__":
    unittest.main()
