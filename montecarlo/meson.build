# montecarlo/: scene reader, iteration driver, statistics, reports, the CLI.
mc_inc = include_directories('.')
mc_args = ['-DSTRAPSIM_VERSION="' + meson.project_version() + '"',
           '-DSTRAPSIM_SCENARIOS_DIR="' + meson.project_source_root() / 'scenarios' + '"']
mc_deps = [traj_dep, yaml_dep, gsl_dep, threads_dep]
if mpi_dep.found()
  mc_args += ['-DSTRAPSIM_MPI']
  mc_deps += [mpi_dep]
endif
mc_lib = static_library('mc',
  'mc_scene.c',
  'mc_stats.c',
  'mc_run.c',
  'mc_mpi.c',
  'mc_report.c',
  'mc_outfile.c',
  'mc_samples.c',
  'mc_checkpoint.c',
  'mc_limits.c',
  'mc_cli.c',
  'cmd_run.c',
  'mc_check.c',
  'cmd_check.c',
  'cmd_generate.c',
  'cmd_import.c',
  'mc_geo.c',
  'mc_budget.c',
  'cmd_budget.c',
  'cmd_predict.c',
  'cmd_tradeoff.c',
  'mc_log.c',
  'cmd_imu.c',
  'cmd_allan.c',
  'mc_plot.c',
  'mc_plot_figs.c',
  'cmd_plot.c',
  c_args : mc_args,
  dependencies : mc_deps)
mc_dep = declare_dependency(link_with : mc_lib, include_directories : mc_inc,
  dependencies : mc_deps)

strapsim = executable('strapsim', 'main.c', dependencies : [mc_dep], install : true,
  c_args : mc_args)
