#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
# GUI test of comparing any two of the four methods in the real editor under Xvfb
# (xdotool): the CorD table shows all four (DaWF, ERI, VTC, MD); VTC and MD are picked in
# the two Compare drop-downs with real clicks and keys, and the Split, Flip and Diff
# views change on screen (read from screenshots), the caption's pair with them.
#
# Usage: test-compare.py CREASE-TEXT-EDITOR OUTPUT-DIR

import math
import os
import time

from guitest import ed, pr, run_on_demo
log, xdo, numbers = ed.log, ed.xdo, ed.numbers
METHODS = ('dawf', 'eri', 'vtc', 'md')


def four_cords(s):
    values = {}
    for m in METHODS:
        text = s.get('cord.' + m, '')
        try:
            values[m] = float(text)
        except ValueError:
            return None
    return values


def view_difference(a, b, editor, half):
    """The share of pixels (in %) of the left or right half of the result view (its
    caption strip left out) whose colour changed by more than 6 levels (R + G + B)
    between two screenshots: the methods differ in the wrinkle regions only."""
    x0, y0, w, h = numbers(editor.state['view.te'])
    x0, y0 = int(x0 + editor.origin[0]), int(y0 + editor.origin[1])
    xs = range(x0 + 10, x0 + int(w) // 2 - 10, 2) if half == 'left' else \
        range(x0 + int(w) // 2 + 10, x0 + int(w) - 10, 2)
    width, changed, n = a[0], 0, 0
    for y in range(y0 + 30, y0 + int(h) - 30, 2):
        for x in xs:
            i = 3 * (y * width + x)
            changed += sum(abs(a[2][i + k] - b[2][i + k]) for k in range(3)) > 6
            n += 1
    return 100.0 * changed / n


def ink_difference(a, b, editor):
    """For the Diff view: the share (in %) of the pixels drawn in the right half of the
    result picture (not white in either screenshot; D_syn only covers the regions, a few
    hundred pixels, so a share of the whole half sits near its noise) whose colour changed
    by more than 6 levels (R + G + B), and how many were drawn."""
    x0, y0, w, h = numbers(editor.state['view.te'])
    px, _, pw, _ = numbers(editor.state['mark.te.picture'])
    ox, oy = editor.origin
    width, changed, drawn = a[0], 0, 0
    for y in range(int(y0 + oy) + 30, int(y0 + oy + h) - 30, 2):
        for x in range(int(x0 + ox + w / 2) + 10, int(px + ox + pw) - 2, 2):
            i = 3 * (y * width + x)
            pa, pb = a[2][i:i + 3], b[2][i:i + 3]
            if 765 - sum(pa) > 6 or 765 - sum(pb) > 6:
                drawn += 1
                changed += sum(abs(pa[k] - pb[k]) for k in range(3)) > 6
    return 100.0 * changed / max(drawn, 1), drawn


def pick(editor, key, index):
    """Opens the drop-down @key with a click and picks its item @index (DaWF, ERI, VTC,
    MD) with the arrow keys from the first item, where the list's focus starts, then
    Return."""
    editor.state = ed.read_state(editor.state_path)
    x, y, w, h = numbers(editor.state['button.' + key])
    xdo('mousemove', round(editor.origin[0] + x + w / 2), round(editor.origin[1] + y + h / 2))
    time.sleep(0.3)
    xdo('click', 1)
    time.sleep(1.0)
    for _ in range(index):
        xdo('key', 'Down')
        time.sleep(0.2)
    xdo('key', 'Return')
    time.sleep(0.5)


def settled_pair(editor, pair, after=-1):
    """Waits for the pair, and a result shown after generation @after with the worker idle
    (-1: the textures are there already, no run is needed)."""
    s = pr.wait_state(editor, lambda s: s.get('compare') == pair and s.get('busy') == '0'
                      and int(s.get('generation', '0')) > after, 'the pair %s' % pair, 60)
    time.sleep(0.8)
    editor.state = ed.read_state(editor.state_path)
    return editor.state


def to_view(editor):
    x0, y0, w, h = numbers(editor.state['view.te'])
    xdo('mousemove', round(editor.origin[0] + x0 + w / 2), round(editor.origin[1] + y0 + h / 2))
    time.sleep(0.3)


def run(editor, out):
    s = pr.wait_state(editor, lambda s: four_cords(s) is not None, 'four CorD figures', 60)
    cords = four_cords(s)
    log('CorD table: %r' % cords)
    for m, v in cords.items():
        assert math.isfinite(v) and -1 <= v <= 1, 'CorD of %s is not a cosine: %r' % (m, v)
    assert s['compare'] == 'dawf,eri', s['compare']
    assert len(set(cords.values())) >= 3, 'the four CorDs are not four methods: %r' % cords

    to_view(editor)
    xdo('key', 'alt+4')
    time.sleep(1.5)
    editor.state = ed.read_state(editor.state_path)
    split_before = ed.screenshot(os.path.join(out, 'c1-split-dawf-eri.png'))
    control = view_difference(split_before, ed.screenshot(os.path.join(out, 'c1-again.png')),
                              editor, 'left')
    log('two screenshots of one state: %.2f %% of the left half differs' % control)
    assert control < 0.05, 'the view changes by itself'
    generation = int(editor.state['generation'])

    pick(editor, 'compare_first', 2)     # DaWF -> VTC
    pick(editor, 'compare_second', 3)    # ERI -> MD
    s = settled_pair(editor, 'vtc,md', generation)
    split_after = ed.screenshot(os.path.join(out, 'c2-split-vtc-md.png'))
    left = view_difference(split_before, split_after, editor, 'left')
    right = view_difference(split_before, split_after, editor, 'right')
    log('Split DaWF | ERI -> VTC | MD: %.2f %% of the left half changed, %.2f %% of the right half'
        % (left, right))
    assert left > 0.3, 'the left of the split did not change from DaWF to VTC'
    assert right > 0.3, 'the right of the split did not change from ERI to MD'
    assert four_cords(s) is not None, 'the CorD table lost a figure: %r' % s

    to_view(editor)
    xdo('key', 'x')
    time.sleep(1.5)
    flipped = ed.screenshot(os.path.join(out, 'c3-split-md-vtc.png'))
    d = view_difference(split_after, flipped, editor, 'left')
    log('Flip: %.2f %% of the left half changed (VTC -> MD)' % d)
    assert d > 0.3, 'Flip did not swap VTC and MD'
    xdo('key', 'x')
    time.sleep(1.0)

    generation = int(editor.state['generation'])
    xdo('key', 'alt+5')
    s = pr.wait_state(editor, lambda s: s.get('busy') == '0'
                      and int(s.get('generation', '0')) > generation, 'the Diff result', 60)
    time.sleep(1.0)
    editor.state = ed.read_state(editor.state_path)
    diff_vtc = ed.screenshot(os.path.join(out, 'c4-diff-vtc.png'))
    pick(editor, 'compare_first', 3)     # VTC -> MD: its D_syn made from the result shown
    settled_pair(editor, 'md,md')
    diff_md = ed.screenshot(os.path.join(out, 'c5-diff-md.png'))
    d, drawn = ink_difference(diff_vtc, diff_md, editor)
    log('Diff: D_syn (VTC) -> D_syn (MD) changed %.1f %% of the %d pixels drawn in the right'
        ' half' % (d, drawn))
    assert drawn >= 20, 'the Diff view draws no D_syn in its right half'
    assert d > 20, 'Diff did not follow the first method'
    pr.quit_clean(editor)


def main():
    run_on_demo(run)


if __name__ == '__main__':
    main()
