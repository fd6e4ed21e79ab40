# The application icon, in the hicolor theme layout (colour and symbolic); installed with
# the editor. application_id comes from data/meson.build.
icondir = get_option('datadir') / 'icons' / 'hicolor'

if have_gui
  install_data('scalable/apps/@0@.svg'.format(application_id),
    install_dir: icondir / 'scalable' / 'apps')
  install_data('symbolic/apps/@0@-symbolic.svg'.format(application_id),
    install_dir: icondir / 'symbolic' / 'apps')
endif
