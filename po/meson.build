# Translations (gettext domain 'crease'): the .mo files are built and installed from here.
#
# After marking new strings with _() in src/app/*.c or translatable="yes" in ui/*.ui, add
# the file to POTFILES.in, then regenerate the template and merge it into every language:
#
#   meson compile -C build crease-pot          # po/crease.pot from the files in POTFILES.in
#   meson compile -C build crease-update-po    # msgmerge crease.pot into each po/<lang>.po
#
# and translate the new (empty or "fuzzy") entries. New languages go into LINGUAS.
i18n = import('i18n')

i18n.gettext('crease', preset: 'glib')
