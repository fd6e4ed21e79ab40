# Translations (gettext domain 'crease'): the .mo files are built and installed from here.
#
# After marking new strings with _() in src/app/*.c or src/core/*/*.c (the core's messages,
# through glib/gi18n-lib.h, the same domain) or translatable="yes" in ui/*.ui, add
# the file to POTFILES.in, then regenerate the template and merge it into every language:
#
#   meson compile -C build crease-pot          # po/crease.pot from the files in POTFILES.in
#   meson compile -C build crease-update-po    # msgmerge crease.pot into each po/<lang>.po
#
# and translate the new (empty or "fuzzy") entries. New languages go into LINGUAS.
i18n = import('i18n')

po_targets = i18n.gettext('crease', preset: 'glib')

# Every translation complete (no fuzzy or untranslated entry, formats checked), and every
# source file with translatable strings listed in POTFILES.in.
sh = find_program('sh')
msgfmt = find_program('msgfmt', required: false)
foreach lang : ['zh_CN']
  if msgfmt.found()
    test('po-complete-' + lang, sh, suite: 'data',
      args: ['-c', 'out=$("$1" --check -c --statistics -o /dev/null "$2" 2>&1) || { echo "$out"; exit 1; }; echo "$out"; case "$out" in *fuzzy*|*untranslated*) exit 1;; esac',
             'sh', msgfmt.full_path(), meson.current_source_dir() / lang + '.po'])
  endif
endforeach
test('potfiles-complete', sh, suite: 'data', workdir: meson.project_source_root(),
  args: ['-c', 'status=0; for f in $(grep -l -E "(^|[^a-z_])N?_ ?\\(\\"" src/app/*.c src/app/*.h src/core/*/*.c) $(grep -l "translatable=\\"yes\\"" ui/*.ui); do grep -qx "$f" po/POTFILES.in || { echo "$f is not in po/POTFILES.in"; status=1; }; done; exit $status'])
# ... and translated up to the sources: a fresh template of the editor's and the core's
# files (written in the build tree, never into po/) has no message zh_CN.po lacks.
xgettext = find_program('xgettext', required: false)
msgcmp = find_program('msgcmp', required: false)
if xgettext.found() and msgcmp.found()
  foreach lang : ['zh_CN']
    test('po-up-to-date-' + lang, sh, suite: 'data', workdir: meson.project_source_root(),
      args: ['-c', 'grep -E "^(src/app|src/core|ui)/" po/POTFILES.in > "$3/editor-files.txt" && "$1" --from-code=UTF-8 --keyword=_ --keyword=N_ --keyword=C_:1c,2 --keyword=NC_:1c,2 --keyword=g_dngettext:2,3 --add-comments=Translators -f "$3/editor-files.txt" -o "$3/editor.pot" && "$2" "po/$4.po" "$3/editor.pot"',
             'sh', xgettext.full_path(), msgcmp.full_path(), meson.current_build_dir(), lang])
  endforeach
  # A format macro (G_GINT64_FORMAT, PRIu64) inside a translatable string cuts it where the
  # macro starts: xgettext sees "... it is %" and the translation can never match.
  test('po-no-cut-format', sh, suite: 'data', workdir: meson.project_source_root(),
    args: ['-c', 'grep -E "^(src/app|src/core|ui)/" po/POTFILES.in > "$2/cut-files.txt" && "$1" --from-code=UTF-8 --keyword=_ --keyword=N_ --keyword=C_:1c,2 --keyword=NC_:1c,2 --keyword=g_dngettext:2,3 -f "$2/cut-files.txt" -o "$2/cut.pot" && if grep -n -B3 -E "(^msgid |^)\"(.*[^%])?%\"$" "$2/cut.pot"; then echo "a translatable string ends in a cut format directive (a macro inside it?)"; exit 1; fi',
           'sh', xgettext.full_path(), meson.current_build_dir()])
endif
