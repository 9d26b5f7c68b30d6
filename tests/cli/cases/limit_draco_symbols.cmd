# Draco's encoder counts each symbol of a quantized attribute in a table
# as long as its largest symbol: a stream quantized to 30 bits would take
# gigabytes to encode again (a fuzz finding: 3.8 GiB for 980 bytes).  The
# limit draco-symbols refuses that before the encoder runs, exit 3 and
# nothing written; lowered below what a 16-bit asset needs, it refuses
# that too, and the default lets it through.
S=../../gltf/synthetic.py
python3 $S "$SCRATCH/ds" draco-compact.glb >/dev/null || exit 9
cp ../../fuzz/corpus/gltf/crash-draco-30-bit-quantization-oom "$SCRATCH/ds/q30.glb"
cd "$SCRATCH/ds" && cp gltf/draco-compact.glb . || exit 9
"$QUATROT" -r z:37 -o q30-out.glb q30.glb 2>&1 | sed 's/^[^:]*: //'
"$QUATROT" --limit draco-symbols=1024 -r z:37 -o small.glb draco-compact.glb 2>/dev/null; echo "draco-symbols=1024 $?"
"$QUATROT" -r z:37 -o default.glb draco-compact.glb; echo "default $?"
ls | grep -c -e q30-out -e small
exit 0
