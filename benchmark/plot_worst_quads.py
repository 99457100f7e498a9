#!/usr/bin/python3
# usage: plot_worst_quads.py OUT.png ELEVATION AZIMUTH LABEL MESH.obj [LABEL MESH.obj ...] (the meshes in one pose,
# e.g. from daqm remesh --poses-out; y up). Made doc/images/untangling-horse-pose4.png.
# Two quad meshes in one pose side by side; quads with scaled Jacobian < 0.2 in that pose red, folded (<= 0) dark red.
import sys, numpy as np, matplotlib
matplotlib.use('Agg')
import matplotlib.pyplot as plt
from mpl_toolkits.mplot3d.art3d import Poly3DCollection
def read(f):
    V, Q = [], []
    for l in open(f):
        if l.startswith('v '): V.append(list(map(float, l.split()[1:4])))
        elif l.startswith('f '): Q.append([int(t.split('/')[0]) - 1 for t in l.split()[1:]])
    return np.array(V), np.array([q for q in Q if len(q) == 4])
def sj(P):
    n = np.cross(P[:, 2] - P[:, 0], P[:, 3] - P[:, 1]); n /= np.linalg.norm(n, axis=1, keepdims=True) + 1e-300
    s = []
    for i in range(4):
        e1 = P[:, (i + 1) % 4] - P[:, i]; e2 = P[:, (i + 3) % 4] - P[:, i]
        s.append(np.einsum('ij,ij->i', np.cross(e1, e2), n) / (np.linalg.norm(e1, axis=1) * np.linalg.norm(e2, axis=1) + 1e-300))
    return np.min(np.array(s), axis=0)
out, elev, azim = sys.argv[1], float(sys.argv[2]), float(sys.argv[3])
pairs = [(sys.argv[i], sys.argv[i + 1]) for i in range(4, len(sys.argv), 2)]
fig = plt.figure(figsize=(8 * len(pairs), 8))
for k, (label, f) in enumerate(pairs):
    V, Q = read(f); V = V[:, [0, 2, 1]] * [1, -1, 1]; P = V[Q]; s = sj(P)
    ax = fig.add_subplot(1, len(pairs), k + 1, projection='3d')
    light = np.array([0.3, 0.5, 0.8]); light /= np.linalg.norm(light)
    n = np.cross(P[:, 2] - P[:, 0], P[:, 3] - P[:, 1]); n /= np.linalg.norm(n, axis=1, keepdims=True) + 1e-300
    shade = 0.35 + 0.65 * np.abs(n @ light)
    col = np.stack([shade * 0.85, shade * 0.85, shade * 0.9, np.ones_like(shade)], axis=1)
    col[s < 0.2] = [1.0, 0.2, 0.1, 1]; col[s <= 0] = [0.55, 0.0, 0.0, 1]
    pc = Poly3DCollection(P, facecolors=col, edgecolors=(0.1, 0.1, 0.1, 0.5), linewidths=0.15)
    ax.add_collection3d(pc)
    c = V.mean(0); r = (V.max(0) - V.min(0)).max() / 2
    ax.set_xlim(c[0] - r, c[0] + r); ax.set_ylim(c[1] - r, c[1] + r); ax.set_zlim(c[2] - r, c[2] + r)
    ax.view_init(elev=elev, azim=azim); ax.set_axis_off()
    ax.set_title('%s: %d quads below 0.2, %d folded' % (label, (s < 0.2).sum(), (s <= 0).sum()))
plt.subplots_adjust(top=0.92); plt.savefig(out, dpi=90, bbox_inches='tight', pad_inches=0.1)
