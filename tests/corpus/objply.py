"""Minimal, independent OBJ and PLY readers for the quatrot corpus checker.

Neither reader shares code or output with quatrot.  Each one returns, for a
file's bytes, where every rotated number is stored (its byte span), the value
stored there and its storage type, so that a comparison can check that

  * everything outside those spans is byte-identical between input and
    output, and
  * the values inside the spans are the rotated input values.

What is read (DESIGN.md section 2):

  OBJ   the x y z of every `v` statement (as a point) and the x y z of every
        `vn` statement (as a direction).  Statements are logical lines:
        tokens are separated by spaces and tabs, lines end in LF, CRLF or a
        lone CR, and a backslash immediately before a line end joins the next
        physical line (the backslash and the line end then separate tokens
        like a blank does).  A line whose first token starts with `#` is a
        comment.
  PLY   ascii, binary_little_endian and binary_big_endian; the eight scalar
        types and their aliases; list properties; header lines ending in LF,
        CRLF or a lone CR; blank header lines and leading/trailing blanks;
        header lines of unknown keywords (an exporter's "Created by ..."),
        kept and listed in PlyHeader.warnings, as quatrot keeps them with a
        warning.  `format`, `element`, `property` and `end_header` lines
        stay strict.  From every element named `vertex`: x y z (a point) and nx ny nz or
        normal_x normal_y normal_z (a direction), when all three of a group
        are scalar properties.

Anything these readers cannot make sense of raises ReadError with a message
naming the place; the checker treats that as "this file must be refused".
"""

from __future__ import annotations

import bisect
import re
import struct
from dataclasses import dataclass, field
from fractions import Fraction

import numpy as np


class ReadError(Exception):
    """The input is malformed for the purpose of rotating it."""


# --------------------------------------------------------------------------
# Numbers in text

# A decimal number as OBJ and PLY writers produce it: optional sign, digits
# with an optional point (at least one digit somewhere), optional exponent.
# No inf/nan, no hex floats, no digit separators: those are not numbers here.
_DECIMAL = re.compile(rb"[+-]?(?:[0-9]+(?:\.[0-9]*)?|\.[0-9]+)(?:[eE][+-]?[0-9]+)?")
_INTEGER = re.compile(rb"[+-]?[0-9]+")


def is_decimal(token: bytes) -> bool:
    return _DECIMAL.fullmatch(token) is not None


def significant_digits(token: bytes) -> int:
    """Digits of the mantissa as written, leading zeros dropped.

    "0.001250" -> 4 ("1250"), "-12.5e3" -> 3, "1.000000" -> 7.  Trailing
    zeros count: they are precision the writer chose to keep.
    """
    mantissa = re.split(rb"[eE]", token, maxsplit=1)[0].lstrip(b"+-")
    return len(mantissa.replace(b".", b"").lstrip(b"0"))


def shortest_digits(token: bytes) -> int:
    """Number of digits between the first and last non-zero digit.

    This is the length of the decimal significand, independent of whether
    the number was written in fixed or exponent form ("1e+20" and
    "100000000000000000000" both give 1).  Zero gives 0.
    """
    mantissa = re.split(rb"[eE]", token, maxsplit=1)[0].lstrip(b"+-")
    return len(mantissa.replace(b".", b"").strip(b"0"))


def parse_float64(token: bytes) -> float:
    """The double nearest to a decimal token (Python's float() rounds right)."""
    if not is_decimal(token):
        raise ValueError(f"{token.decode('latin-1')!r} is not a number")
    value = float(token)
    if not np.isfinite(value):
        raise ValueError(f"{token.decode('latin-1')!r} is out of double range")
    return value


def parse_float32(token: bytes) -> float:
    """The float32 nearest to a decimal token, returned as a Python float.

    Rounding to double and then to float32 can differ from rounding once
    (double rounding) only when the double lands exactly on a midpoint
    between two float32 values; that case is settled exactly with Fraction.
    """
    x = parse_float64(token)
    with np.errstate(over="ignore"):
        f = np.float32(x)
    if not np.isfinite(f):
        raise ValueError(f"{token.decode('latin-1')!r} is out of float range")
    if float(f) != x:
        toward = np.float32(np.inf) if x > float(f) else np.float32(-np.inf)
        neighbour = np.nextafter(f, toward)
        midpoint = (float(f) + float(neighbour)) / 2  # exact in double
        if x == midpoint:
            exact = Fraction(token.decode("ascii"))
            d_f = abs(Fraction(float(f)) - exact)
            d_n = abs(Fraction(float(neighbour)) - exact)
            if d_n < d_f or (d_n == d_f and
                             int(neighbour.view(np.uint32)) % 2 == 0):
                f = neighbour
    return float(f)


