#!/usr/bin/env python3
"""Independent pivots of a glTF scene, for the CLI cases.

usage: scene_pivots.py ASSET [ROTATED]

Evaluates the default scene of ASSET at rest with tests/gltf/worldspace.py
(meshopt views by its own decoder; it leaves Draco primitives out, and so
does this, exit 2 if that leaves nothing) and prints its bounding-box
centre and the mean of its positions,
one "center X Y Z" and one "centroid X Y Z" line.  With ROTATED, an output
of quatrot -m root -p center: also checks that its new root node turns
about that centre (translation = c - R c, to 1e-6 of the scene's extent)
and prints "root turns about the centre", or names the difference and
exits 1.  Nothing of quatrot is used.
"""

import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)),
                                "..", "..", "gltf"))
sys.dont_write_bytecode = True

import worldspace as ws  # noqa: E402


def positions(path):
    asset = ws.Asset(path)
    items = ws.Evaluator(asset).evaluate()[asset.json.get("scene", 0)]
    pts = [it.pos for it in items if it.pos is not None and len(it.pos)]
    return asset, np.concatenate(pts) if pts else np.zeros((0, 3))


def main(argv):
    asset, p = positions(argv[0])
    if len(p) == 0:
        print("no positions read")
        return 2
    center = (p.min(axis=0) + p.max(axis=0)) / 2
    centroid = p.mean(axis=0)
    print("center %.9g %.9g %.9g" % tuple(center))
    print("centroid %.9g %.9g %.9g" % tuple(centroid))
    if len(argv) < 2:
        return 0
    out = ws.Asset(argv[1])
    scene = out.json["scenes"][out.json.get("scene", 0)]
    root = out.json["nodes"][scene["nodes"][0]]
    r = ws.quat_matrix(root.get("rotation", [0, 0, 0, 1]))
    t = np.array(root.get("translation", [0, 0, 0]), dtype=float)
    want = center - r @ center
    extent = float(np.max(p.max(axis=0) - p.min(axis=0)))
    if not np.all(np.abs(t - want) <= 1e-6 * max(extent, 1)):
        print(f"root translation {t}, expected {want}")
        return 1
    print("root turns about the centre")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
