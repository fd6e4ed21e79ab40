#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
# GUI tests of the views and the keyboard in the real editor under Xvfb (xdotool): the
# view the keys go to (Ctrl+Tab, a frame), the keys back to the views after a λ is typed,
# the Keyboard Shortcuts window's size, the keyboard brush, a view enlarged and restored,
# the wheel over the side panel, a region renamed in the region table, Ctrl+Z after d0,
# d0 emptied, a renamed region in the range warning.
#
# Usage: test-views.py CASE CREASE-TEST-EDITOR OUTPUT-DIR
# CASE: next-view, lambda-focus, shortcuts, brush-keys, enlarge, panel-wheel, region-name,
# d0-undo, d0-emptied, warning-name, zh-geometry (with the build's po folder as LOCALE-DIR
# after OUTPUT-DIR). Reuses the helpers of test-editor.py and test-project.py.

import os
import subprocess
import sys
import time

from guitest import ENV, ed, fresh_state, pr, run_case, scroll_to_lambda
log, xdo, read_state, numbers = ed.log, ed.xdo, ed.read_state, ed.numbers
FRAME = (54, 133, 227)   # the active view's frame (crease-canvas.c)


def centre(editor, key):
    x, y, w, h = numbers(editor.state[key])
    return round(editor.origin[0] + x + w / 2), round(editor.origin[1] + y + h / 2)


def framed(shot, editor, view):
    """The active view's frame: its left edge, 1 px in, is the accent colour (sampled at
    three heights; a photo's pixel there would not be that blue at all three)."""
    x, y, w, h = numbers(editor.state['view.' + view])
    sx, sy = editor.origin[0] + x + 1, editor.origin[1] + y
    hits = 0
    for f in (0.3, 0.5, 0.7):
        rgb = ed.pixel(shot, sx, sy + f * h)
        hits += all(abs(a - b) < 40 for a, b in zip(rgb, FRAME))
    return hits == 3


def focus_in(editor, view):
    x, y, w, h = numbers(editor.state['view.' + view])
    xdo('mousemove', round(editor.origin[0] + x + w / 2), round(editor.origin[1] + y + h / 2))
    return pr.wait_state(editor, lambda s: s.get('focus_view') == view, 'the keys in ' + view)


def next_view(exe, out):
    """Ctrl+Tab sends the keys to the next view, Ctrl+Shift+Tab to the previous one, and
    the view they go to is framed (no other is)."""
    editor = ed.Editor(exe, out, ['--demo'], env=ENV)
    try:
        focus_in(editor, 'sn')
        time.sleep(0.5)
        shot = ed.screenshot(os.path.join(out, 'v1-sn.png'))
        assert framed(shot, editor, 'sn') and not framed(shot, editor, 'se'), \
            'the source neutral view, which has the keys, is not the one framed'
        order = ['sn', 'se', 'tn', 'te', 'sn']
        for a, b in zip(order, order[1:]):
            xdo('key', 'ctrl+Tab')
            s = pr.wait_state(editor, lambda s: s.get('focus_view') == b,
                              'Ctrl+Tab from %s to %s' % (a, b))
        time.sleep(0.5)
        xdo('key', 'ctrl+Tab')
        pr.wait_state(editor, lambda s: s.get('focus_view') == 'se', 'Ctrl+Tab to se')
        time.sleep(0.5)
        shot = ed.screenshot(os.path.join(out, 'v2-se.png'))
        assert framed(shot, editor, 'se') and not framed(shot, editor, 'sn'), \
            'after Ctrl+Tab the frame did not move to the source expression'
        xdo('key', 'ctrl+shift+Tab')
        pr.wait_state(editor, lambda s: s.get('focus_view') == 'sn', 'Ctrl+Shift+Tab back')
        log('Ctrl+Tab: sn -> se -> tn -> te -> sn, Ctrl+Shift+Tab back; the frame follows')
    finally:
        editor.close()


