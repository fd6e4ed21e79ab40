#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
# GUI test of projects in the real editor under Xvfb (xdotool): save through the file
# chooser and open again (landmarks, title), a broken project opened over a document
# (a message, the document kept, the file untouched), damaged and newer projects, autosave
# recovery after a kill, and the editor in Simplified Chinese.
#
# Usage: test-project.py CREASE-TEST-EDITOR OUTPUT-DIR LOCALE-DIR [CREASE]
# Reuses the helpers of test-editor.py (Editor, state file, screenshots).

import glob
import importlib.util
import json
import os
import shutil
import signal
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
spec = importlib.util.spec_from_file_location('editor_test', os.path.join(HERE, 'test-editor.py'))
ed = importlib.util.module_from_spec(spec)
spec.loader.exec_module(ed)
log, xdo, read_state, numbers = ed.log, ed.xdo, ed.read_state, ed.numbers
find_window = ed.find_window


def wait_state(editor, test, what, timeout=30.0):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        s = read_state(editor.state_path)
        if s and test(s):
            editor.state = s
            return s
        time.sleep(0.2)
    raise SystemExit('timed out waiting for %s; last state: %r'
                     % (what, {k: v for k, v in read_state(editor.state_path).items()
                               if not k.startswith(('landmarks', 'view', 'transform'))}))


def drag_chin(editor, dy=8):
    lx, ly = editor.landmark('se', 8)
    sx, sy = editor.screen('se', lx, ly)
    scale = numbers(editor.state['transform.se'])[0]
    ed.drag([(sx, sy)] + [(sx, sy + t * dy * scale) for t in (0, 0.25, 0.5, 0.75, 1)])
    editor.settle()
    return editor.landmark('se', 8)


def chooser(path):
    """Types @path into the file chooser that just opened (GTK's own, without a portal),
    once it is on screen (a slow editor, under AddressSanitizer, would take the keys in
    its name entry before Ctrl+L, which selects only "Untitled")."""
    find_window('^(Save the|Open a|Export )', 60)
    time.sleep(1.0)
    xdo('key', 'ctrl+l')
    time.sleep(0.3)
    xdo('key', 'ctrl+a')
    xdo('type', '--delay', '20', path)
    time.sleep(0.5)
    xdo('key', 'Return')


def quit_clean(editor):
    xdo('key', 'ctrl+q')
    status = editor.proc.wait(20)
    assert status == 0, 'exit status %d' % status
    editor.log.flush()
    problems = ed.logged_problems(editor.log.name)
    assert not problems, 'the editor logged problems:\n' + ''.join(problems)


def save_and_reopen(exe, out, env):
    """Ctrl+S on an unnamed changed document asks for a name; the title follows; the
    saved file opens again with what was saved."""
    path = os.path.join(out, 'saved.crease')
    if os.path.exists(path):
        os.unlink(path)
    editor = ed.Editor(exe, out, ["--demo"], env=env)
    try:
        assert editor.state['title'] == 'Demo — Crease', editor.state['title']
        chin = drag_chin(editor)
        wait_state(editor, lambda s: s.get('title', '').startswith('• '), 'the changed mark')
        log('after a drag the title is %r' % editor.state['title'])
        xdo('mousemove', 300, 300)
        xdo('key', 'ctrl+s')
        chooser(path)
        wait_state(editor, lambda s: s.get('title') == 'saved.crease — Crease', 'the saved title')
        log('after saving the title is %r' % editor.state['title'])
        with open(path) as f:
            saved = json.load(f)
        assert saved['format'] == 1
        se = saved['landmarks']['source-expression']
        assert abs(se[8][0] - chin[0]) < 1e-3 and abs(se[8][1] - chin[1]) < 1e-3, (se[8], chin)
        # The chin was dragged: marked as placed by hand (doc/algorithm.md §1), alone.
        hand = saved.get('hand_placed', {})
        log('hand_placed: %r' % {k: [i for i, v in enumerate(m) if v] for k, m in hand.items()})
        assert list(hand) == ['source-expression'], hand
        assert len(hand['source-expression']) == len(se)
        assert [i for i, v in enumerate(hand['source-expression']) if v] == [8], hand
        quit_clean(editor)   # nothing unsaved: no question
    finally:
        editor.close()

    editor = ed.Editor(exe, out, [path], env=env)
    try:
        again = editor.landmark('se', 8)
        log('reopened: chin at (%.2f, %.2f), saved at (%.2f, %.2f)' % (again + chin))
        assert abs(again[0] - chin[0]) < 1e-3 and abs(again[1] - chin[1]) < 1e-3
        assert editor.state['title'] == 'saved.crease — Crease', editor.state['title']
        assert editor.state['message'] == '', editor.state['message']
        export(editor, out)
        dialogs(editor, out)
        broken_over_document(editor, out)
        quit_clean(editor)
    finally:
        editor.close()
    return path


