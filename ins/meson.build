# ins/: the numerical core. Depends on nothing of ours.
ins_inc = include_directories('.')
ins_lib = static_library('ins',
  'ins_status.c',
  'ins_rng.c',
  'ins_noise.c',
  'ins_strapdown.c',
  'ins_closed_form.c',
  dependencies : [m_dep, fftw_dep])
ins_dep = declare_dependency(link_with : ins_lib, include_directories : ins_inc,
  dependencies : [m_dep, fftw_dep])
