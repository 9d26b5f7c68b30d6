#!/usr/bin/env python3
"""Independent corpus check of quatrot's OBJ and PLY stream edit.

usage: check.py QUATROT_BINARY [--corpus DIR] [-j N] [--timeout S]
                [--refusals FILE] [-v]
       check.py --self-test

Runs QUATROT_BINARY over every OBJ under DIR/obj, every PLY under DIR/ply
and every file under DIR/bad/obj and DIR/bad/ply (DIR defaults to
../shared/corpus next to the repository) and checks the results against
DESIGN.md sections 1, 2, 4 and 7 with its own reader (objply.py) and its own
numpy reference rotation; quatrot's code and output are never a reference.

For each valid file:
  identity   -r x:0                 output byte-identical to the input
  4 x z:90   -r z:90 (four times)   output byte-identical to the input
  general    -r 1,2,3:37            positions R.p, normals R.n, everything
  pivot      ... -p 0.5,-1,2        else unchanged; integer-typed files: exit 3
  quarter    -r x:90                exact: components moved and negated (text:
                                    the tokens themselves); exit 3 where a
                                    negated integer leaves its type's range
  --verify   general and pivot again, where they passed here: exit 0 and
             the one line of --verify on stdout saying passed
Every run: no signal, no sanitizer report, nothing on stdout (but the
--verify line), and no file
left in the output folder but the output itself (none at all on failure).
A file with no vertices whose coordinates are integer-typed, or whose vertex
element has only some of x/y/z or nx/ny/nz, may either be left as it is
(exit 0) or be refused on its header (exit 3); the ok line says which.
Files listed in expected_refusals.txt must be refused (exit 1) by the
identity, general and quarter runs.
For each bad file (identity, general and quarter runs): exit 1, stderr
starting "quatrot: " and naming the file, no output file.

One line per file, then "corpus: N passed, M failed[, K skipped]".  Exit
status 1 if anything failed, 0 otherwise (also when DIR does not exist).
"""

from __future__ import annotations

import argparse
import concurrent.futures
import os
import shutil
import subprocess
import sys
import tempfile
from dataclasses import dataclass, field

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.dont_write_bytecode = True      # keep the source folder clean

import objply  # noqa: E402  (after the path set-up)
from objply import INT_RANGE, Mesh, ReadError, line_of  # noqa: E402

REPO = os.path.dirname(os.path.dirname(HERE))
DEFAULT_CORPUS = os.path.join(REPO, "..", "shared", "corpus")

# --------------------------------------------------------------------------
# Reference rotation (numpy; float64, and the x87 long double where the
# stored values are doubles, so the reference's own rounding stays far
# below the 2-ulp tolerance being checked)

PI = {np.float64: np.float64(np.pi),
      np.longdouble: np.longdouble("3.14159265358979323846264338327950288")}
LONG_OK = np.finfo(np.longdouble).nmant >= 60   # x86: 63 mantissa bits


def quaternion(axis, degrees, dtype):
    """Unit quaternion (w, x, y, z) of a turn by `degrees` about `axis`."""
    u = np.array(axis, dtype=dtype)
    u = u / np.sqrt(np.sum(u * u))
    half = dtype(degrees) * PI[dtype] / dtype(360)
    return np.concatenate(([np.cos(half)], np.sin(half) * u)).astype(dtype)


def matrix_from_quaternion(q):
    """The matrix of p -> q p q^-1 for a unit quaternion q = (w, x, y, z)."""
    w, x, y, z = q
    one, two = q.dtype.type(1), q.dtype.type(2)
    return np.array([
        [one - two * (y * y + z * z), two * (x * y - w * z), two * (x * z + w * y)],
        [two * (x * y + w * z), one - two * (x * x + z * z), two * (y * z - w * x)],
        [two * (x * z - w * y), two * (y * z + w * x), one - two * (x * x + y * y)],
    ], dtype=q.dtype)


