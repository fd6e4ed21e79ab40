#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
# GUI tests of the editor's session in the real editor under Xvfb (xdotool): the start
# page of a first start and its menus, the title in the header bar with the unsaved
# marker, New from photos over a document (nothing dropped until the user has chosen),
# Preferences in the editor that build-aux/run-demo starts.
#
# Usage: test-session.py CASE CREASE-TEST-EDITOR OUTPUT-DIR
# CASE: start, new-roles (New project's roles as chosen), swap-off-photo (the swap button
# not over the photo), title, unsaved, run-demo (build-aux/run-demo and its Preferences),
# status (the message after undo and redo), swap (the source photos given swapped),
# outside, photo-demo (`crease --demo` on the photos), undo-running (Ctrl+Z past the
# photos during a stroke's run), project-titles (the photos' names in the views'
# titles), recovery-photos (a crashed editor's copy offered beside photos opened from the
# command line), export-empty (Ctrl+E with no photos), new-broken (Ctrl+N with a broken
# photo over unsaved changes). Reuses the helpers of test-editor.py and test-project.py.

import json
import os
import shutil
import signal
import subprocess
import tempfile
import time

from guitest import ENV, HERE, ed, fresh_state, pr, run_case
log, xdo, read_state = ed.log, ed.xdo, ed.read_state


def focus_editor():
    # Without a window manager a closed dialog takes the keyboard focus with it.
    xdo('windowfocus', '--sync', pr.find_window('Crease$'))
    xdo('mousemove', 300, 300)


def start(exe, out):
    """`crease` without arguments shows the start page (New from photos, Open, Demo) on an
    empty document; the Demo button opens the demo; the header bar's menu that holds
    landmark detection and region suggestion says so."""
    editor = ed.Editor(exe, out, env=ENV)
    try:
        s = pr.wait_state(editor, lambda s: s.get('start_page') == '1', 'the start page')
        assert 'landmarks.sn' not in s, 'a first start opened a document'
        assert s['title'] == 'Crease', 'the start page is titled %r' % s['title']
        # It replaces the views and the timeline, drawn over them before.
        assert s['views_mapped'] == '0', 'the views are on screen under the start page'
        assert s['side_panel_sensitive'] == '0', 'the side panel takes input with no photos'
        ed.screenshot(os.path.join(out, 's1-start.png'))
        log('first start: start page shown alone, no document')
        x, y, w, h = ed.numbers(s['button.start_demo'])
        xdo('mousemove', round(editor.origin[0] + x + w / 2), round(editor.origin[1] + y + h / 2))
        xdo('click', 1)
        s = pr.wait_state(editor, lambda s: s.get('start_page') == '0' and 'landmarks.se' in s,
                          'the demo from the start page')
        assert s['detect_menu'] == 'Detect', 'the detection menu is labelled %r' % s['detect_menu']
        assert s['views_mapped'] == '1', 'the views did not come back with the demo'
        assert s['side_panel_sensitive'] == '1', 'the side panel stays insensitive on the demo'
        ed.screenshot(os.path.join(out, 's2-demo.png'))
        log('the Demo button opened the demo; the menu reads %r' % s['detect_menu'])
        pr.quit_clean(editor)
    finally:
        editor.close()


def title(exe, out):
    """The header bar shows the window's title, `name — Crease`, with a leading • while
    unsaved (the window's title alone is not shown when a widget takes its place); the
    demo is named Demo until saved."""
    path = os.path.join(out, 'titled.crease')
    if os.path.exists(path):
        os.unlink(path)
    editor = ed.Editor(exe, out, ['--demo'], env=ENV)
    try:
        s = pr.wait_state(editor, lambda s: s.get('header_title') == 'Demo — Crease',
                          'the title shown')
        pr.drag_chin(editor)
        s = pr.wait_state(editor, lambda s: s.get('header_title') == '• Demo — Crease',
                          'the unsaved marker in the header bar')
        ed.screenshot(os.path.join(out, 't1-unsaved.png'))
        log('after a drag the header bar reads %r' % s['header_title'])
        focus_editor()
        xdo('key', 'ctrl+s')
        pr.chooser(path)
        s = pr.wait_state(editor, lambda s: s.get('header_title') == 'titled.crease — Crease',
                          'the saved title in the header bar')
        ed.screenshot(os.path.join(out, 't2-saved.png'))
        log('after saving the header bar reads %r' % s['header_title'])
        pr.quit_clean(editor)
    finally:
        editor.close()


ROLE_NAMES = ('source neutral', 'source expression', 'target neutral')


def choose_new(photos, out=None):
    """The three choosers of New project, one per role in order, each given its photo;
    returns their titles."""
    titles = []
    for i, photo in enumerate(photos):
        window = pr.find_window('^New project, photo %d of 3' % (i + 1), 60)
        titles.append(subprocess.run(['xdotool', 'getwindowname', window], capture_output=True,
                                     text=True).stdout.strip())
        time.sleep(1.0)
        if out and i == 1:
            ed.screenshot(os.path.join(out, 'n1-second-chooser.png'))
        xdo('key', 'ctrl+l')
        time.sleep(0.3)
        xdo('type', '--delay', '20', photo)
        time.sleep(0.5)
        xdo('key', 'Return')
    return titles


def new_over(editor, photos):
    """Ctrl+N, the three photos typed into their choosers."""
    focus_editor()
    xdo('key', 'ctrl+n')
    choose_new(photos)


