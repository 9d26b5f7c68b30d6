# Messages of files rotated side by side never mix within a line: 60 bad
# files on 4 threads give 60 whole lines, one per file.
cd "$SCRATCH" && mkdir bmsg bmsg/out && cd bmsg || exit 9
i=0
while [ $i -lt 60 ]; do
	printf 'v 1 2 3\nv 1 nan 2\n' > bad$i.obj
	i=$((i + 1))
done
"$QUATROT" -r 1,1,1:10 -j 4 -O out bad*.obj 2> err; s=$?
grep -c "^quatrot: bad[0-9]*\.obj: line 2: coordinate 'nan' is not finite\$" err
sed 's/bad[0-9]*/bad/' err | sort -u
ls out | wc -l
exit $s