def faces():
    d = os.environ.get('CREASE_FACES_DIR', '')
    return [os.path.join(d, 'neutral', '136.jpg'), os.path.join(d, 'smiling', '136.jpg'),
            os.path.join(d, 'neutral', '002.jpg')]


def saved_chin(path):
    with open(path) as f:
        saved = json.load(f)
    assert saved['format'] == 1
    return tuple(saved['landmarks']['source-expression'][8])


def save_twice(exe, out, env):
    """Real photos: Save As, then edit and Ctrl+S twice. Each Ctrl+S writes the same file
    (no chooser, no other file), with the landmarks of that moment; nothing critical is
    logged (the second Ctrl+S used to read the path it had just freed)."""
    folder = os.path.join(out, 'twice')
    os.makedirs(folder, exist_ok=True)
    for name in os.listdir(folder):
        os.unlink(os.path.join(folder, name))
    path = os.path.join(folder, 'twice.crease')
    missing = [p for p in faces() if not os.path.exists(p)]
    assert not missing, 'test photos missing (tests/data/faces should hold them): %r' % missing
    editor = ed.Editor(exe, out, faces(), env=env)
    try:
        xdo('mousemove', 300, 300)
        xdo('key', 'ctrl+shift+s')
        chooser(path)
        wait_state(editor, lambda s: s.get('title') == 'twice.crease — Crease', 'the saved title')
        first = saved_chin(path)
        assert abs(first[0] - editor.landmark('se', 8)[0]) < 1e-3, first
        for step in (1, 2):
            xdo('windowfocus', '--sync', find_window('Crease$'))
            chin = drag_chin(editor, 6 * step)
            wait_state(editor, lambda s: s.get('title') == '• twice.crease — Crease',
                       'the changed mark after edit %d' % step)
            xdo('mousemove', 300, 300)
            xdo('key', 'ctrl+s')
            wait_state(editor, lambda s: s.get('title') == 'twice.crease — Crease',
                       'the saved title after Ctrl+S %d' % step)
            assert find_windows('Save the project') == [], 'Ctrl+S %d asked for a name' % step
            again = saved_chin(path)
            log('Ctrl+S %d: chin (%.2f, %.2f) in the file, (%.2f, %.2f) in the editor'
                % ((step,) + again + chin))
            assert abs(again[0] - chin[0]) < 1e-3 and abs(again[1] - chin[1]) < 1e-3, (again, chin)
            assert abs(again[1] - first[1]) > 1, 'the file still holds the first landmarks'
            assert sorted(os.listdir(folder)) == ['twice.crease'], os.listdir(folder)
            first = again
        ed.screenshot(os.path.join(out, 'p6-saved-twice.png'))
        sheets(editor, folder)
        quit_clean(editor)
    finally:
        editor.close()


