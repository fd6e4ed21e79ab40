#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
# GUI tests of what the editor says, in the real editor under Xvfb (xdotool): no
# placement prompt while a detection runs, "N ms after the edit" counted from the
# stroke's last input, and the first result timed "after opening the photos".
#
# Usage: test-status.py CASE CREASE-TEST-EDITOR OUTPUT-DIR
# CASE: detect-prompt (needs a build with dlib), lag, lag-drag, overlaps, bad-pts,
# repair-message, long-title. Reuses
# the helpers of test-editor.py and test-project.py.

import os
import re
import shutil
import time

from guitest import ENV, ed, fresh_state, pr, run_case
log, xdo, read_state, numbers = ed.log, ed.xdo, ed.read_state, ed.numbers


def detect_prompt(exe, out):
    """Three photos without landmarks: they are detected at once, and while that runs no
    view asks for the three placement clicks (it says it is detecting); a photo the
    detection leaves without landmarks asks for them after."""
    faces = os.environ.get('CREASE_FACES_DIR', '')
    folder = os.path.join(out, 'bare')
    os.makedirs(folder, exist_ok=True)
    photos = []
    for role, name in (('sn', 'neutral/136'), ('se', 'smiling/136'), ('tn', 'neutral/002')):
        shutil.copy(os.path.join(faces, name + '.jpg'), os.path.join(folder, role + '.jpg'))
        photos.append(os.path.join(folder, role + '.jpg'))
    editor = ed.Editor(exe, out, photos, env=ENV)
    s = editor.state
    assert all('click' in s.get('prompt.' + v, '').lower() for v in ('sn', 'se', 'tn')), \
        'photos without landmarks: the views do not ask for the clicks'
    x, y, w, h = numbers(s['view.se'])
    xdo('mousemove', round(editor.origin[0] + x + w / 2), round(editor.origin[1] + y + h / 2))
    time.sleep(0.3)
    xdo('key', 'ctrl+d')
    watched, deadline = [], time.monotonic() + 120
    while time.monotonic() < deadline:
        s = read_state(editor.state_path)
        if s.get('detect_busy') == '1':
            if not watched:
                ed.screenshot(os.path.join(out, 'd1-detecting.png'))
            watched.append(s)
        elif watched and s.get('detect_busy') == '0' and 'landmarks.tn' in s:
            break
        time.sleep(0.05)
    assert watched, 'no detection seen: %r' % s
    editor.state = s
    try:
        for s in watched:
            prompts = [s.get('prompt.' + v, '') for v in ('sn', 'se', 'tn')]
            assert not any('click' in p.lower() for p in prompts), \
                'asked for clicks while "%s" runs: %r' % (s['message'], prompts)
        log('%d states while detecting; the views said %r, the message %r'
            % (len(watched), [watched[0].get('prompt.' + v) for v in ('sn', 'se', 'tn')],
               watched[0]['message']))
        s = editor.state
        assert all(s.get('prompt.' + v) == '' for v in ('sn', 'se', 'tn')), s
        log('detected: %r; no view asks for clicks' % s['detect_message'])
    finally:
        editor.close()


