#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
# GUI test of the live preview at full resolution, in the real editor under Xvfb
# (xdotool): with the result view at 100 %, a landmark drag and a brush stroke are shown
# while the button is still held, as sharp as the exact result after the release; Flip
# pressed right after a release shows the other method at once.
#
# Usage: test-live.py CASE CREASE-TEST-EDITOR OUTPUT-DIR
# CASE: full-size, flip-after-release. Reuses the helpers of test-editor.py and test-project.py.

import os
import time

from guitest import ENV, ed, fresh_state, pr, run_case
log, xdo, read_state, numbers = ed.log, ed.xdo, ed.read_state, ed.numbers

RADIUS = 40   # of the patches compared, in screen pixels (image pixels at 100 %)


def grey(shot, x, y):
    i = 3 * (y * shot[0] + x)
    return (shot[2][i] + shot[2][i + 1] + shot[2][i + 2]) / 3.0


def fine_energy(shot, cx, cy):
    """The mean absolute Laplacian of the grey patch around (cx, cy): the fine pattern's
    contrast, which a preview enlarged from fewer pixels loses."""
    total, n = 0.0, 0
    for y in range(int(cy) - RADIUS, int(cy) + RADIUS):
        for x in range(int(cx) - RADIUS, int(cx) + RADIUS):
            total += abs(4 * grey(shot, x, y) - grey(shot, x - 1, y) - grey(shot, x + 1, y)
                         - grey(shot, x, y - 1) - grey(shot, x, y + 1))
            n += 1
    return total / n


def zoom_to_full_size(editor, tx, ty):
    """Wheel steps over the result view at te point (tx, ty) until it is drawn at 100 % or
    more, where a preview has as many pixels as the screen shows."""
    for _ in range(20):
        scale = numbers(editor.state['transform.te'])[0]
        if scale >= 1.0:
            return scale
        xdo('mousemove', *[round(v) for v in editor.screen('te', tx, ty)])
        time.sleep(0.1)
        xdo('click', 4)
        time.sleep(0.2)
        fresh_state(editor)
    raise SystemExit('the result view did not zoom to 100 %: %r' % editor.state['transform.te'])


def settled_result(editor, after, what, when):
    """Waits for a result newer than state @after on screen, the worker idle and nothing
    newer for a second, then screenshots it."""
    deadline, seen, s = time.monotonic() + 60, None, {}
    while time.monotonic() < deadline:
        s = read_state(editor.state_path)
        if s.get('busy') == '0' and int(s.get('generation', 0)) > int(after['generation']):
            if seen is None or s['generation'] != seen[0]:
                seen = (s['generation'], time.monotonic())
            elif time.monotonic() - seen[1] > 1.0:
                break
        time.sleep(0.05)
    else:
        raise SystemExit('%s: no result %s: %r' % (what, when, s.get('updated')))
    editor.state = s = read_state(editor.state_path)
    log('%s, %s: generation %s, %r' % (what, when, s['generation'], s['updated']))
    return s, ed.screenshot(os.path.join(editor.out, '%s-%s.png' % (what, when.split()[0])))


def compare(editor, what, before, held, released, cx, cy, min_change):
    """The held preview shows the edit (it differs from @before) at full resolution (its
    fine pattern is the exact result's) and is the exact result within a few grey levels."""
    changed = ed.patch_difference(before, held, cx, cy, RADIUS) / 3
    off = ed.patch_difference(held, released, cx, cy, RADIUS) / 3
    e_held, e_exact = fine_energy(held, cx, cy), fine_energy(released, cx, cy)
    log('%s: held vs before %.2f grey levels, held vs exact %.2f; fine pattern held %.2f, '
        'exact %.2f (ratio %.3f)' % (what, changed, off, e_held, e_exact, e_held / e_exact))
    assert changed > min_change, '%s: the held preview does not show the edit' % what
    assert e_held >= 0.9 * e_exact, \
        '%s: the held preview is blurred (fine pattern %.2f, exact %.2f)' % (what, e_held, e_exact)
    assert off < 2.0, '%s: the held preview is %.2f grey levels off the exact result' % (what, off)


def full_size(exe, out):
    faces = os.environ.get('CREASE_FACES_DIR', '')
    photos = [os.path.join(faces, 'neutral', '136.jpg'), os.path.join(faces, 'smiling', '136.jpg'),
              os.path.join(faces, 'neutral', '002.jpg')]
    editor = ed.Editor(exe, out, photos, env=ENV)
    editor.out = out
    try:
        pr.wait_state(editor, lambda s: s.get('busy') == '0' and 'landmarks.te' in s,
                      'the first result', 120)
        t48 = editor.landmark('te', 48)
        log('result view at %.1f %%' % (100 * zoom_to_full_size(editor, *t48)))
        cx, cy = editor.screen('te', *t48)

        # 1. A drag of the source expression's mouth corner (landmark 48), held at its end.
        start = fresh_state(editor)
        before = ed.screenshot(os.path.join(out, 'drag-before.png'))
        sx, sy = editor.landmark('se', 48)
        xdo('mousemove', *[round(v) for v in editor.screen('se', sx, sy)])
        time.sleep(0.3)
        xdo('mousedown', 1)
        for i in range(1, 9):
            xdo('mousemove', *[round(v) for v in editor.screen('se', sx - 2 * i, sy + i)])
            time.sleep(0.05)
        held_state, held = settled_result(editor, start, 'drag', 'held')
        xdo('mouseup', 1)
        _, released = settled_result(editor, held_state, 'drag', 'released')
        compare(editor, 'drag', before, held, released, cx, cy, 1.0)

        # 2. A brush stroke across the mouth corner where the drag left it, held.
        before = released
        sx, sy = editor.landmark('se', 48)
        cx, cy = editor.screen('te', *editor.landmark('te', 48))
        xdo('mousemove', *[round(v) for v in editor.screen('se', sx - 50, sy - 30)])
        time.sleep(0.2)
        xdo('key', 'b')
        time.sleep(0.3)
        start = fresh_state(editor)
        xdo('mousedown', 1)
        for i in range(1, 13):
            xdo('mousemove', *[round(v) for v in editor.screen('se', sx - 50 + 5 * i, sy - 30 + 4 * i)])
            time.sleep(0.05)
        held_state, held = settled_result(editor, start, 'paint', 'held')
        xdo('mouseup', 1)
        _, released = settled_result(editor, held_state, 'paint', 'released')
        # The stroke shades the corner less than the drag moves it (1.3 grey levels).
        compare(editor, 'paint', before, held, released, cx, cy, 0.5)
    finally:
        editor.close()