def new_roles(exe, out):
    """New project from the start page: each photo's role is the one it was chosen for,
    whatever the file names' order (se.jpg sorts before sn.jpg; it used to become the
    source neutral, unsaid). The choosers name the role they ask for."""
    photos = paired_photos(out, 'roles-by-choice')
    editor = ed.Editor(exe, out, env=ENV)
    try:
        s = pr.wait_state(editor, lambda s: s.get('start_page') == '1', 'the start page')
        x, y, w, h = ed.numbers(s['button.start_new'])
        xdo('mousemove', round(editor.origin[0] + x + w / 2), round(editor.origin[1] + y + h / 2))
        xdo('click', 1)
        titles = choose_new(photos, out)
        log('the choosers: %r' % titles)
        for i, t in enumerate(titles):
            assert ROLE_NAMES[i] in t, 'chooser %d does not name its role: %r' % (i + 1, t)
        s = pr.wait_state(editor, lambda s: 'landmarks.tn' in s and 'box.title.tn' in s,
                          'the three photos')
        time.sleep(1.0)
        s = read_state(editor.state_path)
        ed.screenshot(os.path.join(out, 'n2-new-roles.png'))
        got = {v: s.get('title.' + v) for v in ('sn', 'se', 'tn')}
        log('the views\' titles: %r' % got)
        assert got == {'sn': 'Source neutral · sn.jpg', 'se': 'Source expression · se.jpg',
                       'tn': 'Target neutral · tn.jpg'}, got
        assert 'swapped' not in s['message'], s['message']
    finally:
        editor.close()


def unsaved(exe, out):
    """Ctrl+N cancelled in its chooser keeps the document; over unsaved changes it asks
    (save, discard, cancel) once the photos are chosen, and Cancel keeps them; Discard
    replaces the document by the photos chosen."""
    photos = pr.faces()
    editor = ed.Editor(exe, out, ['--demo'], env=ENV)
    try:
        before = read_state(editor.state_path)
        focus_editor()
        xdo('key', 'ctrl+n')
        pr.find_window('^New project, photo 1 of 3', 60)
        time.sleep(1.0)
        xdo('key', 'Escape')
        time.sleep(1.5)
        s = read_state(editor.state_path)
        assert s.get('start_page') == '0', 'the chooser cancelled, the start page shows'
        assert s.get('landmarks.se') == before.get('landmarks.se'), 'the document was dropped'
        log('Ctrl+N cancelled in the chooser: the document is kept')

        pr.drag_chin(editor)
        changed = pr.wait_state(editor, lambda s: s.get('title', '').startswith('• '), 'the mark')
        new_over(editor, photos)
        question = pr.find_window('^Unsaved changes$', 30)
        ed.screenshot(os.path.join(out, 'u1-question.png'))
        xdo('windowfocus', '--sync', question)
        xdo('key', 'Escape')
        time.sleep(1.5)
        assert pr.find_windows('^Unsaved changes$') == [], 'the question did not close'
        s = read_state(editor.state_path)
        assert s.get('landmarks.se') == changed.get('landmarks.se'), 'Cancel dropped the changes'
        assert s.get('title') == changed.get('title'), s.get('title')
        log('Ctrl+N over unsaved changes asked; Cancel kept them (%r)' % s['title'])

        new_over(editor, photos)
        question = pr.find_window('^Unsaved changes$', 30)
        xdo('windowfocus', '--sync', question)
        xdo('key', 'alt+d')
        s = pr.wait_state(editor, lambda s: s.get('title.tn') == 'Target neutral · 002.jpg'
                          and s.get('labels') == '0,0,0,0,0,0,0,0', 'the new project')
        log('Discard: a new project, title %r' % s['title'])
    finally:
        editor.close()


def new_broken(exe, out):
    """Ctrl+N over unsaved changes with one of the three photos broken (a JPEG cut short):
    the photos are read before the changes are asked about, so nothing is asked, the
    message names the photo, and the document is as it was (Discard then a broken photo
    used to leave a one-photo document)."""
    good = pr.faces()
    cut = os.path.join(out, 'cut-short.jpg')
    with open(good[1], 'rb') as f:
        data = f.read()
    with open(cut, 'wb') as f:
        f.write(data[:len(data) // 2])
    editor = ed.Editor(exe, out, ['--demo'], env=ENV)
    try:
        pr.drag_chin(editor)
        changed = pr.wait_state(editor, lambda s: s.get('title', '').startswith('• '), 'the mark')
        new_over(editor, [good[0], cut, good[2]])
        s = pr.wait_state(editor, lambda s: 'No new project' in s.get('message', ''),
                          'the message that the new project was not started')
        time.sleep(1.5)
        assert pr.find_windows('^Unsaved changes$') == [], 'asked to drop the document first'
        s = read_state(editor.state_path)
        ed.screenshot(os.path.join(out, 'b1-not-started.png'))
        assert 'source expression' in s['message'], s['message']
        for key in ('landmarks.sn', 'landmarks.se', 'landmarks.tn', 'labels', 'title'):
            assert s.get(key) == changed.get(key), '%s changed: %r' % (key, s.get(key))
        log('a broken photo for a new project: %r; the document kept (%r)'
            % (s['message'], s['title']))
    finally:
        editor.close()


def run_demo(exe, out):
    """build-aux/run-demo, with no schema named (none is installed here: the tests run
    before `meson install`, and none in CI): it opens the demo, and
    Preferences (Ctrl+,) open from the schema compiled into the build tree."""
    source = os.path.dirname(os.path.dirname(HERE))
    build = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(exe))))
    env = dict(os.environ, GSK_RENDERER='cairo', GTK_A11Y='none', NO_AT_BRIDGE='1',
               GSETTINGS_BACKEND='memory', CREASE_BUILD=build,
               XDG_CACHE_HOME=tempfile.mkdtemp(prefix='cache-', dir=out))
    env.pop('GSETTINGS_SCHEMA_DIR', None)
    with open(os.path.join(out, 'run-demo.log'), 'w') as logf:
        proc = subprocess.Popen([os.path.join(source, 'build-aux', 'run-demo')], env=env,
                                stdout=logf, stderr=subprocess.STDOUT)
        try:
            window = pr.find_window('Crease$', 120)
            time.sleep(2.0)
            xdo('windowfocus', '--sync', window)
            xdo('mousemove', 300, 300)
            xdo('key', 'ctrl+comma')
            pr.find_window('^Preferences$', 30)
            time.sleep(1.0)
            ed.screenshot(os.path.join(out, 'r1-preferences.png'))
            log('run-demo: Preferences opened')
        finally:
            proc.terminate()
            try:
                proc.wait(10)
            except subprocess.TimeoutExpired:
                proc.kill()
    with open(os.path.join(out, 'run-demo.log')) as f:
        problems = [line for line in f if 'CRITICAL' in line or 'WARNING' in line]
    assert not problems, 'run-demo logged problems:\n' + ''.join(problems)