# --------------------------------------------------------------------------
# Result types


@dataclass(frozen=True)
class Field:
    """One stored coordinate."""

    start: int              # byte offset of the first byte
    end: int                # byte offset one past the last byte
    value: float | int      # the stored value (float32 values are exact)
    stype: str              # numpy-style type: float32, float64, int8, ...
    token: bytes | None     # text formats: the token as written


@dataclass(frozen=True)
class Vec:
    """One rotated vector: a position (point) or a normal (direction)."""

    kind: str                              # "position" or "normal"
    fields: tuple[Field, Field, Field]
    where: str                             # e.g. "line 12", "vertex 3"


@dataclass
class Mesh:
    """What a reader found in one file."""

    fmt: str            # obj, ascii, binary_little_endian, binary_big_endian
    text: bool          # number tokens (True) or fixed binary fields
    vecs: list[Vec] = field(default_factory=list)
    # PLY vertex property groups of which only some members exist, e.g.
    # "normal (ny, nz; no nx)"; such a group cannot be rotated.
    partial: list[str] = field(default_factory=list)
    vertex_count: int = 0   # PLY: records of element "vertex"; OBJ: `v` lines
    # PLY: storage types of each complete vertex group, from the header (so
    # they are known even when there are no vertices).
    group_types: list[tuple[str, list[str]]] = field(default_factory=list)

    def spans(self) -> list[tuple[int, int]]:
        out = [(f.start, f.end) for v in self.vecs for f in v.fields]
        out.sort()
        return out

    def gaps(self, data: bytes) -> list[bytes]:
        """The bytes between consecutive coordinate spans (n spans, n+1 gaps)."""
        pieces, pos = [], 0
        for start, end in self.spans():
            pieces.append(data[pos:start])
            pos = end
        pieces.append(data[pos:])
        return pieces

    def is_integer_typed(self) -> bool:
        """Whether any rotated coordinate is stored as an integer."""
        return (any(t in INT_RANGE for _, types in self.group_types
                    for t in types)
                or any(f.stype in INT_RANGE for v in self.vecs
                       for f in v.fields))


class LineIndex:
    """Maps byte offsets to 1-based line numbers (LF, CRLF, lone CR)."""

    def __init__(self, data: bytes):
        self.ends = [m.end() for m in re.finditer(rb"\r\n|\r|\n", data)]

    def __call__(self, offset: int) -> int:
        return bisect.bisect_right(self.ends, offset) + 1


def line_of(data: bytes, offset: int) -> int:
    """1-based line number of one byte offset."""
    return LineIndex(data[:offset + 1])(offset)


# --------------------------------------------------------------------------
# OBJ

_BLANK = b" \t"
_EOL = b"\r\n"


def _obj_logical_lines(data: bytes):
    """Yield (first physical line number, [(start, end), ...]) per logical line.

    Tokens are runs of bytes other than space, tab, CR and LF.  A backslash
    directly followed by a line end is a continuation: both are skipped.
    """
    n = len(data)
    i, line_no = 0, 1
    while i < n:
        first_line = line_no
        tokens = []
        while i < n:
            c = data[i]
            if c in _BLANK:
                i += 1
            elif c in _EOL:                          # end of the logical line
                i += 2 if data[i:i + 2] == b"\r\n" else 1
                line_no += 1
                break
            elif c == 0x5C and i + 1 < n and data[i + 1] in _EOL:
                i += 3 if data[i + 1:i + 3] == b"\r\n" else 2
                line_no += 1                         # continuation
            else:
                start = i
                while i < n and data[i] not in b" \t\r\n":
                    if data[i] == 0x5C and i + 1 < n and data[i + 1] in _EOL:
                        break                        # continuation ends token
                    i += 1
                tokens.append((start, i))
        yield first_line, tokens