def view_change(a, b, editor):
    """The share (in %) of the result view's pixels (its caption strip left out) whose
    colour changed by more than 6 levels (R + G + B) between two screenshots."""
    x0, y0, w, h = numbers(editor.state['view.te'])
    x0, y0 = int(x0 + editor.origin[0]), int(y0 + editor.origin[1])
    changed, n = 0, 0
    for y in range(y0 + 30, y0 + int(h) - 30, 2):
        for x in range(x0 + 10, x0 + int(w) - 10, 2):
            i = 3 * (y * a[0] + x)
            changed += sum(abs(a[2][i + k] - b[2][i + k]) for k in range(3)) > 6
            n += 1
    return 100.0 * changed / n


def drag_release(editor, index, dx, dy):
    """A real drag of the source expression's landmark @index by (dx, dy) image pixels,
    released; returns the state once the release's result of every method is on screen
    (the editor idle), at once."""
    start = fresh_state(editor)
    sx, sy = editor.landmark('se', index)
    xdo('mousemove', *[round(v) for v in editor.screen('se', sx, sy)])
    time.sleep(0.3)
    xdo('mousedown', 1)
    for i in range(1, 5):
        xdo('mousemove', *[round(v) for v in editor.screen('se', sx + dx * i / 4, sy + dy * i / 4)])
        time.sleep(0.05)
    xdo('mouseup', 1)
    x0, y0, w, h = numbers(editor.state['view.te'])
    xdo('mousemove', round(editor.origin[0] + x0 + w / 2), round(editor.origin[1] + y0 + h / 2))
    return pr.wait_state(editor, lambda s: s.get('busy') == '0'
                         and int(s.get('revision', 0)) > int(start['revision'])
                         and int(s.get('generation', 0)) > int(start['generation']),
                         'the result of the release', 60)


def flip_after_release(exe, out):
    """Flip pressed right after a release shows the other method (ERI for DaWF): its
    screenshot is that of the second method's view, and unlike DaWF's. Pressed once the
    editor has been idle a moment after a release, it asks the worker for nothing: the
    textures were made ahead while it was idle."""
    editor = ed.Editor(exe, out, ['--demo'], env=ENV)
    try:
        pr.wait_state(editor, lambda s: s.get('busy') == '0' and 'landmarks.te' in s,
                      'the first result', 120)
        fresh_state(editor)
        drag_release(editor, 48, -6, 3)
        xdo('key', 'x')
        time.sleep(1.0)
        editor.state = read_state(editor.state_path)
        flipped = ed.screenshot(os.path.join(out, 'f1-flipped-eri.png'))
        xdo('key', 'x')
        time.sleep(1.0)
        dawf = ed.screenshot(os.path.join(out, 'f2-dawf.png'))
        xdo('key', 'alt+2')
        time.sleep(1.0)
        eri = ed.screenshot(os.path.join(out, 'f3-second-eri.png'))
        control = view_change(eri, ed.screenshot(os.path.join(out, 'f3-again.png')), editor)
        log('two screenshots of one state: %.2f %% differs' % control)
        assert control < 0.05, 'the view changes by itself'
        xdo('key', 'alt+1')
        time.sleep(0.5)
        off, unlike = view_change(flipped, eri, editor), view_change(flipped, dawf, editor)
        log('flipped right after the release: %.2f %% unlike ERI, %.2f %% unlike DaWF'
            % (off, unlike))
        assert unlike > 0.3, 'the Flip right after the release still shows DaWF'
        assert off < 0.05, 'the Flip right after the release does not show ERI'

        # Idle a moment after a release: the Flip is answered with no request.
        s = drag_release(editor, 48, 6, -3)
        time.sleep(1.5)
        s = fresh_state(editor)
        before = ed.screenshot(os.path.join(out, 'f4-dawf-later.png'))
        xdo('key', 'x')
        time.sleep(1.0)
        after = fresh_state(editor)
        flipped = ed.screenshot(os.path.join(out, 'f5-flipped-later.png'))
        log('generation %s before the Flip, %s after; %.2f %% of the view changed'
            % (s['generation'], after['generation'], view_change(before, flipped, editor)))
        assert view_change(before, flipped, editor) > 0.3, 'the Flip did not change the view'
        assert after['generation'] == s['generation'] and after['busy'] == '0', \
            'the Flip asked the worker for textures not made ahead'
        editor.log.flush()
        problems = ed.logged_problems(editor.log.name)
        assert not problems, 'the editor logged problems:\n' + ''.join(problems)
    finally:
        editor.close()


CASES = {'full-size': full_size, 'flip-after-release': flip_after_release}


def main():
    run_case(CASES)


if __name__ == '__main__':
    main()
