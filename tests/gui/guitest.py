# SPDX-License-Identifier: GPL-3.0-or-later
# What the GUI test scripts share: the helpers of test-editor.py and test-project.py,
# loaded here once (a file name with hyphens cannot be imported), and the mains of a
# script that runs one named case and of one that runs once on the demo.

import importlib.util
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))


def load(name, file):
    spec = importlib.util.spec_from_file_location(name, os.path.join(HERE, file))
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


ed = load('editor_test', 'test-editor.py')
pr = load('project_test', 'test-project.py')
ENV = {'GSETTINGS_BACKEND': 'memory'}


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
