# A glTF whose positions are Draco or meshopt compressed cannot be drawn
# (the geometry reader does not decode them): --preview says so, naming
# the primitive or accessor, and exits 3 with nothing written, the asset
# included.  Without --preview the same assets rotate.
S=../../gltf/synthetic.py
python3 $S "$SCRATCH/pc" draco-compact.glb meshopt-compact.glb || exit 9
cd "$SCRATCH/pc/gltf" || exit 9
for f in draco-compact.glb meshopt-compact.glb; do
	"$QUATROT" -r y:90 --preview p.png -o out.glb $f; echo "$f: $?"
	ls
	"$QUATROT" -r y:90 -o out.glb $f && echo "$f rotates without --preview" &&
	    rm out.glb
done
