#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
# GUI test of a source sequence in the real editor under Xvfb, with real pointer and key
# events (xdotool):
# - the sequence is made at test time from tests/data by crease-cli animate: 136's smile
#   coming in and going, 7 frames of a WebM at 12 fps;
# - the editor opens 136's pair and 002, then Open Sequence… (Ctrl+Shift+O) and its file
#   chooser open the WebM as the source expression: the bar under the timeline names it,
#   the timeline has its 7 frames;
# - the key frame is set to 4 in its spin button: the document is changed (the title's
#   mark);
# - Stop while it is read leaves the document as it was;
# - the timeline is scrubbed with clicks: the source expression view shows the frame
#   under the playhead and the result follows it (screenshots differ between frames 1 and
#   4, in both views), once the trough has filled (every frame made); with the brush it
#   shows the key frame, where the regions are painted;
# - Export Animation writes the sequence's 7 frames at its rate;
# - Save writes the sequence into the project (relative path, neutral and key frames),
#   and the project opens again in a new editor with the sequence, its key frame, and
#   the same picture of frame 4, unchanged.
#
# Usage: test-sequence.py CREASE-TEST-EDITOR OUTPUT-DIR CREASE-CLI

import json
import os
import shutil
import subprocess
import sys
import time

from guitest import ed, load, pr
log, xdo, numbers = ed.log, ed.xdo, ed.numbers
tl = load('timeline_test', 'test-timeline.py')

FRAMES = 7
KEY = 4


def make_folder(cli, out):
    """The project's folder: the three photos with their landmarks, and the clip."""
    faces = os.environ['CREASE_FACES_DIR']
    folder = os.path.join(out, 'seq')
    os.makedirs(folder)
    photos = []
    for name, src in (('sn', 'neutral/136'), ('se', 'smiling/136'), ('tn', 'neutral/002')):
        for ext in ('.jpg', '.pts'):
            shutil.copy(os.path.join(faces, src + ext), os.path.join(folder, name + ext))
        photos.append(os.path.join(folder, name + '.jpg'))
    # The smile's regions, beside its photo: the editor reads them with it.
    shutil.copy(os.path.join(faces, 'smiling', '136.labels.png'),
                os.path.join(folder, 'se.labels.png'))
    clip = os.path.join(folder, 'clip.webm')
    subprocess.run([cli, 'animate', '--source-neutral', photos[0], '--source-expression',
                    photos[1], '--target-neutral', photos[0], '--regions',
                    os.path.join(faces, 'smiling', '136.labels.png'), '--frames', str(FRAMES),
                    '--fps', '12', '--output', clip], check=True, stdout=subprocess.DEVNULL)
    return folder, photos, clip


def loaded(s, key):
    return (s.get('sequence.shown') == '1' and s.get('timeline.frames') == str(FRAMES)
            and s.get('sequence.key') == str(key)
            and s.get('sequence.label', '').startswith('clip.webm, %d frames' % FRAMES))


def reading(s):
    # The bar shown too: its label keeps the text of a reading stopped before.
    return s.get('sequence.shown') == '1' and s.get('sequence.label', '').startswith('Reading')


def scrub_to(editor, frame):
    """Clicks the timeline's trough where @frame (from 0) lies; returns the frame the
    playhead went to."""
    editor.state = ed.read_state(editor.state_path)
    x, y, w, h = numbers(editor.state['scale.timeline'])
    # GTK's scale: the slider's centre runs over the trough less its ends.
    pad = 10
    tx = editor.origin[0] + x + pad + (w - 2 * pad) * frame / (FRAMES - 1)
    tl.click(tx, editor.origin[1] + y + h / 2)
    xdo('mousemove', editor.origin[0] + 700, editor.origin[1] + 20)
    time.sleep(0.5)
    return int(ed.read_state(editor.state_path)['timeline.frame'])


def all_made(editor):
    return tl.wait_for(editor, lambda s: float(s.get('timeline.fill', -1)) >= FRAMES - 1
                       and '(' not in s.get('timeline.label', '('),
                       'every frame made', 400)