def read_obj(data: bytes) -> Mesh:
    """Read the `v` and `vn` coordinates of an OBJ file.

    Storage type of a statement's three numbers: float32, unless one of the
    three tokens has more than 9 significant digits, then float64 (the rule
    quatrot's text output follows, DESIGN.md section 4).
    """
    mesh = Mesh(fmt="obj", text=True)
    for line_no, tokens in _obj_logical_lines(data):
        if not tokens:
            continue
        keyword = data[tokens[0][0]:tokens[0][1]]
        if keyword not in (b"v", b"vn"):
            continue                     # comments, faces, vt, groups, ...
        kind = "position" if keyword == b"v" else "normal"
        if len(tokens) < 4:
            raise ReadError(f"line {line_no}: `{keyword.decode()}` needs "
                            f"three numbers, has {len(tokens) - 1}")
        spans = tokens[1:4]
        texts = [data[s:e] for s, e in spans]
        for t in texts:
            if not is_decimal(t):
                raise ReadError(f"line {line_no}: {t.decode('latin-1')!r} "
                                f"is not a number")
        wide = any(significant_digits(t) > 9 for t in texts)
        stype = "float64" if wide else "float32"
        parse = parse_float64 if wide else parse_float32
        fields = []
        for (s, e), t in zip(spans, texts):
            try:
                fields.append(Field(s, e, parse(t), stype, t))
            except ValueError as err:
                raise ReadError(f"line {line_no}: {err}") from None
        mesh.vecs.append(Vec(kind, tuple(fields), f"line {line_no}"))
        if kind == "position":
            mesh.vertex_count += 1
    return mesh


# --------------------------------------------------------------------------
# PLY

# Every PLY scalar type name and the numpy-style name it stands for.
PLY_TYPES = {
    "char": "int8", "int8": "int8",
    "uchar": "uint8", "uint8": "uint8",
    "short": "int16", "int16": "int16",
    "ushort": "uint16", "uint16": "uint16",
    "int": "int32", "int32": "int32",
    "uint": "uint32", "uint32": "uint32",
    "float": "float32", "float32": "float32",
    "double": "float64", "float64": "float64",
}
# struct format letter per type (byte order is prefixed separately).
_STRUCT = {"int8": "b", "uint8": "B", "int16": "h", "uint16": "H",
           "int32": "i", "uint32": "I", "float32": "f", "float64": "d"}
INT_RANGE = {"int8": (-2**7, 2**7 - 1), "uint8": (0, 2**8 - 1),
             "int16": (-2**15, 2**15 - 1), "uint16": (0, 2**16 - 1),
             "int32": (-2**31, 2**31 - 1), "uint32": (0, 2**32 - 1)}
SIZE = {t: struct.calcsize(c) for t, c in _STRUCT.items()}

# The vertex property groups that are rotated, and how.
GROUPS = (("position", ("x", "y", "z")),
          ("normal", ("nx", "ny", "nz")),
          ("normal", ("normal_x", "normal_y", "normal_z")))


@dataclass
class Property:
    name: str
    stype: str                  # scalar type, or the item type of a list
    count_type: str | None      # list count type; None for a scalar


@dataclass
class Element:
    name: str
    count: int
    props: list[Property] = field(default_factory=list)


@dataclass
class PlyHeader:
    fmt: str
    elements: list[Element]
    body: int                   # offset of the first body byte
    # Header lines of unknown keywords, kept as they are, as quatrot does
    # (with a warning each): "header line N: unknown keyword 'WORD'".
    warnings: list[str] = field(default_factory=list)


def _header_lines(data: bytes):
    """Yield (line number, start offset, end offset, terminator) per line."""
    i, line_no, n = 0, 1, len(data)
    while i < n:
        j = i
        while j < n and data[j] not in _EOL:
            j += 1
        if j >= n:
            yield line_no, i, j, b""
            return
        term = b"\r\n" if data[j:j + 2] == b"\r\n" else data[j:j + 1]
        yield line_no, i, j, term
        i = j + len(term)
        line_no += 1


# The header keywords a reader needs, which stay strict.
_NEEDED_KEYWORDS = (b"format", b"element", b"property", b"end_header")


