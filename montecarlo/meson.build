# montecarlo/: the layers above the numerical core (ins/) and the trajectory
# (trajectories/), one static library per folder. Each library sees the
# headers of its own folder and of the layers below it only, so an include
# that points upward does not compile:
#
#   cli/       the command line: main, option helpers, one cmd_*.c per command
#   api/       the loader (mc_load.h) and the public C API (strapsim.h) of
#              libstrapsim, over everything below cli/
#   report/    tables, CSVs, figures (gnuplot), GeoJSON/track export: what the
#              analyses and the engine computed, printed and written
#   analysis/  closed forms, budget, predict, tradeoff, check, allan: analyses
#              built on the engine (they compute; report/ prints)
#   engine/    the Monte-Carlo driver: run, statistics, MPI, checkpoint,
#              limits, sample paths
#   scene/     the input files: scene (YAML) and IMU-log readers
mc_args = ['-DSTRAPSIM_VERSION="' + meson.project_version() + '"',
           '-DSTRAPSIM_SCENARIOS_DIR="' + meson.project_source_root() / 'scenarios' + '"',
           # where the shipped scenes are (mc_load.h): installed, and in the source tree for the
           # executable of the build tree
           '-DSTRAPSIM_DATA_DIR="' + strapsim_data_dir + '"',
           '-DSTRAPSIM_SOURCE_ROOT="' + meson.project_source_root() + '"',
           '-DSTRAPSIM_BUILD_EXE_DIR="' + meson.current_build_dir() + '"']
mc_ext_deps = [yaml_dep, gsl_dep, threads_dep]
if mpi_dep.found()
  mc_args += ['-DSTRAPSIM_MPI']
  mc_ext_deps += [mpi_dep]
endif

scene_inc = include_directories('scene')
scene_lib = static_library('mc_scene', 'scene/mc_scene.c', 'scene/mc_yaml_set.c', 'scene/mc_log.c', 'scene/mc_initial.c',
  'scene/mc_scene_keys.c', 'scene/mc_scene_imu.c', 'scene/mc_scene_initial.c', 'scene/mc_scene_vibration.c', 'scene/mc_scene_odo.c', 'scene/mc_scene_lane.c', 'scene/mc_scene_gnss.c',
  c_args : mc_args, dependencies : [traj_dep] + mc_ext_deps)
scene_dep = declare_dependency(link_with : scene_lib, include_directories : scene_inc,
  dependencies : [traj_dep] + mc_ext_deps)

engine_inc = include_directories('engine')
engine_lib = static_library('mc_engine',
  'engine/mc_stats.c',
  'engine/mc_driver.c',
  'engine/mc_imu_gen.c',
  'engine/mc_step.c',
  'engine/mc_modes.c',
  'engine/modes/free_inertial.c',
  'engine/modes/dead_reckoning.c',
  'engine/modes/ekf.c',
  'engine/modes/ekf_gnss.c',
  'engine/mc_ekf_cv.c',
  'engine/mc_mpi.c',
  'engine/mc_samples.c',
  'engine/mc_checkpoint.c',
  'engine/mc_limits.c',
  'engine/mc_odo_truth.c',
  c_args : mc_args, include_directories : engine_inc, dependencies : [scene_dep])
engine_dep = declare_dependency(link_with : engine_lib, include_directories : engine_inc,
  dependencies : [scene_dep])

analysis_inc = include_directories('analysis')
analysis_lib = static_library('mc_analysis',
  'analysis/mc_closed_form.c',
  'analysis/mc_predict.c',
  'analysis/mc_predict_async.c',
  'analysis/mc_departure.c',
  'analysis/mc_predict_odo.c',
  'analysis/mc_predict_ekf.c',
  'analysis/mc_budget.c',
  'analysis/mc_budget_ckpt.c',
  'analysis/mc_tradeoff.c',
  'analysis/mc_check.c',
  'analysis/mc_allan.c',
  'analysis/mc_compare.c',
  'analysis/mc_gnss_sweep.c',
  'analysis/mc_handover.c',
  c_args : mc_args, dependencies : [engine_dep])
analysis_dep = declare_dependency(link_with : analysis_lib, include_directories : analysis_inc,
  dependencies : [engine_dep])

