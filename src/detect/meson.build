# Automatic landmarks (dlib), built only when have_detect; the C++ stays in here.
if have_detect
  libcrease_detect = static_library('crease-detect',
    'crease-detect.cpp', 'crease-forehead.c',
    dependencies: [crease_core, dlib],
    include_directories: config_inc,
    c_args: ['-DG_LOG_DOMAIN="Crease"'],
    cpp_args: ['-DG_LOG_DOMAIN="Crease"'],
    override_options: ['cpp_std=c++14'])

  crease_detect = declare_dependency(
    link_with: libcrease_detect,
    dependencies: [crease_core, dlib],
    include_directories: include_directories('.'))
endif