def shot_at(editor, out, frame, name):
    """A screenshot with the playhead on @frame, its result shown."""
    got = scrub_to(editor, frame)
    if got != frame:
        # A click lands within a frame of where it was aimed: step there with the keys.
        for _ in range(abs(frame - got)):
            xdo('key', 'Right' if frame > got else 'Left')
            time.sleep(0.2)
    s = tl.wait_for(editor, lambda s: s.get('timeline.frame') == str(frame)
                    and s.get('timeline.label', '').startswith('Frame %d / ' % (frame + 1)),
                    'the playhead on frame %d' % (frame + 1))
    time.sleep(1.0)
    log('frame %d: timeline %r, bar %r' % (frame + 1, s['timeline.label'], s['sequence.label']))
    return ed.screenshot(os.path.join(out, name))


def set_key(editor, key):
    x, y, w, h = numbers(editor.state['spin.sequence_key'])
    tl.click(editor.origin[0] + x + w / 3, editor.origin[1] + y + h / 2)
    time.sleep(0.3)
    xdo('key', 'ctrl+a')
    xdo('type', '--delay', '30', str(key))
    xdo('key', 'Tab')


def stop_reading(editor, out, clip):
    """Open Sequence…, then Stop while its frames are read: the document is left as it
    was (the photos' titles, no sequence)."""
    before = ed.read_state(editor.state_path)
    xdo('key', 'ctrl+shift+o')
    pr.chooser(clip)
    s = tl.wait_for(editor, reading, 'the sequence being read', 60)
    tl.click_widget(editor, 'button.sequence_stop')
    s = tl.wait_for(editor, lambda s: s.get('sequence.shown') == '0', 'the reading stopped', 60)
    log('stopped: title %r, source expression %r, timeline %r'
        % (s['title'], s['title.se'], s['timeline.label']))
    assert s['title.se'] == before['title.se'] and s['timeline.frames'] == '48'
    assert s['revision'] == before['revision'], 'the stopped reading changed the document'
    ed.screenshot(os.path.join(out, 'seq-0-stopped.png'))


def export_sequence(editor, out):
    """Export Animation on the sequence: its frames, as a WebM of the target's size."""
    path = os.path.join(out, 'sequence.webm')
    origin = tl.open_dialog(editor)
    tl.type_into(editor, 'dialog.file', origin, path)
    editor.state = ed.read_state(editor.state_path)
    tl.click_widget(editor, 'dialog.export', origin)
    s = tl.wait_for(editor, lambda s: 'Exported' in s.get('message', '')
                    or 'Not exported' in s.get('dialog', ''), 'the export', 400)
    log('export: %r' % s.get('message'))
    frames, width, height = tl.webm_summary(path)
    log('%s: %d frames, %d x %d' % (path, frames, width, height))
    assert (frames, width, height) == (FRAMES, 1350, 1350), (frames, width, height)
    assert 'at 12 fps' in s['message'], "the export is not at the sequence's rate"