def responsive_while_exporting(editor, name):
    """While the sheet is written (seconds at this size), the window takes keys: Ctrl+Tab
    moves the keys to the next view, and the state written for it still says
    "Exporting" (a main loop blocked by the export would move them only after)."""
    s = ed.wait_message(editor, ['exporting', name], 60)
    window = find_window('Crease$')
    xdo('windowfocus', '--sync', window)
    before = read_state(editor.state_path).get('focus_view')
    xdo('key', 'ctrl+Tab')
    s = wait_state(editor, lambda s: s.get('focus_view') != before, 'Ctrl+Tab while exporting')
    log('while exporting %s: the keys went from %r to %r; the message: %r'
        % (name, before, s['focus_view'], s['message']))
    assert 'exporting' in s['message'].lower(), \
        'the window took the key only once the export ended: %r' % s['message']


def sheets(editor, folder):
    """The comparison sheet of real photos as PDF (one page that pdfinfo reads, its fonts
    embedded) and as PNG, at least 2000 px wide (the face at full resolution); the window
    responsive while the PDF is written."""
    pdf, png = os.path.join(folder, 'sheet.pdf'), os.path.join(folder, 'sheet.png')
    for path in (pdf, png):
        xdo('windowfocus', '--sync', find_window('Crease$'))
        xdo('mousemove', 300, 300)
        xdo('key', 'ctrl+shift+e')
        chooser(path)
        if path == pdf:
            responsive_while_exporting(editor, os.path.basename(path))
            ed.screenshot(os.path.join(os.path.dirname(folder), 'p7-exporting.png'))
        ed.wait_message(editor, ['exported', os.path.basename(path)], 120)
    info = subprocess.run(['pdfinfo', pdf], capture_output=True, text=True)
    log('pdfinfo: ' + ' | '.join(l for l in info.stdout.splitlines() if l.startswith(('Pages', 'Page size'))))
    assert info.returncode == 0 and 'Pages:           1' in info.stdout, info.stderr
    fonts = subprocess.run(['pdffonts', pdf], capture_output=True, text=True).stdout.splitlines()[2:]
    assert fonts and all(' yes ' in f for f in fonts), fonts
    w, h = png_size(png)
    log('sheet PNG %dx%d' % (w, h))
    assert w >= 2000, 'the sheet is %d px wide' % w


def png_size(path):
    with open(path, 'rb') as f:
        head = f.read(24)
    assert head[:8] == b'\x89PNG\r\n\x1a\n', '%s is not a PNG' % path
    return int.from_bytes(head[16:20], 'big'), int.from_bytes(head[20:24], 'big')


def export(editor, out):
    """The three exports through their choosers: result, report, comparison sheet."""
    paths = {k: os.path.join(out, 'export-' + k) for k in ('result.png', 'report.json', 'sheet.png')}
    for p in paths.values():
        if os.path.exists(p):
            os.unlink(p)
    xdo('mousemove', 300, 300)
    xdo('key', 'ctrl+e')
    chooser(paths['result.png'])
    ed.wait_message(editor, ['exported', 'export-result.png'])
    xdo('key', 'ctrl+shift+e')
    chooser(paths['sheet.png'])
    ed.wait_message(editor, ['exported', 'export-sheet.png'])
    w, h = png_size(paths['result.png'])
    sw, sh = png_size(paths['sheet.png'])
    log('exported a %dx%d result and a %dx%d sheet' % (w, h, sw, sh))
    assert (w, h) == (512, 512), (w, h)
    assert sw > 3 * 300 and sh > 2 * 300, (sw, sh)
    ed.screenshot(os.path.join(out, 'p0-exported.png'))


def find_windows(name):
    return subprocess.run(['xdotool', 'search', '--onlyvisible', '--name', name],
                          capture_output=True, text=True).stdout.split()


def dialogs(editor, out):
    """Preferences (Ctrl+,) and Keyboard Shortcuts (Ctrl+?) open, and close with Escape."""
    for key, name, shot in (('ctrl+comma', '^Preferences$', 'p4-preferences.png'),
                            ('ctrl+question', '^Keyboard Shortcuts$', 'p5-shortcuts.png')):
        xdo('mousemove', 300, 300)
        xdo('key', key)
        window = find_window(name)
        time.sleep(0.8)
        ed.screenshot(os.path.join(out, shot))
        xdo('windowfocus', '--sync', window)
        xdo('key', 'Escape')
        time.sleep(0.8)
        gone = subprocess.run(['xdotool', 'search', '--onlyvisible', '--name', name],
                              capture_output=True, text=True).stdout.split()
        assert window not in gone, '%s did not close' % name
        log('%s opened and closed' % name)