def status(exe, out):
    """Real photos without a region map: the window says to paint one; a stroke gives a
    result and the words go; Ctrl+Z takes the stroke back and they come back; Ctrl+Shift+Z
    brings the result back, and with it no "No result yet" next to a live result."""
    photos = paired_photos(out, 'unpainted')
    editor = ed.Editor(exe, out, photos, env=ENV)
    try:
        said = ed.wait_message(editor, ['no result yet', 'paint'])
        log('unpainted: %r' % said)
        # Photos from the command line are where the user starts: nothing made yet.
        assert editor.state['title'] == 'Unsaved document — Crease', editor.state['title']
        e42, e45 = editor.landmark('se', 42), editor.landmark('se', 45)
        cx, cy = 2 * e45[0] - e42[0], e45[1]
        sx, sy = editor.screen('se', cx, cy)
        xdo('mousemove', round(sx), round(sy))
        time.sleep(0.2)
        xdo('key', 'b')
        time.sleep(0.3)
        ed.drag([editor.screen('se', cx, cy + d) for d in (-20, -10, 0, 10, 20)])
        s = pr.wait_state(editor, lambda s: s.get('busy') == '0' and 'result.repairs' in s
                          and s.get('labels', '').split(',')[0] != '0', 'the painted result')
        assert 'no result yet' not in s['message'].lower(), 'after a result: %r' % s['message']
        assert s['title'] == '• Unsaved document — Crease', 'after a stroke: %r' % s['title']
        xdo('key', 'ctrl+z')
        s = pr.wait_state(editor, lambda s: 'no result yet' in s.get('message', '').lower(),
                          'the words after Ctrl+Z')
        log('after Ctrl+Z: %r, result %r' % (s['message'], s['stale']))
        generation = int(s['generation'])
        xdo('key', 'ctrl+shift+z')
        s = pr.wait_state(editor, lambda s: s.get('busy') == '0' and
                          int(s.get('generation', '0')) > generation, 'the result after redo')
        time.sleep(1.0)
        s = read_state(editor.state_path)
        assert s['message'] == '', 'after Ctrl+Shift+Z, next to a result: %r' % s['message']
        assert s['stale'] == '', 'the result is marked out of date: %r' % s['stale']
        log('after Ctrl+Shift+Z: no message, the result current')
    finally:
        editor.close()


def swap(exe, out):
    """The smile given as the source neutral: once its landmarks are in, the window says
    the two may be swapped and offers Swap Them, which trades them (landmarks and all);
    the pair in the right order, and the demo, are not questioned."""
    faces = os.environ.get('CREASE_FACES_DIR', '')
    photos = [os.path.join(faces, 'smiling', '136.jpg'), os.path.join(faces, 'neutral', '136.jpg'),
              os.path.join(faces, 'neutral', '002.jpg')]
    editor = ed.Editor(exe, out, photos, env=ENV)
    try:
        s = pr.wait_state(editor, lambda s: 'swapped' in s.get('message', '')
                          and 'button.message_action' in s, 'the swap offer')
        ed.screenshot(os.path.join(out, 'w1-offer.png'))
        log('swapped pair: %r' % s['message'])
        before = dict(s)
        x, y, w, h = ed.numbers(s['button.message_action'])
        xdo('mousemove', round(editor.origin[0] + x + w / 2), round(editor.origin[1] + y + h / 2))
        time.sleep(0.3)
        xdo('click', 1)
        s = pr.wait_state(editor, lambda s: s.get('landmarks.sn') == before['landmarks.se']
                          and s.get('landmarks.se') == before['landmarks.sn'], 'the swap')
        time.sleep(1.0)
        s = read_state(editor.state_path)
        assert 'swapped' not in s['message'], 'asked again after the swap: %r' % s['message']
        log('Swap Them traded the two source photos; message now %r' % s['message'])
    finally:
        editor.close()
    for args in ([photos[1], photos[0], photos[2]], ['--demo']):
        editor = ed.Editor(exe, out, args, env=ENV)
        try:
            time.sleep(1.0)
            s = read_state(editor.state_path)
            assert 'swapped' not in s['message'], '%r questioned: %r' % (args, s['message'])
        finally:
            editor.close()
    log('the pair in order and the demo: no swap offered')


def progressive_cut(src, dst, scans):
    """@src as a progressive JPEG (ImageMagick) cut after @scans scans, FF D9 appended."""
    whole = dst + '.whole.jpg'
    subprocess.run(['convert', src, '-strip', '-interlace', 'JPEG', whole], check=True)
    with open(whole, 'rb') as f:
        data = f.read()
    os.unlink(whole)
    starts = [i for i in range(len(data) - 1) if data[i] == 0xFF and data[i + 1] == 0xDA]
    assert len(starts) > scans, '%s has %d scans' % (src, len(starts))
    with open(dst, 'wb') as f:
        f.write(data[:starts[scans]] + b'\xff\xd9')


