# SPDX-License-Identifier: GPL-3.0-or-later
# What the GUI test scripts share: the helpers of test-editor.py and test-project.py,
# loaded here once (a file name with hyphens cannot be imported), the state as on screen,
# the side panel scrolled to its λ rows, and the mains of a script that runs one named
# case and of one that runs once on the demo.

import importlib.util
import os
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))


def load(name, file):
    spec = importlib.util.spec_from_file_location(name, os.path.join(HERE, file))
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


ed = load('editor_test', 'test-editor.py')
pr = load('project_test', 'test-project.py')
ENV = {'GSETTINGS_BACKEND': 'memory'}


def fresh_state(editor):
    """The state as on screen now: a key (Shift alone, which nothing binds) has the
    window write it after its next frame."""
    ed.xdo('key', 'shift')
    time.sleep(0.8)
    editor.state = ed.read_state(editor.state_path)
    return editor.state


def scroll_to_lambda(editor):
    """The side panel scrolls: its λ rows brought into the window (the wheel over the
    mouth switch), and the state as on screen then."""
    x, y, w, h = ed.numbers(editor.state['button.mouth_check'])
    ed.xdo('mousemove', round(editor.origin[0] + x + w / 2), round(editor.origin[1] + y))
    for _ in range(10):
        ed.xdo('click', 5)
        time.sleep(0.1)
    return fresh_state(editor)


def run_case(cases):
    """The main of a script of cases: `SCRIPT CASE CREASE-TEST-EDITOR OUTPUT-DIR` runs
    cases[CASE](exe, out) in a private session, in a short folder copied to OUTPUT-DIR."""
    case, exe, logs = sys.argv[1], sys.argv[2], sys.argv[3]
    ed.prepare()
    ed.in_short_folder(logs, lambda out: cases[case](exe, out))
    print('ok')


def run_on_demo(run):
    """The main of a script of one run: `SCRIPT CREASE-TEST-EDITOR OUTPUT-DIR` runs
    run(editor, out) in a private session on `crease --demo`."""
    exe, out = sys.argv[1], sys.argv[2]
    os.makedirs(out, exist_ok=True)
    ed.prepare()
    editor = ed.Editor(exe, out, ['--demo'], env=ENV)
    try:
        run(editor, out)
    finally:
        editor.close()
    print('ok')