def lag(exe, out, drag=False):
    """A slow brush stroke or landmark drag (about 3 s): the "ms after the edit" of the
    result after the release counts from the stroke's last input, so it is at most the
    time from the release to the result on screen, which the test measures itself."""
    # The photo demo (136 onto 002), where a run takes long enough to matter.
    editor = ed.Editor(exe, out, ['--demo'], env=dict(ENV, CREASE_DEMO='photos'))
    try:
        # Nothing was edited yet: the first result is timed from opening the photos.
        opened = editor.state.get('updated', '')
        assert 'after opening the photos' in opened, 'first result: %r' % opened
        e42, e45 = editor.landmark('se', 42), editor.landmark('se', 45)
        cx, cy = 2 * e45[0] - e42[0], e45[1]
        if drag:
            cx, cy = editor.landmark('tn', 8)
        view = 'tn' if drag else 'se'
        xdo('mousemove', *[round(v) for v in editor.screen(view, cx, cy)])
        time.sleep(0.3)
        if not drag:
            xdo('key', 'shift+e')   # the eraser, as in the report
        time.sleep(0.5)
        before = read_state(editor.state_path)
        xdo('mousedown', 1)
        start = time.monotonic()
        for i in range(30):
            d = i if drag else 2 * i - 30
            xdo('mousemove', *[round(v) for v in editor.screen(view, cx, cy + d)])
            time.sleep(0.1)
        xdo('mouseup', 1)
        released = time.monotonic()
        key = 'landmarks.tn' if drag else 'labels'
        # When each answer was first on screen; the last one, once idle, is the exact run's.
        first_seen, deadline, s = {}, time.monotonic() + 60, {}
        while time.monotonic() < deadline:
            s = read_state(editor.state_path)
            first_seen.setdefault(s.get('generation'), time.monotonic())
            if s.get('busy') == '0' and s.get(key) != before.get(key) \
                    and time.monotonic() - first_seen[s.get('generation')] > 1.0:
                break
            time.sleep(0.05)
        assert s.get('busy') == '0', 'no result after the stroke: %r' % s
        seen = first_seen[s['generation']]
        ms = float(re.search(r'([0-9]+) ms', s['updated']).group(1))
        ed.screenshot(os.path.join(out, 'g1-after.png'))
        log('stroke %.0f ms; result seen %.0f ms after the release; the panel says %r'
            % (1000 * (released - start), 1000 * (seen - released), s['updated']))
        assert released - start > 2.5
        assert 'after the edit' in s['updated'], s['updated']
        assert ms <= 1000 * (seen - released) + 50, \
            '%s, but the result came %.0f ms after the release' % (s['updated'], 1000 * (seen - released))
    finally:
        editor.close()


def box(s, key):
    return numbers(s[key]) if key in s else None


def overlap(a, b):
    """The area two boxes (x, y, w, h) share, in square pixels."""
    w = min(a[0] + a[2], b[0] + b[2]) - max(a[0], b[0])
    h = min(a[1] + a[3], b[1] + b[3]) - max(a[1], b[1])
    return max(0, w) * max(0, h)


def inside(a, b):
    return a[0] >= b[0] - 0.5 and a[1] >= b[1] - 0.5 and a[0] + a[2] <= b[0] + b[2] + 0.5 \
        and a[1] + a[3] <= b[1] + b[3] + 0.5


def no_overlaps(exe, out):
    """Nothing covers anything, checked on the boxes the widgets are given and the views
    draw into: the target's chin dragged over its nose gives a fold hint (inside its view,
    not under the zoom level) and a message bar (not over the top views' titles); Diff's
    colour bar is off the picture."""
    faces = os.environ.get('CREASE_FACES_DIR', '')
    photos = [os.path.join(faces, 'neutral', '136.jpg'), os.path.join(faces, 'smiling', '136.jpg'),
              os.path.join(faces, 'neutral', '002.jpg')]
    editor = ed.Editor(exe, out, photos, env=ENV)
    try:
        cx, cy = editor.landmark('tn', 8)
        nx, ny = editor.landmark('tn', 33)
        ed.drag([editor.screen('tn', cx + t * (nx + 25 - cx), cy + t * (ny - 40 - cy))
                 for t in (0, 0.25, 0.5, 0.75, 1.0)])
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline:
            s = fresh_state(editor)
            if 'mark.tn.fold' in s and 'box.message_bar' in s and s.get('busy') == '0':
                break
        time.sleep(1.0)   # the bar has slid in
        s = fresh_state(editor)
        ed.screenshot(os.path.join(out, 'o1-fold.png'))
        fold, zoom, view = box(s, 'mark.tn.fold'), box(s, 'mark.tn.zoom'), box(s, 'view.tn')
        bar = box(s, 'box.message_bar')
        log('fold hint %r, zoom level %r, view %r; message bar %r; titles %r %r'
            % (fold, zoom, view, bar, s.get('box.title.sn'), s.get('box.title.se')))
        assert inside(fold, view), 'the fold hint %r is cut off by its view %r' % (fold, view)
        assert overlap(fold, zoom) == 0, 'the fold hint %r is under the zoom level %r' % (fold, zoom)
        for v in ('sn', 'se'):
            title = box(s, 'box.title.' + v)
            assert overlap(title, bar) == 0, 'the message bar %r covers the %s title %r' % (bar, v, title)
        xdo('key', 'ctrl+z')
        pr.wait_state(editor, lambda s: s.get('busy') == '0' and s.get('stale') == '', 'the undo', 60)
        xdo('key', 'alt+5')
        s = pr.wait_state(editor, lambda s: 'mark.te.colour-bar' in s and s.get('busy') == '0',
                          'the colour bar', 60)
        time.sleep(0.5)
        s = read_state(editor.state_path)
        ed.screenshot(os.path.join(out, 'o2-diff.png'))
        colour, picture = box(s, 'mark.te.colour-bar'), box(s, 'mark.te.picture')
        log('Diff: colour bar %r, picture %r, zoom level %r' % (colour, picture, s.get('mark.te.zoom')))
        assert overlap(colour, picture) == 0, 'the colour bar %r is on the picture %r' % (colour, picture)
        assert overlap(colour, box(s, 'mark.te.zoom')) == 0, 'the colour bar is under the zoom level'
        assert inside(colour, box(s, 'view.te')), 'the colour bar is cut off'
    finally:
        editor.close()