def broken_over_document(editor, out):
    """Opening a file that is no project leaves the document and the file as they were."""
    broken = os.path.join(out, 'broken.crease')
    with open(broken, 'w') as f:
        f.write('{"format": 1, "images": {')
    before = dict(editor.state)
    xdo('mousemove', 300, 300)
    xdo('key', 'ctrl+o')
    chooser(broken)
    message = ed.wait_message(editor, ['not opened', 'broken.crease', 'json', 'unchanged'])
    log('broken project: %r' % message)
    s = read_state(editor.state_path)
    for key in ('landmarks.sn', 'landmarks.se', 'landmarks.tn', 'revision', 'title'):
        assert s.get(key) == before.get(key), '%s changed: %r -> %r' % (key, before.get(key), s.get(key))
    with open(broken) as f:
        assert f.read() == '{"format": 1, "images": {', 'the broken file was written'
    ed.screenshot(os.path.join(out, 'p1-broken.png'))


def damaged(exe, out, env, good):
    """A newer format refuses with a reason; landmarks of the wrong count open the rest."""
    with open(good) as f:
        project = json.load(f)
    newer = os.path.join(out, 'newer.crease')
    with open(newer, 'w') as f:
        json.dump(dict(project, format=99), f)
    editor = ed.Editor(exe, out, [newer], env=env)
    try:
        message = ed.wait_message(editor, ['not opened', 'newer', 'format 99'])
        log('newer project: %r' % message)
    finally:
        editor.close()

    bad = os.path.join(out, 'bad-landmarks.crease')
    project['landmarks']['target-neutral'] = project['landmarks']['target-neutral'][:10]
    project['regions']['names'] = {'2': 'left nasolabial fold'}
    with open(bad, 'w') as f:
        json.dump(project, f)
    with open(bad) as f:
        original = f.read()
    editor = ed.Editor(exe, out, [bad], env=env)
    try:
        message = ed.wait_message(editor, ['opened with problems', 'target neutral', '10'])
        log('wrong landmark count: %r' % message)
        s = editor.state = read_state(editor.state_path)
        assert 'landmarks.tn' not in s, 'the bad landmarks were loaded'
        assert 'landmarks.se' in s and 'landmarks.sn' in s, 'the good landmarks were lost'
        assert s['title'].startswith('• '), 'a partly read project is not the file: %r' % s['title']
        # Save does not write over it: it asks for a new name (Escape cancels).
        xdo('mousemove', 300, 300)
        xdo('key', 'ctrl+s')
        time.sleep(1.5)
        xdo('key', 'Escape')
        time.sleep(0.5)
        with open(bad) as f:
            assert f.read() == original, 'the damaged file was overwritten'
        ed.screenshot(os.path.join(out, 'p2-damaged.png'))
        # Opening another project over unsaved changes asks, once it is chosen; Cancel
        # keeps them.
        before = read_state(editor.state_path)
        # Without a window manager the closed chooser took the keyboard focus with it.
        xdo('windowfocus', '--sync', find_window('Crease$'))
        xdo('mousemove', 300, 300)
        xdo('key', 'ctrl+o')
        chooser(good)
        question = find_window('^Unsaved changes$')
        xdo('windowfocus', '--sync', question)
        xdo('key', 'Escape')
        time.sleep(1)
        assert editor.proc.poll() is None
        assert find_windows('^Unsaved changes$') == [], 'the question did not close'
        assert find_windows('Open a project') == [], 'Cancel went on to the chooser'
        after = read_state(editor.state_path)
        assert after.get('landmarks.se') == before.get('landmarks.se')
        assert after.get('title') == before.get('title')
        log('Ctrl+O over unsaved changes asked first; Cancel kept them')
    finally:
        editor.close()


