#!/usr/bin/env python3
"""Conversions checked with readers that share nothing with quatrot.

usage: check.py QUATROT [CORPUS_DIR]

Every sample of data/ (OBJ and PLY in each encoding), an OFF and an STL
(ascii and binary) that trimesh writes here, and the small OBJ and PLY
files of CORPUS_DIR (if given and present) are converted by QUATROT into
OBJ, PLY (ascii and binary), OFF, STL (ascii and binary) and GLB, under a
quarter-turn and under a general rotation.  Each output is read back by
plyfile, trimesh or a few lines of text parsing here, and checked:

- its positions are R p for the input's positions p (numpy, in double):
  the same set of points, exactly for the quarter-turn, within 2 float
  ulps of the largest coordinate otherwise;
- its triangles (faces fanned) number the input's;
- where input and output both hold normals, they are R n;
- the losses quatrot reports name the OBJ groups, materials, smoothing
  groups and lines, and the PLY properties, that the input really had;
- a GLB passes the Khronos glTF-Validator with no error or warning.

Beside those, split_cases() checks values corner by corner: OBJ files
large enough for the reader's two threads (coloured vertices, vt and vn,
faces by number and counting back), and PLY files with every vertex slot
in three layouts, into PLY and GLB; every triangle's corners must carry
R p, their texture coordinate, R n and their colour, exactly as the
target stores them, and an error in the second half must name the line a
reader in order names.  pivot_cases() turns a Draco file and an OBJ
about their centre and centroid, and checks R (p - c) + c.
"""
import json
import os
import re
import subprocess
import sys
import tempfile

import DracoPy
import numpy as np
import plyfile
import trimesh

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, '..', 'gltf'))
import worldspace  # noqa: E402  (the glTF harness's own evaluator)
DATA = os.path.join(HERE, '..', '..', 'data')
VALIDATE = os.path.join(HERE, '..', 'gltf', 'validate.js')

QUARTER = ('x:90', np.array([[1, 0, 0], [0, 0, -1], [0, 1, 0]], float))


def quat_matrix(w, x, y, z):
    n = np.sqrt(w * w + x * x + y * y + z * z)
    w, x, y, z = w / n, x / n, y / n, z / n
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


GENERAL = ('0.9,0.1,0.2,0.3', quat_matrix(0.9, 0.1, 0.2, 0.3))


def significant_digits(token):
    """The significant digits a decimal token carries."""
    mantissa = re.split('[eE]', token.lstrip('+-'))[0].replace('.', '')
    return len(mantissa.lstrip('0'))


def nearest_f32(tokens):
    """The nearest float32 to each decimal token, as floats: a token read
    as a double and rounded again to float32 can miss it where the double
    falls on the midpoint of two floats, so there the decimal decides."""
    d = np.array([float(t) for t in tokens])
    with np.errstate(over='ignore'):
        f = d.astype(np.float32)
    out = f.astype(float)
    up = np.nextafter(f, np.float32(np.inf)).astype(float)
    down = np.nextafter(f, np.float32(-np.inf)).astype(float)
    for i in np.nonzero((d == (out + up) / 2) | (d == (out + down) / 2))[0]:
        from fractions import Fraction
        exact = Fraction(tokens[i])
        best = min((out[i], up[i], down[i]),
                   key=lambda c: (abs(Fraction(c) - exact),
                                  int(np.float32(c).view(np.uint32)) & 1))
        out[i] = best
    return out


def text_vector(tokens):
    """A vector of text that declares no type, as quatrot reads one (its
    design's rule): double where a token has more than 9 significant
    digits or a value is beyond float's range, else float32."""
    d = [float(t) for t in tokens]
    if any(significant_digits(t) > 9 for t in tokens) or \
            any(abs(v) > float(np.finfo(np.float32).max) for v in d):
        return d
    return list(nearest_f32(tokens))


def obj_read(path, as_double=False):
    """Positions, normals, triangle count and statement counts of an OBJ,
    each vector in float32 or double as text_vector() says (or every one
    in double)."""
    vector = (lambda w: [float(t) for t in w]) if as_double else text_vector
    pos, nrm, tris = [], [], 0
    counts = {'groups': 0, 'materials': 0, 'smoothing': 0, 'lines': 0,
              'repeated': 0, 'repeated_tris': 0, 'short': 0}
    with open(path) as f:
        for line in f:
            w = line.split()
            if not w:
                continue
            if w[0] == 'v':
                pos.append(vector(w[1:4]))
            elif w[0] == 'vn':
                nrm.append(vector(w[1:4]))
            elif w[0] == 'f':
                tris += len(w) - 3
                refs = [int(t.split('/')[0]) for t in w[1:]]
                refs = [r if r > 0 else len(pos) + 1 + r for r in refs]
                if len(refs) < 3:
                    counts['short'] += 1
                    tris -= len(w) - 3
                if max(refs) > len(pos) or min(refs) < 1:
                    counts['missing_vertex'] = 1
                if len(set(refs)) != len(refs):
                    counts['repeated'] += 1
                    counts['repeated_tris'] += len(w) - 3
            elif w[0] in ('o', 'g'):
                counts['groups'] += 1
            elif w[0] in ('usemtl', 'mtllib'):
                counts['materials'] += 1
            elif w[0] == 's':
                counts['smoothing'] += 1
            elif w[0] == 'l':
                counts['lines'] += 1
    return (np.array(pos).reshape(-1, 3), np.array(nrm).reshape(-1, 3),
            tris, counts)