def read_ply_header(data: bytes) -> PlyHeader:
    lines = _header_lines(data)
    try:
        _, s, e, magic_term = next(lines)
    except StopIteration:
        raise ReadError("empty file") from None
    if data[s:e].rstrip(_BLANK) != b"ply" or not magic_term:
        raise ReadError("line 1: not a PLY file (no `ply` line)")
    fmt = None
    elements: list[Element] = []
    warnings: list[str] = []
    for line_no, s, e, term in lines:
        words = data[s:e].split()
        where = f"header line {line_no}"
        if not words:
            continue                                    # blank line
        try:
            words = [w.decode("ascii") for w in words]
        except UnicodeDecodeError:
            if words[0] in (b"comment", b"obj_info"):
                continue
            if words[0] not in _NEEDED_KEYWORDS:
                warnings.append(f"{where}: unknown keyword "
                                f"{words[0].decode('latin-1')!r}")
                continue
            raise ReadError(f"{where}: non-ASCII bytes") from None
        key = words[0]
        if key in ("comment", "obj_info"):
            continue
        if key == "format":
            if fmt is not None:
                raise ReadError(f"{where}: second `format` line")
            if elements:
                raise ReadError(f"{where}: `format` after `element`")
            if len(words) != 3 or words[1] not in (
                    "ascii", "binary_little_endian", "binary_big_endian"):
                raise ReadError(f"{where}: bad format line")
            if words[2] not in ("1.0", "1"):
                raise ReadError(f"{where}: unsupported version {words[2]}")
            fmt = words[1]
        elif key == "element":
            if fmt is None:
                raise ReadError(f"{where}: `element` before `format`")
            if len(words) != 3 or not words[2].isdigit():
                raise ReadError(f"{where}: bad element line")
            if any(el.name == words[1] for el in elements):
                raise ReadError(f"{where}: duplicate element {words[1]!r}")
            elements.append(Element(words[1], int(words[2])))
        elif key == "property":
            if not elements:
                raise ReadError(f"{where}: `property` before `element`")
            el = elements[-1]
            if len(words) == 3 and words[1] in PLY_TYPES:
                prop = Property(words[2], PLY_TYPES[words[1]], None)
            elif (len(words) == 5 and words[1] == "list"
                  and words[2] in PLY_TYPES and words[3] in PLY_TYPES):
                count_type = PLY_TYPES[words[2]]
                if count_type not in INT_RANGE:
                    raise ReadError(f"{where}: list count type "
                                    f"{words[2]} is not an integer type")
                prop = Property(words[4], PLY_TYPES[words[3]], count_type)
            else:
                raise ReadError(f"{where}: bad property line")
            if any(p.name == prop.name for p in el.props):
                raise ReadError(f"{where}: duplicate property name "
                                f"{prop.name!r} in element {el.name!r}")
            el.props.append(prop)
        elif key == "end_header":
            if len(words) != 1:
                raise ReadError(f"{where}: extra tokens after end_header")
            if fmt is None:
                raise ReadError(f"{where}: no format line")
            body = e + len(term)
            # A header written with lone-CR line ends that is followed by a
            # binary body starting with 0x0A must not lose that byte.
            if term == b"\r\n" and magic_term == b"\r":
                body -= 1
            return PlyHeader(fmt, elements, body, warnings)
        else:
            # Not a line the reader needs: kept (an exporter's "Created
            # by ..." line), as quatrot keeps it with a warning.
            warnings.append(f"{where}: unknown keyword {key!r}")
    raise ReadError("no end_header line")


def _vertex_groups(el: Element, mesh: Mesh):
    """Yield (kind, [property index x3]) for each complete vertex group."""
    index = {p.name: i for i, p in enumerate(el.props)}
    for kind, names in GROUPS:
        present = [n for n in names if n in index]
        if not present:
            continue
        scalars = [n for n in present if el.props[index[n]].count_type is None]
        if len(scalars) == 3:
            mesh.group_types.append(
                (kind, [el.props[index[n]].stype for n in names]))
            yield kind, [index[n] for n in names]
        else:
            missing = [n for n in names if n not in scalars]
            mesh.partial.append(f"{kind} ({', '.join(present)}; "
                                f"missing or list: {', '.join(missing)})")


def read_ply(data: bytes) -> Mesh:
    head = read_ply_header(data)
    mesh = Mesh(fmt=head.fmt, text=head.fmt == "ascii")
    if head.fmt == "ascii":
        _read_ply_ascii(data, head, mesh)
    else:
        _read_ply_binary(data, head, mesh)
    return mesh


def _read_ply_binary(data: bytes, head: PlyHeader, mesh: Mesh) -> None:
    order = "<" if head.fmt == "binary_little_endian" else ">"
    unpack = {t: struct.Struct(order + c).unpack_from for t, c in _STRUCT.items()}
    pos, n = head.body, len(data)

    def take(stype: str, what: str):
        nonlocal pos
        size = SIZE[stype]
        if pos + size > n:
            raise ReadError(f"{what}: body ends at byte {n}, short of the "
                            f"declared elements")
        value = unpack[stype](data, pos)[0]
        start, pos = pos, pos + size
        return start, value

    for el in head.elements:
        groups = list(_vertex_groups(el, mesh)) if el.name == "vertex" else []
        if el.name == "vertex":
            mesh.vertex_count += el.count
        for rec in range(el.count if el.props else 0):
            what = f"{el.name} {rec}"
            found = {}
            for pi, prop in enumerate(el.props):
                if prop.count_type is None:
                    start, value = take(prop.stype, what)
                    found[pi] = (start, value)
                    continue
                _, count = take(prop.count_type, what)
                if count < 0:
                    raise ReadError(f"{what}: negative list length {count}")
                if pos + count * SIZE[prop.stype] > n:
                    raise ReadError(f"{what}: list {prop.name!r} runs past "
                                    f"the end of the file")
                pos += count * SIZE[prop.stype]
            for kind, idx in groups:
                fields = []
                for pi in idx:
                    start, value = found[pi]
                    stype = el.props[pi].stype
                    if stype.startswith("float") and not np.isfinite(value):
                        raise ReadError(f"{what} (byte {start}): non-finite "
                                        f"{el.props[pi].name}")
                    fields.append(Field(start, start + SIZE[stype], value,
                                        stype, None))
                mesh.vecs.append(Vec(kind, tuple(fields),
                                     f"{what} (byte {fields[0].start})"))
    if pos != n:
        raise ReadError(f"{n - pos} bytes after the last element "
                        f"(from byte {pos})")