def matrix_rodrigues(axis, degrees, dtype):
    """The same rotation by Rodrigues' formula: cI + s[u]x + (1-c)uu^T."""
    u = np.array(axis, dtype=dtype)
    u = u / np.sqrt(np.sum(u * u))
    angle = dtype(degrees) * PI[dtype] / dtype(180)
    c, s = np.cos(angle), np.sin(angle)
    cross = np.array([[0, -u[2], u[1]], [u[2], 0, -u[0]], [-u[1], u[0], 0]],
                     dtype=dtype)
    return c * np.eye(3, dtype=dtype) + s * cross + (1 - c) * np.outer(u, u)


@dataclass
class Rotation:
    """One rotation the checker applies, with its reference matrices."""

    name: str
    args: list[str]
    axis: tuple = (1, 0, 0)
    degrees: float = 0.0
    pivot: tuple = (0.0, 0.0, 0.0)
    m64: np.ndarray = field(init=False)
    mld: np.ndarray = field(init=False)

    def __post_init__(self):
        self.m64 = matrix_from_quaternion(
            quaternion(self.axis, self.degrees, np.float64))
        self.mld = matrix_from_quaternion(
            quaternion(self.axis, self.degrees, np.longdouble))
        # Two independent constructions of R must agree.
        rod = matrix_rodrigues(self.axis, self.degrees, np.float64)
        assert np.max(np.abs(rod - self.m64)) < 1e-15, "R constructions differ"

    def signed_permutation(self):
        """(source index, sign) per output component, for a quarter turn."""
        r = np.rint(self.m64)
        assert np.max(np.abs(r - self.m64)) < 1e-12, "not a signed permutation"
        return [(int(np.argmax(np.abs(row))), int(row[np.argmax(np.abs(row))]))
                for row in r]


IDENTITY = Rotation("identity", ["-r", "x:0"])
FOUR_QUARTERS = Rotation("4 x z:90", ["-r", "z:90"] * 4)
GENERAL = Rotation("general", ["-r", "1,2,3:37"], (1, 2, 3), 37.0)
PIVOT = Rotation("pivot", ["-r", "1,2,3:37", "-p", "0.5,-1,2"],
                 (1, 2, 3), 37.0, (0.5, -1.0, 2.0))
QUARTER = Rotation("quarter", ["-r", "x:90"], (1, 0, 0), 90.0)


# --------------------------------------------------------------------------
# Comparisons.  Each returns a list of problems (empty = correct); the
# first ones are what a FAIL line reports.

def _snip(data: bytes, at: int) -> str:
    return repr(data[max(0, at - 12):at + 20])


def first_difference(a: bytes, b: bytes) -> int:
    """Index of the first differing byte (or the shorter length)."""
    n = min(len(a), len(b))
    x = np.frombuffer(a, np.uint8, n)
    y = np.frombuffer(b, np.uint8, n)
    diff = np.flatnonzero(x != y)
    return int(diff[0]) if diff.size else n


def compare_identical(want: bytes, got: bytes) -> list[str]:
    if got == want:
        return []
    i = first_difference(want, got)
    sizes = f" (sizes {len(want)} and {len(got)})" if len(want) != len(got) else ""
    return [f"output differs from input at byte {i}, line "
            f"{line_of(want, i)}{sizes}: input {_snip(want, i)}, output "
            f"{_snip(got, i)}"]


def compare_layout(in_data: bytes, a: Mesh, out_data: bytes,
                   b: Mesh) -> list[str]:
    """Everything outside the coordinate spans must be unchanged.

    Text: the pieces between consecutive coordinates are compared one by
    one (coordinates may change length).  Binary: the spans are at the same
    offsets, so this is "all bytes except the coordinate fields".
    """
    if len(a.vecs) != len(b.vecs):
        return [f"output has {len(b.vecs)} rotated vectors, input "
                f"{len(a.vecs)}"]
    for va, vb in zip(a.vecs, b.vecs):
        types_a = [f.stype for f in va.fields]
        types_b = [f.stype for f in vb.fields]
        # (OBJ types follow the tokens, which rightly change; not compared.)
        if va.kind != vb.kind or (not a.text and types_a != types_b):
            return [f"{va.where}: output holds a {vb.kind} {types_b} where "
                    f"the input has a {va.kind} {types_a}"]
    spans = a.spans()
    for k, (ga, gb) in enumerate(zip(a.gaps(in_data), b.gaps(out_data))):
        if ga != gb:
            j = first_difference(ga, gb)
            at = (spans[k - 1][1] if k else 0) + j
            return [f"non-coordinate bytes differ at input byte {at}, line "
                    f"{line_of(in_data, at)}: input {_snip(ga, j)}, output "
                    f"{_snip(gb, j)}"]
    return []


