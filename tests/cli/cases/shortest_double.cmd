printf "v 1.0000000000 0 0\n" | "$QUATROT" -r z:30 | python3 -c "
import math, sys
v, x, y, z = sys.stdin.read().split()
ulp = math.ulp(1.0)
ok = len(x) > 10 and abs(float(x) - math.sqrt(3) / 2) <= ulp and abs(float(y) - 0.5) <= ulp and z == \"0\"
print(\"double within 1 ulp\" if ok else \"wrong: \" + x + \" \" + y + \" \" + z)"