def open_through_chooser(editor, path):
    focus_editor()
    xdo('key', 'ctrl+o')
    pr.chooser(path)


def answer_outside(editor, key):
    """Waits for the question about photos outside the project's folder, answers it by
    its mnemonic (alt+c: Cancel, alt+o: Open Anyway) and returns what it said."""
    window = pr.find_window('^Photos outside the project$', 60)
    s = pr.wait_state(editor, lambda s: s.get('question', ''), 'the question in the state')
    ed.screenshot(os.path.join(editor.out, 'o-question.png'))
    time.sleep(0.5)
    xdo('windowfocus', '--sync', window)
    xdo('key', key)
    deadline = time.monotonic() + 10
    while pr.find_windows('^Photos outside the project$') and time.monotonic() < deadline:
        time.sleep(0.2)
    assert not pr.find_windows('^Photos outside the project$'), 'the question stayed open'
    return s['question']


def outside(exe, out):
    """A project naming photos outside its folder (absolute paths) opened over the demo:
    the editor asks, naming each photo and the folder. Cancel keeps the document as it
    was and reads nothing; Open Anyway opens the project, and the target photo (a
    progressive JPEG cut between two scans) is said to be incomplete, by name."""
    folder = os.path.join(out, 'shared')
    photos = os.path.join(out, 'elsewhere')
    os.makedirs(folder, exist_ok=True)
    os.makedirs(photos, exist_ok=True)
    sn, se, tn = pr.faces()
    cut = os.path.join(photos, 'tn-cut.jpg')
    progressive_cut(tn, cut, 4)
    path = os.path.join(folder, 'outside.crease')
    with open(path, 'w') as f:
        json.dump({'format': 1,
                   'images': {'source-neutral': sn, 'source-expression': se,
                              'target-neutral': cut},
                   'landmarks': {'source-neutral': None, 'source-expression': None,
                                 'target-neutral': None},
                   'regions': {'names': {}, 'map': None},
                   'parameters': {'d0': 5, 'eri_sigma': 1, 'eri_epsilon': 1, 'md_gain': 1,
                                  'md_width': 1, 'lambda': {}}}, f)
    editor = ed.Editor(exe, out, ['--demo'], env=ENV)
    editor.out = out
    try:
        before = read_state(editor.state_path)
        open_through_chooser(editor, path)
        question = answer_outside(editor, 'alt+c')
        log('the question: %r' % question)
        for words in ('outside the project', 'outside.crease', folder, sn, se, cut,
                      'source neutral', 'target neutral'):
            assert words in question, 'the question does not say %r: %r' % (words, question)
        ed.wait_message(editor, ['not opened', 'outside.crease', 'unchanged'])
        time.sleep(1.0)
        after = read_state(editor.state_path)
        for key in ('landmarks.sn', 'landmarks.se', 'landmarks.tn', 'revision', 'title'):
            assert after.get(key) == before.get(key), \
                'Cancel changed %s: %r -> %r' % (key, before.get(key), after.get(key))
        log('Cancel kept the document: title %r, revision %s' % (after['title'], after['revision']))
        open_through_chooser(editor, path)
        answer_outside(editor, 'alt+o')
        s = pr.wait_state(editor, lambda s: s.get('title') == 'outside.crease — Crease',
                          'the project opened')
        assert 'landmarks.se' not in s, 'the demo landmarks stayed'
        message = ed.wait_message(editor, ['tn-cut.jpg', 'progressive jpeg', 'last scans'])
        log('Open Anyway opened it; the message: %r' % message)
        ed.screenshot(os.path.join(out, 'o-opened.png'))
    finally:
        editor.close()


def patch_spread(shot, cx, cy, radius):
    """The standard deviation of the grey level of a screenshot over a square patch."""
    width, values = shot[0], []
    for y in range(int(cy - radius), int(cy + radius) + 1):
        for x in range(int(cx - radius), int(cx + radius) + 1):
            i = 3 * (y * width + x)
            values.append(sum(shot[2][i:i + 3]) / 3)
    mean = sum(values) / len(values)
    return (sum((v - mean) ** 2 for v in values) / len(values)) ** 0.5