def _out_values(a: Mesh, b: Mesh) -> np.ndarray:
    """Output values, read with the input's storage types.

    For OBJ the storage type of a statement follows the input tokens (more
    than 9 significant digits = double), so output tokens are read the same
    way; PLY types come from the header, which the layout check compared.
    """
    rows = []
    for va, vb in zip(a.vecs, b.vecs):
        row = []
        for fa, fb in zip(va.fields, vb.fields):
            if not a.text:
                row.append(fb.value)
            elif fa.stype == "float32":
                row.append(objply.parse_float32(fb.token))
            elif fa.stype == "float64":
                row.append(objply.parse_float64(fb.token))
            else:
                row.append(int(fb.token))
        rows.append(row)
    return np.array(rows, dtype=np.float64).reshape(-1, 3)


def _shortest_len(value: float, stype: str) -> int:
    """Digits of the shortest decimal that reads back as value in stype."""
    if stype == "float32":
        text = np.format_float_scientific(np.float32(value), unique=True)
    else:
        text = repr(float(value))
    return objply.shortest_digits(text.encode())


def _describe(f: objply.Field) -> str:
    return f.token.decode("latin-1") if f.token is not None else repr(f.value)


def compare_rotated(a: Mesh, b: Mesh, rot: Rotation) -> list[str]:
    """Output values against the reference R.p (+ pivot term) and R.n.

    Tolerance per component: 1 ulp of float32 at the vector's magnitude for
    float32 storage, 2 ulp of double for double storage (DESIGN.md 4).  The
    magnitude is max(|p|, |R.p'|) and, with a pivot c, also |c| and |p - c|.
    """
    if not a.vecs:
        return []
    problems = []
    p64 = np.array([[f.value for f in v.fields] for v in a.vecs],
                   dtype=np.float64)
    is_pos = np.array([v.kind == "position" for v in a.vecs])[:, None]
    out = _out_values(a, b)

    def reference(m, p, dtype):
        c = np.array(rot.pivot, dtype=dtype) * is_pos   # normals: no pivot
        d = p - c
        r = np.stack([m[i, 0] * d[:, 0] + m[i, 1] * d[:, 1] + m[i, 2] * d[:, 2]
                      for i in range(3)], axis=1)
        return r + c

    ref64 = reference(rot.m64, p64, np.float64)
    pld = p64.astype(np.longdouble)
    refld = reference(rot.mld if LONG_OK else rot.m64.astype(np.longdouble),
                      pld, np.longdouble)
    c64 = np.array(rot.pivot) * is_pos
    scale = np.max(np.stack([np.linalg.norm(p64, axis=1),
                             np.linalg.norm(ref64, axis=1),
                             np.linalg.norm(c64, axis=1),
                             np.linalg.norm(p64 - c64, axis=1)]), axis=0)
    tol32 = np.spacing(scale.astype(np.float32)).astype(np.float64)
    # Long double reference: its own error is < 2^-60 |p|; without it the
    # float64 reference may itself be ~3 ulp off, so allow for that.
    slack = scale * 2.0**-60 if LONG_OK else 3 * np.spacing(scale)
    tol64 = 2 * np.spacing(scale) + slack
    err32 = np.abs(out - ref64)
    err64 = np.abs(out.astype(np.longdouble) - refld)

    for i, (va, vb) in enumerate(zip(a.vecs, b.vecs)):
        for j, (fa, fb) in enumerate(zip(va.fields, vb.fields)):
            name = f"{va.where}: {va.kind} {'xyz'[j]}"
            if fa.stype == "float32":
                err, tol, ref = err32[i, j], tol32[i], ref64[i, j]
                ulp = np.spacing(np.float32(scale[i]))
            else:
                err, tol, ref = err64[i, j], tol64[i], refld[i, j]
                ulp = np.spacing(scale[i])
            if not err <= tol:
                problems.append(
                    f"{name} = {_describe(fb)}, expected {float(ref):.17g} "
                    f"(from {_describe(fa)}; off by {float(err / ulp):.2f} "
                    f"ulp of |p|, {fa.stype})")
            value = out[i, j]
            if value == 0 and (np.signbit(value) if fb.token is None
                               else fb.token.startswith(b"-")):
                problems.append(f"{name}: -0 written ({_describe(fb)})")
            if a.text and fa.stype in ("float32", "float64"):
                want = _shortest_len(value, fa.stype)
                have = objply.shortest_digits(fb.token)
                if have != want:
                    problems.append(
                        f"{name} = {_describe(fb)}: not the shortest "
                        f"{fa.stype} form ({have} digits, {want} suffice)")
    return problems


