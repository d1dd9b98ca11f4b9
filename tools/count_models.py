#!/usr/bin/env python3
# Counts "models" (edge-connected pieces, positions welded) and triangles of a citylod tileset's nodes
# at one level or at the root, from the GLBs: the model counts of docs/benchmarks.md, "Facet counts per
# scale on a generated block". Usage: tools/count_models.py TILESET LEVEL|root
import json, os, struct, sys
def mesh(path):  # triangles of a citylod GLB (one primitive per mesh, float positions, integer indices)
    b = open(path, 'rb').read(); n = struct.unpack_from('<I', b, 12)[0]; g = json.loads(b[20:20 + n]); data = b[28 + n:]
    def read(i):
        a = g['accessors'][i]; v = g['bufferViews'][a['bufferView']]; k = {'SCALAR': 1, 'VEC3': 3}[a['type']]
        f = {5126: 'f', 5125: 'I', 5123: 'H'}[a['componentType']]; o = v.get('byteOffset', 0) + a.get('byteOffset', 0)
        return [struct.unpack_from('<' + f * k, data, o + j * v.get('byteStride', k * struct.calcsize(f))) for j in range(a['count'])]
    tris = []
    for m in g['meshes']:
        for p in m['primitives']:
            pos = [tuple(round(c, 4) for c in q) for q in read(p['attributes']['POSITION'])]; idx = [i[0] for i in read(p['indices'])]
            tris += [(pos[idx[t]], pos[idx[t + 1]], pos[idx[t + 2]]) for t in range(0, len(idx), 3)]
    return tris
def pieces(tris):  # edge-connected pieces, positions welded
    up = list(range(len(tris))); first = {}
    def find(x):
        while up[x] != x: up[x] = up[up[x]]; x = up[x]
        return x
    for i, (a, b, c) in enumerate(tris):
        for e in ((a, b), (b, c), (c, a)):
            k = (min(e), max(e)); j = first.setdefault(k, i); up[find(i)] = find(j)
    return len({find(i) for i in range(len(tris))})
if len(sys.argv) != 3: sys.exit('usage: tools/count_models.py TILESET_DIR LEVEL|root')
out, level = sys.argv[1], sys.argv[2]  # level: a number (its nodes vs their children) or 'root' (vs all leaves)
def tiles(t):
    yield t
    for c in t.get('children', []): yield from tiles(c)
root = json.load(open(os.path.join(out, 'tileset.json')))['root']
stat = lambda ts: [sum(x) for x in zip(*[(len(m), pieces(m)) for m in (mesh(os.path.join(out, t['content']['uri'])) for t in ts)])]
nodes = [root] if level == 'root' else [t for t in tiles(root) if t.get('children') and t['extras']['citylod']['level'] == int(level)]
inputs = [t for t in tiles(root) if not t.get('children')] if level == 'root' else [c for t in nodes for c in t['children']]
(ot, om), (it, im) = stat(nodes), stat(inputs)
print(f'{len(nodes)} nodes: input {im} models {it} triangles -> {om} models {ot} triangles ({100 * ot / it:.1f} %)')
