# An OBJ written into another folder takes its material libraries and the
# textures they name along, under the same relative names (texture options
# such as -s 1 1 1 skipped; a name may hold blanks; a texture is relative
# to its library's folder).  What cannot be copied is named with the
# reason: missing, absolute, '..', a symbolic link out of the folder.
D=$(pwd)/../../../data
cd "$SCRATCH" && mkdir -p mat/in/tex mat/in/sub mat/out && cd mat || exit 9
cp $D/cube.obj in/m.obj || exit 9
printf 'mtllib cube.mtl sub/other.mtl missing.mtl ../up.mtl link.mtl\n' >> in/m.obj
printf 'newmtl grey\nKd 0.5 0.5 0.5\nmap_Kd -s 1 1 1 -o 0.5 -blendu on tex/diffuse map.png\nbump -bm 0.3 tex/n.png\nmap_Ks /etc/hostname\nrefl -type sphere ../../x.png\nmap_d tex/none.png\n' > in/cube.mtl
echo d > "in/tex/diffuse map.png" && echo n > in/tex/n.png
printf 'newmtl b\r\nnorm n2.png\r\n' > in/sub/other.mtl && echo n2 > in/sub/n2.png
echo up > up.mtl && ln -s ../up.mtl in/link.mtl
"$QUATROT" -r z:90 -o out/m.obj in/m.obj || exit 8
(cd out && find . -type f | sort)
cmp "in/tex/diffuse map.png" "out/tex/diffuse map.png" && cmp in/sub/n2.png out/sub/n2.png && echo same bytes
"$QUATROT" --quiet -r z:90 -o out/quiet.obj in/m.obj
