#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
# GUI test of the timeline and Export Animation in the real editor under Xvfb, with real
# pointer and key events (xdotool), on the built-in demo:
# - the play button plays the timeline: the result view changes between two screenshots
#   taken while it plays, and stops changing after Space pauses it;
# - Export Animation (main menu, F10) exports a 12-frame WebM through its dialog: the file
#   is there, an EBML/Matroska file of 12 frames of the target's size, with no temporary
#   left beside it;
# - a second, long export is stopped from the dialog while it writes: no file, and no
#   temporary, is left.
#
# Usage: test-timeline.py CREASE-TEST-EDITOR OUTPUT-DIR

import glob
import os
import sys
import time

from guitest import ed
log, xdo, numbers = ed.log, ed.xdo, ed.numbers


def view_change(a, b, editor, view='te'):
    """The share (%) of the pixels of @view's picture whose colour changed by more than 6
    levels (R + G + B) between two screenshots, sampled every other pixel, the view's
    caption and zoom level left out."""
    x0, y0, w, h = numbers(editor.state['view.' + view])
    x0, y0 = int(x0 + editor.origin[0]), int(y0 + editor.origin[1])
    width, changed, n = a[0], 0, 0
    for y in range(y0 + 25, y0 + int(h) - 25, 2):
        for x in range(x0 + 10, x0 + int(w) - 10, 2):
            i = 3 * (y * width + x)
            changed += sum(abs(a[2][i + k] - b[2][i + k]) for k in range(3)) > 6
            n += 1
    return 100.0 * changed / n


def wait_for(editor, test, what, timeout=120.0):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        s = ed.read_state(editor.state_path)
        if s and test(s):
            editor.state = s
            return s
        time.sleep(0.1)
    raise SystemExit('%s did not happen within %.0f s; last state: %r'
                     % (what, timeout, {k: v for k, v in ed.read_state(editor.state_path).items()
                                        if k.startswith(('timeline', 'dialog', 'message'))}))


def click(x, y):
    """A click held for 0.1 s, as a hand's: with xdotool's click the X server has the
    button up again before GTK reads the press, and a motion GTK makes up after a relayout
    (Export Animation's on each frame it writes) carries that state and cancels the
    button's gesture: Stop lost about one click in ten under load."""
    xdo('mousemove', round(x), round(y))
    time.sleep(0.3)
    xdo('mousedown', 1)
    time.sleep(0.1)
    xdo('mouseup', 1)


def click_widget(editor, key, origin=None):
    x, y, w, h = numbers(editor.state[key])
    ox, oy = origin or editor.origin
    click(ox + x + w / 2, oy + y + h / 2)


# --- The WebM, read without FFmpeg: EBML elements, as Matroska lays them out ---

SEGMENT, CLUSTER, TRACKS, TRACK_ENTRY, VIDEO = 0x18538067, 0x1F43B675, 0x1654AE6B, 0xAE, 0xE0
SIMPLE_BLOCK, BLOCK_GROUP, PIXEL_WIDTH, PIXEL_HEIGHT = 0xA3, 0xA0, 0xB0, 0xBA
CONTAINERS = (SEGMENT, CLUSTER, TRACKS, TRACK_ENTRY, VIDEO)


def vint(data, pos, keep_marker):
    first = data[pos]
    length = 1
    while length <= 8 and not first & (0x80 >> (length - 1)):
        length += 1
    if length > 8:
        raise ValueError('bad EBML length at %d' % pos)
    value = first if keep_marker else first & (0xFF >> length)
    for b in data[pos + 1:pos + length]:
        value = (value << 8) | b
    unknown = not keep_marker and value == (1 << (7 * length)) - 1
    return value, pos + length, unknown


def webm_summary(path):
    """(frames, width, height) of a WebM: its blocks counted, its video track's size."""
    with open(path, 'rb') as f:
        data = f.read()
    assert data[:4] == b'\x1a\x45\xdf\xa3', 'not an EBML file: %r' % data[:4]
    summary = {'frames': 0, 'width': None, 'height': None}

    def walk(pos, end):
        while pos < end:
            ident, pos, _ = vint(data, pos, True)
            size, pos, unknown = vint(data, pos, False)
            stop = end if unknown else min(end, pos + size)
            if ident in CONTAINERS:
                walk(pos, stop)
            elif ident in (SIMPLE_BLOCK, BLOCK_GROUP):
                summary['frames'] += 1
            elif ident in (PIXEL_WIDTH, PIXEL_HEIGHT):
                summary['width' if ident == PIXEL_WIDTH else 'height'] = \
                    int.from_bytes(data[pos:stop], 'big')
            pos = stop

    ident, pos, _ = vint(data, 0, True)
    size, pos, _ = vint(data, pos, False)
    doc_type = data[pos:pos + size]
    assert b'webm' in doc_type, 'the EBML header names no webm: %r' % doc_type
    walk(pos + size, len(data))
    return summary['frames'], summary['width'], summary['height']


# --- The cases ---

