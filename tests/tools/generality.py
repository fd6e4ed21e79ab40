#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
# Generality on purpose: runs crease-cli synth on a few pairs as they are and again with
# one photo (or the source pair) rotated, scaled, cropped, padded, relit, mirrored or its
# landmarks jittered, maps each result back onto the untouched pair's frame where the
# change was geometric, and compares it with the untouched result (grey levels over the
# target's face), besides the report's CorD, folds and range figures. Writes a TSV, a
# summary and, per pair, a sheet of 100 % mouth crops (untouched first).
#
# Usage: generality.py CREASE_CLI FACES_DIR OUT_DIR [SOURCE:TARGET ...]
# FACES_DIR as for cross-pairs.sh (neutral/ID.jpg, smiling/ID.jpg, smiling/ID.labels.png,
# .pts beside them). Needs PIL and numpy.

import json
import math
import os
import random
import subprocess
import sys

import numpy as np
from PIL import Image, ImageDraw

# The 68-point scheme's left-right pairs, for a mirrored photo.
MIRROR = (list(range(16, -1, -1)) + list(range(26, 16, -1)) + [27, 28, 29, 30]
          + [35, 34, 33, 32, 31] + [45, 44, 43, 42, 47, 46] + [39, 38, 37, 36, 41, 40]
          + [54, 53, 52, 51, 50, 49, 48, 59, 58, 57, 56, 55]
          + [64, 63, 62, 61, 60, 67, 66, 65])


def read_pts(path):
    lines = open(path).read().split('{')[1].split('}')[0].split()
    v = [float(x) for x in lines]
    return np.array(v).reshape(-1, 2)


def write_pts(path, pts):
    with open(path, 'w') as f:
        f.write('version: 1\nn_points: %d\n{\n' % len(pts))
        for x, y in pts:
            f.write('%.3f %.3f\n' % (x, y))
        f.write('}\n')


class Photo:
    def __init__(self, image, pts, labels=None, fmt=('png', {})):
        self.image, self.pts, self.labels, self.fmt = image, pts, labels, fmt


def affine(photo, m, size, fill=(128, 128, 128)):
    """@photo moved by the 2x3 matrix @m (new = m @ [x y 1]) onto a frame of @size."""
    a = np.vstack([m, [0, 0, 1]])
    inv = np.linalg.inv(a)[:2].flatten().tolist()
    img = photo.image.transform(size, Image.AFFINE, inv, resample=Image.BICUBIC, fillcolor=fill)
    lab = None
    if photo.labels is not None:
        lab = photo.labels.transform(size, Image.AFFINE, inv, resample=Image.NEAREST, fillcolor=0)
    pts = photo.pts @ m[:, :2].T + m[:, 2]
    return Photo(img, pts, lab), a


def rotate(photo, deg):
    w, h = photo.image.size
    c = photo.pts.mean(axis=0)
    t = math.radians(deg)
    r = np.array([[math.cos(t), -math.sin(t)], [math.sin(t), math.cos(t)]])
    m = np.hstack([r, (c - r @ c)[:, None]])
    return affine(photo, m, (w, h))


def scale(photo, s):
    w, h = photo.image.size
    m = np.array([[s, 0, 0], [0, s, 0]], float)
    return affine(photo, m, (round(w * s), round(h * s)))


def crop_tight(photo):
    lo, hi = photo.pts.min(axis=0), photo.pts.max(axis=0)
    margin = 0.12 * (hi - lo)
    x0, y0 = np.floor(lo - margin).astype(int)
    x1, y1 = np.ceil(hi + margin).astype(int)
    x0, y0 = max(x0, 0), max(y0, 0)
    m = np.array([[1, 0, -x0], [0, 1, -y0]], float)
    return affine(photo, m, (x1 - x0, y1 - y0))


def pad(photo, factor):
    w, h = photo.image.size
    W, H = round(w * factor), round(h * factor)
    m = np.array([[1, 0, (W - w) * 0.3], [0, 1, (H - h) * 0.6]], float)
    return affine(photo, m, (W, H))


