# Build a unit-radius icosphere STL (subdivision 2 -> 320 triangles) and a UV sphere STL.
import os
import numpy as np
from stl import mesh

HERE = os.path.dirname(os.path.abspath(__file__))
os.makedirs(os.path.join(HERE, 'Sphere/Mesh/Visual'), exist_ok=True)

def icosphere(n_sub):
    t = (1 + 5 ** 0.5) / 2
    v = [(-1, t, 0), (1, t, 0), (-1, -t, 0), (1, -t, 0), (0, -1, t), (0, 1, t), (0, -1, -t), (0, 1, -t),
         (t, 0, -1), (t, 0, 1), (-t, 0, -1), (-t, 0, 1)]
    v = [np.array(p, float) / np.linalg.norm(p) for p in v]
    f = [(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11), (1, 5, 9), (5, 11, 4), (11, 10, 2), (10, 7, 6),
         (7, 1, 8), (3, 9, 4), (3, 4, 2), (3, 2, 6), (3, 6, 8), (3, 8, 9), (4, 9, 5), (2, 4, 11), (6, 2, 10),
         (8, 6, 7), (9, 8, 1)]
    for _ in range(n_sub):
        cache = {}
        def mid(a, b):
            k = (min(a, b), max(a, b))
            if k not in cache:
                m = v[a] + v[b]; v.append(m / np.linalg.norm(m)); cache[k] = len(v) - 1
            return cache[k]
        nf = []
        for a, b, c in f:
            ab, bc, ca = mid(a, b), mid(b, c), mid(c, a)
            nf += [(a, ab, ca), (b, bc, ab), (c, ca, bc), (ab, bc, ca)]
        f = nf
    return np.array(v), np.array(f)

def uvsphere(nlat=16, nlon=32):
    verts = [np.array([0, 0, 1.0])]
    for i in range(1, nlat):
        th = np.pi * i / nlat
        for j in range(nlon):
            ph = 2 * np.pi * j / nlon
            verts.append(np.array([np.sin(th) * np.cos(ph), np.sin(th) * np.sin(ph), np.cos(th)]))
    verts.append(np.array([0, 0, -1.0]))
    V = np.array(verts); F = []
    idx = lambda i, j: 1 + (i - 1) * nlon + (j % nlon)
    for j in range(nlon):
        F.append((0, idx(1, j), idx(1, j + 1)))
    for i in range(1, nlat - 1):
        for j in range(nlon):
            a, b, c, d = idx(i, j), idx(i, j + 1), idx(i + 1, j), idx(i + 1, j + 1)
            F += [(a, c, d), (a, d, b)]
    S = len(V) - 1
    for j in range(nlon):
        F.append((S, idx(nlat - 1, j + 1), idx(nlat - 1, j)))
    return V, np.array(F)

def save(V, F, path):
    m = mesh.Mesh(np.zeros(len(F), dtype=mesh.Mesh.dtype))
    for i, tri in enumerate(F):
        m.vectors[i] = V[tri]
    m.save(path)
    print(path, 'triangles', len(F), 'vertex extent min', V.min(0), 'max', V.max(0))

V, F = icosphere(2); save(V, F, os.path.join(HERE, 'Sphere/Mesh/Visual/Sphere.stl'))
V, F = uvsphere(); save(V, F, os.path.join(HERE, 'Sphere/Mesh/Visual/SphereUV.stl'))