def photo_demo(exe, out):
    """`crease --demo` as a user starts it (the other GUI tests ask for the drawn faces):
    the photo demo, 136 smiling onto 002, opens on a current result. On the screenshot the
    result view shows the target's photo, the same as the target view on the forehead and
    changed round the mouth, where the smile was mapped."""
    editor = ed.Editor(exe, out, ['--demo'], env=dict(ENV, CREASE_DEMO='photos'))
    try:
        s = pr.wait_state(editor, lambda s: s.get('busy') == '0' and s.get('stale') == ''
                          and 'landmarks.te' in s and s.get('cord_label', '') != '',
                          'a current result of the photo demo', 180)
        tn = ed.numbers(s['landmarks.tn'])
        assert max(tn[0::2]) > 800, 'not the 1350 px photo demo: %r' % tn[:8]
        assert s['cord_dim'] == '0', 'the result figures are dimmed'
        assert abs(ed.numbers(s['transform.tn'])[0] - ed.numbers(s['transform.te'])[0]) < 1e-6
        time.sleep(1.0)
        shot = ed.screenshot(os.path.join(out, 'p1-photo-demo.png'))
        te = ed.numbers(s['landmarks.te'])
        mouth = (sum(te[2 * i] for i in range(48, 60)) / 12,
                 sum(te[2 * i + 1] for i in range(48, 60)) / 12)
        eyes = ((tn[2 * 42] - tn[2 * 39]) ** 2 + (tn[2 * 43] - tn[2 * 40]) ** 2) ** 0.5  # inner corners
        brow = (tn[2 * 27], tn[2 * 27 + 1] - 0.6 * eyes)
        scale = ed.numbers(s['transform.te'])[0]
        radius = max(4, 0.15 * eyes * scale)
        at = {(v, name): editor.screen(v, *p) for v in ('tn', 'te')
              for name, p in (('mouth', mouth), ('brow', brow))}
        spread = patch_spread(shot, *at[('te', 'mouth')], radius)
        mouth_diff = patch_difference2(shot, at[('tn', 'mouth')], at[('te', 'mouth')], radius)
        brow_diff = patch_difference2(shot, at[('tn', 'brow')], at[('te', 'brow')], radius)
        log('photo demo: %r, CorD %r; result view round the mouth: spread %.1f, %.1f from '
            'the target; on the forehead %.1f' % (s['updated'], s['cord_label'], spread,
                                                  mouth_diff, brow_diff))
        assert spread > 8, 'the result view is blank round the mouth (spread %.1f)' % spread
        assert brow_diff < 6, 'the result is not the target photo (forehead %.1f)' % brow_diff
        assert mouth_diff > 2 * brow_diff + 4, 'no smile mapped round the mouth (%.1f)' % mouth_diff
        pr.quit_clean(editor)
    finally:
        editor.close()


def patch_difference2(shot, a, b, radius):
    """Mean absolute RGB difference between two square patches of one screenshot."""
    width, total, n = shot[0], 0, 0
    for dy in range(-int(radius), int(radius) + 1):
        for dx in range(-int(radius), int(radius) + 1):
            i = 3 * ((int(a[1]) + dy) * width + int(a[0]) + dx)
            j = 3 * ((int(b[1]) + dy) * width + int(b[0]) + dx)
            total += sum(abs(shot[2][i + k] - shot[2][j + k]) for k in range(3))
            n += 3
    return total / n


def roles(exe, out):
    """Three photos without landmarks, the smile given first: before any run the views'
    titles say which file has which role, and one click on the swap button trades the two
    source photos (one undo step), still before any run."""
    faces = os.environ.get('CREASE_FACES_DIR', '')
    folder = os.path.join(out, 'roles')
    os.makedirs(folder, exist_ok=True)
    photos = []
    for name, src in (('a-smile.jpg', 'smiling/136.jpg'), ('b-neutral.jpg', 'neutral/136.jpg'),
                      ('c-target.jpg', 'neutral/002.jpg')):
        shutil.copy(os.path.join(faces, src), os.path.join(folder, name))
        photos.append(os.path.join(folder, name))
    editor = ed.Editor(exe, out, photos, env=ENV)
    try:
        s = pr.wait_state(editor, lambda s: 'button.swap_sources' in s, 'the swap button')
        time.sleep(1.0)   # the message bar has slid in, the button below it
        focus_editor()
        s = fresh_state(editor)
        ed.screenshot(os.path.join(out, 'o1-roles.png'))
        log('before any run (generation %s): %r, %r, %r' % (s['generation'], s['title.sn'],
                                                           s['title.se'], s['title.tn']))
        assert s['generation'] == '0', 'a run was answered'
        assert 'a-smile.jpg' in s['title.sn'] and 'b-neutral.jpg' in s['title.se'] \
            and 'c-target.jpg' in s['title.tn'], 'the titles do not name the files'
        x, y, w, h = ed.numbers(s['button.swap_sources'])
        xdo('mousemove', round(editor.origin[0] + x + w / 2), round(editor.origin[1] + y + h / 2))
        time.sleep(0.3)
        xdo('click', 1)
        s = pr.wait_state(editor, lambda s: 'b-neutral.jpg' in s.get('title.sn', '')
                          and 'a-smile.jpg' in s.get('title.se', ''), 'the swapped roles')
        ed.screenshot(os.path.join(out, 'o2-swapped.png'))
        assert s['generation'] == '0', 'a run was answered'
        log('one click: %r, %r' % (s['title.sn'], s['title.se']))
        focus_editor()
        xdo('key', 'ctrl+z')
        s = pr.wait_state(editor, lambda s: 'a-smile.jpg' in s.get('title.sn', ''), 'the undo')
        log('Ctrl+Z: %r, %r' % (s['title.sn'], s['title.se']))
    finally:
        editor.close()


def paired_photos(out, folder_name):
    """Copies of 136 -> 002 with their landmarks, as sn.jpg, se.jpg and tn.jpg."""
    faces = os.environ.get('CREASE_FACES_DIR', '')
    folder = os.path.join(out, folder_name)
    os.makedirs(folder, exist_ok=True)
    photos = []
    for role, name in (('sn', 'neutral/136'), ('se', 'smiling/136'), ('tn', 'neutral/002')):
        for ext in ('.jpg', '.pts'):
            shutil.copy(os.path.join(faces, name + ext), os.path.join(folder, role + ext))
        photos.append(os.path.join(folder, role + '.jpg'))
    return photos