def mirror(photo):
    w, h = photo.image.size
    m = np.array([[-1, 0, w - 1], [0, 1, 0]], float)
    out, a = affine(photo, m, (w, h))
    out.pts = out.pts[MIRROR]
    return out, a


def relight(photo, fn):
    x = np.asarray(photo.image.convert('RGB'), np.float64)
    y = np.clip(fn(x), 0, 255).round().astype(np.uint8)
    return Photo(Image.fromarray(y), photo.pts.copy(), photo.labels), None


def jitter(photo, px, seed):
    rnd = random.Random(seed)
    d = np.array([[rnd.uniform(-px, px), rnd.uniform(-px, px)] for _ in photo.pts])
    return Photo(photo.image, photo.pts + d, photo.labels), None


def stored(photo, mode=None, ext='png', **kw):
    """@photo as a file of another kind: another pixel mode (greyscale, CMYK, palette,
    16-bit) or JPEG with @kw as PIL's save options."""
    img = photo.image if mode is None else photo.image.convert(mode)
    return Photo(img, photo.pts.copy(), photo.labels, (ext, kw)), None


def with_alpha(photo):
    """RGBA, opaque over the face, a transparent band along the top."""
    img = photo.image.convert('RGBA')
    a = np.full(img.size[::-1], 255, np.uint8)
    a[:max(4, img.size[1] // 20)] = 0
    img.putalpha(Image.fromarray(a))
    return Photo(img, photo.pts.copy(), photo.labels), None


def grey16(photo):
    y = np.asarray(photo.image.convert('L'), np.uint16) * 257
    return Photo(Image.fromarray(y), photo.pts.copy(), photo.labels), None


def noisy(photo, sigma, seed):
    x = np.asarray(photo.image.convert('RGB'), np.float64)
    x = x + np.random.default_rng(seed).normal(0, sigma, x.shape)
    return Photo(Image.fromarray(np.clip(x, 0, 255).round().astype(np.uint8)), photo.pts.copy(),
                 photo.labels), None


def blurred(photo, radius):
    from PIL import ImageFilter
    return Photo(photo.image.filter(ImageFilter.GaussianBlur(radius)), photo.pts.copy(),
                 photo.labels), None


LIGHT = {
    'tn darker (x0.55)': lambda x: 0.55 * x,
    'tn brighter (gamma 0.6)': lambda x: 255 * (x / 255) ** 0.6,
    'tn low contrast': lambda x: 128 + 0.5 * (x - 128),
    'tn warm cast': lambda x: x * np.array([1.12, 1.0, 0.8]),
    'tn overexposed (x1.6)': lambda x: 1.6 * x,
}
# A greyscale target's result is compared with the untouched one's luma.
GREY = ('tn greyscale JPEG', 'tn 16-bit grey PNG')
KIND = {
    'tn JPEG quality 20': lambda p: stored(p, None, 'jpg', quality=20),
    'tn progressive JPEG': lambda p: stored(p, None, 'jpg', quality=90, progressive=True),
    'tn greyscale JPEG': lambda p: stored(p, 'L', 'jpg', quality=92),
    'tn 16-bit grey PNG': grey16,
    'tn CMYK JPEG': lambda p: stored(p, 'CMYK', 'jpg', quality=92),
    'tn palette PNG': lambda p: stored(p, 'P'),
    'tn RGBA PNG': with_alpha,
    'tn sensor noise 8': lambda p: noisy(p, 8.0, 5),
    'tn blurred 2 px': lambda p: blurred(p, 2.0),
    'tn scaled 0.25': lambda p: scale(p, 0.25),
}
TARGET = {
    'tn rotated +12 deg': lambda p: rotate(p, 12),
    'tn rotated -25 deg': lambda p: rotate(p, -25),
    'tn scaled 0.5': lambda p: scale(p, 0.5),
    'tn scaled 1.7': lambda p: scale(p, 1.7),
    'tn cropped to the face': crop_tight,
    'tn padded 2.2x': lambda p: pad(p, 2.2),
    **{k: (lambda f: lambda p: relight(p, f))(f) for k, f in LIGHT.items()},
    'tn landmarks jittered 2 px': lambda p: jitter(p, 2.0, 7),
    **KIND,
}
SOURCE = {
    'source pair rotated -10 deg': lambda p: rotate(p, -10),
    'source pair scaled 0.6': lambda p: scale(p, 0.6),
    'all three mirrored': mirror,
    'se brighter (x1.12)': None,
    'se landmarks jittered 2 px': None,
}


def load(faces, kind, ident, labels=False):
    d = os.path.join(faces, kind)
    img = Image.open(os.path.join(d, ident + '.jpg')).convert('RGB')
    lab = Image.open(os.path.join(d, ident + '.labels.png')) if labels else None
    return Photo(img, read_pts(os.path.join(d, ident + '.pts')), lab)


def save(photo, d, name):
    ext, kw = photo.fmt
    path = os.path.join(d, name + '.' + ext)
    photo.image.save(path, **kw)
    write_pts(os.path.join(d, name + '.pts'), photo.pts)
    if photo.labels is not None:
        photo.labels.save(os.path.join(d, name + '.labels.png'))
    return path


def synth(cli, d, sn, se, tn, name):
    out = os.path.join(d, name + '.result.png')
    rep = os.path.join(d, name + '.json')
    run = subprocess.run([cli, 'synth', '--source-neutral=' + sn, '--source-expression=' + se,
                          '--target-neutral=' + tn,
                          '--regions=' + os.path.splitext(se)[0] + '.labels.png', '-o', out, '--report=' + rep],
                         capture_output=True, text=True)
    if run.returncode != 0:
        return None, None, run.stderr.strip().split('\n')[-1]
    return Image.open(out).convert('RGB'), json.load(open(rep)), ''


def face_mask(pts, size):
    m = Image.new('L', size, 0)
    hull = [tuple(p) for p in pts[list(range(17)) + list(range(26, 16, -1))]]
    ImageDraw.Draw(m).polygon(hull, fill=1)
    return np.asarray(m, bool)


def back(result, a, size):
    """@result (on the moved target's frame) mapped back onto the untouched frame."""
    if a is None:
        return result
    return result.transform(size, Image.AFFINE, a[:2].flatten().tolist(), resample=Image.BICUBIC)


def mouth_box(pts, a=None):
    if a is not None:
        pts = pts @ a[:2, :2].T + a[:2, 2]
    c = pts[48:60].mean(axis=0)
    iod = np.linalg.norm(pts[36:42].mean(axis=0) - pts[42:48].mean(axis=0))
    h = 0.9 * iod
    return [int(c[0] - h), int(c[1] - 0.75 * h), int(c[0] + h), int(c[1] + 0.55 * h)]


def figures(rep):
    rng = rep.get('range', {})
    out = [r for r, v in rng.items() if v['outside'] > 0.002]
    return rep['cord']['overall'], rep['cord_mapped']['overall'], out, \
        rep['mesh']['inverted'], rep['mesh']['min_angle_deg']


def chroma(img, mask):
    """The mean spread of the channels over the face: 0 for a grey result."""
    x = np.asarray(img.convert('RGB'), np.float64)
    return (x.max(axis=2) - x.min(axis=2))[mask].mean()


def luma(rgb):
    y = rgb @ np.array([0.299, 0.587, 0.114])
    return np.repeat(y[..., None], 3, axis=2)


def run_pair(cli, faces, out, s, t):
    d = os.path.join(out, '%s-on-%s' % (s, t))
    os.makedirs(d, exist_ok=True)
    sn, se, tn = load(faces, 'neutral', s), load(faces, 'smiling', s, True), load(faces, 'neutral', t)
    base_paths = (save(sn, d, 'sn'), save(se, d, 'se'), save(tn, d, 'tn'))
    base, base_rep, err = synth(cli, d, *base_paths, 'base')
    if base is None:
        return [(s, t, 'untouched', 'failed: ' + err)], []
    mask = face_mask(tn.pts, tn.image.size)
    bx = mouth_box(tn.pts)
    crops = [('untouched', base.crop(bx))]
    rows = [(s, t, 'untouched', 'ok', *figures(base_rep), 0.0, 0.0, chroma(base, mask))]
    ref = np.asarray(base, np.float64)
    cases = [(k, f, 'tn') for k, f in TARGET.items()] + [(k, f, 'src') for k, f in SOURCE.items()]
    for i, (what, fn, role) in enumerate(cases):
        name = 'case%02d' % i
        a = None
        p_sn, p_se, p_tn = base_paths
        if role == 'tn' or what.startswith('all'):
            moved, a = fn(tn)
            p_tn = save(moved, d, name + '-tn')
        if what.startswith('se brighter'):
            p_se = save(relight(se, lambda x: 1.12 * x)[0], d, name + '-se')
        elif what.startswith('se landmarks'):
            p_se = save(jitter(se, 2.0, 11)[0], d, name + '-se')
        elif role == 'src':
            m_sn, _ = fn(sn)
            m_se, _ = fn(se)
            p_sn, p_se = save(m_sn, d, name + '-sn'), save(m_se, d, name + '-se')
        res, rep, err = synth(cli, d, p_sn, p_se, p_tn, name)
        if res is None:
            rows.append((s, t, what, 'failed: ' + err))
            continue
        crops.append((what, res.crop(mouth_box(tn.pts, a))))
        # A relit target's result against the untouched result relit the same way.
        want = np.clip(LIGHT[what](ref), 0, 255).round() if what in LIGHT else ref
        if what in GREY:
            want = luma(ref)
        got = np.asarray(back(res, a, base.size), np.float64)
        delta = np.abs(got - want).mean(axis=2)[mask]
        diff, p99 = delta.mean(), np.percentile(delta, 99)
        rows.append((s, t, what, 'ok', *figures(rep), diff, p99,
                     chroma(back(res, a, base.size), mask)))
    return rows, crops


def sheet(crops, path, per_row=4):
    """The crops at 100 % (each labelled), @per_row to a row."""
    tiles = crops
    height = max(c.size[1] for _, c in crops)
    width = max(sum(t.size[0] + 4 for _, t in tiles[i:i + per_row])
                for i in range(0, len(tiles), per_row))
    rows = (len(tiles) + per_row - 1) // per_row
    out = Image.new('RGB', (width, rows * (height + 18)), (255, 255, 255))
    draw = ImageDraw.Draw(out)
    for r in range(rows):
        x = 0
        for what, t in tiles[r * per_row:(r + 1) * per_row]:
            y = r * (height + 18)
            draw.text((x + 2, y + 3), what, fill=(0, 0, 0))
            out.paste(t, (x, y + 16))
            x += t.size[0] + 4
    out.save(path)


def main():
    cli, faces, out = sys.argv[1:4]
    pairs = [a.split(':') for a in sys.argv[4:]] or [('119', '002'), ('092', '136'),
                                                     ('136', '002'), ('002', '119')]
    os.makedirs(out, exist_ok=True)
    all_rows = []
    for s, t in pairs:
        rows, crops = run_pair(cli, faces, out, s, t)
        all_rows += rows
        if crops:
            sheet(crops, os.path.join(out, 'crops-%s-on-%s.png' % (s, t)))
    with open(os.path.join(out, 'generality.tsv'), 'w') as f:
        f.write('source\ttarget\tcase\tstatus\tcord\tcord_folds\toutside\tinverted\t'
                'min_angle\tmean_diff\tp99_diff\tchroma\n')
        for r in all_rows:
            f.write('\t'.join(str(x) for x in r) + '\n')
    for r in all_rows:
        if r[3] != 'ok':
            print('%s -> %s  %-30s %s' % r[:4])
            continue
        print('%s -> %s  %-30s CorD %.4f folds %.4f outside %-8s inv %d angle %5.2f  '
              'diff mean %.2f p99 %.1f chroma %.1f'
              % (r[0], r[1], r[2], r[4], r[5], ','.join(r[6]) or '-', r[7], r[8] or 0, r[9],
                 r[10], r[11]))


if __name__ == '__main__':
    main()