# The vertex properties a mesh holds, by the names exporters use; a face
# holds its vertex indices.
KNOWN_PLY = {
    'vertex': {'x', 'y', 'z', 'nx', 'ny', 'nz', 'normal_x', 'normal_y',
               'normal_z', 'u', 'v', 's', 't', 'texture_u', 'texture_v',
               'texture_s', 'texture_t', 'red', 'green', 'blue', 'alpha',
               'diffuse_red', 'diffuse_green', 'diffuse_blue',
               'diffuse_alpha', 'r', 'g', 'b', 'a'},
    'face': {'vertex_indices', 'vertex_index'}}


def ply_read(path):
    p = plyfile.PlyData.read(path)
    v = p['vertex']
    names = v.data.dtype.names
    pos = np.stack([v['x'], v['y'], v['z']], 1).astype(float)
    nrm = (np.stack([v['nx'], v['ny'], v['nz']], 1).astype(float)
           if 'nx' in names else np.zeros((0, 3)))
    tris = 0
    extra = 0
    for e in p.elements:
        if e.name not in ('vertex', 'face'):
            continue
        for prop in e.properties:
            if prop.name not in KNOWN_PLY[e.name]:
                extra += 1
    if 'face' in p:
        f = p['face']
        key = 'vertex_indices' if 'vertex_indices' in \
            f.data.dtype.names else 'vertex_index'
        tris = sum(len(x) - 2 for x in f[key])
    return pos, nrm, tris, {'custom': extra}


def off_read(path):
    """An OFF read by hand, a vertex or a face a line (a colour may have
    three or four components)."""
    with open(path) as f:
        lines = [ln.split('#')[0].split() for ln in f]
    lines = [ln for ln in lines if ln]
    head = lines[0][0]
    nv, nf = int(lines[1][0]), int(lines[1][1])
    vals = [[float(t) for t in ln] for ln in lines[2:2 + nv]]
    pos = np.array([v[:3] for v in vals]).reshape(-1, 3)
    nrm = (np.array([v[3:6] for v in vals]).reshape(-1, 3)
           if 'N' in head else np.zeros((0, 3)))
    tris = sum(int(ln[0]) - 2 for ln in lines[2 + nv:2 + nv + nf])
    return pos, nrm, tris, {}


def ply_encoding(path):
    """The encoding a PLY header names (read here: plyfile refuses a few
    headers that quatrot reads)."""
    with open(path, 'rb') as f:
        head = f.read(4096)
    for word, enc in ((b'format ascii', 'ascii'),
                      (b'format binary_little_endian', 'binary'),
                      (b'format binary_big_endian', 'binary_big_endian')):
        if word in head:
            return enc
    return None


def mesh_read(path):
    """An STL or GLB through trimesh: its points (a point cloud's too)."""
    loaded = trimesh.load(path, process=False)
    parts = list(loaded.geometry.values()) if hasattr(loaded, 'geometry') \
        else [loaded]
    pos = [np.asarray(g.vertices, float) for g in parts]
    faces = sum(len(getattr(g, 'faces', [])) for g in parts)
    return (np.concatenate(pos) if pos else np.zeros((0, 3)),
            np.zeros((0, 3)), faces, {})


def draco_gltf_read(asset):
    """An asset with Draco primitives (which the evaluator leaves out):
    the default scene's nodes multiplied out here with worldspace's
    node_local, each Draco primitive's points decoded by DracoPy through
    worldspace's _draco_points; positions and triangles."""
    j = asset.json
    nodes, meshes = j.get('nodes', []), j.get('meshes', [])
    scenes = j.get('scenes', [])
    if not scenes:
        return np.zeros((0, 3)), np.zeros((0, 3)), 0, {}
    pos, tris = [], 0
    stack = [(r, np.eye(4)) for r in scenes[j.get('scene', 0)]['nodes']]
    while stack:
        n, parent = stack.pop()
        world = parent @ worldspace.node_local(nodes[n], None)
        stack += [(c, world) for c in nodes[n].get('children', [])]
        if 'mesh' not in nodes[n]:
            continue
        for prim in meshes[nodes[n]['mesh']]['primitives']:
            if 'KHR_draco_mesh_compression' not in prim.get('extensions',
                                                               {}):
                raise worldspace.Skip('Draco beside plain primitives')
            pts, faces = worldspace._draco_points(asset, prim)
            pos.append(pts @ world[:3, :3].T + world[:3, 3])
            tris += faces
    return (np.concatenate(pos) if pos else np.zeros((0, 3)),
            np.zeros((0, 3)), tris, {'draco': 1})