def swap_off_photo(exe, out):
    """The swap button is not on the source expression's view: a brush stroke that starts
    where it was drawn (the view's top right, under its title row) paints, and the roles
    stay as they were (the button took the press, and on release swapped the photos)."""
    editor = ed.Editor(exe, out, paired_photos(out, 'swap-off'), env=ENV)
    try:
        ed.wait_message(editor, ['no result yet', 'paint'])
        time.sleep(1.0)   # the message bar has slid in, the titles below it
        focus_editor()
        s = fresh_state(editor)
        button, view = ed.numbers(s['button.swap_sources']), ed.numbers(s['view.se'])
        title = ed.numbers(s['box.title.se'])
        log('swap button %r, source expression view %r' % (button, view))
        w = min(button[0] + button[2], view[0] + view[2]) - max(button[0], view[0])
        h = min(button[1] + button[3], view[1] + view[3]) - max(button[1], view[1])
        assert w <= 0 or h <= 0, 'the swap button %r lies on the photo %r' % (button, view)
        # The row's free width is the slider's: long enough to scrub 48 frames.
        scale = ed.numbers(s['scale.timeline'])
        log('window %sx%s, timeline slider %r' % (s['window_width'], s['window_height'], scale))
        assert scale[2] >= 150, 'the frame slider %r is too short to scrub' % (scale,)
        # Where the button was: 44 px from the view's right, 28 px below its title's top.
        x0, y = view[0] + view[2] - 44 - 60, title[1] + 28 + 15
        xdo('mousemove', round(editor.origin[0] + x0), round(editor.origin[1] + y))
        time.sleep(0.2)
        xdo('key', 'b')
        time.sleep(0.3)
        ed.drag([(editor.origin[0] + x0 - d, editor.origin[1] + y) for d in (0, 30, 60, 90, 120)])
        s = pr.wait_state(editor, lambda s: s.get('labels', '').split(',')[0] != '0',
                          'the stroke painted')
        ed.screenshot(os.path.join(out, 'w2-stroke.png'))
        log('a stroke from where the button was: labels %r, titles %r, %r'
            % (s['labels'], s['title.sn'], s['title.se']))
        assert 'sn.jpg' in s['title.sn'] and 'se.jpg' in s['title.se'], 'the photos were swapped'
    finally:
        editor.close()


def doubled_photos(out):
    """The status case's three photos at twice their size (the landmarks too), so that an
    exact run takes long enough for an edit to come while it goes."""
    faces = os.environ.get('CREASE_FACES_DIR', '')
    folder = os.path.join(out, 'doubled')
    os.makedirs(folder, exist_ok=True)
    photos = []
    for role, name in (('sn', 'neutral/136'), ('se', 'smiling/136'), ('tn', 'neutral/002')):
        subprocess.run(['convert', os.path.join(faces, name + '.jpg'), '-resize', '200%',
                        os.path.join(folder, role + '.jpg')], check=True)
        with open(os.path.join(faces, name + '.pts')) as f:
            text = f.read()
        head, _, rest = text.partition('{')
        body, _, tail = rest.partition('}')
        points = ['%g %g' % tuple(2 * float(v) for v in line.split())
                  for line in body.splitlines() if line.strip()]
        with open(os.path.join(folder, role + '.pts'), 'w') as f:
            f.write(head + '{\n' + '\n'.join(points) + '\n}' + tail)
        photos.append(os.path.join(folder, role + '.jpg'))
    return photos


def undo_running(exe, out):
    """Ctrl+Z back past the photos while the stroke's exact run still goes: its result, of
    a document no longer there, is not shown as current (it was: no "Out of date", the
    figures of the stroke beside an empty document); Ctrl+Shift+Z brings it back."""
    editor = ed.Editor(exe, out, doubled_photos(out), env=ENV)
    try:
        ed.wait_message(editor, ['no result yet', 'paint'])
        e42, e45 = editor.landmark('se', 42), editor.landmark('se', 45)
        cx, cy = 2 * e45[0] - e42[0], e45[1]
        sx, sy = editor.screen('se', cx, cy)
        xdo('mousemove', round(sx), round(sy))
        time.sleep(0.2)
        xdo('key', 'b')
        time.sleep(0.3)
        ed.drag([editor.screen('se', cx, cy + d) for d in (-40, -20, 0, 20, 40)])
        for _ in range(6):
            xdo('key', 'ctrl+z')
            time.sleep(0.1)
        s = read_state(editor.state_path)
        log('six Ctrl+Z right after the stroke: busy %s' % s.get('busy'))
        s = pr.wait_state(editor, lambda s: s.get('busy') == '0' and s.get('start_page') == '1',
                          'the undo back to no photos, answered')
        time.sleep(3.0)
        s = read_state(editor.state_path)
        ed.screenshot(os.path.join(out, 'r1-undone.png'))
        log('no photos: stale %r, %r, CorD %r' % (s['stale'], s['updated'], s['cord_label']))
        assert s['stale'] != '' and not s['updated'].startswith('Updated'), \
            'a result is shown as current with no photos open: %r' % s['updated']
        # The start page replaces the views: no result view to show an old result in, no
        # view to keep the undone stroke drawn on.
        assert s['views_mapped'] == '0', 'the views are on screen with no photos open'
        # Nothing left to paint on: the words asking for it went with the photos.
        assert 'paint' not in s['message'], 'with no photos open: %r' % s['message']
        assert 'photos' in s['stale'], 'out of date for another reason: %r' % s['stale']

        generation = int(s['generation'])
        for _ in range(6):
            xdo('key', 'ctrl+shift+z')
            time.sleep(0.1)
        s = pr.wait_state(editor, lambda s: s.get('busy') == '0' and s.get('stale') == '' and
                          int(s.get('generation', '0')) > generation, 'the result after redo')
        time.sleep(1.0)
        ed.screenshot(os.path.join(out, 'r2-redone.png'))
        assert read_state(editor.state_path)['views_mapped'] == '1', 'no views after redo'
    finally:
        editor.close()