def negate_token(token: bytes) -> bytes:
    """A number token negated textually.  A zero token keeps its text: it is
    never given a sign, and a "-0" that the input wrote stays as written, so
    that four quarter-turns give the input back byte for byte."""
    if float(token) == 0:
        return token
    if token.startswith(b"-"):
        return token[1:]
    if token.startswith(b"+"):
        return b"-" + token[1:]
    return b"-" + token


def quarter_out_of_range(a: Mesh, rot: Rotation) -> str | None:
    """Why an integer-typed file cannot take this quarter turn, or None."""
    for v in a.vecs:
        for src, sign in rot.signed_permutation():
            f = v.fields[src]
            if sign < 0 and f.stype in INT_RANGE:
                lo, hi = INT_RANGE[f.stype]
                if not lo <= -f.value <= hi:
                    return (f"{v.where}: -({f.value}) does not fit "
                            f"{f.stype}")
    return None


def compare_quarter(a: Mesh, b: Mesh, rot: Rotation) -> list[str]:
    """A signed permutation must move (and negate) the stored values exactly."""
    problems = []
    perm = rot.signed_permutation()
    for va, vb in zip(a.vecs, b.vecs):
        for j, (src, sign) in enumerate(perm):
            fa, fb = va.fields[src], vb.fields[j]
            name = f"{va.where}: {va.kind} {'xyz'[j]}"
            source = f"{'-' if sign < 0 else ''}{'xyz'[src]}"
            if a.text:
                if sign < 0:
                    ok = [negate_token(fa.token)]
                else:
                    ok = [fa.token]
                    if float(fa.token) == 0 and fa.token[:1] in b"+-":
                        ok.append(fa.token.lstrip(b"+-"))  # may lose its sign
                good = fb.token in ok
                want = " or ".join(t.decode("latin-1") for t in ok)
            else:
                # Binary values move as bits: a nonzero one is negated, a
                # zero keeps its sign (as a zero token keeps its text).
                expected = fa.value if fa.value == 0 else sign * fa.value
                good = fb.value == expected and (
                    fb.value != 0 or np.signbit(fb.value) == np.signbit(expected))
                want = repr(expected)
            if not good:
                problems.append(f"{name} = {_describe(fb)}, expected exactly "
                                f"{want} (= {source}, input {'xyz'[src]} = "
                                f"{_describe(fa)})")
    return problems


# --------------------------------------------------------------------------
# Running quatrot

SANITIZER_MARKS = ("AddressSanitizer", "LeakSanitizer", "runtime error:",
                   "UndefinedBehaviorSanitizer", "MemorySanitizer")


@dataclass
class Run:
    rc: int | None              # None: timed out
    stdout: bytes
    stderr: bytes
    output: bytes | None        # the -o file, if it exists
    leftovers: list[str]        # other files in the output folder

    def first_stderr_line(self) -> str:
        lines = self.stderr.decode("utf-8", "replace").splitlines()
        return lines[0] if lines else "(no message)"