def gltf_read(path):
    """The default scene at rest in world space, by the glTF harness's
    evaluator (numpy, nothing of quatrot's): its positions, and the
    triangles its primitives of modes 4, 5 and 6 make."""
    asset = worldspace.Asset(path)
    if 'KHR_draco_mesh_compression' in asset.json.get('extensionsUsed', []):
        return draco_gltf_read(asset)
    ev = worldspace.Evaluator(asset)
    scenes = ev.evaluate()
    if not scenes:
        return np.zeros((0, 3)), np.zeros((0, 3)), 0, {}
    items = scenes[asset.json.get('scene', 0)]
    pos, tris = [], 0
    meshes = asset.json.get('meshes', [])
    accessors = asset.json.get('accessors', [])
    for it in items:
        if it.key[0] != 'prim' or it.pos is None:
            continue
        pos.append(it.pos)
        prim = meshes[it.key[1]]['primitives'][it.key[2]]
        mode = prim.get('mode', 4)
        n = accessors[prim['indices']]['count'] if 'indices' in prim \
            else len(it.pos)
        tris += n // 3 if mode == 4 else max(n - 2, 0) if mode in (5, 6) \
            else 0
    j = asset.json
    counts = {'animations': len(j.get('animations', [])),
              'cameras': len(j.get('cameras', [])),
              'gltf_materials': len(j.get('materials', [])),
              'scenes': max(len(j.get('scenes', [])) - 1, 0)}
    return (np.concatenate(pos) if pos else np.zeros((0, 3)),
            np.zeros((0, 3)), tris, counts)


def drc_read(path):
    """A Draco file through DracoPy (Google's decoder, not quatrot's
    build of it)."""
    with open(path, 'rb') as f:
        m = DracoPy.decode(f.read())
    pos = np.asarray(m.points, float).reshape(-1, 3)
    faces = getattr(m, 'faces', None)
    faces = [] if faces is None or len(faces) == 0 else \
        np.asarray(faces).reshape(-1, 3)
    nrm = np.asarray(m.normals, float).reshape(-1, 3) \
        if getattr(m, 'normals', None) is not None and len(m.normals) \
        else np.zeros((0, 3))
    return pos, nrm, len(faces), {}


def read(path, fmt):
    if fmt == 'obj-double':
        return obj_read(path, as_double=True)
    return {'obj': obj_read, 'ply': ply_read, 'off': off_read,
            'stl': mesh_read, 'glb': mesh_read, 'gltf': gltf_read,
            'drc': drc_read,
            'glb-in': gltf_read}[fmt](path)


def unique_rows(a):
    return np.unique(a, axis=0) if len(a) else a


def same_points(want, got, exact, what, subset=False):
    want, got = unique_rows(want), unique_rows(got)
    if subset and len(got) == 0:
        return None
    if subset:
        # Only some are written (STL: the vertices of faces; normals:
        # those a vertex has): each must be one of R p.
        want, got = got, want
        got_set = {tuple(r) for r in got}
        if exact:
            missing = [r for r in want if tuple(r) not in got_set]
            return '%s: %r is not R p' % (what, missing[0]) \
                if missing else None
    elif len(want) != len(got):
        return '%s: %d distinct points, expected %d' % (what, len(got),
                                                         len(want))
    if exact:
        if not np.array_equal(want, got):
            return '%s: not exactly R p' % what
        return None
    scale = max(np.abs(want).max(), 1e-30)
    tol = 2 * np.spacing(np.float32(scale))
    for p in want:
        if len(got) == 0 or np.min(np.abs(got - p).max(axis=1)) > tol:
            return '%s: R p = %r has no match within %g' % (what, p, tol)
    return None


def near_points(want, got, tol, what):
    """Every point of got within tol (per axis) of one of want, found
    through a grid of cells of size tol (each point is looked for in the
    27 cells around its own)."""
    if len(got) == 0 or len(want) == 0:
        return None if len(got) == len(want) else '%s: %d points, %d ' \
            'expected' % (what, len(got), len(want))
    tol = max(tol, 1e-300)
    cells = {}
    for p in unique_rows(want):
        cells.setdefault(tuple(np.floor(p / tol).astype(np.int64)),
                         []).append(p)
    for p in unique_rows(got):
        c = np.floor(p / tol).astype(np.int64)
        near = [w for dx in (-1, 0, 1) for dy in (-1, 0, 1)
                for dz in (-1, 0, 1)
                for w in cells.get((c[0] + dx, c[1] + dy, c[2] + dz), [])]
        if not near or np.min(np.abs(np.array(near) - p).max(axis=1)) > tol:
            return '%s: %r is not within %g of any R p' % (what, p, tol)
    return None


