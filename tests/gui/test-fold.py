#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
# GUI test of a landmark dragged into a fold (doc/algorithm.md §3, §9): the real
# editor under Xvfb on the 136 -> 002 photos, real pointer and key events (xdotool). The
# target neutral's mouth corner (48) is dragged across the inner lip's corner (60), then
# in a second editor a jaw point (5) across the next (6), so that the meshes would
# fold. While the button is still held (every state written), and after release, the
# result view shows a current result (never stale, never empty) whose meshes hold no
# folded triangle; the repaired points are ringed in amber in the views (read from the
# screenshots) and the message names them; Apply Repairs asks before it moves the landmarks
# of a photo not dragged (Cancel moves nothing), then writes them into the landmarks and
# one Ctrl+Z takes them back. With the motion form of eq. 1 (the default, doc/algorithm.md
# §2) the result follows the target's landmarks as they were dragged, so only the sources,
# whose triangles follow the target neutral's, fold and are repaired; with the paper's
# form the result is repaired too.
#
# Usage: test-fold.py CREASE-TEST-EDITOR OUTPUT-DIR

import math
import os
import sys
import time

from guitest import ed as te
log, read_state, numbers, xdo, screenshot = te.log, te.read_state, te.numbers, te.xdo, te.screenshot

# (the landmark dragged, the neighbour it is dragged past, by how many image px, its part)
CASES = [(48, 60, 18, 'mouth'),     # 36 px in all on 002
         (5, 6, 10, 'profile')]     # the jaw: 68 px


def wait_for(editor, what, predicate, timeout=120.0):
    """Polls the state file until @predicate(state) holds; returns that state."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        s = read_state(editor.state_path)
        if s and predicate(s):
            time.sleep(0.4)   # the frame after the one that wrote the state
            again = read_state(editor.state_path)
            if predicate(again):
                editor.state = again
                return again
        time.sleep(0.1)
    raise SystemExit('timed out waiting for %s; last state: %r'
                     % (what, {k: v for k, v in read_state(editor.state_path).items()
                               if not k.startswith('landmarks')}))


def points(state, key):
    v = numbers(state.get('landmarks.' + key, ''))
    return [(v[2 * i], v[2 * i + 1]) for i in range(len(v) // 2)]


def amber(rgb):
    """The rings' colour (1, 0.7, 0.1), anti-aliased over the photo."""
    r, g, b = rgb
    return r > 190 and 110 < g < 215 and b < 110 and r - b > 120


def ring_radius(editor, view, radius):
    """A ring's radius on @view: @radius at 60 % zoom and over, shrinking with the zoom
    below that to 0.45 of it (crease_landmark_marker_scale), so that the rings of a large
    photo fitted to the window (26 % here) do not merge."""
    return radius * min(1.0, max(0.45, numbers(editor.state['transform.' + view])[0] / 0.6))


def ring_score(shot, cx, cy, radius, base=None):
    """The share of 24 directions around (cx, cy) with an amber pixel at @radius ± 1.5
    (with @base, a screenshot of the same views: only where @base has none there, so a
    region's orange under the ring does not count)."""
    hits = 0
    for k in range(24):
        a = 2 * math.pi * k / 24
        found = False
        for dr in (-1.5, -1, -0.5, 0, 0.5, 1, 1.5):
            x, y = cx + (radius + dr) * math.cos(a), cy + (radius + dr) * math.sin(a)
            if 0 <= x < shot[0] and 0 <= y < shot[1] and amber(te.pixel(shot, x, y)) \
                    and (base is None or not amber(te.pixel(base, x, y))):
                found = True
                break
        hits += found
    return hits / 24


def check_rings(shot, editor, state, what, moved_index, base, result_repaired):
    """Amber rings: on the result view at the result's repaired corner (radius 6 at full
    size), and on each source view at its repaired corner (radius 7 at full size), none at
    a point not repaired (none that @base, the views before any repair, did not show
    there); on these 1350 px photos fitted to the window, at 0.45 of those radii and not at
    the full ones."""
    s = state
    editor.state = s
    if result_repaired:
        te_point = points(s, 'te')[moved_index]
        score = ring_score(shot, *editor.screen('te', *te_point), ring_radius(editor, 'te', 6))
        log('%s: amber ring on the result at %d: %.2f' % (what, moved_index, score))
        assert score >= 0.5, '%s: no amber ring at the result\'s repaired point %d' % (what, moved_index)
    for view in ('sn', 'se'):
        doc, used = points(s, view), points(s, 'used.' + view)
        moved = [i for i in range(len(doc)) if math.dist(doc[i], used[i]) > 1e-6]
        log('%s: %s points repaired: %r' % (what, view, moved))
        assert moved_index in moved, '%s: %s %d was not repaired' % (what, view, moved_index)
        at = editor.screen(view, *doc[moved_index])
        radius = ring_radius(editor, view, 7)
        score, full = ring_score(shot, *at, radius), ring_score(shot, *at, 7 + 1.5, base)
        log('%s: amber ring on %s at %d, radius %.2f: %.2f (at the full size: %.2f)'
            % (what, view, moved_index, radius, score, full))
        assert score >= 0.5, '%s: no amber ring at %s %d' % (what, view, moved_index)
        assert radius > 6 or full < 0.5, \
            '%s: the ring at %s %d keeps its full size at a low zoom' % (what, view, moved_index)
        far = 27   # the top of the nose: never repaired here
        assert far not in moved
        score = ring_score(shot, *editor.screen(view, *doc[far]), ring_radius(editor, view, 7), base)
        assert score < 0.2, '%s: an amber ring at %s %d, which was not repaired' % (what, view, far)