def _copied_along(folder: str, name: str, path: str) -> bool:
    """Whether folder/name is a copy of the file or tree of that name
    beside the input (an OBJ's materials and textures, DESIGN.md 1)."""
    here = os.path.join(folder, name)
    there = os.path.join(os.path.dirname(os.path.abspath(path)), name)
    if os.path.isdir(here) and not os.path.islink(here):
        return os.path.isdir(there) and all(
            _copied_along(here, n, os.path.join(there, "x"))
            for n in os.listdir(here))
    if not os.path.isfile(there):
        return False
    with open(here, "rb") as a, open(there, "rb") as b:
        return a.read() == b.read()


class Runner:
    def __init__(self, binary: str, scratch: str, timeout: float,
                 fewer: bool = False):
        self.binary, self.scratch, self.timeout = binary, scratch, timeout
        # Fewer runs a file, for a binary behind a slow wrapper
        # (valgrind): the identity, the general rotation once with
        # --verify, the quarter-turn.
        self.fewer = fewer

    def run(self, rot: Rotation, path: str, ext: str,
            fmt: str | None = None, extra: tuple = ()) -> Run:
        folder = tempfile.mkdtemp(dir=self.scratch)
        out = os.path.join(folder, "out" + ext)
        cmd = [self.binary, *rot.args, *extra, "-o", out]
        if fmt:
            cmd += ["-f", fmt]
        cmd.append(path)
        try:
            p = subprocess.run(cmd, capture_output=True, timeout=self.timeout,
                               stdin=subprocess.DEVNULL)
            rc, so, se = p.returncode, p.stdout, p.stderr
        except subprocess.TimeoutExpired as e:
            rc, so, se = None, e.stdout or b"", e.stderr or b""
        output = None
        if os.path.exists(out):
            with open(out, "rb") as fh:
                output = fh.read()
        leftovers = sorted(n for n in os.listdir(folder) if n != "out" + ext
                           and not _copied_along(folder, n, path))
        shutil.rmtree(folder, ignore_errors=True)
        return Run(rc, so, se, output, leftovers)


def _process_problems(r: Run) -> list[str]:
    """Problems any run can have, whatever it was expected to do."""
    if r.rc is None:
        return ["timed out"]
    problems = []
    if r.rc < 0:
        problems.append(f"killed by signal {-r.rc}")
    text = r.stderr.decode("utf-8", "replace")
    for mark in SANITIZER_MARKS:
        if mark in text:
            line = next(ln for ln in text.splitlines() if mark in ln)
            problems.append(f"sanitizer report: {line.strip()}")
            break
    if r.stdout:
        problems.append(f"wrote {len(r.stdout)} bytes to stdout despite -o")
    return problems


def expect_success(r: Run) -> list[str]:
    problems = _process_problems(r)
    if r.rc not in (0, None):
        problems.insert(0, f"exit {r.rc}: {r.first_stderr_line()}")
    elif r.rc == 0 and r.output is None:
        problems.append("exit 0 but no output file")
    if r.leftovers:
        problems.append(f"left files next to the output: {r.leftovers}")
    return problems


def expect_verified(r: Run) -> list[str]:
    """--verify: exit 0 and its one line on stdout saying passed (the
    line is the product's own judgement; the values were checked above by
    this checker's reference)."""
    problems = [p for p in _process_problems(r) if not p.startswith("wrote ")]
    if problems:
        return problems
    if r.rc != 0:
        return [f"--verify: exit {r.rc}: {r.first_stderr_line()}"]
    lines = r.stdout.decode("utf-8", "replace").splitlines()
    if len(lines) != 1 or not lines[0].startswith("verify ") or \
            not lines[0].endswith("; every other byte as in the input; passed"):
        return [f"--verify printed {lines!r}"]
    return []


def expect_refusal(r: Run, path: str, status: int) -> list[str]:
    problems = _process_problems(r)
    if r.rc is None:
        return problems
    if r.rc != status:
        what = "" if r.rc == 0 else f": {r.first_stderr_line()}"
        problems.append(f"exit {r.rc}, expected {status}{what}")
    first = r.first_stderr_line()
    if not r.stderr.startswith(b"quatrot: "):
        problems.append(f"stderr does not start with 'quatrot: ' ({first!r})")
    elif path.encode() not in r.stderr:
        problems.append(f"message does not name {path} ({first!r})")
    if r.output is not None or r.leftovers:
        made = (["out"] if r.output is not None else []) + r.leftovers
        problems.append(f"created output file(s) on failure: {made}")
    return problems