def type_lambda(editor, text):
    # Ticking λ by hand can show a range warning above the rows and move them: the field's
    # place is read again after the next frame.
    fresh_state(editor)
    xdo('mousemove', *centre(editor, 'entry.lambda1'))
    time.sleep(0.3)
    xdo('click', 1)
    time.sleep(0.3)
    xdo('key', 'ctrl+a')
    xdo('type', '--delay', '40', text)


def lambda_focus(exe, out):
    """A λ typed and set with Enter: 0, 1 and + go to the views, not into the field; a λ
    typed and left by moving onto a view is set, and the keys go to that view."""
    editor = ed.Editor(exe, out, ['--demo'], env=ENV)
    try:
        focus_in(editor, 'se')
        scroll_to_lambda(editor)
        ed.click_check(editor, 'lambda_set1')
        pr.wait_state(editor, lambda s: s.get('lambda1') != 'nan', 'λ 1 set')
        type_lambda(editor, '1.5')
        xdo('key', 'Return')
        s = pr.wait_state(editor, lambda s: s.get('lambda1') == '1.500', 'λ 1.5')
        scale = numbers(s['transform.se'])[0]
        xdo('key', 'plus')
        s = pr.wait_state(editor, lambda s: numbers(s['transform.se'])[0] > scale * 1.1
                          or s.get('focus_type') == 'GtkText', 'the key after Enter')
        time.sleep(0.5)
        s = read_state(editor.state_path)
        assert numbers(s['transform.se'])[0] > scale * 1.1, \
            '+ after Enter in the λ field did not zoom the view (focus on %s)' % s['focus_type']
        assert s['lambda1'] == '1.500', s['lambda1']
        log('Enter in the λ field: λ 1.5, and + zoomed the source expression view')

        type_lambda(editor, '2')
        time.sleep(0.3)
        focus_in(editor, 'tn')
        scale = numbers(read_state(editor.state_path)['transform.tn'])[0]
        xdo('key', '1')
        s = pr.wait_state(editor, lambda s: s.get('lambda1') == '2.000'
                          and numbers(s['transform.tn'])[0] != scale, 'λ 2 and 1:1')
        assert abs(numbers(s['transform.tn'])[0] - 1) < 1e-3, s['transform.tn']
        log('λ typed then the pointer on a view: λ 2 set, 1 gave the view 1:1')
        ed.screenshot(os.path.join(out, 'l1-after.png'))
    finally:
        editor.close()


def shortcuts(exe, out):
    """The Keyboard Shortcuts window fits a 1080p screen (and the 1400×900 test screen),
    its keys in sections."""
    editor = ed.Editor(exe, out, ['--demo'], env=ENV)
    try:
        focus_in(editor, 'se')
        xdo('key', 'ctrl+question')
        window = pr.find_window('^Keyboard Shortcuts$', 30)
        time.sleep(1.5)
        ed.screenshot(os.path.join(out, 'k1-shortcuts.png'))
        geometry = subprocess.run(['xdotool', 'getwindowgeometry', '--shell', window],
                                  check=True, capture_output=True, text=True).stdout
        g = dict(line.split('=') for line in geometry.split())
        width, height = int(g['WIDTH']), int(g['HEIGHT'])
        log('Keyboard Shortcuts: %d×%d' % (width, height))
        assert height <= 900 and width <= 1400, \
            'the Keyboard Shortcuts window is %d×%d: taller or wider than the screen' % (width, height)
    finally:
        editor.close()


def region1(s):
    return int(s['labels'].split(',')[0])