def repaired_here(s, part, result_repaired):
    """Whether the repairs name @part where this geometry repairs it."""
    return (('result ' if result_repaired else 'source-neutral ') + part) in s.get('result.repairs', '')


def check_current(s, what, moved_index, part, result_repaired):
    """A result for the landmarks as they stand: shown, not stale, no fold, repaired."""
    assert s.get('stale') == '', '%s: the result is marked out of date: %r' % (what, s.get('stale'))
    assert int(s.get('generation', '0')) > 0 and s.get('landmarks.te'), '%s: no result' % what
    assert s.get('result.inverted') == '0', '%s: %s folded triangles' % (what, s.get('result.inverted'))
    assert float(s['result.min_angle']) > 0, '%s: a degenerate triangle' % what
    assert 'no new result' not in s['message'].lower(), '%s: refused: %r' % (what, s['message'])
    assert 'repaired' in s['message'].lower() and str(moved_index) in s['message'], \
        '%s: the message does not name the repair: %r' % (what, s['message'])
    assert repaired_here(s, part, result_repaired) and str(moved_index) in s['result.repairs'], \
        '%s: not repaired at %d: %r' % (what, moved_index, s['result.repairs'])
    if not result_repaired:
        assert 'result ' not in s['result.repairs'], \
            '%s: the motion form repaired the result: %r' % (what, s['result.repairs'])


def check_shown(s, what):
    """Any state while the button is held: the result shown is current or being replaced,
    never marked out of date, never gone."""
    if int(s.get('generation', '0')) == 0:
        return
    assert s.get('stale') == '', '%s: the result is marked out of date: %r' % (what, s.get('stale'))
    assert s.get('landmarks.te') and s.get('result.inverted') == '0', \
        '%s: no result, or a folded one: %r' % (what, s.get('result.inverted'))