def titled_project(out):
    """A project of copies of 136 -> 002 (sn.jpg, se.jpg, tn.jpg) without regions: its path."""
    faces = os.environ.get('CREASE_FACES_DIR', '')
    folder = os.path.join(out, 'titled-project')
    os.makedirs(folder, exist_ok=True)
    for role, name in (('sn', 'neutral/136'), ('se', 'smiling/136'), ('tn', 'neutral/002')):
        for ext in ('.jpg', '.pts'):
            shutil.copy(os.path.join(faces, name + ext), os.path.join(folder, role + ext))
    roles = {'sn': 'source-neutral', 'se': 'source-expression', 'tn': 'target-neutral'}
    landmarks = {}
    for role, key in roles.items():
        with open(os.path.join(folder, role + '.pts')) as f:
            body = f.read().partition('{')[2].partition('}')[0]
        # .pts files are 1-based, a project's landmarks 0-based.
        landmarks[key] = [[float(v) - 1 for v in line.split()] for line in body.splitlines()
                          if line.strip()]
    path = os.path.join(folder, 'titled.crease')
    with open(path, 'w') as f:
        json.dump({'format': 1, 'images': {key: role + '.jpg' for role, key in roles.items()},
                   'landmarks': landmarks, 'regions': {'names': {}, 'map': None},
                   'parameters': {'d0': 5, 'eri_sigma': 1, 'eri_epsilon': 1, 'md_gain': 1,
                                  'md_width': 1, 'intensity': 1, 'lambda': {}}}, f)
    return path


TITLES = {'sn': 'Source neutral · sn.jpg', 'se': 'Source expression · se.jpg',
          'tn': 'Target neutral · tn.jpg'}


def project_titles(exe, out):
    """A project opened with Ctrl+O over the demo names each photo in its view's title, as
    photos opened one by one do ("Source neutral · sn.jpg"); the titles said the role
    alone. It has no regions: the window says to paint them (it said nothing)."""
    path = titled_project(out)
    editor = ed.Editor(exe, out, ['--demo'], env=ENV)
    try:
        want = TITLES
        focus_editor()
        xdo('key', 'ctrl+o')
        pr.chooser(path)
        s = pr.wait_state(editor, lambda s: s.get('title') == 'titled.crease — Crease'
                          and 'box.title.tn' in s, 'the project open')
        time.sleep(1.0)
        s = read_state(editor.state_path)
        ed.screenshot(os.path.join(out, 't1-project-titles.png'))
        got = {v: s.get('title.' + v) for v in want}
        log('the views\' titles: %r' % got)
        assert got == want, got
        # No regions in it: the next step is said, as for new photos.
        said = ed.wait_message(editor, ['no result yet', 'paint'])
        log('a project without regions: %r' % said)
        # The title drawn is as wide as the file name makes it: more than the role alone.
        width = ed.numbers(s['box.title.sn'])[2]
        assert width > 140, 'the source neutral title is %.0f px wide' % width
    finally:
        editor.close()


def start_drop(exe, out):
    """Files dropped on the start page open as the command line opens them: three photos
    as source neutral, source expression and target neutral, a project alone as the
    project (the start page hides the views, which took drops before it did), a project
    beside a photo not at all, with a message. The drop
    goes through the start page's own GtkDropTarget (CREASE_TEST_DROP_START)."""
    photos = paired_photos(out, 'dropped')
    editor = ed.Editor(exe, out, env=dict(ENV, CREASE_TEST_DROP_START=os.pathsep.join(photos)))
    try:
        s = pr.wait_state(editor, lambda s: s.get('start_page') == '0' and 'box.title.tn' in s
                          and s.get('title.tn') == TITLES['tn'], 'the dropped photos open')
        time.sleep(1.0)
        s = fresh_state(editor)
        ed.screenshot(os.path.join(out, 'd1-dropped-photos.png'))
        got = {v: s.get('title.' + v) for v in TITLES}
        log('photos dropped on the start page: %r' % got)
        assert got == TITLES, got
    finally:
        editor.close()
    path = titled_project(out)
    editor = ed.Editor(exe, out, env=dict(ENV, CREASE_TEST_DROP_START=path))
    try:
        s = pr.wait_state(editor, lambda s: s.get('title') == 'titled.crease — Crease'
                          and 'box.title.tn' in s and s.get('start_page') == '0',
                          'the dropped project open')
        time.sleep(1.0)
        s = fresh_state(editor)
        ed.screenshot(os.path.join(out, 'd2-dropped-project.png'))
        got = {v: s.get('title.' + v) for v in TITLES}
        log('a project dropped on the start page: %r, %r' % (s['title'], got))
        assert got == TITLES, got
    finally:
        editor.close()
    # With a photo beside it, neither opens: the window says why.
    dropped = os.pathsep.join([photos[0], path])
    editor = ed.Editor(exe, out, env=dict(ENV, CREASE_TEST_DROP_START=dropped))
    try:
        s = pr.wait_state(editor, lambda s: 'is a Crease project' in s.get('message', ''),
                          'the message about the project')
        log('a project and a photo dropped: %r' % s['message'])
        assert s.get('start_page') == '1', 'the photo opened'
    finally:
        editor.close()


def view_drop(exe, out):
    """A project dropped on a photo view opens as the project, once the unsaved changes
    are asked about (it was read as a photo: "Could not open the ... photo"); Discard
    opens it."""
    made = titled_project(out)
    path = os.path.join(os.path.dirname(made), 'dropped.crease')
    editor = ed.Editor(exe, out, ['--demo'], env=dict(ENV, CREASE_TEST_DROP_VIEW='se=' + path))
    try:
        pr.drag_chin(editor)
        changed = pr.wait_state(editor, lambda s: s.get('title', '').startswith('• '), 'the mark')
        os.rename(made, path)   # now the harness drops it on the source expression view
        question = pr.find_window('^Unsaved changes$', 30)
        ed.screenshot(os.path.join(out, 'v1-question.png'))
        xdo('windowfocus', '--sync', question)
        xdo('key', 'alt+d')
        s = pr.wait_state(editor, lambda s: s.get('title') == 'dropped.crease — Crease'
                          and s.get('title.tn') == TITLES['tn'], 'the dropped project open')
        log('a project dropped on a view over unsaved changes (%r): asked, then %r'
            % (changed['title'], s['title']))
        assert 'Could not open' not in s.get('message', ''), s.get('message')
    finally:
        editor.close()