# --------------------------------------------------------------------------
# Per-file checks


@dataclass
class Result:
    status: str     # ok, refused, fail, skip
    line: str
    details: list[str] = field(default_factory=list)   # shown with -v


def _join(failures: list[tuple[str, list[str]]]) -> str:
    parts = []
    for name, problems in failures:
        more = f" [+{len(problems) - 1} more]" if len(problems) > 1 else ""
        parts.append(f"{name}: {problems[0]}{more}")
    return "; ".join(parts)


def _details(failures: list[tuple[str, list[str]]], most: int = 20) -> list[str]:
    out = []
    for name, problems in failures:
        out += [f"{name}: {p}" for p in problems[:most]]
        if len(problems) > most:
            out.append(f"{name}: ... {len(problems) - most} more")
    return out


def check_valid(runner: Runner, corpus: str, rel: str,
                refusals: dict[str, str]) -> Result:
    path = os.path.join(corpus, rel)
    ext = os.path.splitext(rel)[1]
    try:
        with open(path, "rb") as fh:
            data = fh.read()
    except OSError as e:
        return Result("skip", f"skip {rel}: cannot read ({e.strerror})")
    try:
        mesh, read_error = objply.read(rel, data), None
    except ReadError as e:
        mesh, read_error = None, str(e)

    reason = refusals.get(rel)
    if reason is not None:
        failures = []
        for rot in (GENERAL,) if runner.fewer else (IDENTITY, GENERAL,
                                                     QUARTER):
            problems = expect_refusal(runner.run(rot, path, ext), path, 1)
            if problems:
                failures.append((rot.name, problems))
        if failures:
            return Result("fail", f"FAIL {rel}: expected refusal ({reason}), "
                          f"but {_join(failures)}", _details(failures))
        note = "" if read_error else " [note: the checker's reader accepts it]"
        return Result("refused", f"refused as expected: {rel} ({reason}){note}")

    if read_error is not None:
        r = runner.run(GENERAL, path, ext)
        return Result("fail", f"FAIL {rel}: the checker's reader refuses it "
                      f"({read_error}) and it is not an expected refusal; "
                      f"quatrot -r 1,2,3:37 exits {r.rc}")

    failures: list[tuple[str, list[str]]] = []
    accepted: list[str] = []        # which of two acceptable outcomes it was

    def note(name, problems):
        if problems:
            failures.append((name, problems))

    # (a), (b): identity rotations leave the file byte for byte.
    for rot in (IDENTITY,) if runner.fewer else (IDENTITY, FOUR_QUARTERS):
        r = runner.run(rot, path, ext)
        problems = expect_success(r)
        if not problems and r.output is not None:
            problems = compare_identical(data, r.output)
        note(rot.name, problems)

    # A vertex group with only some of x/y/z (or nx/ny/nz) cannot be rotated
    # when there are vertices; with none, leaving the file as it is (exit 0)
    # and refusing on the header (exit 3) are both acceptable.
    if mesh.partial:
        for rot in (GENERAL, QUARTER):
            r = runner.run(rot, path, ext)
            accepted.append(f"{rot.name} exit {r.rc}")
            if mesh.vertex_count == 0 and r.rc == 0:
                problems = expect_success(r) or compare_identical(
                    data, r.output)
            elif mesh.vertex_count == 0:
                problems = expect_refusal(r, path, 3)
            else:
                problems = expect_refusal(r, path, r.rc if r.rc in (1, 3)
                                          else 3)
            note(rot.name + " (partial " + "; ".join(mesh.partial) + ")",
                 problems)
        return _result(rel, failures, mesh, accepted)

    # (c) general rotation, without and with a pivot.  Integer-typed
    # coordinates cannot take it: exit 3.  With no vertices nothing would be
    # rounded, so leaving the file as it is (exit 0) is accepted too.
    for rot in (GENERAL,) if runner.fewer else (GENERAL, PIVOT):
        extra = ("--verify",) if runner.fewer and \
            not mesh.is_integer_typed() else ()
        r = runner.run(rot, path, ext, extra=extra)
        if mesh.is_integer_typed() and mesh.vertex_count == 0:
            accepted.append(f"{rot.name} exit {r.rc}")
        if mesh.is_integer_typed() and mesh.vertex_count == 0 and r.rc == 0:
            note(rot.name + " (integer-typed, no vertices)",
                 expect_success(r) or compare_identical(data, r.output))
            continue
        if mesh.is_integer_typed():
            note(rot.name + " (integer-typed)", expect_refusal(r, path, 3))
            continue
        problems = expect_verified(r) if extra else expect_success(r)
        if not problems and r.output is not None:
            problems = _compare_output(data, mesh, r.output, ext,
                                       lambda a, b: compare_rotated(a, b, rot))
        note(rot.name, problems)
        # (e) what passed here passes --verify too.
        if not problems and not runner.fewer:
            note(rot.name + " --verify", expect_verified(
                runner.run(rot, path, ext, extra=("--verify",))))

    # (d) quarter turn: exact.
    r = runner.run(QUARTER, path, ext)
    why = quarter_out_of_range(mesh, QUARTER)
    if why:
        note(f"quarter ({why})", expect_refusal(r, path, 3))
    else:
        problems = expect_success(r)
        if not problems and r.output is not None:
            problems = _compare_output(data, mesh, r.output, ext,
                                       lambda a, b: compare_quarter(a, b,
                                                                    QUARTER))
        note(QUARTER.name, problems)
    return _result(rel, failures, mesh, accepted)