def float_format(fmt):
    return fmt in ('stl', 'glb', 'gltf', 'off', 'ply')


def check(quatrot, src, fmt, target, enc, rot, scratch, glbs):
    name = '%s -> %s%s %s' % (os.path.basename(src), target,
                              ' ' + enc if enc else '', rot[0])
    # Each output in a folder of its own: a .gltf has its .bin beside it.
    folder = os.path.join(scratch, 'out%d' % len(glbs['all']))
    os.mkdir(folder)
    out = os.path.join(folder, 'out.%s' % target)
    glbs['all'].append(out)
    cmd = [quatrot, '-r' if ':' in rot[0] else '-q', rot[0], src, '-o', out]
    if enc:
        cmd += ['--%s-format' % target, enc]
    p, n, tris, counts = read(src, fmt)
    r = subprocess.run(cmd, capture_output=True, text=True)
    if counts.get('missing_vertex'):
        # A face naming a vertex that does not exist cannot be placed.
        if r.returncode != 1 or os.path.exists(out) or \
                'names a vertex that does not exist' not in r.stderr:
            return name, 'a face names no vertex, yet exit %d: %s' % (
                r.returncode, r.stderr.strip())
        return name, None
    if target == 'drc' and len(p) == 0:
        # Draco holds no mesh without vertices: exit 3, nothing written.
        if r.returncode != 3 or os.path.exists(out):
            return name, 'empty into Draco: exit %d' % r.returncode
        return name, None
    if r.returncode != 0:
        return name, 'exit %d: %s' % (r.returncode, r.stderr.strip())
    def verdict(reading, tris=tris):
        problem = None
        try:
            q, qn, qtris, _ = read(out, reading)
        except Exception as e:
            return 'the output does not read back: %r' % e
        want = p @ rot[1].T
        # A glTF asset's nodes are multiplied out in an order of quatrot's.
        exact = rot is QUARTER and fmt not in ('gltf', 'glb-in')
        if float_format(target):
            # Text of 9 digits reads back as the float written.
            want = want.astype(np.float32).astype(float)
            q = q.astype(np.float32).astype(float)
        if counts.get('draco'):
            # The input's own Draco codes: a step of 8 bits at the coarsest.
            extent = max(np.ptp(want, axis=0).max() if len(want) else 0, 1e-30)
            problem = near_points(want, q, extent / 255, 'positions')
        elif target == 'stl' and fmt == 'drc' and qtris == 0:
            problem = None  # STL holds no points outside faces (said)
        elif target == 'drc' or fmt == 'drc':
            # Draco stores codes: one quantization step of the extent (14
            # bits for what was not a .drc, the input's bits otherwise,
            # taken as 8 at the least), plus the float of each side.
            extent = max(np.ptp(want, axis=0).max() if len(want) else 0, 1e-30)
            tol = extent / (2 ** 8 - 1) if fmt == 'drc' else \
                extent / (2 ** 14 - 1)
            problem = near_points(want, q, tol, 'positions')
        else:
            problem = same_points(want, q, exact, 'positions', target == 'stl')
        # A halfedge mesh (PLY, OFF and STL through OpenMesh) cannot hold a
        # face that names one vertex twice: quatrot must say how many.
        if counts.get('repeated') and target in ('ply', 'off'):
            tris -= counts['repeated_tris']
            if 'cannot hold %d faces naming one vertex twice' % \
                    counts['repeated'] not in r.stderr:
                problem = 'dropped faces not reported: ' + r.stderr.strip()
        elif counts.get('repeated') and target in ('stl', 'drc'):
            # Fanned first: which of the face's triangles name a vertex
            # twice depends on the fan.
            tris = qtris
        if problem is None and tris != qtris:
            problem = '%d triangles, expected %d' % (qtris, tris)
        if problem is None and len(n) and len(qn):
            wn = unique_rows(n @ rot[1].T)
            if float_format(target):
                wn = wn.astype(np.float32).astype(float)
                qn = qn.astype(np.float32).astype(float)
            # A vertex with no normal is written with a zero one, and said.
            if 'with no normal' in r.stderr:
                wn = np.vstack([wn, np.zeros((1, 3))])
            if 'drc' in (fmt, target):
                # Octahedral codes of 10 bits (the input's, for a .drc):
                # directions, made unit; a zero normal has none (said).
                def unit(a):
                    n = np.linalg.norm(a, axis=1)
                    return a[n > 0] / n[n > 0, None]
                wn = unit(wn)
                if 'zero normals' in r.stderr:
                    wn = np.vstack([wn, [[1.0, 0.0, 0.0]]])
                problem = near_points(wn, unit(qn), 0.01, 'normals')
            else:
                problem = same_points(wn, unique_rows(qn), exact, 'normals',
                                      True)
        return problem

    problem = verdict(target)
    if problem and target == 'obj':
        # quatrot writes each number of an OBJ as the shortest text of
        # the float or double its mesh holds: a mesh of doubles whose
        # numbers are short reads back as those doubles.
        if verdict('obj-double') is None:
            problem = None
    # Every loss the input really has is named with its count.
    labels = {'groups': 'OBJ groups', 'materials': 'OBJ material',
              'smoothing': 'OBJ smoothing', 'lines': 'OBJ lines',
              'custom': 'PLY properties besides',
              'short': 'faces of fewer than three corners',
              'animations': 'glTF animations', 'cameras': 'glTF cameras',
              'gltf_materials': 'glTF materials',
              'scenes': 'glTF scenes besides', 'draco': None}
    for key, count in counts.items():
        if labels.get(key) is None:
            continue
        if problem is None and count and target != fmt:
            if not re.search(r'cannot hold %d %s' % (count, labels[key]),
                             r.stderr):
                problem = 'loss of %d %s not reported: %s' % (
                    count, key, r.stderr.strip())
    if target in ('glb', 'gltf'):
        glbs['glb'].append((name, out))
    return name, problem


