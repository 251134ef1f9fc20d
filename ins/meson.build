# ins/: the numerical core. Depends on nothing of ours.
ins_inc = include_directories('.')
ins_lib = static_library('ins',
  'ins_status.c',
  'ins_rng.c',
  'ins_noise.c',
  'ins_strapdown.c',
  'ins_strapdown_quat.c',
  'ins_closed_form.c',
  'ins_linear.c',
  'ins_allan.c',
  'ins_noise_terms.c',
  'ins_pink_filter.c',
  'ins_geo.cpp',
  dependencies : [m_dep, fftw_dep, gsl_dep, geographiclib_dep])
ins_dep = declare_dependency(link_with : ins_lib, include_directories : ins_inc,
  dependencies : [m_dep, fftw_dep, gsl_dep, geographiclib_dep])
