#!/usr/bin/env python3
"""One road-cell block through every HLOD level, side by side (issue 6, item 7).

For each tileset given (one row each) and each level 0..N (one column each), `citylod render` draws the
tileset with --max-draw-level L and a huge --tau, so every node that can be drawn at level <= L is drawn at
the coarsest such level, from a camera close to one block. The images are composed into one PNG with
nothing but the Python standard library (zlib + struct: PNG decode/encode of 8-bit RGB/RGBA).

  tools/generalize_block_levels.py --citylod build/tools/citylod/citylod --out docs/images/x.png \
      --camera ex,ey,ez,tx,ty,tz --levels 0,1,2,3,4 --row default=/tmp/t_default --row roof=/tmp/t_roof
"""
import argparse
import os
import struct
import subprocess
import sys
import tempfile
import zlib


def read_png(path):
    data = open(path, 'rb').read()
    if data[:8] != b'\x89PNG\r\n\x1a\n':
        sys.exit(f'{path}: not a PNG')
    pos, idat, width = 8, b'', None
    while pos < len(data):
        (length,) = struct.unpack('>I', data[pos:pos + 4])
        kind, body = data[pos + 4:pos + 8], data[pos + 8:pos + 8 + length]
        pos += 12 + length
        if kind == b'IHDR':
            width, height, depth, ctype, _, _, interlace = struct.unpack('>IIBBBBB', body)
            if depth != 8 or ctype not in (2, 6) or interlace:
                sys.exit(f'{path}: only 8-bit RGB/RGBA non-interlaced PNGs are supported')
            channels = 3 if ctype == 2 else 4
        elif kind == b'IDAT':
            idat += body
        elif kind == b'IEND':
            break
    raw = zlib.decompress(idat)
    stride = width * channels
    out = bytearray()
    prev = bytearray(stride)
    i = 0
    for _ in range(height):
        f = raw[i]
        line = bytearray(raw[i + 1:i + 1 + stride])
        i += 1 + stride
        for x in range(stride):
            a = line[x - channels] if x >= channels else 0
            b = prev[x]
            c = prev[x - channels] if x >= channels else 0
            if f == 1:
                line[x] = (line[x] + a) & 255
            elif f == 2:
                line[x] = (line[x] + b) & 255
            elif f == 3:
                line[x] = (line[x] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                pr = a if pa <= pb and pa <= pc else (b if pb <= pc else c)
                line[x] = (line[x] + pr) & 255
        prev = line
        out += line if channels == 3 else bytes(line[i] for i in range(stride) if i % 4 != 3)
    return width, height, bytes(out)


def write_png(path, width, height, rgb):
    rows = b''.join(b'\x00' + rgb[y * width * 3:(y + 1) * width * 3] for y in range(height))

    def chunk(kind, body):
        return struct.pack('>I', len(body)) + kind + body + struct.pack('>I', zlib.crc32(kind + body) & 0xffffffff)

    png = (b'\x89PNG\r\n\x1a\n' + chunk(b'IHDR', struct.pack('>IIBBBBB', width, height, 8, 2, 0, 0, 0)) +
           chunk(b'IDAT', zlib.compress(rows, 9)) + chunk(b'IEND', b''))
    tmp = path + '.tmp'
    with open(tmp, 'wb') as f:
        f.write(png)
    os.replace(tmp, path)  # atomic: a reader never sees half a picture


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('--citylod', required=True)
    ap.add_argument('--out', required=True)
    ap.add_argument('--camera', required=True, help='eye,target as for citylod render --camera')
    ap.add_argument('--levels', default='0,1,2,3,4')
    ap.add_argument('--row', action='append', required=True, help='label=tileset folder')
    ap.add_argument('--width', type=int, default=320)
    ap.add_argument('--height', type=int, default=240)
    ap.add_argument('--extra', default='', help='more render options, space separated')
    args = ap.parse_args()
    levels = [int(x) for x in args.levels.split(',')]
    gap = 4
    tiles = []
    with tempfile.TemporaryDirectory() as tmp:
        for row in args.row:
            label, tileset = row.split('=', 1)
            line = []
            for level in levels:
                png = os.path.join(tmp, f'{label}-{level}.png')
                cmd = [args.citylod, 'render', tileset, '--camera', args.camera, '--max-draw-level', str(level),
                       '--tau', '100000', '--width', str(args.width), '--height', str(args.height), '-o', png]
                cmd += args.extra.split()
                print(' '.join(cmd), flush=True)
                subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
                line.append(read_png(png))
            tiles.append(line)
    w, h = tiles[0][0][0], tiles[0][0][1]
    cols, rows = len(levels), len(tiles)
    width, height = cols * w + (cols - 1) * gap, rows * h + (rows - 1) * gap
    canvas = bytearray(b'\xff' * (width * height * 3))
    for r, line in enumerate(tiles):
        for c, (tw, th, px) in enumerate(line):
            for y in range(th):
                dst = ((r * (h + gap) + y) * width + c * (w + gap)) * 3
                canvas[dst:dst + tw * 3] = px[y * tw * 3:(y + 1) * tw * 3]
    write_png(args.out, width, height, bytes(canvas))
    print(f'{args.out}: {width}x{height}')


if __name__ == '__main__':
    main()
