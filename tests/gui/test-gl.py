#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
# GUI test of the result view under GTK's GL renderer (GSK_RENDERER=gl, Mesa's llvmpipe
# under Xvfb), the renderer most users have: its tiles are texture nodes, not the cairo
# drawing every other GUI test sees. The demo's result is shown under cairo, then under
# GL, at its first zoom and zoomed in over the tiles' corner (image (256, 256)), at 200 %
# and 800 %, then in Split after a Flip; each GL screenshot matches the cairo one, no tile
# border shows, and at 800 % the pixels are squares under GL too, as under cairo.
#
# Usage: test-gl.py CREASE-TEST-EDITOR OUTPUT-DIR

import os
import sys
import time

from guitest import ed, fresh_state, pr
log, xdo, numbers = ed.log, ed.xdo, ed.numbers
RENDERERS = {'cairo': 'GskCairoRenderer', 'gl': 'GskGLRenderer'}
CORNER = 256         # CREASE_TILE_SIZE: the demo's 512 × 512 result is 2 × 2 tiles
SHOTS = ('fit', 'zoom', 'near', 'flip')


def zoom_over_corner(editor, scale):
    """Wheel steps over the tiles' corner until the result view is at @scale or more."""
    for _ in range(30):
        if numbers(editor.state['transform.te'])[0] >= scale:
            return
        xdo('mousemove', *[round(v) for v in editor.screen('te', CORNER, CORNER)])
        time.sleep(0.1)
        xdo('click', 4)
        time.sleep(0.3)
        fresh_state(editor)
    raise SystemExit('the result view did not zoom to %.0f %%: %r'
                     % (100 * scale, editor.state['transform.te']))


def shots(exe, out, renderer):
    """The three screenshots under @renderer, with the state each was taken in."""
    editor = ed.Editor(exe, out, ['--demo'], env={'GSK_RENDERER': renderer})
    taken = {}
    try:
        s = pr.wait_state(editor, lambda s: s.get('busy') == '0' and 'transform.te' in s,
                          'the first result', 60)
        assert s['renderer'] == RENDERERS[renderer], \
            'GSK_RENDERER=%s drew with %s' % (renderer, s['renderer'])
        time.sleep(1.0)
        taken['fit'] = (fresh_state(editor), ed.screenshot(os.path.join(out, renderer + '-fit.png')))
        zoom_over_corner(editor, 2.0)
        time.sleep(1.0)
        taken['zoom'] = (fresh_state(editor), ed.screenshot(os.path.join(out, renderer + '-zoom.png')))
        zoom_over_corner(editor, 8.0)
        time.sleep(1.0)
        taken['near'] = (fresh_state(editor), ed.screenshot(os.path.join(out, renderer + '-near.png')))
        xdo('key', 'alt+4')
        time.sleep(1.0)
        xdo('key', 'x')
        time.sleep(1.5)
        taken['flip'] = (fresh_state(editor), ed.screenshot(os.path.join(out, renderer + '-flip.png')))
        taken['origin'] = editor.origin
        pr.quit_clean(editor)
    finally:
        editor.close()
    return taken


def picture_box(editor, s):
    """The screen pixels of the result view that show the picture, its caption strips and
    the picture's anti-aliased edge left out."""
    editor.state = s
    vx, vy, vw, vh = numbers(s['view.te'])
    x0, y0 = editor.screen('te', 0, 0)
    x1, y1 = editor.screen('te', 2 * CORNER, 2 * CORNER)
    ox, oy = editor.origin
    return (int(max(x0, ox + vx)) + 2, int(max(y0, oy + vy + 24)) + 2,
            int(min(x1, ox + vx + vw)) - 2, int(min(y1, oy + vy + vh - 24)) - 2)


def grey(shot, x, y):
    i = 3 * (y * shot[0] + x)
    return sum(shot[2][i:i + 3]) / 3


