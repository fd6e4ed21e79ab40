#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
# GUI test of the dip's mark in the side panel's Regions list (doc/algorithm.md §5): on the
# drawn demo, region 1's λ was lowered locally, and its row says so after the λ with a
# mark whose tooltip gives the share; a region the dip left alone shows none. λ 1 ticked
# with a real click (λ by hand: no dip) takes the mark away, and the λ field stays put.
#
# Usage: test-lowered.py CREASE-TEST-EDITOR OUTPUT-DIR

import os
import re
import time

from guitest import ed, pr, run_on_demo
log, xdo, numbers = ed.log, ed.xdo, ed.numbers


def exact(editor, after, what):
    """The exact result of a generation past @after, its figures in the panel."""
    s = pr.wait_state(editor, lambda s: s.get('busy') == '0' and s.get('stale') == ''
                      and int(s.get('generation', '0')) > after
                      and s.get('updated', '').startswith('Updated'), what, 90)
    time.sleep(1.0)
    editor.state = ed.read_state(editor.state_path)
    return editor.state


def run(editor, out):
    s = exact(editor, 0, 'the demo\'s exact result')
    counts = numbers(s['labels'])
    log('regions (pixels):', counts, 'marks:',
        {r: s['lowered.%d' % r] for r in range(1, 9)}, 'tip 1:', s['lowered_tip.1'])
    assert s['lowered.1'] == '↓', 'region 1 shows no lowered mark: %r' % s['lowered.1']
    m = re.search(r'lowered locally on ([0-9.]+) %', s['lowered_tip.1'])
    assert m and 0 < float(m.group(1)) <= 100, 'region 1\'s tooltip: %r' % s['lowered_tip.1']
    assert 'by hand' in s['lowered_tip.1'], s['lowered_tip.1']
    plain = [r for r in range(2, 9) if counts[r - 1] > 0 and s['lowered.%d' % r] == '']
    marks = {r: (s['lowered.%d' % r], s['lowered_tip.%d' % r]) for r in range(1, 9)}
    assert plain, 'no painted region without the mark: %r' % marks
    for r in plain:
        assert s['lowered_tip.%d' % r] == '', 'region %d has a tooltip: %r' % (r, marks)
    log('region 1 marked (%s %%), regions %s painted and not' % (m.group(1), plain))

    # The side panel scrolls: its λ rows brought into the window first.
    x, y, w, h = numbers(s['button.mouth_check'])
    xdo('mousemove', round(editor.origin[0] + x + w / 2), round(editor.origin[1] + y))
    for _ in range(10):
        xdo('click', 5)
        time.sleep(0.1)
    xdo('key', 'shift')   # nothing binds it: the state is written after the next frame
    time.sleep(0.8)
    s = editor.state = ed.read_state(editor.state_path)
    x, y, w, h = numbers(s['mark.lowered1'])
    xdo('mousemove', round(editor.origin[0] + x + w / 2), round(editor.origin[1] + y + h / 2))
    time.sleep(2.0)
    ed.screenshot(os.path.join(out, 'm1-lowered-tooltip.png'))
    marked = numbers(s['entry.lambda1'])

    ed.click_check(editor, 'lambda_set1')
    s = exact(editor, int(s['generation']), 'the result with λ 1 by hand')
    assert s['lambda1'] != 'nan', 'the click did not set λ 1'
    assert s['lowered.1'] == '', 'λ 1 by hand still shows the mark: %r' % s['lowered.1']
    assert s['lowered_tip.1'] == '', s['lowered_tip.1']
    x = numbers(s['entry.lambda1'])[0]
    assert x == marked[0], 'the λ field moved with the mark: x %.1f, then %.1f' % (marked[0], x)
    log('λ 1 by hand (%s): no mark; the λ field stays at x %.1f' % (s['lambda1'], x))
    ed.screenshot(os.path.join(out, 'm2-by-hand.png'))

    xdo('key', 'ctrl+q')
    ed.answer_unsaved(editor, 'alt+d')
    status = editor.proc.wait(20)
    assert status == 0, 'the editor did not quit cleanly: %d' % status


def main():
    run_on_demo(run)


if __name__ == '__main__':
    main()