def _compare_output(data, mesh, output, ext, values) -> list[str]:
    """Layout first (the most telling problem), then the rotated values."""
    if mesh.text:
        try:
            out_mesh = objply.read("out" + ext, output)
        except ReadError as e:
            return [f"output unreadable: {e}"]
        return compare_layout(data, mesh, output, out_mesh) or values(
            mesh, out_mesh)
    # Binary: the fields must be where the input has them; compare with the
    # input's layout, so a damaged output header is reported as such.
    if len(output) != len(data):
        return compare_identical(data, output)
    out_mesh = objply.reread_binary(mesh, output)
    problems = compare_layout(data, mesh, output, out_mesh) or values(
        mesh, out_mesh)
    if not problems:
        try:
            objply.read("out" + ext, output)
        except ReadError as e:
            problems.append(f"output unreadable: {e}")
    return problems


def _result(rel, failures, mesh, accepted) -> Result:
    if failures:
        return Result("fail", f"FAIL {rel}: {_join(failures)}",
                      _details(failures))
    kinds = {}
    for v in mesh.vecs:
        key = f"{v.kind}s {v.fields[0].stype}"
        kinds[key] = kinds.get(key, 0) + 1
    what = ", ".join(f"{n} {k}" for k, n in kinds.items())
    if not what:
        types = sorted({t for _, ts in mesh.group_types for t in ts})
        what = "no vertices" + (f"; {'/'.join(types)} coordinates"
                                if types else "")
    if mesh.partial:
        what += "; partial " + "; ".join(mesh.partial)
    if accepted:
        what += "; " + ", ".join(accepted)
    return Result("ok", f"ok   {rel} ({mesh.fmt}: {what})")


def check_bad(runner: Runner, corpus: str, rel: str) -> Result:
    path = os.path.join(corpus, rel)
    kind = "obj" if rel.startswith("bad/obj/") else "ply"
    ext = os.path.splitext(rel)[1].lower()
    fmt = None if ext == "." + kind else kind
    failures = []
    for rot in (IDENTITY, GENERAL, QUARTER):
        problems = expect_refusal(runner.run(rot, path, "." + kind, fmt),
                                  path, 1)
        if problems:
            failures.append((rot.name, problems))
    if failures:
        return Result("fail", f"FAIL {rel}: must be refused, but "
                      f"{_join(failures)}", _details(failures))
    return Result("ok", f"ok   {rel} (refused)")