def recovery(exe, out, env):
    """Autosave every second; a killed editor's changes are offered at the next start and
    come back with Restore; saving them discards the copy."""
    env = autosave_every_second(out, env)
    editor = ed.Editor(exe, out, ["--demo"], env=env)
    cache = editor.cache
    try:
        chin = drag_chin(editor, 10)
        copy = wait_copies(cache, 1)[0]
        time.sleep(1.5)   # the copy after the last change
        editor.proc.send_signal(signal.SIGKILL)
        editor.proc.wait(10)
    finally:
        editor.close()

    editor = ed.Editor(exe, out, ["--demo"], env=env, cache=cache)
    try:
        message = ed.wait_message(editor, ['did not close properly', 'restored'])
        log('offer: %r' % message)
        s = wait_state(editor, lambda s: 'button.message_action' in s, 'the Restore button')
        x, y, w, h = numbers(s['button.message_action'])
        xdo('mousemove', round(editor.origin[0] + x + w / 2), round(editor.origin[1] + y + h / 2))
        time.sleep(0.3)
        xdo('click', 1)
        s = wait_state(editor, lambda s: s.get('title', '').startswith('• ')
                       and s.get('message') == '', 'the restored document')
        editor.state = ed.wait_settled(editor.state_path)
        again = editor.landmark('se', 8)
        log('restored: chin at (%.2f, %.2f), before the kill (%.2f, %.2f)' % (again + chin))
        assert abs(again[0] - chin[0]) < 1e-3 and abs(again[1] - chin[1]) < 1e-3
        path = os.path.join(out, 'recovered.crease')
        if os.path.exists(path):
            os.unlink(path)   # else the chooser asks whether to replace it
        xdo('mousemove', 300, 300)
        xdo('key', 'ctrl+s')
        chooser(path)
        wait_state(editor, lambda s: s.get('title') == 'recovered.crease — Crease', 'saved')
        assert not os.path.exists(copy), 'the recovery copy outlived the save'
        assert not copies(cache), 'a recovery copy outlived the save: %r' % copies(cache)
        quit_clean(editor)
    finally:
        editor.close()


def copies(cache):
    """The recovery copies in @cache: one per window (autosave-ID.crease)."""
    return sorted(glob.glob(os.path.join(cache, 'crease', 'autosave-*.crease')))


def wait_copies(cache, n, timeout=15.0):
    deadline = time.monotonic() + timeout
    while len(copies(cache)) < n and time.monotonic() < deadline:
        time.sleep(0.2)
    assert len(copies(cache)) >= n, '%d autosave copies within %.0f s at a 1 s interval, ' \
        'not %d: %r' % (len(copies(cache)), timeout, n, copies(cache))
    return copies(cache)


def autosave_every_second(out, env):
    config = os.path.join(out, 'config')
    os.makedirs(os.path.join(config, 'glib-2.0', 'settings'), exist_ok=True)
    with open(os.path.join(config, 'glib-2.0', 'settings', 'keyfile'), 'w') as f:
        f.write('[org/crease/Crease]\nautosave-interval=1\n')
    return dict(env, GSETTINGS_BACKEND='keyfile', XDG_CONFIG_HOME=config)


class Window:
    """A further window of a running editor: its own state file (state.txt.N) and place."""

    def __init__(self, state_path, title):
        self.state_path = state_path
        self.state = ed.wait_settled(state_path)
        assert self.state.get('title') == title, self.state.get('title')
        self.wid = find_window('^%s$' % title, 20)
        geometry = subprocess.run(['xdotool', 'getwindowgeometry', '--shell', self.wid],
                                  check=True, capture_output=True, text=True).stdout
        g = dict(line.split('=') for line in geometry.split())
        self.origin = (int(g['X']), int(g['Y']))

    screen = ed.Editor.screen
    landmark = ed.Editor.landmark
    settle = ed.Editor.settle