def brush_keys(exe, out):
    """The brush by keyboard: arrows move it (a cross in the view, nothing painted), Space
    paints a dab, Shift+arrows a line, each one undo step."""
    editor = ed.Editor(exe, out, ['--demo'], env=ENV)
    try:
        # A corner of the photo, outside the demo's regions.
        sx, sy = editor.screen('se', 40, 40)
        xdo('mousemove', round(sx), round(sy))
        pr.wait_state(editor, lambda s: s.get('focus_view') == 'se', 'the keys in se')
        xdo('key', 'b')
        time.sleep(0.5)
        before = read_state(editor.state_path)
        shot0 = ed.screenshot(os.path.join(out, 'b0-before.png'))
        for _ in range(4):   # 4 × half the 12 px radius: 24 px right
            xdo('key', 'Right')
            time.sleep(0.1)
        time.sleep(0.8)
        s = read_state(editor.state_path)
        shot1 = ed.screenshot(os.path.join(out, 'b1-moved.png'))
        assert s['labels'] == before['labels'], 'arrows painted: %s' % s['labels']
        cx, cy = editor.screen('se', 64, 40)
        moved = ed.patch_difference(shot0, shot1, cx, cy, 5)
        log('cross at the moved brush: mean difference %.1f' % moved)
        assert moved > 8, 'no brush cursor where the arrows moved it (difference %.1f)' % moved
        xdo('key', 'space')
        s = pr.wait_state(editor, lambda s: region1(s) > region1(before), 'the dab')
        dab = region1(s) - region1(before)
        for _ in range(5):
            xdo('key', 'shift+Down')
            time.sleep(0.1)
        s = pr.wait_state(editor, lambda s: region1(s) > region1(before) + dab + 300, 'the line')
        time.sleep(1.0)
        s = read_state(editor.state_path)
        line = region1(s) - region1(before) - dab
        shot2 = ed.screenshot(os.path.join(out, 'b2-painted.png'))
        log('Space painted %d px, five Shift+Down %d px more' % (dab, line))
        # The line goes down from the dab: painted under it, the pointer's column not.
        below = ed.patch_difference(shot0, shot2, *editor.screen('se', 64, 62), 2)
        pointer = ed.patch_difference(shot0, shot2, *editor.screen('se', 40, 64), 2)
        log("below the dab: difference %.1f; at the pointer's column %.1f" % (below, pointer))
        assert below > 8 and pointer < 4, 'the line is not drawn down from the dab'
        # The dab itself, outside the regions' part of the frame that the overlay covered.
        at_dab = ed.patch_difference(shot0, shot2, cx, cy, 2)
        log('at the dab: difference %.1f' % at_dab)
        assert at_dab > 8, 'the dab is not drawn (difference %.1f)' % at_dab
        assert 300 < dab < 600, 'a dab of radius 12 painted %d px' % dab
        xdo('key', 'ctrl+z')
        s = pr.wait_state(editor, lambda s: region1(s) < region1(before) + dab + line,
                          'the undo')
        time.sleep(1.0)
        s = read_state(editor.state_path)
        log('Ctrl+Z: region 1 at %d px (before the keys %d)' % (region1(s), region1(before)))
        assert region1(s) > region1(before) + dab - 40, 'one Ctrl+Z undid the dab too'
    finally:
        editor.close()


def click_enlarge(editor, view, test, what):
    xdo('mousemove', *centre(editor, 'button.enlarge.' + view))
    time.sleep(0.3)
    xdo('click', 1)
    s = pr.wait_state(editor, test, what)
    time.sleep(1.0)
    return pr.wait_state(editor, test, what)


