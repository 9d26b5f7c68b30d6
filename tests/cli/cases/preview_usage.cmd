# The usage errors of --preview and --preview-size, each exit 2 before
# any file is read or written: a size that is not WxH from 64 to 4096,
# a size without --preview, several outputs (-i, -O, --frames), --mode
# local (which does not turn the asset as a whole), and a picture that
# would overwrite the input or the output.
D=$(pwd)/../../../data
mkdir "$SCRATCH/pu" && cd "$SCRATCH/pu" && cp "$D/cube.obj" . || exit 9
for size in 10x10 1200 1200x 1200x800x 5000x800 x800 -64x64 64x64.5; do
	"$QUATROT" -r z:90 --preview p.png --preview-size "$size" -o o.obj \
	    cube.obj; echo "$size: $?"
done
"$QUATROT" -r z:90 --preview-size 300x200 -o o.obj cube.obj; echo "size alone: $?"
"$QUATROT" -r z:90 --preview p.png -i cube.obj; echo "-i: $?"
"$QUATROT" -r z:90 --preview p.png -O . cube.obj; echo "-O: $?"
"$QUATROT" -r z:90 --preview p.png --frames 2 -o f-%d.obj cube.obj; echo "--frames: $?"
"$QUATROT" -r z:90 --preview p.png -m local -o o.gltf "$D/tower_zup.gltf"; echo "local: $?"
"$QUATROT" -r z:90 --preview cube.obj -o o.obj cube.obj; echo "input: $?"
"$QUATROT" -r z:90 --preview o.obj -o o.obj cube.obj; echo "output: $?"
ls
