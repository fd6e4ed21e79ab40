#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
# GUI test of the Geometry drop-down in the real editor under Xvfb (xdotool): picking
# Tent with a real click and keys sets the document's geometry, runs again, moves the
# result's landmarks (doc/algorithm.md §13) with no fold and changes the result on screen;
# Ctrl+Z brings DaWF's geometry and its very landmarks back; Motion (doc/algorithm.md §2)
# moves them again, with no fold.
#
# Usage: test-geometry.py CREASE-TEST-EDITOR OUTPUT-DIR

import os
import time

from guitest import ed, pr, run_on_demo
log, xdo, numbers = ed.log, ed.xdo, ed.numbers


def view_difference(a, b, editor):
    """The share of pixels (in %) of the result view (its caption strip left out) whose
    colour changed by more than 6 levels (R + G + B) between two screenshots."""
    x0, y0, w, h = numbers(editor.state['view.te'])
    x0, y0 = int(x0 + editor.origin[0]), int(y0 + editor.origin[1])
    width, changed, n = a[0], 0, 0
    for y in range(y0 + 30, y0 + int(h) - 30, 2):
        for x in range(x0 + 10, x0 + int(w) - 10, 2):
            i = 3 * (y * width + x)
            changed += sum(abs(a[2][i + k] - b[2][i + k]) for k in range(3)) > 6
            n += 1
    return 100.0 * changed / n


def settled(editor, geometry, after):
    s = pr.wait_state(editor, lambda s: s.get('geometry') == geometry and s.get('busy') == '0'
                      and int(s.get('generation', '0')) > after and 'landmarks.te' in s,
                      'a result with the %s geometry' % geometry, 90)
    time.sleep(1.0)
    editor.state = ed.read_state(editor.state_path)
    return editor.state


def largest_move(a, b):
    pa, pb = numbers(a['landmarks.te']), numbers(b['landmarks.te'])
    return max(((pa[i] - pb[i]) ** 2 + (pa[i + 1] - pb[i + 1]) ** 2) ** 0.5
               for i in range(0, len(pa), 2))


def pick(editor, state, steps):
    """Opens the Geometry drop-down with a click and moves @steps entries down from DaWF."""
    x, y, w, h = numbers(state['button.geometry'])
    xdo('mousemove', round(editor.origin[0] + x + w / 2), round(editor.origin[1] + y + h / 2))
    time.sleep(0.3)
    xdo('click', 1)
    time.sleep(1.0)
    for _ in range(steps):
        xdo('key', 'Down')
        time.sleep(0.2)
    xdo('key', 'Return')


def run(editor, out):
    first = settled(editor, 'dawf', 0)
    assert first['result.inverted'] == '0', first
    before = ed.screenshot(os.path.join(out, 'g1-dawf.png'))
    control = view_difference(before, ed.screenshot(os.path.join(out, 'g1-again.png')), editor)
    log('two screenshots of one state: %.2f %% of the result view differs' % control)
    assert control < 0.05, 'the view changes by itself'
    generation = int(first['generation'])

    pick(editor, first, 1)
    tent = settled(editor, 'tent', generation)
    moved = largest_move(first, tent)
    log('Tent: the result landmarks moved up to %.2f px; inverted %s; repairs %r'
        % (moved, tent['result.inverted'], tent.get('result.repairs')))
    assert moved > 0.5, 'the tent geometry did not move the landmarks'
    assert tent['result.inverted'] == '0', tent
    after = ed.screenshot(os.path.join(out, 'g2-tent.png'))
    d = view_difference(before, after, editor)
    log('DaWF -> Tent geometry: %.2f %% of the result view changed' % d)
    assert d > 0.3, 'the result on screen did not change with the geometry'

    xdo('key', 'ctrl+z')
    back = settled(editor, 'dawf', int(tent['generation']))
    assert back['landmarks.te'] == first['landmarks.te'], 'Ctrl+Z did not bring eq. 1 back'
    log('Ctrl+Z: the DaWF geometry and its landmarks are back')

    # Motion, the third entry: eq. 1's scaling of the motion (doc/algorithm.md §2).
    pick(editor, back, 2)
    motion = settled(editor, 'motion', int(back['generation']))
    moved = largest_move(back, motion)
    log('Motion: the result landmarks moved up to %.2f px from eq. 1\'s; inverted %s'
        % (moved, motion['result.inverted']))
    assert moved > 0.5, 'the motion form did not move the landmarks'
    assert motion['result.inverted'] == '0', motion
    ed.screenshot(os.path.join(out, 'g3-motion.png'))
    # The demo was edited (and the edit undone): Ctrl+Q asks first; Discard closes it.
    xdo('key', 'ctrl+q')
    ed.answer_unsaved(editor, 'alt+d')
    status = editor.proc.wait(20)
    assert status == 0, 'the editor did not quit cleanly: %d' % status
    with open(os.path.join(out, 'editor.log')) as f:
        problems = [line for line in f if ('CRITICAL' in line or 'WARNING' in line)
                    and 'session bus' not in line]
    assert not problems, 'the editor logged problems:\n' + ''.join(problems)


def main():
    run_on_demo(run)


if __name__ == '__main__':
    main()
