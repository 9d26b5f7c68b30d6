# A glTF's strings quoted in a message are escaped as well.
printf '{"asset":{"version":"2.0"},"extensionsUsed":["X\\u001bY"],"extensionsRequired":["X\\u001bY"]}' > "$SCRATCH/ext.gltf"
cd "$SCRATCH" && "$QUATROT" -r z:90 ext.gltf