def play_and_pause(editor, out):
    shot0 = ed.screenshot(os.path.join(out, 'timeline-0-result.png'))
    click_widget(editor, 'button.timeline_play')
    # The pointer off the button: its tooltip would come and go over the result view.
    # The button keeps the focus, so Space still goes to the timeline.
    xdo('mousemove', editor.origin[0] + 700, editor.origin[1] + 20)
    wait_for(editor, lambda s: s.get('timeline.label', '').startswith('Frame')
             and s.get('timeline.playing') == '1', 'playback')
    log('playing:', editor.state['timeline.label'])
    changes, frames = [], set()
    for k in range(3):
        a = ed.screenshot(os.path.join(out, 'timeline-1-playing-%da.png' % k))
        frames.add(ed.read_state(editor.state_path)['timeline.frame'])
        time.sleep(0.25)
        b = ed.screenshot(os.path.join(out, 'timeline-1-playing-%db.png' % k))
        frames.add(ed.read_state(editor.state_path)['timeline.frame'])
        changes.append(view_change(a, b, editor))
    log('result pixels changed between screenshots while playing: %s %%; frames seen %s'
        % (', '.join('%.2f' % c for c in changes), sorted(frames, key=int)))
    assert max(changes) > 2.0, 'the result view did not change while the timeline played'
    assert len(frames) >= 3, 'the playhead did not move while playing'
    # The play button has the keys: Space pauses.
    xdo('key', 'space')
    wait_for(editor, lambda s: s.get('timeline.playing') == '0', 'the pause')
    paused_at = editor.state['timeline.frame']
    a = ed.screenshot(os.path.join(out, 'timeline-2-paused-a.png'))
    time.sleep(0.8)
    b = ed.screenshot(os.path.join(out, 'timeline-2-paused-b.png'))
    still = view_change(a, b, editor)
    now = ed.read_state(editor.state_path)['timeline.frame']
    log('paused at frame %s (then %s): %.3f %% of the pixels changed' % (paused_at, now, still))
    assert still == 0 and now == paused_at, 'the result kept changing after the pause'
    # A frame on the way is not the result shown before playing (the full expression).
    log('paused frame against the result before playing: %.2f %% of the pixels differ'
        % view_change(shot0, b, editor))


def open_dialog(editor):
    xdo('key', 'F10')
    time.sleep(1.0)
    # Export Animation is the 11th item of the main menu, after the first, which has
    # the focus when it opens.
    for _ in range(10):
        xdo('key', 'Down')
        time.sleep(0.1)
    xdo('key', 'Return')
    wait_for(editor, lambda s: 'dialog.file' in s and numbers(s['dialog.file'])[2] > 50,
             'the Export Animation dialog')
    dialog = ed.find_window('^Export Animation$')
    g = dict(line.split('=') for line in ed.subprocess.run(
        ['xdotool', 'getwindowgeometry', '--shell', dialog], check=True,
        capture_output=True, text=True).stdout.split())
    return int(g['X']), int(g['Y'])


def type_into(editor, key, origin, text):
    click_widget(editor, key, origin)
    time.sleep(0.2)
    xdo('key', 'ctrl+a')
    xdo('type', '--delay', '20', text)
    xdo('key', 'Tab')
    time.sleep(0.3)


def export_webm(editor, out):
    path = os.path.join(out, 'smile.webm')
    origin = open_dialog(editor)
    type_into(editor, 'dialog.file', origin, path)
    type_into(editor, 'dialog.frames', origin, '12')
    editor.state = ed.read_state(editor.state_path)
    ed.screenshot(os.path.join(out, 'export-0-dialog.png'))
    click_widget(editor, 'dialog.export', origin)
    s = wait_for(editor, lambda s: 'Exported' in s.get('message', '')
                 or 'Not exported' in s.get('dialog', ''), 'the export', 300)
    log('message:', s.get('message'), '| dialog:', s.get('dialog'))
    assert os.path.isfile(path), 'no WebM was written'
    frames, width, height = webm_summary(path)
    log('%s: %d bytes, %d frames, %s x %s' % (path, os.path.getsize(path), frames, width, height))
    assert frames == 12, 'the WebM holds %d frames, not 12' % frames
    assert width and height and width >= 100 and height >= 100
    assert '%d × %d' % (width, height) in s['message'] or width % 2 == 0
    assert not glob.glob(path + '.part-*'), 'a temporary was left'
    ed.screenshot(os.path.join(out, 'export-1-done.png'))


def stop_export(editor, out):
    path = os.path.join(out, 'long.webm')
    origin = open_dialog(editor)
    type_into(editor, 'dialog.file', origin, path)
    type_into(editor, 'dialog.frames', origin, '3000')
    editor.state = ed.read_state(editor.state_path)
    click_widget(editor, 'dialog.export', origin)
    # Once frames are being encoded, the temporary is there.
    wait_for(editor, lambda s: s.get('dialog', '').startswith('1|Frame '), 'the long export')
    deadline = time.monotonic() + 30
    while not glob.glob(path + '.part-*') and time.monotonic() < deadline:
        time.sleep(0.1)
    temps = glob.glob(path + '.part-*')
    log('exporting:', editor.state['dialog'], 'temporary', temps)
    assert temps, 'no temporary beside the export while it is written'
    ed.screenshot(os.path.join(out, 'export-2-progress.png'))
    editor.state = ed.read_state(editor.state_path)
    click_widget(editor, 'dialog.cancel', origin)
    s = wait_for(editor, lambda s: 'Stopped' in s.get('dialog', ''), 'the stop', 60)
    log('after Stop:', s['dialog'])
    ed.screenshot(os.path.join(out, 'export-3-stopped.png'))
    left = glob.glob(path + '*')
    assert not left, 'the stopped export left %r' % left


def run(exe, out):
    editor = ed.Editor(exe, out, ['--demo'])
    try:
        play_and_pause(editor, out)
        export_webm(editor, out)
        stop_export(editor, out)
    finally:
        editor.close()


def main():
    exe, logs = sys.argv[1], sys.argv[2]
    ed.prepare()
    ed.in_short_folder(logs, lambda out: run(exe, out))
    print('ok')


if __name__ == '__main__':
    main()