def open_in_running(exe, out, path, env):
    """`crease PATH` while an editor runs: it hands PATH over and ends at once, 0."""
    with open(os.path.join(out, 'second.log'), 'w') as log_file:
        second = subprocess.run([exe] + ([path] if path else []),
                                env=dict(os.environ, GSK_RENDERER='cairo', **env),
                                stdout=log_file, stderr=subprocess.STDOUT, timeout=60)
    log('`crease %s` while one runs: exit status %d'
        % (os.path.basename(path or ''), second.returncode))
    assert second.returncode == 0, 'the second crease exited %d' % second.returncode


def second_instance(exe, out, env, good):
    """The application is unique: a second `crease FILE` opens FILE in a second window of
    the editor already running, and exits 0; a second `crease` makes no window."""
    other = os.path.join(out, 'other.crease')
    shutil.copy(good, other)   # its photos are beside it, found through relative paths
    editor = ed.Editor(exe, out, [good], env=env)
    try:
        open_in_running(exe, out, other, env)
        window = Window(editor.state_path + '.2', 'other.crease — Crease')
        first = [find_window('^saved.crease — Crease$')]
        pids = {subprocess.run(['xdotool', 'getwindowpid', w], check=True, capture_output=True,
                               text=True).stdout.strip() for w in first + [window.wid]}
        log('windows %s and %s, of processes %s; the editor is %d'
            % (first, window.wid, sorted(pids), editor.proc.pid))
        assert pids == {str(editor.proc.pid)}, 'the second window is not in the first editor'
        assert editor.proc.poll() is None, 'the first editor ended'
        ed.screenshot(os.path.join(out, 'p-second-window.png'))
        # `crease` without a file brings a window forward: no third window, no demo.
        open_in_running(exe, out, None, env)
        time.sleep(2)
        windows = find_windows(' — Crease$') + find_windows('^Crease$')
        log('after a second `crease`: windows %s' % windows)
        assert len(windows) == 2, 'a second `crease` made a window: %s' % windows
        assert not os.path.exists(editor.state_path + '.3'), 'a third window wrote its state'
    finally:
        editor.close()


def recovery_two_windows(exe, out, env, good):
    """Two windows with unsaved changes, one copy each; the editor is killed; at the next
    start each copy is offered in a window of its own, neither lost. The further window
    offers its copy over the start page, not over the demo, and Restore opens the copy
    there."""
    env = autosave_every_second(out, env)
    other = os.path.join(out, 'other.crease')
    editor = ed.Editor(exe, out, ["--demo"], env=env)
    cache = editor.cache
    try:
        drag_chin(editor, 10)
        wait_copies(cache, 1)
        open_in_running(exe, out, other, env)
        window = Window(editor.state_path + '.2', 'other.crease — Crease')
        drag_chin(window, 12)
        both = wait_copies(cache, 2)
        time.sleep(1.5)   # the copies after the last change
        log('copies before the kill: %r' % [os.path.basename(c) for c in both])
        editor.proc.send_signal(signal.SIGKILL)
        editor.proc.wait(10)
    finally:
        editor.close()

    editor = ed.Editor(exe, out, ["--demo"], env=env, cache=cache)
    try:
        offers = [ed.wait_message(editor, ['did not close properly', 'restored'])]
        second = ed.Editor.__new__(ed.Editor)
        second.state_path = editor.state_path + '.2'
        offers.append(ed.wait_message(second, ['did not close properly', 'restored']))
        log('offers: %r' % offers)
        assert sum('other.crease' in o for o in offers) == 1, 'other.crease is not offered once'
        assert sum('unsaved document' in o for o in offers) == 1, \
            'the unsaved document is not offered once'
        assert copies(cache) == both, 'a copy went: %r, before %r' % (copies(cache), both)
        ed.screenshot(os.path.join(out, 'p-two-offers.png'))
        window = Window(second.state_path, 'Crease')
        assert window.state.get('start_page') == '1', 'the further window is not on the start page'
        assert 'landmarks.se' not in window.state, 'the further window opened a document'
        x, y, w, h = numbers(window.state['button.message_action'])
        xdo('windowraise', window.wid)
        xdo('mousemove', round(window.origin[0] + x + w / 2), round(window.origin[1] + y + h / 2))
        time.sleep(0.3)
        xdo('click', 1)
        name = 'other.crease' if 'other.crease' in offers[1] else 'Demo'
        s = wait_state(window, lambda s: s.get('title') == '• %s — Crease' % name
                       and s.get('message') == '', 'the copy restored in the further window')
        assert s.get('start_page') == '0' and 'landmarks.se' in s, s.get('start_page')
        log('the further window offered its copy on the start page; restored: %r' % s['title'])
        ed.screenshot(os.path.join(out, 'p-restored-further.png'))
    finally:
        editor.close()