def open_target(editor, path):
    """Open ▸ Target Neutral… (the menu's mnemonic T), @path typed into its chooser."""
    x, y = editor.origin
    xdo('windowfocus', '--sync', pr.find_window('Crease$'))
    xdo('mousemove', x + 300, y + 300)
    xdo('key', 'alt+o')
    time.sleep(1.0)
    xdo('key', 't')
    pr.find_window('^Open the target neutral photo', 60)
    time.sleep(1.0)
    xdo('key', 'ctrl+l')
    time.sleep(0.3)
    xdo('key', 'ctrl+a')
    xdo('type', '--delay', '20', path)
    time.sleep(0.5)
    xdo('key', 'Return')


def bad_pts(exe, out):
    """A target photo whose .pts beside it holds a NaN: the photo opens, without
    landmarks; the message names the file, the line and the point, and says what to do
    (detect them, place them, or correct the file); the demo's other photos and landmarks
    stay, and Ctrl+Z brings its target back. With the .pts deleted, the photo opens as
    well. (The photo was refused.)"""
    faces = os.environ.get('CREASE_FACES_DIR', '')
    folder = os.path.join(out, 'nan')
    os.makedirs(folder, exist_ok=True)
    photo, pts = os.path.join(folder, 'tn.jpg'), os.path.join(folder, 'tn.pts')
    shutil.copy(os.path.join(faces, 'neutral', '002.jpg'), photo)
    with open(os.path.join(faces, 'neutral', '002.pts')) as f:
        lines = f.read().splitlines()
    first = lines.index('{') + 1
    lines[first + 30] = 'nan ' + lines[first + 30].split()[1]
    with open(pts, 'w') as f:
        f.write('\n'.join(lines) + '\n')
    editor = ed.Editor(exe, out, ['--demo'], env=ENV)
    try:
        demo = dict(editor.state)
        open_target(editor, photo)
        s = pr.wait_state(editor, lambda s: s.get('title.tn') == 'Target neutral · tn.jpg',
                          'the photo opened')
        said = ed.wait_message(editor, ['tn.pts', 'landmark 30'])
        time.sleep(1.0)
        s = read_state(editor.state_path)
        ed.screenshot(os.path.join(out, 'n1-nan.png'))
        log('a NaN in the .pts: %r' % s['message'])
        assert s['message'] == said, 'the message was replaced: %r' % s['message']
        for words in ('open without landmarks', 'Detect them (Ctrl+D)', 'three clicks',
                      'correct that landmark file'):
            assert words in said, 'the message does not say %r: %r' % (words, said)
        assert 'box.message_bar' in s, 'the message bar is not on screen'
        assert 'landmarks.tn' not in s, 'landmarks were read from the broken file'
        for key in ('landmarks.sn', 'landmarks.se', 'title.sn', 'title.se', 'labels'):
            assert s.get(key) == demo.get(key), '%s changed: %r' % (key, s.get(key))
        xdo('key', 'ctrl+z')
        s = pr.wait_state(editor, lambda s: s.get('landmarks.tn') == demo['landmarks.tn'],
                          'the demo\'s target back after Ctrl+Z')
        log('Ctrl+Z: the demo\'s target is back, %r' % s['title.tn'])
        os.unlink(pts)
        open_target(editor, photo)
        s = pr.wait_state(editor, lambda s: s.get('title.tn') == 'Target neutral · tn.jpg',
                          'the photo opened once the file is gone')
        ed.screenshot(os.path.join(out, 'n2-opened.png'))
        log('the .pts deleted: %r opened, %r' % (s['title.tn'], s['message']))
    finally:
        editor.close()