def samples(scratch, corpus):
    found = [(os.path.join(DATA, 'cube.obj'), 'obj')]
    for f in sorted(os.listdir(DATA)):
        if f.startswith('cube_') and f.endswith('.ply') and \
                f != 'cube_short.ply':
            found.append((os.path.join(DATA, f), 'ply'))
    cube = trimesh.creation.box(extents=(1, 2, 3))
    cube.apply_translation((0.5, 0.25, -1.5))
    for kind in ('off', 'stl', 'stl_ascii'):
        path = os.path.join(scratch, 'box_%s.%s' % (kind, kind[:3]))
        data = cube.export(file_type=kind)
        with open(path, 'wb') as f:
            f.write(data if isinstance(data, bytes) else data.encode())
        found.append((path, kind[:3]))
    if corpus and os.path.isdir(corpus):
        for sub, fmt in (('obj', 'obj'), ('ply', 'ply')):
            for d, _, files in sorted(os.walk(os.path.join(corpus, sub))):
                for f in sorted(files):
                    path = os.path.join(d, f)
                    if f.endswith('.' + fmt) and \
                            os.path.getsize(path) < 400000:
                        found.append((path, fmt))
    elif corpus:
        print('convert: %s is absent: its files are skipped' % corpus)
    # A Draco mesh that DracoPy encodes here (11-bit positions).
    path = os.path.join(scratch, 'box.drc')
    with open(path, 'wb') as f:
        f.write(DracoPy.encode(cube.vertices.astype(np.float32).ravel(),
                               cube.faces.ravel(), quantization_bits=11))
    found.append((path, 'drc'))
    if corpus and os.path.isdir(os.path.join(corpus, 'drc')):
        for d, _, files in sorted(os.walk(os.path.join(corpus, 'drc'))):
            for f in sorted(files):
                if f.endswith('.drc'):
                    found.append((os.path.join(d, f), 'drc'))
    found += [(os.path.join(DATA, f), 'gltf' if f.endswith('.gltf')
               else 'glb-in') for f in ('triangle.gltf', 'triangle.glb',
                                        'tower_zup.gltf')]
    if corpus and os.path.isdir(corpus):
        gltf = os.path.join(corpus, 'gltf')
        for d, dirs, files in sorted(os.walk(gltf)):
            dirs[:] = sorted(x for x in dirs if x != 'quirks')
            for f in sorted(files):
                if f.endswith('.gltf') or f.endswith('.glb'):
                    found.append((os.path.join(d, f), 'gltf'
                                  if f.endswith('.gltf') else 'glb-in'))
    return found


# --- Vertex attributes, corner by corner, on OBJ files that the reader
# splits between its two threads. ---