def fold_drag(exe, out, moved_index, past_index, past_px, part):
    faces = os.environ.get('CREASE_FACES_DIR', '')
    photos = [os.path.join(faces, 'neutral', '136.jpg'), os.path.join(faces, 'smiling', '136.jpg'),
              os.path.join(faces, 'neutral', '002.jpg')]
    missing = [p for p in photos if not os.path.exists(p)]
    assert not missing, 'missing test photos: %r' % missing
    editor = te.Editor(exe, out, photos)
    try:
        s0 = editor.state
        assert s0['stale'] == '' and s0['result.inverted'] == '0', s0
        result_repaired = s0.get('geometry') != 'motion'
        log('before: repairs %r; geometry %s' % (s0['result.repairs'], s0.get('geometry')))
        name = lambda n: os.path.join(out, 'f%d-%d-%s.png' % (moved_index, n, part))
        before = screenshot(name(0))
        corner, inner = editor.landmark('tn', moved_index), editor.landmark('tn', past_index)
        length = math.dist(corner, inner)
        goal = (inner[0] + (inner[0] - corner[0]) / length * past_px,
                inner[1] + (inner[1] - corner[1]) / length * past_px)
        start, end = editor.screen('tn', *corner), editor.screen('tn', *goal)
        generation0, revision0 = int(s0['generation']), int(s0['revision'])

        xdo('mousemove', round(start[0]), round(start[1]))
        time.sleep(0.3)
        xdo('mousedown', 1)
        for t in (0.2, 0.4, 0.6, 0.8, 1.0):
            xdo('mousemove', round(start[0] + t * (end[0] - start[0])),
                round(start[1] + t * (end[1] - start[1])))
            for _ in range(3):
                time.sleep(0.05)
                check_shown(read_state(editor.state_path), 'while dragging')
        # Still held: the preview of the fold's repair, at once, not a refusal.
        def previewed(s):
            check_shown(s, 'while held')
            return (s.get('busy') == '0' and int(s.get('generation', '0')) > generation0
                    and int(s.get('revision', '0')) > revision0
                    and math.dist(points(s, 'tn')[moved_index], goal) < 0.25 * math.dist(corner, goal)
                    and repaired_here(s, part, result_repaired))
        s = wait_for(editor, 'a preview of the dragged point', previewed)
        during = screenshot(name(1))
        dragged = points(s, 'tn')[moved_index]
        log('during the drag: tn %d at (%.1f, %.1f), %d at (%.1f, %.1f); message %r; repairs %r'
            % (moved_index, dragged[0], dragged[1], past_index, inner[0], inner[1], s['message'],
               s['result.repairs']))
        assert math.dist(points(s, 'tn')[past_index], inner) < 1e-3, 'the drag moved the wrong point'
        check_current(s, 'during the drag', moved_index, part, result_repaired)
        assert s['cord_dim'] == '0', 'the figures are dimmed during the drag'
        check_rings(during, editor, s, 'during the drag', moved_index, before, result_repaired)
        spot = editor.screen('te', *points(s0, 'te')[moved_index])
        d = te.patch_difference(before, during, spot[0], spot[1], 5)
        log('result change at the dragged point during the drag: %.2f' % d)
        assert d > 1.0, 'the preview did not follow the drag'

        xdo('mouseup', 1)
        s = wait_for(editor, 'the exact result after release',
                     lambda s: s.get('busy') == '0' and int(s.get('revision', '0')) > revision0
                     and s.get('button.message_action.sensitive') == '1'
                     and int(s.get('generation', '0')) > int(editor.state['generation']))
        time.sleep(0.5)
        s = editor.state = read_state(editor.state_path)
        released = screenshot(name(2))
        log('after release: message %r; repairs %r; min angle %s°'
            % (s['message'], s['result.repairs'], s['result.min_angle']))
        check_current(s, 'after release', moved_index, part, result_repaired)
        assert math.dist(points(s, 'tn')[moved_index], dragged) < 1e-3, 'the point moved on release'
        check_rings(released, editor, s, 'after release', moved_index, before, result_repaired)
        assert te.mean_brightness(released, editor, 'te') > 0.7 * te.mean_brightness(before, editor, 'te'), \
            'the result view is dimmed or empty after release'

        # Apply Repairs: the source neutral was not dragged: a question lists its repairs;
        # Cancel moves nothing, Apply All every photo's repaired landmarks.
        used = {v: points(s, 'used.' + v) for v in ('sn', 'se', 'tn')}
        was = {v: points(s, v) for v in ('sn', 'se', 'tn')}
        x, y, w, h = numbers(s['button.message_action'])
        for answer in ('Escape', 'alt+a'):
            xdo('mousemove', round(editor.origin[0] + x + w / 2), round(editor.origin[1] + y + h / 2))
            time.sleep(0.3)
            xdo('click', 1)
            question = te.find_window('^Apply Repairs$', 20)
            time.sleep(0.5)
            xdo('windowfocus', '--sync', question)
            xdo('key', answer)
            if answer == 'Escape':
                time.sleep(1.5)
                s = read_state(editor.state_path)
                for v in ('sn', 'se', 'tn'):
                    assert points(s, v) == was[v], 'Cancel moved the %s landmarks' % v
                log('Apply Repairs asked about the photos not dragged; Cancel moved nothing')
                xdo('windowfocus', '--sync', te.find_window('Crease$', 10))
        editor.settle()
        s = editor.state
        applied = screenshot(name(3))
        for v in ('sn', 'se', 'tn'):
            now = points(s, v)
            assert max(math.dist(a, b) for a, b in zip(now, used[v])) < 1e-3, \
                'Apply Repairs did not write the %s landmarks' % v
        moved = max(math.dist(a, b) for a, b in zip(points(s, 'sn'), was['sn']))
        log('applied: sn moved up to %.1f px; message %r; repairs %r'
            % (moved, s['message'], s['result.repairs']))
        assert moved > 1, 'Apply Repairs changed nothing'
        assert s['stale'] == '' and s['result.inverted'] == '0', s
        assert 'source-neutral' not in s['result.repairs'], \
            'the applied source landmarks were repaired again: %r' % s['result.repairs']
        # No ring left on the sources: they are where the repair put them.
        for view in ('sn', 'se'):
            score = ring_score(applied, *editor.screen(view, *points(s, view)[moved_index]),
                               ring_radius(editor, view, 7))
            assert score < 0.2, 'an amber ring is left on %s after Apply Repairs' % view

        # One Ctrl+Z takes the whole repair back; the drag stays.
        xdo('key', 'ctrl+z')
        editor.settle()
        s = editor.state
        screenshot(name(4))
        for v in ('sn', 'se', 'tn'):
            assert max(math.dist(a, b) for a, b in zip(points(s, v), was[v])) < 1e-3, \
                'one undo did not take the repair of %s back' % v
        check_current(s, 'after Ctrl+Z', moved_index, part, result_repaired)
        log('after Ctrl+Z: repairs %r' % s['result.repairs'])
    finally:
        editor.close()


def main():
    exe, out = sys.argv[1], sys.argv[2]
    os.makedirs(out, exist_ok=True)
    te.prepare()
    for case in CASES:
        fold_drag(exe, out, *case)
    print('ok')


if __name__ == '__main__':
    main()
