# --frames N writes N files, the k-th turned k/N of the way.  A single -r
# keeps its angle as written: 360 degrees in 4 frames is 0, 90, 180 and
# 270 degrees, each exact (the frame of 90 is byte-identical to -r z:90,
# frame 0 to the input), and 720 degrees in 4 frames turns 180 at a time.
# Anything else goes the shortest way: -q for 60 degrees about (1,2,3)
# in 3 frames gives 0, 20 and 40 degrees about that axis.  Each frame is
# checked independently by rotated.py.
R=$(pwd)/../tools/rotated.py
D=../../../data
cp $D/cube.obj $D/cube.mtl "$SCRATCH/" && cd "$SCRATCH" || exit 9
"$QUATROT" --frames 4 -r z:360 cube.obj -o turn-%02d.obj; echo "frames $?"
ls turn-*.obj
cmp cube.obj turn-00.obj && echo "frame 0: the input"
"$QUATROT" -r z:90 cube.obj | cmp - turn-01.obj && echo "frame 1: -r z:90"
for k in 1 2 3; do python3 $R cube.obj turn-0$k.obj -r z:$((90 * k)); done
"$QUATROT" --frames 4 -r x:720 cube.obj -o two-%d.obj; echo "frames $?"
python3 $R cube.obj two-1.obj -r x:180
python3 $R cube.obj two-2.obj -r x:360
python3 - > q.txt <<'PY'
import math
s = math.sin(math.radians(30)) / math.sqrt(14)
print("%.17g,%.17g,%.17g,%.17g" % (math.cos(math.radians(30)), s, 2 * s, 3 * s))
PY
"$QUATROT" --frames 3 -q "$(cat q.txt)" cube.obj -o q%d.obj; echo "frames $?"
python3 $R cube.obj q1.obj -r 1,2,3:20
python3 $R cube.obj q2.obj -r 1,2,3:40