def split_obj(path, rng, relative=False, second_colours=True, bad_line=None):
    """An OBJ of two halves of about 600 KB each (the reader reads it on
    two threads, a half each): the first with coloured vertices and plain
    faces, the second with more vertices, vt and vn, and faces naming all
    three, by 1-based numbers or, if relative, counting back from the last
    (negative).  The second half's vertices have no colour unless
    second_colours; bad_line, if given, is made a bad number.  Returns
    the corners as rows (position, uv, normal, colour) per triangle, with
    a (0, 0) uv and zero normal where a corner names none."""
    n = 9000
    pos = rng.standard_normal((2 * n, 3)).round(6)
    col = rng.random((2 * n, 3)).round(4)
    uv = rng.random((n, 2)).round(5)
    nrm = rng.standard_normal((n, 3)).round(5)
    lines = ['# two halves\n']
    lines += ['v %.6f %.6f %.6f %.4f %.4f %.4f\n' % (*pos[i], *col[i])
              for i in range(n)]
    faces = [((i, -1, -1), (i + 1, -1, -1), (i + 2, -1, -1))
             for i in range(0, n - 2, 2)]
    lines += ['f %d %d %d\n' % tuple(c[0] + 1 for c in f) for f in faces]
    for i in range(n, 2 * n):
        lines.append('v %.6f %.6f %.6f' % tuple(pos[i]) +
                     (' %.4f %.4f %.4f' % tuple(col[i])
                      if second_colours else '') + '\n')
    lines += ['vt %.5f %.5f\n' % tuple(t) for t in uv]
    lines += ['vn %.5f %.5f %.5f\n' % tuple(x) for x in nrm]
    for i in range(n, 2 * n - 2, 2):
        f = tuple((v, int(rng.integers(n)), int(rng.integers(n)))
                  for v in (i, i + 1, i + 2))
        faces.append(f)
        if relative:
            text = ['%d/%d/%d' % (v - 2 * n, t - n, m - n) for v, t, m in f]
        else:
            text = ['%d/%d/%d' % (v + 1, t + 1, m + 1) for v, t, m in f]
        lines.append('f ' + ' '.join(text) + '\n')
    if bad_line is not None:
        lines[bad_line - 1] = 'v 1 2 three\n'
    with open(path, 'w') as f:
        f.write(''.join(lines))

    # What the text means: each vector of at most 9 digits is float32.
    def meant(a, fmt):
        return nearest_f32([fmt % x for x in a.ravel()]).reshape(a.shape)
    pos, uv, nrm = meant(pos, '%.6f'), meant(uv, '%.5f'), meant(nrm, '%.5f')
    rows = []
    for f in faces:
        rows.append([np.concatenate([pos[v], uv[t] if t >= 0 else (0, 0),
                                     nrm[m] if m >= 0 else (0, 0, 0),
                                     col[v] if second_colours or v < n
                                     else (0, 0, 0)]) for v, t, m in f])
    return np.array(rows)


def canonical_faces(rows):
    """Triangles of corner rows, each started at its smallest corner (its
    winding kept), in sorted order: two meshes with the same faces give
    the same array."""
    out = []
    for f in rows:
        k = min(range(3), key=lambda i: tuple(f[i]))
        out.append(np.concatenate([f[(k + j) % 3] for j in range(3)]))
    out = np.array(out)
    return out[np.lexsort(out.T[::-1])]


def ply_corner_rows(path):
    """A PLY's triangles as corner rows (position, uv, normal, colour as
    fractions of 255), read by plyfile."""
    p = plyfile.PlyData.read(path)
    v = p['vertex'].data
    vals = np.stack([v[k].astype(float) for k in
                     ('x', 'y', 'z', 'u', 'v', 'nx', 'ny', 'nz')] +
                    [v[k].astype(float) / 255 for k in
                     ('red', 'green', 'blue')], 1)
    faces = np.array([list(f) for f in p['face']['vertex_indices']])
    return vals[faces]


def glb_corner_rows(path):
    """A GLB's one primitive as corner rows (position, uv as stored, with
    glTF's top-left origin, normal or zeros, colour), read by the glTF
    harness's evaluator."""
    asset = worldspace.Asset(path)
    prim = asset.json['meshes'][0]['primitives'][0]
    att = prim['attributes']
    pos = asset.floats(att['POSITION'])
    uv = asset.floats(att['TEXCOORD_0'])
    nrm = asset.floats(att['NORMAL']) if 'NORMAL' in att else \
        np.zeros_like(pos)
    col = asset.floats(att['COLOR_0'])
    vals = np.concatenate([pos, uv, nrm, col], 1)
    return vals[asset.raw(prim['indices']).astype(int).reshape(-1, 3)]


def turn_quarter(quatrot, src, out):
    """Converts src into out under the quarter-turn: None, or what went
    wrong."""
    r = subprocess.run([quatrot, '-r', QUARTER[0], '-o', out, src],
                       capture_output=True, text=True)
    return None if r.returncode == 0 else 'exit %d: %s' % (
        r.returncode, r.stderr.strip())


def corners_differ(want, got):
    """None if the triangles of corner rows want and got are the same,
    else how they differ."""
    a, b = canonical_faces(want), canonical_faces(got)
    if a.shape == b.shape and np.array_equal(a, b):
        return None
    if a.shape != b.shape:
        return 'corner rows of shape %s, expected %s' % (b.shape, a.shape)
    bad = np.abs(a - b)
    return 'corners differ (largest %g in column %d)' % (
        bad.max(), bad.max(axis=0).argmax())


