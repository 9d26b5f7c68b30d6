cd "$SCRATCH" && python3 -c '
import struct
rows = [(-0.0, 1.5, 0.0, 0.0, -0.0, 1.0), (2.0, -0.0, -0.0, -1.0, 0.0, -0.0), (0.0, 0.0, -3.0, -0.0, 1.0, 0.0)]
for name, fmt, order in (("le", "f", "<"), ("be", "f", ">"), ("f64", "d", "<")):
    t = "float" if fmt == "f" else "double"
    head = "ply\nformat binary_%s_endian 1.0\nelement vertex 3\n" % ("big" if order == ">" else "little")
    head += "".join("property %s %s\n" % (t, p) for p in ("x", "y", "z", "nx", "ny", "nz")) + "end_header\n"
    open("z_%s.ply" % name, "wb").write(head.encode() + b"".join(struct.pack(order + "6" + fmt, *r) for r in rows))
' && for f in z_le.ply z_be.ply z_f64.ply; do
"$QUATROT" -r y:90 -o a.ply $f && "$QUATROT" -r y:90 -o b.ply a.ply && "$QUATROT" -r y:90 -o c.ply b.ply && "$QUATROT" -r y:90 -o d.ply c.ply && cmp d.ply $f && "$QUATROT" -r y:90 -r y:90 -r y:90 -r y:90 -o e.ply $f && cmp e.ply $f && python3 -c '
import struct, sys
d = open("a.ply", "rb").read().split(b"end_header\n")[1]
o = ">" if b"big" in open(sys.argv[1], "rb").read(40) else "<"
f = "f" if len(d) == 72 else "d"
print(sys.argv[1], " ".join(repr(v) for v in struct.unpack(o + "18" + f, d)[:6]))' $f || exit 1; done
