#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
# GUI test: starts the real editor on the demo under Xvfb, drags one landmark and paints
# one brush stroke with real X pointer events (xdotool), waits for the worker, takes
# screenshots (ImageMagick import) and checks that the result view changed inside the
# painted region and that the CorD shown is a number.
#
# Usage: test-editor.py CREASE-TEST-EDITOR OUTPUT-DIR
# crease-test-editor (tests/gui/crease-test-editor.c) is the editor's application with
# a state file, CREASE_TEST_STATE, that each window writes (a key=value file, after each
# frame painted since a result, a message, ...) from its own properties and signals:
# where its views are, landmarks, busy; pixels are read from the screenshots only.

import glob
import math
import os
import shutil
import subprocess
import sys
import tempfile
import time

SCREEN = (1400, 900)


def log(*args):
    print('#', *args, flush=True)


def need(tool):
    # A missing tool fails the test: build-aux/install-deps installs every one.
    if shutil.which(tool) is None:
        log('%s is not installed: run build-aux/install-deps' % tool)
        sys.exit(1)


def read_state(path):
    state = {}
    try:
        with open(path) as f:
            for line in f:
                key, _, value = line.rstrip('\n').partition('=')
                state[key] = value
    except FileNotFoundError:
        pass
    return state


def numbers(text):
    return [float(v) for v in text.split(',') if v]