report_inc = include_directories('report')
report_lib = static_library('mc_report',
  'report/mc_report.c',
  'report/mc_departure_report.c',
  'report/mc_outnames.c',
  'report/mc_fmt.c',
  'report/mc_budget_report.c',
  'report/mc_predict_report.c',
  'report/mc_compare_report.c',
  'report/mc_handover_report.c',
  'report/mc_allan_report.c',
  'report/mc_tradeoff_report.c',
  'report/mc_check_report.c',
  'report/mc_json.c',
  'report/mc_export.c',
  'report/mc_plot.c',
  'report/mc_plot_figs.c',
  'report/mc_runinfo.c',
  'report/mc_html.c',
  'report/mc_gnss_report.c',
  c_args : mc_args, dependencies : [analysis_dep])
report_dep = declare_dependency(link_with : report_lib, include_directories : report_inc,
  dependencies : [analysis_dep])

api_inc = include_directories('api')
api_lib = static_library('mc_api', 'api/mc_load.c', 'api/mc_modes_run.c', 'api/mc_outdir.c', 'api/mc_run_gnss.c',
  'api/strapsim.c',
  c_args : mc_args, dependencies : [report_dep])
api_dep = declare_dependency(link_with : api_lib, include_directories : api_inc,
  dependencies : [report_dep])

cli_inc = include_directories('cli')
cli_lib = static_library('mc_cli',
  'cli/mc_cli.c',
  'cli/mc_inputs.c',
  'cli/mc_stop.c',
  'cli/mc_stdout.c',
  'cli/cmd_run.c',
  'cli/mc_stats_opts.c',
  'cli/mc_pct_file.c',
  'cli/cmd_check.c',
  'cli/cmd_generate.c',
  'cli/cmd_import.c',
  'cli/cmd_budget.c',
  'cli/cmd_predict.c',
  'cli/cmd_modes.c',
  'cli/cmd_compare.c',
  'cli/cmd_handover.c',
  'cli/cmd_tradeoff.c',
  'cli/cmd_imu.c',
  'cli/cmd_allan.c',
  'cli/cmd_plot.c',
  'cli/cmd_report.c',
  c_args : mc_args, dependencies : [api_dep])
# Everything above trajectories/: what the tests and the fuzz targets link.
mc_dep = declare_dependency(link_with : cli_lib, include_directories : cli_inc,
  dependencies : [api_dep])

strapsim = executable('strapsim', 'cli/main.c', dependencies : [mc_dep], install : true,
  c_args : mc_args)

# libstrapsim (shared and static): the public API of api/strapsim.h over every
# library below cli/; the shared one exports strapsim_* alone (libstrapsim.map).
# The static sub-libraries are position-independent (meson's b_staticpic, on
# by default), so their objects go into the shared library whole.
libstrapsim_map = meson.current_source_dir() / 'api' / 'libstrapsim.map'
libstrapsim = both_libraries('strapsim',
  link_whole : [api_lib, report_lib, analysis_lib, engine_lib, scene_lib, traj_lib, ins_lib],
  dependencies : [m_dep, fftw_dep, gsl_dep, geographiclib_dep] + mc_ext_deps,
  link_args : cc.get_supported_link_arguments('-Wl,--version-script=' + libstrapsim_map),
  link_depends : libstrapsim_map,
  version : meson.project_version(), soversion : '0',
  install : true)
libstrapsim_dep = declare_dependency(link_with : libstrapsim.get_shared_lib(),
  include_directories : api_inc)
install_headers('api/strapsim.h')
# strapsim.pc: ${prefix}-relative directories where the options are relative.
pc_dir = {}
foreach d : ['includedir', 'libdir']
  pc_dir += {d : get_option(d).startswith('/') ? get_option(d) : '${prefix}' / get_option(d)}
endforeach
configure_file(input : 'api/strapsim.pc.in', output : 'strapsim.pc',
  configuration : {'prefix' : get_option('prefix'), 'includedir' : pc_dir['includedir'],
    'libdir' : pc_dir['libdir'], 'version' : meson.project_version()},
  install_dir : get_option('libdir') / 'pkgconfig')
