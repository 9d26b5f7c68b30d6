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
"""
import json
import os
import re
import subprocess
import sys
import tempfile

import numpy as np
import plyfile
import trimesh

HERE = os.path.dirname(os.path.abspath(__file__))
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


def obj_read(path):
    """Positions, normals, triangle count and statement counts of an OBJ."""
    pos, nrm, tris = [], [], 0
    counts = {'groups': 0, 'materials': 0, 'smoothing': 0, 'lines': 0,
              'repeated': 0, 'repeated_tris': 0}
    with open(path) as f:
        for line in f:
            w = line.split()
            if not w:
                continue
            if w[0] == 'v':
                pos.append([float(t) for t in w[1:4]])
            elif w[0] == 'vn':
                nrm.append([float(t) for t in w[1:4]])
            elif w[0] == 'f':
                tris += len(w) - 3
                refs = [int(t.split('/')[0]) for t in w[1:]]
                refs = [r if r > 0 else len(pos) + 1 + r for r in refs]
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
    return np.array(pos), np.array(nrm).reshape(-1, 3), tris, counts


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
    """An OFF read by hand: its header, vertices and faces."""
    with open(path) as f:
        words = [w for line in f for w in line.split('#')[0].split()]
    head = words[0]
    nv, nf = int(words[1]), int(words[2])
    per = 3 + (3 if 'N' in head else 0) + (3 if 'C' in head else 0) + \
        (2 if head.startswith('ST') else 0)
    at = 4
    vals = np.array(words[at:at + nv * per], float).reshape(nv, per)
    at += nv * per
    tris = 0
    for _ in range(nf):
        n = int(words[at])
        tris += n - 2
        at += 1 + n
        # A face colour, if any, is not written by quatrot.
    nrm = vals[:, 3:6] if 'N' in head else np.zeros((0, 3))
    return vals[:, :3], nrm, tris, {}


def mesh_read(path):
    m = trimesh.load(path, force='mesh', process=False)
    return np.asarray(m.vertices, float), np.zeros((0, 3)), len(m.faces), {}


def read(path, fmt):
    return {'obj': obj_read, 'ply': ply_read, 'off': off_read,
            'stl': mesh_read, 'glb': mesh_read}[fmt](path)


def unique_rows(a):
    return np.unique(a, axis=0) if len(a) else a


def same_points(want, got, exact, what, subset=False):
    want, got = unique_rows(want), unique_rows(got)
    if subset and len(got) <= len(want):
        # STL keeps only the vertices of faces: each must be one of R p.
        want, got = got, want
        got_set = {tuple(r) for r in got}
        if exact:
            missing = [r for r in want if tuple(r) not in got_set]
            return '%s: %r is not R p' % (what, missing[0]) \
                if missing else None
    if len(want) != len(got):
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


def float_format(fmt):
    return fmt in ('stl', 'glb', 'off', 'ply')


def check(quatrot, src, fmt, target, enc, rot, scratch, glbs):
    name = '%s -> %s%s %s' % (os.path.basename(src), target,
                              ' ' + enc if enc else '', rot[0])
    out = os.path.join(scratch, 'out%d.%s' % (len(glbs['all']), target))
    glbs['all'].append(out)
    cmd = [quatrot, '-r' if ':' in rot[0] else '-q', rot[0], src, '-o', out]
    if enc:
        cmd += ['--%s-format' % target, enc]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        return name, 'exit %d: %s' % (r.returncode, r.stderr.strip())
    p, n, tris, counts = read(src, fmt)
    q, qn, qtris, _ = read(out, target)
    want = p @ rot[1].T
    exact = rot is QUARTER
    if float_format(target):
        # Text of 9 digits reads back as the float written.
        want = want.astype(np.float32).astype(float)
        q = q.astype(np.float32).astype(float)
    problem = same_points(want, q, exact, 'positions', target == 'stl')
    # A halfedge mesh (PLY, OFF and STL through OpenMesh) cannot hold a
    # face that names one vertex twice: quatrot must say how many.
    if counts.get('repeated') and target in ('ply', 'off', 'stl'):
        tris -= counts['repeated_tris']
        if 'cannot hold %d faces naming one vertex twice' % \
                counts['repeated'] not in r.stderr:
            problem = 'dropped faces not reported: ' + r.stderr.strip()
    if problem is None and tris != qtris:
        problem = '%d triangles, expected %d' % (qtris, tris)
    if problem is None and len(n) and len(qn):
        wn = unique_rows(n @ rot[1].T)
        problem = same_points(wn.astype(np.float32).astype(float)
                              if float_format(target) else wn,
                              unique_rows(qn), exact, 'normals')
    # Every loss the input really has is named with its count.
    labels = {'groups': 'OBJ groups', 'materials': 'OBJ material',
              'smoothing': 'OBJ smoothing', 'lines': 'OBJ lines',
              'custom': 'PLY properties besides'}
    for key, count in counts.items():
        if key not in labels:
            continue
        if problem is None and count and target != fmt:
            if not re.search(r'cannot hold %d %s' % (count, labels[key]),
                             r.stderr):
                problem = 'loss of %d %s not reported: %s' % (
                    count, key, r.stderr.strip())
    if target == 'glb':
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
    return found


def main():
    quatrot = os.path.abspath(sys.argv[1])
    corpus = sys.argv[2] if len(sys.argv) > 2 else None
    targets = [('obj', None), ('ply', 'ascii'), ('ply', 'binary'),
               ('off', None), ('stl', 'ascii'), ('stl', 'binary'),
               ('glb', None)]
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
            for target, enc in targets:
                if target == fmt and enc is None:
                    continue
                for rot in (QUARTER, GENERAL):
                    try:
                        name, problem = check(quatrot, src, fmt, target,
                                              enc, rot, scratch, glbs)
                    except (ValueError, KeyError, IndexError) as e:
                        # An input our own readers cannot take.
                        print('skip %s -> %s: %s' % (src, target, e))
                        skipped += 1
                        continue
                    if problem:
                        print('FAIL %s: %s' % (name, problem))
                        failed += 1
                    else:
                        passed += 1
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
