# Many unknown header lines: the first warnings, then how many more.
mkdir "$SCRATCH/plymany" && cd "$SCRATCH/plymany" || exit 9
{
	printf 'ply\nformat ascii 1.0\n'
	i=0; while [ $i -lt 20 ]; do printf 'Made%d by\n' $i; i=$((i + 1)); done
	printf 'element vertex 1\nproperty float x\nproperty float y\nproperty float z\nend_header\n1 0 0\n'
} > many.ply
"$QUATROT" -r z:90 many.ply | tail -1