def enlarge(exe, out):
    """The result view's enlarge button enlarges it, and a second click on it restores
    the four views as they were (the old code compared the name it had just freed, so the
    second click kept the view enlarged)."""
    editor = ed.Editor(exe, out, ['--demo'], env=ENV)
    try:
        four = {v: numbers(editor.state['view.' + v]) for v in ('sn', 'se', 'tn', 'te')}
        slider = numbers(editor.state['scale.timeline'])[2]
        time.sleep(0.5)
        shot0 = ed.screenshot(os.path.join(out, 'e1-four.png'))
        s = click_enlarge(editor, 'te', lambda s: numbers(s['view.te'])[2] > 1.5 * four['te'][2],
                          'the result view enlarged')
        log('enlarged: te %r, sn %r' % (s['view.te'], s['view.sn']))
        ed.screenshot(os.path.join(out, 'e2-enlarged.png'))
        # Every view inside the four views' bounds: a grid wider than its pane overflowed
        # it to both sides and cut the leftmost titles off.
        left = min(four[v][0] for v in four)
        right = max(four[v][0] + four[v][2] for v in four)
        for v in ('sn', 'se', 'tn', 'te'):
            x, _, w, _ = numbers(s['view.' + v])
            assert x >= left - 0.5 and x + w <= right + 0.5, (v, s['view.' + v], left, right)
        # The frame slider under the whole strip, not in its source expression's third
        # (where the row's label and buttons left it a stub of about 20 px).
        x, _, w, _ = numbers(s['scale.timeline'])
        log('frame slider: %.0f px in the four views, %.0f px enlarged' % (slider, w))
        assert w >= slider, ('the frame slider is short', s['scale.timeline'], slider)
        assert x < numbers(s['view.se'])[0], ('the frame slider is not under the strip', x)
        s = click_enlarge(editor, 'te', lambda s: numbers(s['view.te']) == four['te'],
                          'the four views restored by a second click')
        log('restored: te %r, sn %r' % (s['view.te'], s['view.sn']))
        shot2 = ed.screenshot(os.path.join(out, 'e3-restored.png'))
        for v in ('sn', 'se', 'tn'):
            assert numbers(s['view.' + v]) == four[v], (v, s['view.' + v], four[v])
        assert numbers(s['scale.timeline'])[2] == slider, s['scale.timeline']
        x, y, w, h = four['sn']
        diff = ed.patch_difference(shot0, shot2, editor.origin[0] + x + w / 2,
                                   editor.origin[1] + y + h / 2, 40)
        log('the source neutral view before and after: difference %.1f' % diff)
        assert diff < 2, 'the source neutral view is not shown as before'
    finally:
        editor.close()


def zh_geometry(exe, out):
    """LANGUAGE=zh_CN: the Geometry drop-down reads 帐篷 and 运动 for Tent and Motion (they
    were English in a Chinese window), and picking 运动 with the keys sets the Motion
    geometry."""
    localedir = sys.argv[4]
    env = dict(ENV, LANGUAGE='zh_CN', LANG='C.UTF-8', LC_ALL='C.UTF-8', CREASE_LOCALEDIR=localedir)
    editor = ed.Editor(exe, out, ['--demo'], env=env)
    try:
        s = editor.state
        log('geometry %r, items %r' % (s['geometry'], s['geometry.items']))
        assert s['geometry.items'] == 'DaWF,帐篷,运动', s['geometry.items']
        assert s['geometry'] == 'dawf', s['geometry']
        before = ed.screenshot(os.path.join(out, 'g1-dawf.png'))
        xdo('mousemove', *centre(editor, 'button.geometry'))
        time.sleep(0.3)
        xdo('click', 1)
        time.sleep(1.5)
        ed.screenshot(os.path.join(out, 'g2-list.png'))
        for key in ('Down', 'Down', 'Return'):
            xdo('key', key)
            time.sleep(0.4)
        s = pr.wait_state(editor, lambda s: s.get('geometry') == 'motion' and s.get('busy') == '0',
                          'the Motion geometry picked')
        time.sleep(1.0)
        after = ed.screenshot(os.path.join(out, 'g3-motion.png'))
        x, y = centre(editor, 'button.geometry')
        diff = ed.patch_difference(before, after, x - 10, y, 8)
        log('the drop-down after picking 运动: difference %.1f' % diff)
        assert diff > 5, 'the drop-down still shows the same label'
    finally:
        editor.close()


