# montecarlo/: the layers above the numerical core (ins/) and the trajectory
# (trajectories/), one static library per folder. Each library sees the
# headers of its own folder and of the layers below it only, so an include
# that points upward does not compile:
#
#   cli/       the command line: main, option helpers, one cmd_*.c per command
#   analysis/  budget, predict, tradeoff, check: analyses built on the engine
#   report/    tables, CSVs, figures (gnuplot), GeoJSON/track export
#   engine/    the Monte-Carlo driver: run, statistics, MPI, checkpoint,
#              limits, sample paths
#   scene/     the input files: scene (YAML) and IMU-log readers
mc_args = ['-DSTRAPSIM_VERSION="' + meson.project_version() + '"',
           '-DSTRAPSIM_SCENARIOS_DIR="' + meson.project_source_root() / 'scenarios' + '"']
mc_ext_deps = [yaml_dep, gsl_dep, threads_dep]
if mpi_dep.found()
  mc_args += ['-DSTRAPSIM_MPI']
  mc_ext_deps += [mpi_dep]
endif

scene_inc = include_directories('scene')
scene_lib = static_library('mc_scene', 'scene/mc_scene.c', 'scene/mc_yaml_set.c', 'scene/mc_log.c', 'scene/mc_initial.c',
  c_args : mc_args, dependencies : [traj_dep] + mc_ext_deps)
scene_dep = declare_dependency(link_with : scene_lib, include_directories : scene_inc,
  dependencies : [traj_dep] + mc_ext_deps)

engine_inc = include_directories('engine')
engine_lib = static_library('mc_engine',
  'engine/mc_stats.c',
  'engine/mc_run.c',
  'engine/mc_mpi.c',
  'engine/mc_samples.c',
  'engine/mc_checkpoint.c',
  'engine/mc_limits.c',
  c_args : mc_args, dependencies : [scene_dep])
engine_dep = declare_dependency(link_with : engine_lib, include_directories : engine_inc,
  dependencies : [scene_dep])

report_inc = include_directories('report')
report_lib = static_library('mc_report',
  'report/mc_report.c',
  'report/mc_json.c',
  'report/mc_export.c',
  'report/mc_plot.c',
  'report/mc_plot_figs.c',
  c_args : mc_args, dependencies : [engine_dep])
report_dep = declare_dependency(link_with : report_lib, include_directories : report_inc,
  dependencies : [engine_dep])

analysis_inc = include_directories('analysis')
analysis_lib = static_library('mc_analysis',
  'analysis/mc_predict.c',
  'analysis/mc_budget.c',
  'analysis/mc_tradeoff.c',
  'analysis/mc_check.c',
  c_args : mc_args, dependencies : [report_dep])
analysis_dep = declare_dependency(link_with : analysis_lib, include_directories : analysis_inc,
  dependencies : [report_dep])

cli_inc = include_directories('cli')
cli_lib = static_library('mc_cli',
  'cli/mc_cli.c',
  'cli/mc_inputs.c',
  'cli/cmd_run.c',
  'cli/cmd_check.c',
  'cli/cmd_generate.c',
  'cli/cmd_import.c',
  'cli/cmd_budget.c',
  'cli/cmd_predict.c',
  'cli/cmd_compare.c',
  'cli/cmd_tradeoff.c',
  'cli/cmd_imu.c',
  'cli/cmd_allan.c',
  'cli/cmd_plot.c',
  c_args : mc_args, dependencies : [analysis_dep])
# Everything above trajectories/: what the tests and the fuzz targets link.
mc_dep = declare_dependency(link_with : cli_lib, include_directories : cli_inc,
  dependencies : [analysis_dep])

strapsim = executable('strapsim', 'cli/main.c', dependencies : [mc_dep], install : true,
  c_args : mc_args)