def chinese(exe, out, env, localedir):
    """LANGUAGE=zh_CN: the window's messages and title are Simplified Chinese."""
    broken = os.path.join(out, 'broken.crease')
    env = dict(env, LANGUAGE='zh_CN', LANG='C.UTF-8', LC_ALL='C.UTF-8', CREASE_LOCALEDIR=localedir)
    editor = ed.Editor(exe, out, [broken], env=env)
    try:
        message = ed.wait_message(editor, ['broken.crease', '未打开'])
        log('zh_CN message: %r' % message)
        ed.screenshot(os.path.join(out, 'p3-zh_CN.png'))
    finally:
        editor.close()
    editor = ed.Editor(exe, out, ["--demo"], env=env)
    try:
        drag_chin(editor)
        s = wait_state(editor, lambda s: s.get('title', '').startswith('• '), 'the changed mark')
        log('zh_CN title: %r' % s['title'])
        assert s['title'] == '• 演示 — Crease', s['title']
    finally:
        editor.close()


def chinese_build_tree(app, out, env):
    """The shipped editor run from the build tree (build/src/app/crease) with LANGUAGE=zh_CN
    and nothing else finds the build's catalogue: its New project chooser has a Chinese
    title, and the region names in the side panel are translated (screenshot, CJK font)."""
    env = dict(os.environ, GSK_RENDERER='cairo', GTK_A11Y='none', NO_AT_BRIDGE='1',
               LANGUAGE='zh_CN', LANG='C.UTF-8', LC_ALL='C.UTF-8', **env)
    env.pop('CREASE_LOCALEDIR', None)
    env['XDG_CACHE_HOME'] = os.path.join(out, 'cache-zh')
    with open(os.path.join(out, 'editor-zh.log'), 'w') as logf:
        proc = subprocess.Popen([app], env=env, stdout=logf, stderr=subprocess.STDOUT)
        try:
            window = find_window('Crease$', 60)
            time.sleep(2.0)
            ed.screenshot(os.path.join(out, 'p7-zh_CN-build-tree.png'))
            xdo('windowfocus', '--sync', window)
            xdo('mousemove', 300, 300)
            xdo('key', 'ctrl+n')
            chooser_window = find_window('^新建项目', 60)
            log('zh_CN from the build tree: the New project chooser is %r'
                % subprocess.run(['xdotool', 'getwindowname', chooser_window],
                                 capture_output=True, text=True).stdout.strip())
            ed.screenshot(os.path.join(out, 'p8-zh_CN-new.png'))
        finally:
            proc.terminate()
            try:
                proc.wait(10)
            except subprocess.TimeoutExpired:
                proc.kill()


def run_all(exe, out, localedir):
    # Settings in memory: the user's recent files and preferences are not touched.
    env = {'GSETTINGS_BACKEND': 'memory'}
    save_twice(exe, out, env)
    good = save_and_reopen(exe, out, env)
    damaged(exe, out, env, good)
    second_instance(exe, out, env, good)
    recovery(exe, out, env)
    recovery_two_windows(exe, out, env, good)
    chinese(exe, out, env, localedir)
    if len(sys.argv) > 4:
        chinese_build_tree(sys.argv[4], out, env)


def main():
    exe, logs, localedir = sys.argv[1], sys.argv[2], sys.argv[3]
    ed.prepare()
    # The documents live in a short folder, for the file chooser (ed.in_short_folder).
    ed.in_short_folder(logs, lambda out: run_all(exe, out, localedir))
    print('ok')


if __name__ == '__main__':
    main()