def wheel(editor, key, clicks):
    xdo('mousemove', *centre(editor, key))
    time.sleep(0.3)
    for _ in range(clicks):
        xdo('click', 5)
        time.sleep(0.15)
    time.sleep(0.5)
    return fresh_state(editor)


def panel_wheel(exe, out):
    """The wheel over the side panel scrolls it, even when the intensity slider and the
    d0 field pass under the pointer: neither value changes (three wheel clicks set the
    intensity to 0.25 on the way down to the regions). A field clicked first, which has
    the focus, still takes the wheel."""
    editor = ed.Editor(exe, out, ['--demo'], env=ENV)
    try:
        s = editor.state
        before = {k: s[k] for k in ('param.intensity', 'param.d0')}
        y0 = numbers(s['scale.intensity'])[1]
        ed.screenshot(os.path.join(out, 'w1-before.png'))
        s = wheel(editor, 'scale.intensity', 3)
        ed.screenshot(os.path.join(out, 'w2-scrolled.png'))
        log('the intensity slider from y %.0f to %.0f; %r' % (y0, numbers(s['scale.intensity'])[1],
                                                              {k: s[k] for k in before}))
        assert {k: s[k] for k in before} == before, ('the wheel changed a parameter', before)
        assert numbers(s['scale.intensity'])[1] < y0 - 20, 'the side panel did not scroll'
        xdo('mousemove', *centre(editor, 'spin.d0'))
        time.sleep(0.3)
        xdo('click', 1)
        time.sleep(0.5)
        s = wheel(editor, 'spin.d0', 1)
        s = pr.wait_state(editor, lambda s: s['param.d0'] != before['param.d0'],
                          'the focused d0 field taking the wheel')
        log('d0 focused: the wheel set it to %s' % s['param.d0'])
    finally:
        editor.close()


def region_name(exe, out):
    """Region 1 renamed in its row: the region table under the CorD figures names it so at
    once (it said "Region 1" until the next result, and a rename starts no run)."""
    editor = ed.Editor(exe, out, ['--demo'], env=ENV)
    try:
        s = scroll_to_lambda(editor)
        assert '|1 Region 1 ' in s['region_table'], s['region_table']
        x, y, w, h = numbers(s['button.lambda_set1'])
        xdo('mousemove', round(editor.origin[0] + x - 60), round(editor.origin[1] + y + h / 2))
        time.sleep(0.3)
        xdo('click', '--repeat', '3', 1)
        time.sleep(0.3)
        xdo('key', 'ctrl+a')
        xdo('type', 'Left fold')
        xdo('key', 'Return')
        s = pr.wait_state(editor, lambda s: '|1 Left fold ' in s['region_table'],
                          'the region table naming region 1 "Left fold"', timeout=10)
        ed.screenshot(os.path.join(out, 'n1-renamed.png'))
        log('region table: %r' % s['region_table'])
    finally:
        editor.close()


def d0_undo(exe, out):
    """d0 typed and set with Enter, then Ctrl+Z: the document's undo brings d0 back to 5
    and the keys are the views' (left in the field, Ctrl+Z undid its text instead, and the
    field emptied set d0 to 0 once the pointer moved onto a view)."""
    editor = ed.Editor(exe, out, ['--demo'], env=ENV)
    try:
        focus_in(editor, 'se')
        assert editor.state['param.d0'] == '5.000', editor.state['param.d0']
        x, y, w, h = numbers(editor.state['spin.d0'])   # its text, left of − and +
        xdo('mousemove', round(editor.origin[0] + x + 20), round(editor.origin[1] + y + h / 2))
        time.sleep(0.3)
        xdo('click', '--repeat', '3', 1)
        time.sleep(0.3)
        xdo('type', '9')
        xdo('key', 'Return')
        s = pr.wait_state(editor, lambda s: s['param.d0'] == '9.000' and s['busy'] == '0', 'd0 9')
        time.sleep(0.5)
        xdo('key', 'ctrl+z')
        time.sleep(1.0)
        focus_in(editor, 'se')
        s = pr.wait_state(editor, lambda s: s['param.d0'] == '5.000' and s['busy'] == '0',
                          'Ctrl+Z bringing d0 back to 5', timeout=10)
        ed.screenshot(os.path.join(out, 'd1-undone.png'))
        log('d0 9 then Ctrl+Z: d0 %s, keys in %s' % (s['param.d0'], s['focus_type']))
        time.sleep(1.0)
        s = fresh_state(editor)
        assert s['param.d0'] == '5.000', s['param.d0']
    finally:
        editor.close()