def split_cases(quatrot, scratch):
    """Each split OBJ into binary PLY and GLB under a quarter-turn: every
    triangle's corners have R p, their uv, R n and their colour, exactly
    as the target stores them; and errors in the second half name the
    line that one reader in order names.  Returns (passed, failed)."""
    rng = np.random.default_rng(20261225)
    R = QUARTER[1]
    passed = failed = 0

    def f32(a):
        return a.astype(np.float32).astype(float)

    for relative in (False, True):
        src = os.path.join(scratch, 'split%d.obj' % relative)
        rows = split_obj(src, rng, relative=relative)
        want = rows.copy()
        want[..., 0:3] = rows[..., 0:3] @ R.T
        want[..., 5:8] = rows[..., 5:8] @ R.T
        for target in ('ply', 'glb'):
            name = '%s -> %s' % (os.path.basename(src), target)
            out = os.path.join(scratch, 'split%d.%s' % (relative, target))
            problem = turn_quarter(quatrot, src, out)
            if problem:
                print('FAIL %s: %s' % (name, problem))
                failed += 1
                continue
            w = want.copy()
            if target == 'ply':
                got = ply_corner_rows(out)
                # PLY stores floats, and colours as bytes: OpenMesh
                # rounds c * 255 in float.
                w[..., :8] = f32(w[..., :8])
                w[..., 8:] = np.floor(
                    w[..., 8:].astype(np.float32) * np.float32(255) +
                    np.float32(0.5)).astype(float) / 255
            else:
                got = glb_corner_rows(out)
                # A zero normal has no direction: glTF holds none, and
                # quatrot leaves NORMAL out (said).
                w[..., 5:8] = 0
                # glTF's texture origin is the top left: v is 1 - v.
                w[..., 4] = 1 - w[..., 4]
                w = f32(w)
                got = f32(got)
            problem = corners_differ(w, got)
            if problem:
                print('FAIL %s: %s' % (name, problem))
            passed += problem is None
            failed += problem is not None
    # PLY inputs with every slot, in the layouts its reader takes apart:
    # floats in the host's order, doubles big-endian, ascii.
    n = 5000
    pos = rng.standard_normal((n, 3))
    uv = rng.random((n, 2))
    nrm = rng.standard_normal((n, 3))
    col = rng.integers(0, 256, (n, 4))
    tri = np.array([(i, i + 1, i + 2) for i in range(n - 2)])
    for kind, ftype, text, order in (('f4', 'f4', False, '<'),
                                     ('f8', 'f8', False, '>'),
                                     ('ascii', 'f4', True, '=')):
        vert = np.empty(n, dtype=[(k, ftype) for k in
                                  ('x', 'y', 'z', 'nx', 'ny', 'nz', 'u',
                                   'v')] +
                        [(k, 'u1') for k in ('red', 'green', 'blue',
                                             'alpha')])
        for k, vals in zip(('x', 'y', 'z', 'nx', 'ny', 'nz', 'u', 'v'),
                           np.concatenate([pos, nrm, uv], 1).T):
            vert[k] = vals
        for k, vals in zip(('red', 'green', 'blue', 'alpha'), col.T):
            vert[k] = vals
        face = np.empty(len(tri), dtype=[('vertex_indices', 'i4', (3,))])
        face['vertex_indices'] = tri
        src = os.path.join(scratch, 'slots_%s.ply' % kind)
        plyfile.PlyData([plyfile.PlyElement.describe(vert, 'vertex'),
                         plyfile.PlyElement.describe(face, 'face')],
                        text=text, byte_order=order).write(src)
        # What the file holds, as numbers.
        back = plyfile.PlyData.read(src)['vertex'].data
        stored = np.stack([back[k].astype(float) for k in
                           ('x', 'y', 'z', 'u', 'v', 'nx', 'ny', 'nz')] +
                          [back[k].astype(float) / 255 for k in
                           ('red', 'green', 'blue', 'alpha')], 1)
        out = os.path.join(scratch, 'slots_%s.glb' % kind)
        name = '%s -> glb' % os.path.basename(src)
        problem = turn_quarter(quatrot, src, out)
        if problem:
            print('FAIL %s: %s' % (name, problem))
            failed += 1
            continue
        w = stored.copy()
        w[:, 0:3] = stored[:, 0:3] @ R.T
        n3 = stored[:, 5:8] @ R.T
        w[:, 5:8] = n3 / np.linalg.norm(n3, axis=1)[:, None]
        w[:, 4] = 1 - w[:, 4]
        w = f32(w)[tri]
        problem = corners_differ(w, f32(glb_corner_rows(out)))
        if problem:
            print('FAIL %s: %s' % (name, problem))
        passed += problem is None
        failed += problem is not None
    # The second half's vertices without colours, and a bad number there:
    # the line one reader in order names.
    for kind, kwargs, line, text in (
            ('colour', {'second_colours': False}, 1 + 9000 + 4499 + 1,
             'this vertex has no colour and an earlier one has'),
            ('number', {'bad_line': 17000}, 17000,
             "'three' is not a number")):
        src = os.path.join(scratch, 'split_%s.obj' % kind)
        split_obj(src, rng, **kwargs)
        out = os.path.join(scratch, 'split_%s.ply' % kind)
        r = subprocess.run([quatrot, '-r', QUARTER[0], '-o', out, src],
                           capture_output=True, text=True)
        expect = '%s: line %d: %s' % (src, line, text)
        if r.returncode == 0 or os.path.exists(out) or \
                expect not in r.stderr:
            print('FAIL split %s error: exit %d, %r (wanted %r)' % (
                kind, r.returncode, r.stderr.strip(), expect))
            failed += 1
        else:
            passed += 1
    return passed, failed