def difference(a, b, box):
    """Mean grey-level difference and the share (%) of pixels off by more than 6 levels."""
    x0, y0, x1, y1 = box
    total, off, n = 0.0, 0, 0
    for y in range(y0, y1):
        for x in range(x0, x1):
            d = abs(grey(a, x, y) - grey(b, x, y))
            total += d
            off += d > 6
            n += 1
    return total / n, 100.0 * off / n


def square_share(shot, box):
    """The share (%) of pixels in @box of the very colour of their right neighbour: most,
    zoomed far in, where the picture's pixels are shown as squares."""
    x0, y0, x1, y1 = box
    same, n = 0, 0
    for y in range(y0, y1):
        row = shot[2][3 * (y * shot[0] + x0):3 * (y * shot[0] + x1)]
        same += sum(row[i:i + 3] == row[i + 3:i + 6] for i in range(0, len(row) - 3, 3))
        n += x1 - x0 - 1
    return 100.0 * same / n


def step(shot, box, x=None, y=None):
    """The mean grey-level step across screen column @x (from x - 1 to x) or row @y
    inside @box."""
    x0, y0, x1, y1 = box
    if x is not None:
        steps = [abs(grey(shot, x, v) - grey(shot, x - 1, v)) for v in range(y0, y1)]
    else:
        steps = [abs(grey(shot, u, y) - grey(shot, u, y - 1)) for u in range(x0, x1)]
    return sum(steps) / len(steps)


def seams(editor, s, shot, box, what, lines):
    """The steps across the screen column and row where the tiles meet are no bigger than
    across their neighbours: a seam (a gap, a line drawn twice) is a step along all of it."""
    editor.state = s
    cx, cy = [int(v + 0.5) for v in editor.screen('te', CORNER, CORNER)]
    for name, at, key in [t for t in (('column', cx, 'x'), ('row', cy, 'y')) if t[0] in lines]:
        if not box[0 if key == 'x' else 1] + 4 <= at < box[2 if key == 'x' else 3] - 4:
            continue
        border = max(step(shot, box, **{key: at + d}) for d in (0, 1))
        around = [step(shot, box, **{key: at + d}) for d in (-4, -3, -2, 2, 3, 4)]
        log('%s: tile border %s %d: step %.2f grey levels, its neighbours %.2f..%.2f'
            % (what, name, at, border, min(around), max(around)))
        assert border <= 1.5 * max(around) + 0.5, \
            '%s: the tiles\' border %s %d shows (step %.2f, neighbours up to %.2f)' \
            % (what, name, at, border, max(around))


def run(exe, out):
    cairo = shots(exe, out, 'cairo')
    gl = shots(exe, out, 'gl')
    for what in SHOTS:
        (sc, a), (sg, b) = cairo[what], gl[what]
        assert sc['transform.te'] == sg['transform.te'] and cairo['origin'] == gl['origin'], \
            '%s: the views differ: %s, %s' % (what, sc['transform.te'], sg['transform.te'])
        editor = Placed(sg, gl['origin'])
        box = picture_box(editor, sg)
        mean, off = difference(a, b, box)
        log('%s at %.1f %%: GL vs cairo %.2f grey levels, %.2f %% of pixels off by more than 6'
            % (what, 100 * numbers(sg['transform.te'])[0], mean, off))
        assert mean < 1.5 and off < 1.0, '%s: the GL result is not the cairo one' % what
        # Split's line is the view's middle column, where the zoom kept the tiles' corner.
        if what == 'near':
            squares = square_share(a, box), square_share(b, box)
            log('near: %.1f %% of pixels the colour of their right neighbour under cairo, '
                '%.1f %% under GL' % squares)
            assert squares[1] > 0.95 * squares[0], 'near: GL blurs the pixels cairo shows'
        seams(editor, sg, b, box, what + ' (GL)', ('row',) if what == 'flip' else ('column', 'row'))


class Placed(ed.Editor):
    """An editor's state and window origin alone, for its screen positions."""
    def __init__(self, state, origin):
        self.state, self.origin = state, origin


def main():
    exe, logs = sys.argv[1], sys.argv[2]
    ed.prepare()
    ed.in_short_folder(logs, lambda out: run(exe, out))
    print('ok')


if __name__ == '__main__':
    main()
