#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
# GUI test of the dip's mark in the side panel's Regions list (doc/algorithm.md §5): on the
# drawn demo, region 1's λ was lowered locally, and its λ field reads "0.98 ↓", with a
# tooltip giving the share; a painted region the dip left alone shows its λ alone. λ 1
# ticked with a real click (λ by hand: no dip) takes the mark away at once, and after the
# run with it. The mark costs no width: the views are as wide as without it. The region
# table under CorD marks the same λ.
#
# Usage: test-lowered.py CREASE-TEST-EDITOR OUTPUT-DIR

import os
import re
import time

from guitest import ed, pr, run_on_demo, scroll_to_lambda
log, xdo, numbers = ed.log, ed.xdo, ed.numbers
NUMBER = re.compile(r'^[0-9]+\.[0-9]{2}$')
# The least lowering counted, in per cent, as the tooltip gives it (C's %g).
with open(os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..', 'src', 'core',
                       'method', 'crease-range.h')) as header:
    LOWERED = '%g' % (100 * (1 - float(re.search(r'#define CREASE_RANGE_LOWERED ([0-9.]+)',
                                                 header.read()).group(1))))


def exact(editor, after, what):
    """The exact result of a generation past @after, its figures in the panel."""
    s = pr.wait_state(editor, lambda s: s.get('busy') == '0' and s.get('stale') == ''
                      and int(s.get('generation', '0')) > after
                      and s.get('updated', '').startswith('Updated'), what, 90)
    time.sleep(1.0)
    editor.state = ed.read_state(editor.state_path)
    return editor.state


def fields(s):
    return {r: (s['lambda_text.%d' % r], s['lambda_tip.%d' % r]) for r in range(1, 9)}


def run(editor, out):
    s = exact(editor, 0, 'the demo\'s exact result')
    counts = numbers(s['labels'])
    log('regions (pixels):', counts, 'λ fields:', fields(s))
    text, tip = s['lambda_text.1'], s['lambda_tip.1']
    assert text.endswith(' ↓') and NUMBER.match(text[:-2]), \
        'region 1\'s λ shows no lowered mark: %r' % text
    m = re.search(r'lowered locally on ([0-9.]+)\s% of this region, by more than '
                  + re.escape(LOWERED) + r'\s%', tip)
    assert m and 0 < float(m.group(1)) <= 100, 'region 1\'s tooltip: %r' % tip
    assert 'by hand' in tip, tip
    plain = [r for r in range(2, 9) if counts[r - 1] > 0 and NUMBER.match(s['lambda_text.%d' % r])]
    assert plain, 'no painted region without the mark: %r' % fields(s)
    for r in plain:
        assert s['lambda_tip.%d' % r] == '', 'region %d has a tooltip: %r' % (r, fields(s))
    log('region 1 reads %r (%s %%), regions %s painted and not marked' % (text, m.group(1), plain))
    rows = {int(row.split()[0]): row.strip() for row in s['region_table'].split('|')[1:]
            if row.strip()[:1].isdigit()}
    assert rows.get(1, '').endswith('↓'), 'the region table does not mark region 1: %r' % rows
    for r in plain:
        assert r in rows and not rows[r].endswith('↓'), 'region %d marked: %r' % (r, rows)
    log('the region table marks region 1 alone: %r' % rows)
    width = numbers(s['view.te'])[2]

    s = scroll_to_lambda(editor)
    x, y, w, h = numbers(s['entry.lambda1'])
    xdo('mousemove', round(editor.origin[0] + x + w / 4), round(editor.origin[1] + y + h / 2))
    time.sleep(2.0)
    ed.screenshot(os.path.join(out, 'm1-lowered-tooltip.png'))

    ed.click_check(editor, 'lambda_set1')
    s = exact(editor, int(s['generation']), 'the result with λ 1 by hand')
    assert s['lambda1'] != 'nan', 'the click did not set λ 1'
    assert NUMBER.match(s['lambda_text.1']), 'λ 1 by hand still marked: %r' % s['lambda_text.1']
    assert abs(float(s['lambda_text.1']) - float(s['lambda1'])) < 0.005, (s['lambda_text.1'], s['lambda1'])
    assert s['lambda_tip.1'] == '', s['lambda_tip.1']
    assert numbers(s['view.te'])[2] == width, (s['view.te'], width)
    log('λ 1 by hand: its field reads %r; the result view %d px wide before and after'
        % (s['lambda_text.1'], width))
    x, y, w, h = numbers(s['view.te'])   # the pointer off the panel: no tooltip over row 1
    xdo('mousemove', round(editor.origin[0] + x + w / 2), round(editor.origin[1] + y + h / 2))
    time.sleep(1.0)
    ed.screenshot(os.path.join(out, 'm2-by-hand.png'))

    xdo('key', 'ctrl+q')
    ed.answer_unsaved(editor, 'alt+d')
    status = editor.proc.wait(20)
    assert status == 0, 'the editor did not quit cleanly: %d' % status


def main():
    run_on_demo(run)


if __name__ == '__main__':
    main()