def pivot_cases(quatrot, scratch):
    """A Draco file (DracoPy's decoder reads it here) and an OBJ turned
    about their centre and centroid into PLY: the positions are
    R (p - c) + c, c from the input's own positions (the bounds' middle,
    the mean), within a float's rounding.  Returns (passed, failed)."""
    rng = np.random.default_rng(37)
    pts = rng.random((200, 3)) * (4, 2, 1) + (10, -3, 5)
    faces = np.array([(i, i + 1, i + 2) for i in range(198)])
    drc = os.path.join(scratch, 'pivot.drc')
    with open(drc, 'wb') as f:
        f.write(DracoPy.encode(pts.astype(np.float32).ravel(),
                               faces.ravel(), quantization_bits=14))
    obj = os.path.join(scratch, 'pivot.obj')
    with open(obj, 'w') as f:
        f.write(''.join('v %.6f %.6f %.6f\n' % tuple(p) for p in pts))
        f.write(''.join('f %d %d %d\n' % tuple(t + 1) for t in faces))
    passed = failed = 0
    R = GENERAL[1]
    for src, fmt in ((drc, 'drc'), (obj, 'obj')):
        p = read(src, fmt)[0]
        for pivot in ('center', 'centroid'):
            c = (p.min(axis=0) + p.max(axis=0)) / 2 if pivot == 'center' \
                else p.mean(axis=0)
            out = os.path.join(scratch, 'pivot_%s_%s.ply' % (fmt, pivot))
            r = subprocess.run([quatrot, '-q', GENERAL[0], '-p', pivot,
                                '-o', out, src], capture_output=True,
                               text=True)
            name = '%s -p %s -> ply' % (os.path.basename(src), pivot)
            if r.returncode != 0:
                problem = 'exit %d: %s' % (r.returncode, r.stderr.strip())
            else:
                # A face on a non-manifold edge gets vertices of its own
                # (said): the same points, each within a float's rounding.
                problem = same_points((p - c) @ R.T + c,
                                      ply_read(out)[0], False, 'positions')
            if problem:
                print('FAIL %s: %s' % (name, problem))
            passed += problem is None
            failed += problem is not None
    return passed, failed


def main():
    quatrot = os.path.abspath(sys.argv[1])
    corpus = sys.argv[2] if len(sys.argv) > 2 else None
    targets = [('obj', None), ('ply', 'ascii'), ('ply', 'binary'),
               ('off', None), ('stl', 'ascii'), ('stl', 'binary'),
               ('glb', None), ('gltf', None), ('drc', None)]
    gltf_targets = [t for t in targets if t[0] not in ('glb', 'gltf')]
    failed = passed = skipped = 0
    with tempfile.TemporaryDirectory() as scratch:
        glbs = {'all': [], 'glb': []}
        for src, fmt in samples(scratch, corpus):
            # A file quatrot refuses to rotate is not converted either.
            if subprocess.run([quatrot, '-n', '--quiet', '-r', 'x:90', src],
                              capture_output=True).returncode != 0:
                print('skip %s: refused as input' % src)
                skipped += 1
                continue
            for target, enc in (gltf_targets if fmt in ('gltf', 'glb-in')
                                else targets):
                # Within one format and encoding it is a rotation.
                if target == fmt and (enc is None or (fmt == 'ply' and
                                      enc == ply_encoding(src))):
                    continue
                for rot in (QUARTER, GENERAL):
                    try:
                        name, problem = check(quatrot, src, fmt, target,
                                              enc, rot, scratch, glbs)
                    except (ValueError, KeyError, IndexError,
                            UnicodeDecodeError, plyfile.PlyParseError,
                            worldspace.ReadError, worldspace.Skip) as e:
                        # An input our own readers cannot take.
                        print('skip %s -> %s: %s' % (src, target, e))
                        skipped += 1
                        continue
                    if problem:
                        print('FAIL %s: %s' % (name, problem))
                        failed += 1
                    else:
                        passed += 1
        for cases in (split_cases, pivot_cases):
            more, bad = cases(quatrot, scratch)
            passed += more
            failed += bad
        files = [f for _, f in glbs['glb']]
        reports = subprocess.run(['node', VALIDATE] + files,
                                 capture_output=True, text=True).stdout
        for (name, _), line in zip(glbs['glb'],
                                   reports.strip().split('\n')
                                   if len(files) > 1 else [reports]):
            rep = json.loads(line)
            if rep.get('numErrors', 1) or rep.get('numWarnings', 1):
                print('FAIL %s: validator: %s' % (name, rep.get('issues',
                                                              rep)))
                failed += 1
    print('convert: %d passed, %d failed, %d skipped' % (passed, failed,
                                                         skipped))
    return 1 if failed else 0


if __name__ == '__main__':
    sys.exit(main())