def repair_message(exe, out):
    """The drawn demo's mouth corner (target 48) dragged past 60 until repaired, on into a
    fold (refused), and back where it was repaired, then released: the repairs' message
    is on screen with the exact result (it went with the refusal, and an answer with the
    same repairs as said before did not say them again)."""
    editor = ed.Editor(exe, out, ['--demo'], env=ENV)
    try:
        corner, inner = editor.landmark('tn', 48), editor.landmark('tn', 60)
        length = ((inner[0] - corner[0]) ** 2 + (inner[1] - corner[1]) ** 2) ** 0.5

        def past(px):
            return [round(v) for v in editor.screen(
                'tn', inner[0] + (inner[0] - corner[0]) / length * px,
                inner[1] + (inner[1] - corner[1]) / length * px)]

        xdo('mousemove', *[round(v) for v in editor.screen('tn', *corner)])
        time.sleep(0.3)
        xdo('mousedown', 1)
        said = []
        for px in (10, 20, 60, 20):
            before = int(read_state(editor.state_path)['generation'])
            xdo('mousemove', *past(px))
            s = pr.wait_state(editor, lambda s: s.get('busy') == '0'
                              and int(s.get('generation', '0')) > before,
                              'the preview at %d px' % px, 60)
            time.sleep(0.3)
            said.append((px, read_state(editor.state_path)['message']))
        xdo('mouseup', 1)
        log('while held: %r' % [(px, m[:40]) for px, m in said])
        assert 'repaired' in said[1][1].lower(), 'not repaired at 20 px: %r' % said
        assert 'folds' in said[2][1], 'no fold at 60 px: %r' % said
        s = pr.wait_state(editor, lambda s: s.get('busy') == '0' and s.get('stale') == '',
                          'the exact result', 60)
        time.sleep(1.5)
        s = read_state(editor.state_path)
        ed.screenshot(os.path.join(out, 'm1-repaired.png'))
        log('after release: repairs %r; message %r' % (s['result.repairs'], s['message']))
        assert 'repaired' in s['message'].lower(), 'the repairs are not said: %r' % s['message']
    finally:
        editor.close()


def long_title(exe, out):
    """A target photo with a long file name: its view's title ends in an ellipsis beside
    the enlarge button, not under it, and keeps the role at its start (the label ran past
    its view, cut off on the left: "a-target-neutral-photo-with-a-rather-long-file-na"
    without "Target neutral ·")."""
    faces = os.environ.get('CREASE_FACES_DIR', '')
    name = 'a-target-neutral-photo-with-a-rather-long-file-name-2026-12-25'
    for ext in ('.jpg', '.pts'):
        shutil.copy(os.path.join(faces, 'neutral', '002' + ext), os.path.join(out, name + ext))
    photos = [os.path.join(faces, 'neutral', '136.jpg'), os.path.join(faces, 'smiling', '136.jpg'),
              os.path.join(out, name + '.jpg')]
    editor = ed.Editor(exe, out, photos, env=ENV)
    try:
        s = fresh_state(editor)
        ed.screenshot(os.path.join(out, 't1-long-title.png'))
        title, button, view = box(s, 'box.title.tn'), box(s, 'button.enlarge.tn'), box(s, 'view.tn')
        log('title %r, enlarge button %r, view %r' % (title, button, view))
        assert s['title.tn'] == 'Target neutral · ' + name + '.jpg', s['title.tn']
        assert inside(title, view), 'the title %r runs past its view %r' % (title, view)
        assert overlap(title, button) == 0, 'the title %r is under the enlarge button %r' % (title, button)
    finally:
        editor.close()


CASES = {'overlaps': no_overlaps, 'detect-prompt': detect_prompt, 'lag': lag,
         'lag-drag': lambda exe, out: lag(exe, out, True), 'bad-pts': bad_pts,
         'repair-message': repair_message, 'long-title': long_title}


def main():
    run_case(CASES)


if __name__ == '__main__':
    main()