# --------------------------------------------------------------------------


def load_refusals(path: str) -> dict[str, str]:
    """Lines "relative/path: reason"; '#' starts a comment line."""
    refusals = {}
    with open(path, encoding="utf-8") as fh:
        for line in fh:
            line = line.strip()
            if not line or line.startswith("#"):
                continue
            rel, _, reason = line.partition(": ")
            refusals[rel.strip()] = reason.strip() or "no reason given"
    return refusals


def corpus_files(corpus: str):
    """(relative path, is_bad) for every file the check covers, sorted."""
    found = []
    for sub, exts, bad in (("obj", (".obj",), False), ("ply", (".ply",), False),
                           ("bad/obj", None, True), ("bad/ply", None, True)):
        top = os.path.join(corpus, sub)
        for folder, dirs, files in os.walk(top):
            dirs.sort()
            for name in sorted(files):
                if exts and not name.lower().endswith(exts):
                    continue
                full = os.path.join(folder, name)
                found.append((os.path.relpath(full, corpus), bad))
    return found


def self_test() -> int:
    import unittest
    suite = unittest.defaultTestLoader.discover(HERE, pattern="test_objply.py")
    ok = unittest.TextTestRunner(verbosity=1).run(suite).wasSuccessful()
    return 0 if ok else 1


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("binary", nargs="?", help="the quatrot binary to check")
    ap.add_argument("--corpus", help="corpus folder (default ../shared/corpus)")
    ap.add_argument("--refusals", default=os.path.join(
        HERE, "expected_refusals.txt"), help="expected refusals list")
    ap.add_argument("-j", "--jobs", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--timeout", type=float, default=60.0,
                    help="seconds per quatrot run (default 60)")
    ap.add_argument("-v", "--verbose", action="store_true",
                    help="list every problem found under each FAIL line")
    ap.add_argument("--fewer-runs", action="store_true",
                    help="three runs a file (identity; general with "
                    "--verify; quarter-turn), for a slow wrapper")
    ap.add_argument("--self-test", action="store_true",
                    help="run the checker's own tests and exit")
    args = ap.parse_args(argv)
    if args.self_test:
        return self_test()
    if not args.binary:
        ap.error("QUATROT_BINARY is required")

    shown = args.corpus or "../shared/corpus"
    corpus = args.corpus or os.path.relpath(DEFAULT_CORPUS)
    if not os.path.isdir(corpus):
        print(f"corpus: {shown} not found, skipping corpus checks")
        return 0
    binary = os.path.abspath(args.binary)
    if not os.access(binary, os.X_OK):
        print(f"check.py: {args.binary}: not an executable", file=sys.stderr)
        return 2
    refusals = load_refusals(args.refusals) if os.path.exists(
        args.refusals) else {}

    counts = {"ok": 0, "refused": 0, "fail": 0, "skip": 0}
    with tempfile.TemporaryDirectory(prefix="quatrot-corpus-") as scratch:
        runner = Runner(binary, scratch, args.timeout, args.fewer_runs)

        def one(item):
            rel, bad = item
            try:
                if bad:
                    return check_bad(runner, corpus, rel)
                return check_valid(runner, corpus, rel, refusals)
            except Exception as e:  # a checker bug must not hide other files
                return Result("fail", f"FAIL {rel}: checker error "
                              f"{type(e).__name__}: {e}")

        with concurrent.futures.ThreadPoolExecutor(max(1, args.jobs)) as pool:
            for res in pool.map(one, corpus_files(corpus)):
                counts[res.status] += 1
                print(res.line, flush=True)
                if args.verbose:
                    for detail in res.details:
                        print("    " + detail)

    summary = (f"corpus: {counts['ok'] + counts['refused']} passed, "
               f"{counts['fail']} failed")
    if counts["skip"]:
        summary += f", {counts['skip']} skipped"
    print(summary)
    return 1 if counts["fail"] else 0


if __name__ == "__main__":
    sys.exit(main())