def _ascii_value(token: bytes, stype: str):
    """Parse an ascii PLY token as the property's type; ValueError if bad."""
    if stype in INT_RANGE:
        if _INTEGER.fullmatch(token) is None:
            raise ValueError(f"{token.decode('latin-1')!r} is not an integer")
        value = int(token)
        lo, hi = INT_RANGE[stype]
        if not lo <= value <= hi:
            raise ValueError(f"{value} does not fit {stype}")
        return value
    return parse_float32(token) if stype == "float32" else parse_float64(token)


def _read_ply_ascii(data: bytes, head: PlyHeader, mesh: Mesh) -> None:
    # The body is a stream of blank-separated tokens; line ends are blanks.
    tokens = [(m.start(), m.end())
              for m in re.finditer(rb"[^ \t\r\n]+", data[head.body:])]
    base = head.body
    line_at = LineIndex(data)
    k = 0

    def take(stype: str, what: str):
        nonlocal k
        if k >= len(tokens):
            raise ReadError(f"{what}: body ends before the declared elements")
        s, e = tokens[k]
        k += 1
        token = data[base + s:base + e]
        try:
            return base + s, base + e, token, _ascii_value(token, stype)
        except ValueError as err:
            raise ReadError(f"{what} (line {line_at(base + s)}): "
                            f"{err}") from None

    for el in head.elements:
        groups = list(_vertex_groups(el, mesh)) if el.name == "vertex" else []
        if el.name == "vertex":
            mesh.vertex_count += el.count
        for rec in range(el.count if el.props else 0):
            what = f"{el.name} {rec}"
            found = {}
            for pi, prop in enumerate(el.props):
                if prop.count_type is None:
                    found[pi] = take(prop.stype, what)
                    continue
                count = take(prop.count_type, what)[3]
                if count < 0:
                    raise ReadError(f"{what}: negative list length {count}")
                for _ in range(count):
                    take(prop.stype, what)
            for kind, idx in groups:
                fields = tuple(Field(found[pi][0], found[pi][1], found[pi][3],
                                     el.props[pi].stype, found[pi][2])
                               for pi in idx)
                mesh.vecs.append(Vec(kind, fields, f"{what} (line "
                                     f"{line_at(fields[0].start)})"))
    if k != len(tokens):
        s = base + tokens[k][0]
        raise ReadError(f"line {line_at(s)}: {len(tokens) - k} tokens "
                        f"after the last element")


def reread_binary(mesh: Mesh, data: bytes) -> Mesh:
    """The same binary PLY layout with the values stored in another file.

    For comparing an output with its input field by field even when the
    output's header or body is damaged.  data must be as long as the input.
    """
    assert not mesh.text
    order = "<" if mesh.fmt == "binary_little_endian" else ">"
    out = Mesh(mesh.fmt, mesh.text, [], list(mesh.partial), mesh.vertex_count,
               list(mesh.group_types))
    for v in mesh.vecs:
        fields = tuple(Field(f.start, f.end, struct.unpack_from(
            order + _STRUCT[f.stype], data, f.start)[0], f.stype, None)
            for f in v.fields)
        out.vecs.append(Vec(v.kind, fields, v.where))
    return out


# --------------------------------------------------------------------------


def read(path_or_name: str, data: bytes) -> Mesh:
    """Read by file name extension (.obj or .ply)."""
    name = str(path_or_name).lower()
    if name.endswith(".obj"):
        return read_obj(data)
    if name.endswith(".ply"):
        return read_ply(data)
    raise ReadError(f"{path_or_name}: neither .obj nor .ply")
