#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
# Prints the mean 68-point shape table of src/core/crease-mean-shape.c from the .pts files
# of the Face Research Lab London Set: each set is similarity-normalised so that its eye
# centres land at (-0.5, 0) and (0.5, 0), then the sets are averaged.
# Usage: mean-shape.py FACES/*/*.pts (e.g. tests/data/faces, or the whole London set)
import sys

def read_pts(path):
    lines = open(path).read().split('\n')
    start = lines.index('{') + 1
    pts = [complex(*map(float, l.split())) for l in lines[start:start + 68]]
    assert len(pts) == 68
    return [p - (1 + 1j) for p in pts]        # 1-based on disk

def mean(pts):
    return sum(pts) / len(pts)

paths = sys.argv[1:]
acc = [0j] * 68
for path in paths:
    pts = read_pts(path)
    er, el = mean(pts[36:42]), mean(pts[42:48])
    # z -> (z - m) / (el - er) is a similarity (no reflection) taking er to -0.5, el to 0.5.
    acc = [a + (p - (er + el) / 2) / (el - er) for a, p in zip(acc, pts)]
shape = [a / len(paths) for a in acc]
print('/* mean of %d sets */' % len(paths))
for i in range(0, 68, 2):
    print('  ' + ' '.join('{ %.7f, %.7f },' % (p.real, p.imag) for p in shape[i:i + 2]))