def d0_emptied(exe, out):
    """The d0 field emptied and left for a view: d0 stays 5 and the field shows it again
    (an empty field set d0 to 0, the attenuation off)."""
    editor = ed.Editor(exe, out, ['--demo'], env=ENV)
    try:
        x, y, w, h = numbers(editor.state['spin.d0'])   # its text, left of − and +
        xdo('mousemove', round(editor.origin[0] + x + 20), round(editor.origin[1] + y + h / 2))
        time.sleep(0.3)
        xdo('click', '--repeat', '3', 1)
        time.sleep(0.3)
        xdo('key', 'BackSpace')
        time.sleep(0.3)
        focus_in(editor, 'se')
        time.sleep(1.5)
        s = fresh_state(editor)
        ed.screenshot(os.path.join(out, 'd2-emptied.png'))
        log('d0 emptied and left: d0 %s, busy %s' % (s['param.d0'], s['busy']))
        assert s['param.d0'] == '5.000', 'the emptied field set d0 to %s' % s['param.d0']
    finally:
        editor.close()


def warning_name(exe, out):
    """119 -> 030 with λ 2.5 set by hand for region 1: the range warning names the region,
    and once it is renamed "Left fold" it says so at once (it said "Region 1" whatever
    the name)."""
    faces = os.environ.get('CREASE_FACES_DIR', '')
    photos = [os.path.join(faces, 'neutral', '119.jpg'), os.path.join(faces, 'smiling', '119.jpg'),
              os.path.join(faces, 'neutral', '030.jpg')]
    editor = ed.Editor(exe, out, photos, env=ENV)
    try:
        scroll_to_lambda(editor)
        ed.click_check(editor, 'lambda_set1')
        pr.wait_state(editor, lambda s: s.get('lambda1') != 'nan', 'λ 1 set')
        type_lambda(editor, '2.5')
        xdo('key', 'Return')
        s = pr.wait_state(editor, lambda s: 'Region 1 leaves' in s['range_warning'],
                          'the range warning of region 1')
        s = fresh_state(editor)
        x, y, w, h = numbers(s['button.lambda_set1'])
        xdo('mousemove', round(editor.origin[0] + x - 60), round(editor.origin[1] + y + h / 2))
        time.sleep(0.3)
        xdo('click', '--repeat', '3', 1)
        time.sleep(0.3)
        xdo('key', 'ctrl+a')
        xdo('type', 'Left fold')
        xdo('key', 'Return')
        s = pr.wait_state(editor, lambda s: 'Left fold leaves' in s['range_warning'],
                          'the range warning naming "Left fold"', timeout=10)
        ed.screenshot(os.path.join(out, 'n2-warning.png'))
        log('range warning: %r' % s['range_warning'])
    finally:
        editor.close()


CASES = {'next-view': next_view, 'lambda-focus': lambda_focus, 'shortcuts': shortcuts,
         'brush-keys': brush_keys, 'enlarge': enlarge, 'panel-wheel': panel_wheel,
         'region-name': region_name, 'd0-undo': d0_undo,
         'd0-emptied': d0_emptied, 'warning-name': warning_name,
         'zh-geometry': zh_geometry}


def main():
    run_case(CASES)


if __name__ == '__main__':
    main()
