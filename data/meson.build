# Desktop entry, AppStream metainfo and GSettings schema: translated, installed, validated.

# Must match APPLICATION_ID in the root meson.build (config.h).
application_id = 'org.crease.Crease'

i18n = import('i18n')
gnome = import('gnome')

# They describe the editor, so they are installed only when it is built.
desktop_file = i18n.merge_file(
  input: application_id + '.desktop.in',
  output: application_id + '.desktop',
  type: 'desktop',
  po_dir: meson.project_source_root() / 'po',
  install: have_gui,
  install_dir: get_option('datadir') / 'applications')

metainfo_file = i18n.merge_file(
  input: application_id + '.metainfo.xml.in',
  output: application_id + '.metainfo.xml',
  type: 'xml',
  po_dir: meson.project_source_root() / 'po',
  install: have_gui,
  install_dir: get_option('datadir') / 'metainfo')

if have_gui
  install_data(application_id + '.gschema.xml',
    install_dir: get_option('datadir') / 'glib-2.0' / 'schemas')
  gnome.post_install(
    glib_compile_schemas: true,
    gtk_update_icon_cache: true,
    update_desktop_database: true)
endif

# Compiled into the build tree too, so the editor and its tests can run uninstalled with
# GSETTINGS_SCHEMA_DIR=<build>/data.
compiled_schemas = gnome.compile_schemas(build_by_default: true)

# Validators are optional: where one is missing its test still runs and reports SKIP (77).
icon_files = [
  meson.project_source_root() / 'icons' / 'scalable' / 'apps' / application_id + '.svg',
  meson.project_source_root() / 'icons' / 'symbolic' / 'apps' / application_id + '-symbolic.svg',
]
validators = [
  ['validate-desktop', 'desktop-file-validate', 'desktop-file-utils', [desktop_file]],
  ['validate-metainfo', 'appstreamcli', 'appstream',
   ['validate', '--no-net', '--explain', metainfo_file]],
  ['validate-schema', 'glib-compile-schemas', 'libglib2.0-bin',
   ['--strict', '--dry-run', meson.current_source_dir()]],
  ['validate-icon', 'rsvg-convert', 'librsvg2-bin',
   ['-o', meson.current_build_dir() / 'icon-check.png', icon_files[0]]],
  ['validate-symbolic-icon', 'rsvg-convert', 'librsvg2-bin',
   ['-o', meson.current_build_dir() / 'symbolic-icon-check.png', icon_files[1]]],
]
sh = find_program('sh')
foreach v : validators
  prog = find_program(v[1], required: false)
  if prog.found()
    test(v[0], prog, args: v[3], suite: 'data')
  else
    test(v[0], sh, suite: 'data',
      args: ['-c', 'echo "@0@ not found (Debian package @1@)"; exit 77'.format(v[1], v[2])])
  endif
endforeach

# GTK recolours a symbolic icon by overriding fills, so a stroke would keep its colour.
test('symbolic-icon-fills-only', sh, suite: 'data',
  args: ['-c', '! grep -n "stroke" "$1"', 'sh', icon_files[1]])