def wait_settled(path, after_revision=-1, timeout=60.0):
    """Waits until a result for the latest edit is painted and the worker is idle."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        s = read_state(path)
        if s and s.get('busy') == '0' and int(s.get('revision', '-1')) > after_revision:
            time.sleep(0.4)   # the frame after the one that wrote the state
            again = read_state(path)
            if again.get('generation') == s.get('generation') and again.get('busy') == '0':
                return again
        time.sleep(0.1)
    raise SystemExit('the editor did not settle within %.0f s; last state: %r'
                     % (timeout, read_state(path)))


def private_session():
    """Runs this script again under a private X server and a private D-Bus session bus:
    never the user's display, and never another test's editor (the application is unique
    per session bus: a second `crease` would open its window in an editor running there)."""
    if os.environ.get('CREASE_GUI_TEST_INNER'):
        return
    need('xvfb-run')
    need('dbus-run-session')
    os.environ['CREASE_GUI_TEST_INNER'] = '1'
    # -noreset: by default Xvfb resets when its last client leaves, and an editor started
    # right after another one closed then failed with "cannot open display".
    os.execvp('dbus-run-session', ['dbus-run-session', '--', 'xvfb-run', '-a', '-s',
                                   '-noreset -screen 0 %dx%dx24' % SCREEN,
                                   sys.executable] + sys.argv)


def prepare():
    """Checks the tools the tests use and moves the script into a private session."""
    for tool in ('xdotool', 'import', 'convert'):
        need(tool)
    private_session()


def copy_if_regular(src, dst):
    if os.path.isfile(src):
        shutil.copy2(src, dst)


def in_short_folder(logs, run):
    """Runs @run(out) in a new short folder, copied to @logs at the end: the file choosers
    show short paths (see logged_problems for what GTK's own chooser warns)."""
    logs = os.path.abspath(logs)
    os.makedirs(logs, exist_ok=True)
    out = tempfile.mkdtemp(prefix='crease-')
    try:
        run(out)
    finally:
        shutil.copytree(out, logs, dirs_exist_ok=True, symlinks=True,
                        copy_function=copy_if_regular)
        shutil.rmtree(out, ignore_errors=True)


def logged_problems(path):
    """The criticals and warnings in the editor's log at @path, less two that are not the
    editor's: GTK's on a machine without a D-Bus session bus (a CI container), and GTK
    4.8.3's own file chooser (no portal under Xvfb) warning "Trying to snapshot GtkButton
    ... without a current allocation" for the two scroll arrows of its path bar, which it
    maps unallocated about once in 100 openings under load, whatever the folder's path
    (3 times in 300 openings at load 15-20, its path bar 662 px wide for
    /tmp/crease-XXXXXXXX/seq). crease-test-editor writes each such widget and its parents
    under the warning: only an arrow whose parent is the chooser's path bar
    (#browse_path_bar) is left out; any other warning is a problem."""
    with open(path) as f:
        lines = f.read().splitlines(True)
    problems = []
    for i, line in enumerate(lines):
        if ('CRITICAL' not in line and 'WARNING' not in line) or 'session bus' in line:
            continue
        widget, parent = (lines[i + 1:i + 3] + ['', ''])[:2]
        if ('without a current allocation' in line and widget.startswith('  GtkButton icon=pan-')
                and parent.startswith('  GtkPathBar #browse_path_bar ')):
            continue
        problems.append(line)
    return problems


def xdo(*args):
    subprocess.run(['xdotool'] + [str(a) for a in args], check=True)


def screenshot(path):
    subprocess.run(['import', '-window', 'root', path], check=True)
    ppm = path[:-4] + '.ppm'
    subprocess.run(['convert', path, ppm], check=True)
    with open(ppm, 'rb') as f:
        data = f.read()
    os.unlink(ppm)
    # Binary PPM: P6 <ws> width <ws> height <ws> maxval <single ws> pixels
    fields, pos = [], 0
    while len(fields) < 4:
        while data[pos:pos + 1].isspace():
            pos += 1
        if data[pos:pos + 1] == b'#':
            pos = data.index(b'\n', pos) + 1
            continue
        end = pos
        while not data[end:end + 1].isspace():
            end += 1
        fields.append(data[pos:end])
        pos = end
    assert fields[0] == b'P6' and fields[3] == b'255', fields
    return int(fields[1]), int(fields[2]), data[pos + 1:]


def patch_difference(a, b, cx, cy, radius):
    """Mean absolute RGB difference of two screenshots over a square patch."""
    width = a[0]
    total, n = 0, 0
    for y in range(int(cy - radius), int(cy + radius) + 1):
        for x in range(int(cx - radius), int(cx + radius) + 1):
            i = 3 * (y * width + x)
            total += sum(abs(a[2][i + k] - b[2][i + k]) for k in range(3))
            n += 3
    return total / n


class Editor:
    def __init__(self, exe, out, args=(), env=None, cache=None):
        # The first window writes state.txt, the n-th state.txt.n.
        self.state_path = os.path.join(out, 'state.txt')
        for old in glob.glob(self.state_path + '*'):
            os.unlink(old)
        # A cache folder of its own: no recovery copy from another run is offered.
        self.cache = cache or tempfile.mkdtemp(prefix='cache-', dir=out)
        # @env may name another renderer (GSK_RENDERER=gl): a plain update, not keywords.
        env = dict(dict(os.environ, GSK_RENDERER='cairo', CREASE_TEST_STATE=self.state_path,
                        GTK_A11Y='none', NO_AT_BRIDGE='1', XDG_CACHE_HOME=self.cache),
                   **(env or {}))
        self.log = open(os.path.join(out, 'editor.log'), 'w')
        self.proc = subprocess.Popen([exe] + list(args), env=env, stdout=self.log, stderr=subprocess.STDOUT)
        self.state = wait_settled(self.state_path)
        # "Crease", or "NAME — Crease" with a project open.
        geometry = subprocess.run(['xdotool', 'search', '--sync', '--onlyvisible', '--name',
                                   'Crease$', 'getwindowgeometry', '--shell'],
                                  check=True, capture_output=True, text=True).stdout
        g = dict(line.split('=') for line in geometry.split())
        self.origin = (int(g['X']), int(g['Y']))
        log('window at', self.origin, 'state', {k: v for k, v in self.state.items()
                                                 if not k.startswith('landmarks')})

    def screen(self, view, ix, iy):
        """Screen position of image point (ix, iy) of @view."""
        vx, vy, _, _ = numbers(self.state['view.' + view])
        scale, ox, oy = numbers(self.state['transform.' + view])
        return (self.origin[0] + vx + ix * scale + ox, self.origin[1] + vy + iy * scale + oy)

    def landmark(self, view, index):
        pts = numbers(self.state['landmarks.' + view])
        return pts[2 * index], pts[2 * index + 1]

    def settle(self):
        self.state = wait_settled(self.state_path, int(self.state['revision']))

    def close(self):
        self.proc.terminate()
        try:
            self.proc.wait(10)
        except subprocess.TimeoutExpired:
            self.proc.kill()
        self.log.close()


def find_window(name, timeout=10.0):
    """The id of a visible window whose name matches @name, once one appears."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        found = subprocess.run(['xdotool', 'search', '--onlyvisible', '--name', name],
                               capture_output=True, text=True).stdout.split()
        if found:
            return found[0]
        time.sleep(0.2)
    raise SystemExit('no window named %r appeared' % name)


def drag(points, button=1):
    x, y = points[0]
    xdo('mousemove', round(x), round(y))
    time.sleep(0.2)
    xdo('mousedown', button)
    time.sleep(0.1)
    for x, y in points[1:]:
        xdo('mousemove', round(x), round(y))
        time.sleep(0.05)
    time.sleep(0.1)
    xdo('mouseup', button)


def mean_brightness(shot, editor, view):
    x0, y0, w, h = numbers(editor.state['view.' + view])
    x0, y0 = int(x0 + editor.origin[0]), int(y0 + editor.origin[1])
    width, total, n = shot[0], 0, 0
    for y in range(y0 + 20, y0 + int(h) - 20, 4):
        for x in range(x0 + 20, x0 + int(w) - 20, 4):
            i = 3 * (y * width + x)
            total += shot[2][i] + shot[2][i + 1] + shot[2][i + 2]
            n += 3
    return total / n


def hold_chin_over_nose(editor):
    """The target's chin dragged over its nose in four steps, the button still held: an
    edit that gives no result (a folded mesh) while it lasts."""
    cx, cy = editor.landmark('tn', 8)
    nx, ny = editor.landmark('tn', 33)
    sx, sy = editor.screen('tn', cx, cy)
    tx, ty = editor.screen('tn', nx + 25, ny - 40)
    xdo('mousemove', round(sx), round(sy))
    time.sleep(0.2)
    xdo('mousedown', 1)
    for t in (0.25, 0.5, 0.75, 1.0):
        xdo('mousemove', round(sx + t * (tx - sx)), round(sy + t * (ty - sy)))
        time.sleep(0.1)


def stale_on_failure(exe, out):
    """Real photos; the target neutral's chin dragged up over the nose: the run fails, and
    while the drag lasts the old result is dimmed with the reason and its CorD figures are
    dimmed too; Ctrl+Z brings a current result back, no longer marked."""
    faces = os.environ.get('CREASE_FACES_DIR', '')
    photos = [os.path.join(faces, 'neutral', '136.jpg'), os.path.join(faces, 'smiling', '136.jpg'),
              os.path.join(faces, 'neutral', '002.jpg')]
    missing = [p for p in photos if not os.path.exists(p)]
    assert not missing, 'missing test photos: %r' % missing
    editor = Editor(exe, out, photos)
    try:
        assert editor.state['stale'] == '' and editor.state['cord_dim'] == '0', editor.state
        before = screenshot(os.path.join(out, '7-current.png'))
        hold_chin_over_nose(editor)
        # Still held: the edit that fails is in progress.
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline:
            s = read_state(editor.state_path)
            if s.get('stale') and s.get('cord_dim') == '1' and s.get('busy') == '0':
                break
            time.sleep(0.2)
        else:
            raise SystemExit('the old result was not marked out of date: %r' % read_state(editor.state_path))
        time.sleep(0.5)
        during = screenshot(os.path.join(out, '7-stale.png'))
        log('during the failing drag: %r; message %r' % (s['stale'], s['message']))
        b0, b1 = mean_brightness(before, editor, 'te'), mean_brightness(during, editor, 'te')
        log('result view brightness %.1f before, %.1f while out of date' % (b0, b1))
        assert b1 < 0.7 * b0, 'the out-of-date result is not dimmed'
        assert 'no new result' in s['message'].lower(), s['message']
        # The user moved the target neutral's chin: the message says so, whichever image
        # the fold shows on (every image shares the target's triangles).
        assert 'change to the target neutral' in s['message'], s['message']
        xdo('mouseup', 1)
        time.sleep(1.0)
        s = read_state(editor.state_path)
        assert s.get('stale'), 'the failed result lost its mark on release'
        xdo('key', 'ctrl+z')
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline:
            s = read_state(editor.state_path)
            if s.get('stale') == '' and s.get('cord_dim') == '0' and s.get('busy') == '0':
                break
            time.sleep(0.2)
        else:
            raise SystemExit('Ctrl+Z did not bring a current result: %r' % read_state(editor.state_path))
        time.sleep(0.5)
        after = screenshot(os.path.join(out, '7-current-again.png'))
        b2 = mean_brightness(after, editor, 'te')
        log('after Ctrl+Z: brightness %.1f, CorD %s' % (b2, s['cord_label']))
        assert abs(b2 - b0) < 3, 'the result view did not come back'
    finally:
        editor.close()


MINT = (0, 255, 160)   # crease_mouth_color (src/app/crease-palette.c)


def mint_pixels(shot, box):
    """Pixels near the mouth outline's colour inside @box (screen x0, y0, x1, y1)."""
    n = 0
    for y in range(int(box[1]), int(box[3]) + 1):
        for x in range(int(box[0]), int(box[2]) + 1):
            r, g, b = pixel(shot, x, y)
            if abs(r - MINT[0]) + abs(g - MINT[1]) + abs(b - MINT[2]) < 90:
                n += 1
    return n


def click_check(editor, key):
    x, y, w, h = numbers(editor.state['button.' + key])
    # The box of a GtkCheckButton is at its left end.
    xdo('mousemove', round(editor.origin[0] + x + 10), round(editor.origin[1] + y + h / 2))
    time.sleep(0.3)
    xdo('click', 1)


def wait_state(editor, key, value, timeout=60.0):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        s = read_state(editor.state_path)
        if s.get(key) == value and s.get('busy') == '0':
            time.sleep(0.5)   # the frame that shows it
            editor.state = read_state(editor.state_path)
            return editor.state
        time.sleep(0.2)
    raise SystemExit('%s did not become %r: %r' % (key, value, read_state(editor.state_path)))


def mouth_overlay(exe, out):
    """doc/algorithm.md §10: an open smile (030) onto a closed mouth (119) fills the mouth
    from the source. "Outline the filled mouth on the result" (off at first) draws the
    filled mask in mint on the result: mint pixels inside the result's mouth, none
    elsewhere in the view; clicking the fill switch off hides it at once and the next
    result has no filled mouth (no mint anywhere); on again, it comes back. An out-of-date
    result (a drag that gives none) does not show it."""
    faces = os.environ.get('CREASE_FACES_DIR', '')
    photos = [os.path.join(faces, 'neutral', '030.jpg'), os.path.join(faces, 'smiling', '030.jpg'),
              os.path.join(faces, 'neutral', '119.jpg')]
    missing = [p for p in photos if not os.path.exists(p)]
    assert not missing, 'missing test photos: %r' % missing
    editor = Editor(exe, out, photos)
    try:
        x0, y0, w, h = numbers(editor.state['view.te'])
        view = (editor.origin[0] + x0 + 2, editor.origin[1] + y0 + 2,
                editor.origin[0] + x0 + w - 3, editor.origin[1] + y0 + h - 30)
        lips = [editor.screen('te', *editor.landmark('te', i)) for i in range(48, 60)]
        inner = [editor.screen('te', *editor.landmark('te', i)) for i in range(60, 68)]
        mouth = (min(p[0] for p in lips) - 3, min(p[1] for p in lips) - 3,
                 max(p[0] for p in lips) + 3, max(p[1] for p in lips) + 3)
        opened = (min(p[0] for p in inner) - 3, min(p[1] for p in inner) - 3,
                  max(p[0] for p in inner) + 3, max(p[1] for p in inner) + 3)
        assert editor.state['mouth_overlay'] == '0', 'the mouth outline is on by default'
        off = screenshot(os.path.join(out, '9-mouth-off.png'))
        assert mint_pixels(off, view) == 0, 'mint on the result before the outline was asked for'

        click_check(editor, 'mouth_on_result')
        wait_state(editor, 'mouth_overlay', '1')
        on = screenshot(os.path.join(out, '9-mouth-on.png'))
        inside, total = mint_pixels(on, opened), mint_pixels(on, view)
        log('mouth outline on: %d mint pixels round the opened mouth, %d in the whole view'
            % (inside, total))
        assert inside >= 40, 'no outline round the filled mouth'
        assert total == inside, 'mint outside the filled mouth'
        assert mint_pixels(on, mouth) == inside

        # A change that gives no result: the old result is out of date, and so is its
        # mouth (the target's chin dragged over its nose, held; Ctrl+Z after release).
        hold_chin_over_nose(editor)
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline:
            s = read_state(editor.state_path)
            if s.get('stale') and s.get('busy') == '0':
                break
            time.sleep(0.2)
        else:
            raise SystemExit('the failed drag did not mark the result: %r' % read_state(editor.state_path))
        time.sleep(0.5)
        stale = screenshot(os.path.join(out, '9-mouth-stale.png'))
        s = read_state(editor.state_path)
        log('out of date: mouth_overlay=%s, %d mint pixels' % (s['mouth_overlay'], mint_pixels(stale, view)))
        assert s['mouth_overlay'] == '0' and mint_pixels(stale, view) == 0, \
            'the outline stayed on an out-of-date result'
        xdo('mouseup', 1)
        time.sleep(1.0)
        xdo('key', 'ctrl+z')
        wait_state(editor, 'stale', '')
        wait_state(editor, 'mouth_overlay', '1')

        revision = int(editor.state['revision'])
        click_check(editor, 'mouth_check')
        editor.state = wait_settled(editor.state_path, revision)
        assert editor.state['mouth_overlay'] == '0', 'the outline outlived the fill switch'
        unfilled = screenshot(os.path.join(out, '9-mouth-unfilled.png'))
        log('fill off: %d mint pixels; the mouth changed by %.1f'
            % (mint_pixels(unfilled, view), patch_difference(off, unfilled,
                                                             (opened[0] + opened[2]) / 2,
                                                             (opened[1] + opened[3]) / 2, 3)))
        assert mint_pixels(unfilled, view) == 0, 'mint on a result without a filled mouth'

        revision = int(editor.state['revision'])
        click_check(editor, 'mouth_check')
        editor.state = wait_settled(editor.state_path, revision)
        wait_state(editor, 'mouth_overlay', '1')
        again = screenshot(os.path.join(out, '9-mouth-again.png'))
        assert mint_pixels(again, opened) >= 40, 'the outline did not come back with the fill'
    finally:
        editor.close()


def main():
    exe, out = sys.argv[1], sys.argv[2]
    os.makedirs(out, exist_ok=True)
    prepare()

    editor = Editor(exe, out, ["--demo"])
    try:
        run(editor, out)
    finally:
        editor.close()
    bad_input(exe, out)
    stale_on_failure(exe, out)
    mouth_overlay(exe, out)
    print('ok')


def answer_unsaved(editor, key, timeout=10.0):
    """Answers the "Save the changes?" question by its mnemonic (alt+d: Discard)."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        found = subprocess.run(['xdotool', 'search', '--onlyvisible', '--name',
                                '^Unsaved changes$'], capture_output=True, text=True)
        if found.returncode == 0 and found.stdout.split():
            time.sleep(0.5)
            xdo('windowfocus', '--sync', found.stdout.split()[0])
            xdo('key', key)
            return
        if editor.proc.poll() is not None:
            return
        time.sleep(0.2)
    raise SystemExit('no question about unsaved changes appeared')


def wait_message(editor, words, timeout=30.0):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        message = read_state(editor.state_path).get('message', '')
        if all(w in message.lower() for w in words):
            return message
        time.sleep(0.2)
    raise SystemExit('no message with %r; last: %r'
                     % (words, read_state(editor.state_path).get('message')))


def bad_input(exe, out):
    """An unreadable photo, and three photos without landmarks (not taken as aligned
    unless the user says so): a message in the window, no run, no crash."""
    junk = os.path.join(out, 'junk.jpg')
    with open(junk, 'wb') as f:
        f.write(b'\xff\xd8\xff\xe0 this is not a JPEG' * 20)
    grey = []
    for name, size in (('a.png', '64x64'), ('b.png', '64x64'), ('c.png', '80x64')):
        grey.append(os.path.join(out, name))
        subprocess.run(['convert', '-size', size, 'xc:gray50', grey[-1]], check=True)

    editor = Editor(exe, out, [junk, grey[1], grey[2]])
    try:
        message = wait_message(editor, ['could not open', 'source neutral', 'junk.jpg'])
        log('unreadable photo: %r' % message)
        screenshot(os.path.join(out, '5-unreadable.png'))
        assert editor.proc.poll() is None, 'the editor died on an unreadable photo'
    finally:
        editor.close()

    editor = Editor(exe, out, grey)
    try:
        # Aligned mode is the user's choice, never a fallback: photos without landmarks
        # give no result, and the window says which photos and what to do.
        message = wait_message(editor, ['no result yet', 'source neutral', 'target neutral',
                                        'ctrl+d', 'aligned photos'])
        log('no landmarks: %r' % message)
        s = read_state(editor.state_path)
        assert s.get('generation') == '0' and s.get('busy') == '0', 'a run without landmarks'
        screenshot(os.path.join(out, '6-no-landmarks.png'))
        assert editor.proc.poll() is None, 'the editor died on photos without landmarks'
    finally:
        editor.close()


def repairs(editor, out, sx, sy):
    """doc/algorithm.md §1: the target's lower inner lip (66) dragged over the upper one
    (62) is a crossed closed mouth, repaired, not refused: a result comes, the message
    names the repair with Apply Repairs. 66 was placed by hand, so the repair leaves it
    and moves 62 above it; one click writes that into the landmarks (66 where it was
    dropped, 62 the closed gap above), and one Ctrl+Z takes the whole repair back."""
    xdo('mousemove', round(sx), round(sy))
    time.sleep(0.2)
    xdo('key', 'l')
    time.sleep(0.3)
    up, low = editor.landmark('tn', 62), editor.landmark('tn', 66)
    start = editor.screen('tn', *low)
    end = editor.screen('tn', low[0], up[1] - 3)
    drag([start] + [(start[0], start[1] + t * (end[1] - start[1])) for t in (0.25, 0.5, 0.75, 1)])
    editor.settle()
    message = wait_message(editor, ['repaired', 'inner lip', '62'])
    log('repair message: %r' % message)
    editor.state = wait_settled(editor.state_path)
    crossed_up, crossed_low = editor.landmark('tn', 62), editor.landmark('tn', 66)
    log('dragged: 62 at y %.1f, 66 at y %.1f' % (crossed_up[1], crossed_low[1]))
    assert crossed_low[1] < crossed_up[1], 'the drag did not cross the lips'
    assert 'no new result' not in message.lower(), 'a crossed mouth was refused'
    screenshot(os.path.join(out, '4a-repaired.png'))
    x, y, w, h = numbers(editor.state['button.message_action'])
    xdo('mousemove', round(editor.origin[0] + x + w / 2), round(editor.origin[1] + y + h / 2))
    time.sleep(0.3)
    xdo('click', 1)
    editor.settle()
    fixed_up, fixed_low = editor.landmark('tn', 62), editor.landmark('tn', 66)
    log('applied: 62 at y %.1f, 66 at y %.1f' % (fixed_up[1], fixed_low[1]))
    assert fixed_low[1] > fixed_up[1], 'Apply Repairs did not uncross the lips'
    assert math.hypot(fixed_low[0] - crossed_low[0], fixed_low[1] - crossed_low[1]) < 1e-3, \
        'the repair moved 66, placed by hand'
    assert fixed_up[1] < crossed_up[1] - 1, 'the repair did not move 62 above 66'
    assert 'inner lip 62' in message and '66' not in message.split('inner lip')[1][:8], \
        'the message lists 66, placed by hand: %r' % message
    xdo('mousemove', round(sx), round(sy))
    time.sleep(0.2)
    xdo('key', 'ctrl+z')
    editor.settle()
    back_up, back_low = editor.landmark('tn', 62), editor.landmark('tn', 66)
    assert math.hypot(back_up[0] - crossed_up[0], back_up[1] - crossed_up[1]) < 1e-3
    assert math.hypot(back_low[0] - crossed_low[0], back_low[1] - crossed_low[1]) < 1e-3, \
        'one undo did not take the whole repair back'
    # R over the target's view, 66 still selected: its mark goes, and the repair moves it
    # again (both points to their midline).
    xdo('mousemove', round(start[0]), round(start[1] - 40))
    time.sleep(0.3)
    xdo('key', 'r')
    editor.settle()
    message = wait_message(editor, ['repaired', 'inner lip 62, 66'])
    log('after R: %r' % message)
    screenshot(os.path.join(out, '4b-let-repair.png'))


def pixel(shot, x, y):
    i = 3 * (int(y) * shot[0] + int(x))
    return tuple(shot[2][i:i + 3])


def diff_colour_bar(editor, out):
    """Alt+5: Diff mode shows D_src | D_syn with a colour bar at the right of the result
    view (red at the top, white in the middle, blue at the bottom); Alt+1 goes back to
    DaWF, without it."""
    x0, y0, w, h = numbers(editor.state['view.te'])
    # In the 96 px strip at the right edge (crease-result-view.c): 10 px in, 14 px wide.
    bar_x = editor.origin[0] + x0 + w - 96 + 10 + 7
    bar_h = max(40, int(h) // 2)
    bar_y = editor.origin[1] + y0 + (int(h) - bar_h) // 2
    xdo('mousemove', round(editor.origin[0] + x0 + w / 2), round(editor.origin[1] + y0 + h / 2))
    revision = int(editor.state['revision'])
    xdo('key', 'alt+5')
    time.sleep(1.0)
    editor.state = wait_settled(editor.state_path, revision - 1)
    time.sleep(0.5)
    shot = screenshot(os.path.join(out, '8-diff.png'))
    top, middle, bottom = (pixel(shot, bar_x, bar_y + 3), pixel(shot, bar_x, bar_y + bar_h // 2),
                           pixel(shot, bar_x, bar_y + bar_h - 3))
    log('Diff colour bar: top %r, middle %r, bottom %r' % (top, middle, bottom))
    assert top[0] > 200 and top[2] < 60, 'no red at the top of the colour bar'
    assert min(middle) > 200, 'no white in the middle of the colour bar'
    assert bottom[2] > 200 and bottom[0] < 60, 'no blue at the bottom of the colour bar'
    xdo('key', 'alt+1')
    time.sleep(1.5)
    shot = screenshot(os.path.join(out, '8-dawf-again.png'))
    top = pixel(shot, bar_x, bar_y + 3)
    log('DaWF again: %r where the bar was' % (top,))
    assert not (top[0] > 200 and top[2] < 60 and top[1] < 60), 'the colour bar outlived Diff mode'


def run(editor, out):
    shot0 = screenshot(os.path.join(out, '0-start.png'))

    # 1. Drag the chin (landmark 8) of the source expression down: the jaw drops, the
    #    transfer moves the target's chin, and nothing folds.
    moved, dx, dy = int(os.environ.get('TEST_LANDMARK', 8)), 0, int(os.environ.get('TEST_DY', 8))
    lx, ly = editor.landmark('se', moved)
    sx, sy = editor.screen('se', lx, ly)
    scale = numbers(editor.state['transform.se'])[0]
    before_te = editor.landmark('te', moved)
    path = [(sx, sy)] + [(sx + t * dx * scale, sy + t * dy * scale) for t in (0, 0.25, 0.5, 0.75, 1)]
    drag(path)
    editor.settle()
    nx, ny = editor.landmark('se', moved)
    log('landmark %d moved from (%.1f, %.1f) to (%.1f, %.1f)' % (moved, lx, ly, nx, ny))
    assert math.hypot(nx - lx - dx, ny - ly - dy) < 2.5, 'the drag did not move the landmark'
    shot1 = screenshot(os.path.join(out, '1-dragged.png'))
    after_te = editor.landmark('te', moved)
    log('its transfer onto the target moved from (%.1f, %.1f) to (%.1f, %.1f)'
        % (before_te + after_te))
    mx, my = editor.screen('te', (before_te[0] + after_te[0]) / 2, (before_te[1] + after_te[1]) / 2)
    d = patch_difference(shot0, shot1, mx, my, 4)
    log('result change at the moved landmark after the drag: %.2f' % d)
    assert d > 1.0, 'the result did not follow the landmark drag'

    # 2. Brush: paint region 1 over the left crow's feet (region 4 there in the demo,
    #    lambda changes), a short stroke beside the outer corner of the left eye (45).
    xdo('mousemove', round(sx), round(sy))
    time.sleep(0.2)
    xdo('key', 'b')
    time.sleep(0.3)
    e42, e45 = editor.landmark('se', 42), editor.landmark('se', 45)
    iod = math.hypot(*[a - b for a, b in zip(editor.landmark('se', 45), editor.landmark('se', 36))])
    cx, cy = e45[0] + 0.45 * (e45[0] - e42[0]), e45[1] + 0.45 * (e45[1] - e42[1])
    stroke = [editor.screen('se', cx, cy + t * 0.12 * iod) for t in (-1, -0.5, 0, 0.5, 1)]
    drag(stroke)
    editor.settle()
    shot2 = screenshot(os.path.join(out, '2-painted.png'))

    t42, t45 = editor.landmark('te', 42), editor.landmark('te', 45)
    tx, ty = t45[0] + 0.45 * (t45[0] - t42[0]), t45[1] + 0.45 * (t45[1] - t42[1])
    px, py = editor.screen('te', tx, ty)
    d_paint = patch_difference(shot1, shot2, px, py, 5)
    log('result change inside the painted region: %.2f' % d_paint)
    # Far from the stroke (the lower lip) nothing may change.
    lip = editor.screen('te', *editor.landmark('te', 57))
    d_far = patch_difference(shot1, shot2, lip[0], lip[1], 4)
    log('result change at the lower lip: %.2f' % d_far)
    assert d_paint > 1.0, 'the result did not change inside the painted region'
    assert d_far < 0.5, 'the result changed far from the stroke'

    # 3. Undo (Ctrl+Z, a real key press) takes the stroke back: the result returns to
    #    what it was after the drag.
    xdo('mousemove', round(px), round(py))
    time.sleep(0.2)
    xdo('key', 'ctrl+z')
    editor.settle()
    shot3 = screenshot(os.path.join(out, '3-undone.png'))
    d_undo = patch_difference(shot1, shot3, px, py, 5)
    log('after undo, difference from before the stroke: %.2f' % d_undo)
    assert d_undo < 0.5, 'undo did not restore the result'
    xdo('key', 'ctrl+shift+z')
    editor.settle()
    d_redo = patch_difference(shot2, screenshot(os.path.join(out, '4-redone.png')), px, py, 5)
    log('after redo, difference from the painted result: %.2f' % d_redo)
    assert d_redo < 0.5, 'redo did not bring the stroke back'

    cord = editor.state.get('cord_label', '')
    log('CorD shown: %r' % cord)
    value = float(cord)
    assert math.isfinite(value) and -1 <= value <= 1, 'CorD is not a cosine: %r' % cord

    repairs(editor, out, sx, sy)
    diff_colour_bar(editor, out)

    # 4. Quit (Ctrl+Q): the document changed, so the editor asks first; Discard (Alt+D)
    #    closes it. The window disposes its worker; a clean exit, no critical.
    xdo('key', 'ctrl+q')
    answer_unsaved(editor, 'alt+d')
    status = editor.proc.wait(20)
    log('exit status after Ctrl+Q: %d' % status)
    assert status == 0, 'the editor did not quit cleanly'
    problems = logged_problems(os.path.join(out, 'editor.log'))
    assert not problems, 'the editor logged problems:\n' + ''.join(problems)


if __name__ == '__main__':
    main()
