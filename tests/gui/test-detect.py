#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
# GUI test of "Suggest Regions" and "Detect Landmarks": the real editor under Xvfb, real
# key presses and clicks (xdotool), the window's state file (CREASE_TEST_STATE) and
# screenshots. Suggest on the demo, accept with a click, check that the region map and
# the result changed and that Ctrl+Z takes it back; with dlib, detect on the demo, on
# real photos without landmarks (checked against the dlib .pts files beside the test
# faces), on a photo holding two faces, and on photos without any face (the message,
# then the three-click placement); Ctrl+Z undoes each detection in one step.
#
# Usage: test-detect.py CREASE-TEST-EDITOR OUTPUT-DIR detect|nodetect

import math
import os
import subprocess
import sys
import time

from guitest import ed as te
log, read_state, numbers, xdo, screenshot = te.log, te.read_state, te.numbers, te.xdo, te.screenshot


def wait_for(editor, what, predicate, timeout=120.0):
    """Polls the state file until @predicate(state) holds; returns that state."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        s = read_state(editor.state_path)
        if s and predicate(s):
            time.sleep(0.4)   # the frame after the one that wrote the state
            editor.state = read_state(editor.state_path)
            return editor.state
        time.sleep(0.1)
    raise SystemExit('timed out waiting for %s; last state: %r'
                     % (what, {k: v for k, v in read_state(editor.state_path).items()
                               if not k.startswith('landmarks')}))


def settled(s):
    """Every run asked for is answered (busy: the window's "busy" property), and no
    detection or suggestion runs."""
    return s.get('busy') == '0' and s.get('detect_busy') == '0'


def idle(s):
    """Nothing runs, also when no run could start (photos without landmarks of different
    sizes) or the last one failed: since "busy" counts answers, the same as settled()."""
    return settled(s)


def labels(s):
    return [int(v) for v in numbers(s['labels'])]


def points(s, view):
    v = numbers(s.get('landmarks.' + view, ''))
    return list(zip(v[0::2], v[1::2]))


def view_difference(a, b, editor, view, size=12):
    """The largest mean absolute RGB difference of two screenshots over the square
    patches (of @size pixels) tiling a view: a change in one small region shows."""
    x0, y0, w, h = numbers(editor.state['view.' + view])
    x0, y0 = int(x0 + editor.origin[0]) + 2, int(y0 + editor.origin[1]) + 2
    width, best = a[0], 0.0
    for py in range(y0, y0 + int(h) - 4 - size, size):
        for px in range(x0, x0 + int(w) - 4 - size, size):
            total = 0
            for y in range(py, py + size):
                i, j = 3 * (y * width + px), 3 * (y * width + px + size)
                total += sum(abs(p - q) for p, q in zip(a[2][i:j], b[2][i:j]))
            best = max(best, total / (3 * size * size))
    return best


def key(editor, keys):
    # The pointer over the source expression view: keys go to the window either way.
    x, y, w, h = numbers(editor.state['view.se'])
    xdo('mousemove', round(editor.origin[0] + x + w / 2), round(editor.origin[1] + y + 20))
    time.sleep(0.2)
    xdo('key', keys)


def click(editor, x, y):
    """A real click at window surface position (x, y)."""
    xdo('mousemove', round(editor.origin[0] + x), round(editor.origin[1] + y))
    time.sleep(0.3)
    xdo('click', 1)


def check_log(out):
    problems = te.logged_problems(os.path.join(out, 'editor.log'))
    assert not problems, 'the editor logged problems:\n' + ''.join(problems)


def suggest_on_demo(editor, out):
    before = screenshot(os.path.join(out, 'd0-demo.png'))
    labels0 = labels(editor.state)
    log('region map before:', labels0)

    key(editor, 'ctrl+r')
    s = wait_for(editor, 'a proposal', lambda s: int(s.get('suggested', 0)) > 0
                 and 'button.accept' in s)
    n = int(s['suggested'])
    log('proposed %d regions; the map is still %r' % (n, labels(s)))
    assert labels(s) == labels0, 'a proposal changed the region map before Accept'
    proposal = screenshot(os.path.join(out, 'd1-proposal.png'))
    d = view_difference(before, proposal, editor, 'se')
    log('source expression view change with the proposal shown: %.2f' % d)
    assert d > 5, 'the proposal is not shown on the source expression'

    # A real click on the banner's Accept button.
    x, y, w, h = numbers(s['button.accept'])
    click(editor, x + w / 2, y + h / 2)
    s = wait_for(editor, 'the accepted map', lambda s: s.get('suggested') == '0'
                 and labels(s) != labels0 and settled(s))
    accepted = labels(s)
    log('region map after Accept:', accepted)
    assert sum(1 for c in accepted if c > 0) == n, 'the map does not hold the %d regions' % n
    shot = screenshot(os.path.join(out, 'd2-accepted.png'))
    d = view_difference(before, shot, editor, 'te')
    log('result view change after Accept: %.2f' % d)
    assert d > 2, 'the result did not change with the accepted regions'

    # One undo step takes the whole suggestion back.
    key(editor, 'ctrl+z')
    s = wait_for(editor, 'the undone map', lambda s: labels(s) == labels0 and settled(s))
    undone = screenshot(os.path.join(out, 'd3-undone.png'))
    d = view_difference(before, undone, editor, 'te')
    log('after Ctrl+Z: map %r, result view difference from before: %.2f' % (labels(s), d))
    assert d < 0.5, 'undo did not restore the result'

    # Suggest again and Discard (a real click): the map and the view are as before.
    key(editor, 'ctrl+r')
    s = wait_for(editor, 'a second proposal', lambda s: 'button.discard' in s)
    x, y, w, h = numbers(s['button.discard'])
    click(editor, x + w / 2, y + h / 2)
    s = wait_for(editor, 'the discarded proposal', lambda s: s.get('suggested') == '0'
                 and 'button.discard' not in s)
    time.sleep(0.5)
    shot = screenshot(os.path.join(out, 'd4-discarded.png'))
    d = view_difference(before, shot, editor, 'se')
    log('after Discard: map %r, source expression view difference from before: %.2f'
        % (labels(s), d))
    assert labels(s) == labels0, 'Discard changed the region map'
    assert d < 0.5, 'the source expression view still shows something after Discard'


def detect_and_undo(editor, out, name, views, expect_words):
    """Ctrl+D; waits for the message; returns the state after. Ctrl+Z must then restore
    every view's landmarks at once."""
    old = {v: points(editor.state, v) for v in views}
    key(editor, 'ctrl+d')
    # What the detection said (a failed run after it may have put its own message up).
    s = wait_for(editor, 'the detection', lambda s: idle(s)
                 and all(w in s.get('detect_message', '').lower() for w in expect_words))
    log('%s: %r' % (name, s['detect_message']))
    if s['message'] != s['detect_message']:
        log('%s: then the run said %r' % (name, s['message']))
    screenshot(os.path.join(out, 'd-%s-detected.png' % name))
    detected = {v: points(s, v) for v in views}
    key(editor, 'ctrl+z')
    s = wait_for(editor, 'the undone detection',
                 lambda s: idle(s) and all(points(s, v) == old[v] for v in views))
    screenshot(os.path.join(out, 'd-%s-undone.png' % name))
    log('%s: Ctrl+Z restored the landmarks of %s in one step' % (name, ', '.join(views)))
    return detected


def detect_on_demo(editor, out):
    detected = detect_and_undo(editor, out, 'demo', ('sn', 'se', 'tn'),
                               ['landmarks detected on 3 photos'])
    for v in ('sn', 'se', 'tn'):
        old = points(read_state(editor.state_path), v)
        shift = max(math.hypot(a[0] - b[0], a[1] - b[1]) for a, b in zip(old, detected[v]))
        log('demo %s: %d points detected, up to %.1f px from the demo\'s own' % (v, len(detected[v]), shift))
        assert len(detected[v]) == len(old) and 0 < shift < 60, 'implausible detection on the demo'


def read_pts(path):
    with open(path) as f:
        lines = f.read().split('{')[1].split('}')[0].split('\n')
    return [tuple(float(v) - 1 for v in line.split()) for line in lines if line.strip()]


def detect_on_faces(exe, out, faces):
    """Real photos without landmarks beside them (links in @out): three-click prompts,
    then Ctrl+D. The .pts files beside the test photos were made by the same dlib
    predictor, so the detection must land on them. The target is two faces side by side,
    the left one smaller: the largest is used and the count said."""
    sn, se = os.path.join(faces, 'neutral', '136.jpg'), os.path.join(faces, 'smiling', '136.jpg')
    tn = os.path.join(faces, 'neutral', '002.jpg')
    links = []
    # The region map goes with the source expression (a run needs one); no .pts.
    for name, src in (('sn-136.jpg', sn), ('se-136.jpg', se),
                      ('se-136.labels.png', se[:-4] + '.labels.png')):
        link = os.path.join(out, name)
        if os.path.lexists(link):
            os.unlink(link)
        os.symlink(src, link)
        if name.endswith('.jpg'):
            links.append(link)
    pair = os.path.join(out, 'tn-two-faces.jpg')
    # 030 cropped and shrunk beside 002 cropped: 1360 x 800, both faces large enough for
    # dlib's first search; 002's pixel (x, y) lands at (x + 257, y - 300).
    subprocess.run(['convert', '(', os.path.join(faces, 'neutral', '030.jpg'), '-crop',
                    '800x800+292+250', '+repage', '-resize', '70%', ')', '(', tn, '-crop',
                    '800x800+303+300', '+repage', ')', '-background', 'gray', '-gravity',
                    'center', '+append', '-quality', '95', pair], check=True)
    links.append(pair)

    editor = te.Editor(exe, out, links)
    try:
        assert 'landmarks.sn' not in editor.state, 'landmarks came from somewhere'
        detected = detect_and_undo(editor, out, 'faces', ('sn', 'se', 'tn'),
                                   ['landmarks detected on 3 photos',
                                    '2 faces in the target neutral photo: the largest was used'])
        for v, pts in (('sn', read_pts(sn[:-4] + '.pts')), ('se', read_pts(se[:-4] + '.pts')),
                       ('tn', [(x + 257, y - 300) for x, y in read_pts(tn[:-4] + '.pts')])):
            errors = sorted(math.hypot(a[0] - b[0], a[1] - b[1]) for a, b in zip(pts, detected[v]))
            log('%s: %d points, median %.1f px and max %.1f px from dlib\'s .pts'
                % (v, len(detected[v]), errors[len(errors) // 2], errors[-1]))
            assert len(detected[v]) == 68, 'not 68 points on %s' % v
            assert errors[len(errors) // 2] < 4, 'the detection on %s is off its face' % v
    finally:
        editor.close()
    check_log(out)


def no_face(exe, out):
    """Blank photos: a message naming the photos, the landmark tool's three-click
    placement offered, and three real clicks place the mean shape."""
    grey = []
    for name in ('blank-a.png', 'blank-b.png', 'blank-c.png'):
        grey.append(os.path.join(out, name))
        subprocess.run(['convert', '-size', '300x300', 'xc:gray60', grey[-1]], check=True)
    editor = te.Editor(exe, out, grey)
    try:
        key(editor, 'ctrl+d')
        # No result runs (the blank photos have no region): the run's generation is not
        # the last one written.
        s = wait_for(editor, 'the no-face message', lambda s: s.get('detect_busy') == '0'
                     and 'no face found in the source neutral photo' in s.get('message', '').lower()
                     and s['message'] == s.get('detect_message'))
        log('no face: %r' % s['message'])
        assert 'three clicks' in s['message'], 'the message does not offer the three clicks'
        assert 'landmarks.sn' not in s, 'landmarks appeared on a blank photo'
        screenshot(os.path.join(out, 'd-noface.png'))
        # The fallback: right eye, left eye, mouth in the source neutral view.
        for ix, iy in ((110, 120), (190, 120), (150, 210)):
            x, y = editor.screen('sn', ix, iy)
            xdo('mousemove', round(x), round(y))
            time.sleep(0.2)
            xdo('click', 1)
            time.sleep(0.3)
        s = wait_for(editor, 'the placed landmarks', lambda s: 'landmarks.sn' in s)
        pts = points(s, 'sn')
        eye = [sum(p[0] for p in pts[36:42]) / 6, sum(p[1] for p in pts[36:42]) / 6]
        log('three clicks placed %d points, right eye at (%.1f, %.1f)' % (len(pts), eye[0], eye[1]))
        assert len(pts) == 68 and math.hypot(eye[0] - 110, eye[1] - 120) < 3, \
            'the three-click placement did not follow the clicks'
        screenshot(os.path.join(out, 'd-noface-placed.png'))
    finally:
        editor.close()
    check_log(out)


def window_geometry(name, timeout=10.0):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        found = subprocess.run(['xdotool', 'search', '--onlyvisible', '--name', name],
                               capture_output=True, text=True).stdout.split()
        if found:
            out = subprocess.run(['xdotool', 'getwindowgeometry', '--shell', found[0]],
                                 check=True, capture_output=True, text=True).stdout
            g = dict(line.split('=') for line in out.split())
            return int(g['X']), int(g['Y']), int(g['WIDTH']), int(g['HEIGHT'])
        time.sleep(0.2)
    raise SystemExit('no window named %r appeared' % name)


def choose_all(editor, folder, steps):
    """The New project choosers (GTK's own), one per role in order: each (step, name) of
    @steps gives the chooser of that step its photo of @folder. A region map is said to
    be no photo, and its step asked again."""
    for step, name in steps:
        window_geometry('^New project, photo %d of 3' % step)
        time.sleep(1.0)
        xdo('key', 'ctrl+l')
        time.sleep(0.3)
        xdo('type', '--delay', '20', os.path.join(folder, name))
        time.sleep(0.5)
        xdo('key', 'Return')
        if name.endswith('.labels.png'):
            s = wait_for(editor, 'the region map refused', lambda s: 'region map, not a photo'
                         in s.get('message', ''))
            log('a region map chosen as a photo: %r' % s['message'])
            time.sleep(1.0)


def new_project(exe, out, faces, detect):
    """Ctrl+N over the demo; its choosers take three real photos without .pts, one per
    role (and a region map, given for the expression, is said to be no photo and the
    expression asked again). The views fill,
    the regions are empty, no run happens without landmarks; with dlib they are detected
    at once, and still no result until a region exists; Suggest + Accept gives one."""
    folder = os.path.join(out, 'new-photos')
    os.makedirs(folder, exist_ok=True)
    for name in os.listdir(folder):
        os.unlink(os.path.join(folder, name))
    for name, src in (('1-sn.jpg', os.path.join(faces, 'neutral', '136.jpg')),
                      ('2-se.jpg', os.path.join(faces, 'smiling', '136.jpg')),
                      ('2-se.labels.png', os.path.join(faces, 'smiling', '136.labels.png')),
                      ('3-tn.jpg', os.path.join(faces, 'neutral', '002.jpg'))):
        os.symlink(src, os.path.join(folder, name))
    editor = te.Editor(exe, out, ["--demo"])
    try:
        gen0 = editor.state['generation']   # the demo's result: nothing is run after it
        key(editor, 'ctrl+n')
        time.sleep(1.0)
        screenshot(os.path.join(out, 'n0-start-page.png'))
        choose_all(editor, folder, [(1, '1-sn.jpg'), (2, '2-se.labels.png'), (2, '2-se.jpg'),
                                    (3, '3-tn.jpg')])
        s = wait_for(editor, 'the three photos', lambda s: 'view.tn' in s
                     and numbers(s['transform.tn'])[0] < 0.5 and numbers(s['transform.sn'])[0] < 0.5)
        assert labels(s) == [0] * 8, 'a new project came with regions: %r' % labels(s)
        assert s['generation'] == gen0 and s['busy'] == '0', 'a run was answered'
        if not detect:
            s = wait_for(editor, 'the three-click offer',
                         lambda s: 'three clicks' in s.get('message', ''))
            log('without dlib: %r' % s['message'])
            assert s['generation'] == gen0 and s['busy'] == '0', 'a run without landmarks'
            screenshot(os.path.join(out, 'n1-no-dlib.png'))
            return
        s = wait_for(editor, 'the detection', lambda s: idle(s) and 'landmarks detected on 3'
                     in s.get('detect_message', '').lower())
        log('new project: %r, then %r' % (s['detect_message'], s['message']))
        for v in ('sn', 'se', 'tn'):
            assert len(points(s, v)) == 68, 'no 68 landmarks on %s' % v
        assert s['generation'] == gen0 and s['busy'] == '0', 'a run without regions'
        assert 'no wrinkle region' in s['stale'], 'the result view does not say why: %r' % s['stale']
        screenshot(os.path.join(out, 'n1-detected.png'))
        key(editor, 'ctrl+r')
        s = wait_for(editor, 'a proposal', lambda s: 'button.accept' in s)
        x, y, w, h = numbers(s['button.accept'])
        click(editor, x + w / 2, y + h / 2)
        s = wait_for(editor, 'the first result', lambda s: settled(s) and s['stale'] == ''
                     and s['cord_label'] not in ('', '–'))
        log('after Suggest and Accept: CorD %s, regions %r' % (s['cord_label'], labels(s)))
        float(s['cord_label'])
        screenshot(os.path.join(out, 'n2-first-result.png'))
    finally:
        editor.close()
    check_log(out)


def main():
    exe, out, detect = sys.argv[1], sys.argv[2], sys.argv[3] == 'detect'
    os.makedirs(out, exist_ok=True)
    te.prepare()

    editor = te.Editor(exe, out, ["--demo"])
    try:
        suggest_on_demo(editor, out)
        if detect:
            detect_on_demo(editor, out)
        else:
            key(editor, 'ctrl+d')
            s = wait_for(editor, 'the no-dlib message', lambda s: 'need dlib' in s.get('message', ''))
            log('without dlib: %r' % s['message'])
    finally:
        editor.close()
    check_log(out)
    new_project(exe, out, os.environ.get('CREASE_FACES_DIR', ''), detect)
    if not detect:
        log('built without dlib: detection on real photos not tested')
        print('ok')
        return
    no_face(exe, out)
    faces = os.environ.get('CREASE_FACES_DIR', '')
    if not os.path.isdir(os.path.join(faces, 'neutral')):
        sys.exit('the test photos %r (CREASE_FACES_DIR) are absent: tests/data/faces '
                 'should hold them' % faces)
    detect_on_faces(exe, out, faces)
    print('ok')


if __name__ == '__main__':
    main()