def first_session(exe, out, folder, photos, clip):
    project = os.path.join(folder, 'seq.crease')
    editor = ed.Editor(exe, out, photos)
    try:
        tl.wait_for(editor, lambda s: s.get('generation', '0') != '0', 'a first result', 120)
        stop_reading(editor, out, clip)
        xdo('key', 'ctrl+shift+o')
        pr.chooser(clip)
        s = tl.wait_for(editor, reading, 'the sequence being read', 60)
        log('while reading:', s['sequence.label'])
        ed.screenshot(os.path.join(out, 'seq-0-reading.png'))
        s = tl.wait_for(editor, lambda s: loaded(s, 1), 'the sequence opened', 300)
        log('opened:', s['sequence.label'], '| timeline', s['timeline.label'])
        ed.screenshot(os.path.join(out, 'seq-1-opened.png'))
        set_key(editor, KEY)
        s = tl.wait_for(editor, lambda s: loaded(s, KEY) and s.get('title', '').startswith('• '),
                        'the key frame set (a change)', 60)
        log('key frame %s, title %r' % (s['sequence.key'], s['title']))
        scrub_to(editor, 2)
        s = tl.wait_for(editor, lambda s: 'made' in s.get('timeline.label', ''),
                        'frames being made', 120)
        log('while making:', s['timeline.label'], 'fill', s['timeline.fill'])
        ed.screenshot(os.path.join(out, 'seq-2-making.png'))
        all_made(editor)
        a = shot_at(editor, out, 0, 'seq-3-frame1.png')
        b = shot_at(editor, out, KEY - 1, 'seq-4-frame4.png')
        se, te = tl.view_change(a, b, editor, 'se'), tl.view_change(a, b, editor, 'te')
        log('frame 1 against frame %d: %.2f %% of the source view and %.2f %% of the result '
            'changed' % (KEY, se, te))
        assert se > 2.0, 'the source view did not follow the playhead'
        assert te > 1.0, 'the result did not follow the playhead'
        again = shot_at(editor, out, 0, 'seq-5-frame1-again.png')
        same = tl.view_change(a, again, editor, 'te')
        log('frame 1 shown again: %.3f %% of the result differs' % same)
        assert same < 0.5, 'frame 1 is not shown the same way twice'
        # The brush paints on the key frame: the source view shows it, and says so.
        xdo('key', 'b')
        s = tl.wait_for(editor, lambda s: 'the key frame %d shown' % KEY in s.get('sequence.label', ''),
                        'the key frame shown for the brush')
        brush = ed.screenshot(os.path.join(out, 'seq-5-brush.png'))
        changed = tl.view_change(again, brush, editor, 'se')
        log('brush on frame 1: %r; %.2f %% of the source view changed' % (s['sequence.label'], changed))
        assert changed > 2.0, 'the brush did not show the key frame'
        xdo('key', 'l')
        tl.wait_for(editor, lambda s: 'frame 1 shown' in s.get('sequence.label', ''),
                    'frame 1 shown again with the landmark tool')
        export_sequence(editor, out)
        xdo('key', 'ctrl+s')
        pr.chooser(project)
        tl.wait_for(editor, lambda s: s.get('title') == 'seq.crease — Crease', 'the save')
        with open(project) as f:
            saved = json.load(f)
        log('saved sequence:', saved.get('sequence'), 'images', saved['images'])
        assert saved['sequence'] == {'path': 'clip.webm', 'neutral_frame': 1, 'key_frame': KEY}
        assert saved['images']['source-neutral'] is None
        assert saved['images']['source-expression'] is None
        assert saved['images']['target-neutral'] == 'tn.jpg'
        pr.quit_clean(editor)
    finally:
        editor.close()
    return project, b


def second_session(exe, out, project, before):
    editor = ed.Editor(exe, out, [project])
    try:
        s = tl.wait_for(editor, lambda s: loaded(s, KEY), 'the project with its sequence', 300)
        log('reopened: %r, title %r, neutral %s, key %s' % (s['sequence.label'], s['title'],
                                                           s['sequence.neutral'], s['sequence.key']))
        assert s['title'] == 'seq.crease — Crease', s['title']
        assert s['sequence.neutral'] == '1'
        scrub_to(editor, 0)
        all_made(editor)
        b = shot_at(editor, out, KEY - 1, 'seq-6-reopened-frame4.png')
        se, te = tl.view_change(before, b, editor, 'se'), tl.view_change(before, b, editor, 'te')
        log('frame %d after reopening against before: %.3f %% (source), %.3f %% (result)'
            % (KEY, se, te))
        assert se < 0.5 and te < 0.5, 'the reopened project shows another frame'
        pr.quit_clean(editor)
    finally:
        editor.close()


def run(exe, cli, out):
    folder, photos, clip = make_folder(cli, out)
    project, before = first_session(exe, out, folder, photos, clip)
    second_session(exe, out, project, before)


def main():
    exe, logs, cli = sys.argv[1], sys.argv[2], sys.argv[3]
    ed.prepare()
    ed.in_short_folder(logs, lambda out: run(exe, cli, out))
    print('ok')


if __name__ == '__main__':
    main()
