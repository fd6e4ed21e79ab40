if have_gui
  gnome = import('gnome')
  crease_resources = gnome.compile_resources('crease-resources', 'crease.gresource.xml',
    c_name: 'crease')
endif