def start_recent(exe, out):
    """The start page lists the recent projects that still exist, newest first (a keyfile
    of settings holds two, one of them gone), and a click on one opens it."""
    path = titled_project(out)
    config = tempfile.mkdtemp(prefix='config-', dir=out)
    os.makedirs(os.path.join(config, 'glib-2.0', 'settings'))
    with open(os.path.join(config, 'glib-2.0', 'settings', 'keyfile'), 'w') as f:
        f.write("[org/crease/Crease]\nrecent-files=['file://%s', 'file:///nowhere/gone.crease']\n"
                % path)
    env = dict(ENV, GSETTINGS_BACKEND='keyfile', XDG_CONFIG_HOME=config)
    editor = ed.Editor(exe, out, env=env)
    try:
        s = pr.wait_state(editor, lambda s: s.get('start_page') == '1'
                          and 'button.start_recent' in s, 'the start page with its recent list')
        shot = ed.screenshot(os.path.join(out, 'r1-start-recent.png'))
        x, y, w, h = ed.numbers(s['button.start_recent'])
        inked = ink_share(shot, editor.origin[0] + x, editor.origin[1] + y, w, h)
        log('the recent project listed at %r, %.3f of it inked' % ((x, y, w, h), inked))
        assert inked > 0.02, 'the recent project button shows no name'
        xdo('mousemove', round(editor.origin[0] + x + w / 2), round(editor.origin[1] + y + h / 2))
        time.sleep(0.3)
        xdo('click', 1)
        s = pr.wait_state(editor, lambda s: s.get('title') == 'titled.crease — Crease'
                          and s.get('start_page') == '0', 'the recent project open')
        ed.screenshot(os.path.join(out, 'r2-recent-open.png'))
        log('a click on it opened %r' % s['title'])
    finally:
        editor.close()


def ink_share(shot, x, y, w, h):
    """The share of a box's pixels much darker than its brightest: text drawn in it."""
    width, values = shot[0], []
    for row in range(round(y), round(y + h)):
        for col in range(round(x), round(x + w)):
            i = 3 * (row * width + col)
            values.append(sum(shot[2][i:i + 3]) / 3)
    top = max(values)
    return sum(v < top - 80 for v in values) / max(1, len(values))


def recovery_photos(exe, out):
    """A killed editor's copy, then three photos opened from the command line whose first
    run repairs landmarks (119 -> 030): the copy is offered in a window of its own, still
    there once the photos' window says what it repaired (the offer was made in the photos'
    window, and the repair message replaced it a second later)."""
    env = pr.autosave_every_second(out, ENV)
    editor = ed.Editor(exe, out, ['--demo'], env=env)
    cache = editor.cache
    try:
        pr.drag_chin(editor, 10)
        copy = pr.wait_copies(cache, 1)[0]
        time.sleep(1.5)   # the copy after the last change
        editor.proc.send_signal(signal.SIGKILL)
        editor.proc.wait(10)
    finally:
        editor.close()

    faces = os.environ.get('CREASE_FACES_DIR', '')
    photos = [os.path.join(faces, 'neutral', '119.jpg'), os.path.join(faces, 'smiling', '119.jpg'),
              os.path.join(faces, 'neutral', '030.jpg')]
    editor = ed.Editor(exe, out, photos, env=env, cache=cache)
    try:
        repaired = ed.wait_message(editor, ['repaired landmarks'])
        time.sleep(1.0)
        offer = ed.wait_message(pr.Window(editor.state_path + '.2', 'Crease'),
                                ['did not close properly', 'restored'], timeout=10)
        ed.screenshot(os.path.join(out, 'c1-offer.png'))
        log('the photos\' window: %r; the other: %r' % (repaired[:40], offer))
        assert 'did not close' not in read_state(editor.state_path).get('message', '')
        assert os.path.exists(copy), 'the old copy went'
    finally:
        editor.close()


def export_empty(exe, out):
    """Ctrl+E on the start page, no photos open: the message says to open the three
    photos (it said to wait until the result is computed at full size)."""
    editor = ed.Editor(exe, out, env=ENV)
    try:
        pr.wait_state(editor, lambda s: s.get('start_page') == '1', 'the start page')
        focus_editor()
        xdo('key', 'ctrl+e')
        message = ed.wait_message(editor, ['nothing to export'], timeout=10)
        ed.screenshot(os.path.join(out, 'x1-export-empty.png'))
        log('Ctrl+E with no photos: %r' % message)
        assert 'open the three photos' in message, message
    finally:
        editor.close()


CASES = {'new-broken': new_broken, 'recovery-photos': recovery_photos, 'export-empty': export_empty, 'roles': roles, 'new-roles': new_roles, 'swap-off-photo': swap_off_photo, 'start': start, 'title': title, 'unsaved': unsaved, 'run-demo': run_demo,
         'status': status, 'swap': swap, 'outside': outside, 'photo-demo': photo_demo,
         'undo-running': undo_running, 'project-titles': project_titles,
         'start-drop': start_drop, 'start-recent': start_recent, 'view-drop': view_drop}


def main():
    run_case(CASES)


if __name__ == '__main__':
    main()
