# One test program per module, plus end-to-end tests of the CLI.
# Each C test is a cmocka program; its expected values say where they come from.
test_env = environment()
test_env.set('STRAPSIM_SOURCE_ROOT', meson.project_source_root())

unit_tests = {
  'rng' : [ins_dep],
  'trig' : [ins_dep],
  'noise' : [ins_dep],
  'strapdown' : [ins_dep],
  'strapdown_batch' : [ins_dep],
  'quat' : [ins_dep],
  'closed_form' : [ins_dep],
  'mvn' : [ins_dep],
  'mat' : [ins_dep],
  'fft_conv' : [ins_dep],
  'allan' : [ins_dep],
  'noise_terms' : [mc_dep],
  'pink_filter' : [ins_dep],
  'imu_exact' : [mc_dep],
  'traj' : [traj_dep],
  'maneuver' : [traj_dep],
  'geo' : [mc_dep],
  'import' : [traj_dep],
  'scene' : [mc_dep],
  'stats' : [mc_dep],
  'mc' : [mc_dep],
  'checkpoint' : [mc_dep],
  'ckpt_gnss' : [mc_dep],
  'outfile' : [mc_dep],
  'write_errors' : [mc_dep],
  'stdout' : [mc_dep],
  'linear' : [ins_dep],
  'ekf' : [ins_dep],
  'budget' : [mc_dep],
  'scale_factor' : [mc_dep],
  'sf_instability' : [mc_dep],
  'gauss_markov' : [mc_dep],
  'noise_kinds' : [ins_dep],
  'rate_ramp' : [mc_dep],
  'predict_terms' : [mc_dep],
  'vibration' : [mc_dep],
  'datasheet' : [mc_dep],
  'initial' : [mc_dep],
  'handover_bias' : [mc_dep],
  'outage' : [mc_dep],
  'gnss' : [ins_dep],
  'gnss_mode' : [mc_dep],
  'gnss_sweep' : [mc_dep],
  'deterministic' : [mc_dep],
  'cv' : [mc_dep],
  'odo' : [mc_dep],
  'ekf_mode' : [mc_dep],
  'ekf_budget' : [mc_dep],
  'ekf_cov' : [mc_dep],
  'ekf_nees_exact' : [mc_dep],
  'ekf_library_exact' : [mc_dep],
  'ekf_gnss_cov' : [mc_dep],
  'odo_truth' : [mc_dep],
  'nees_verdict' : [mc_dep],
  'driver' : [mc_dep],
  'departure' : [mc_dep],
  'stop_worst' : [mc_dep],
  'predict_stop' : [mc_dep],
}
foreach name, deps : unit_tests
  exe = executable('test_' + name, 'test_' + name + '.c',
    dependencies : deps + [cmocka_dep],
    c_args : ['-DSOURCE_ROOT="' + meson.project_source_root() + '"'])
  # the GNSS drive's covariance analysis runs 130 s at 200 Hz per case: slow under ASan
  test(name, exe, env : test_env, timeout : name == 'ekf_gnss_cov' ? 1500 : 600)
endforeach

# The public C API given NULL pointers: refused, never dereferenced.
test('api_null', executable('test_api_null', 'test_api_null.c',
    dependencies : [libstrapsim_dep, cmocka_dep],
    c_args : ['-DSOURCE_ROOT="' + meson.project_source_root() + '"']), env : test_env)
test('api_set', executable('test_api_set', 'test_api_set.c',
    dependencies : [libstrapsim_dep, cmocka_dep],
    c_args : ['-DSOURCE_ROOT="' + meson.project_source_root() + '"']), env : test_env)
# strapsim_scene_open_mode and mode ekf_gnss: the scenes it fits, the cross-overs refused.
test('api_mode_gnss', executable('test_api_mode_gnss', 'test_api_mode_gnss.c',
    dependencies : [libstrapsim_dep, cmocka_dep],
    c_args : ['-DSOURCE_ROOT="' + meson.project_source_root() + '"']), env : test_env)
# The JSON calls of API version 3: their texts, their refusals (and under ASan their memory).
test('api_json', executable('test_api_json', 'test_api_json.c',
    dependencies : [libstrapsim_dep, cmocka_dep],
    c_args : ['-DSOURCE_ROOT="' + meson.project_source_root() + '"']), env : test_env)
# strapsim_modes_json (API version 6): the rows of an ekf_gnss scene and a plain one, the files.
test('api_modes', executable('test_api_modes', 'test_api_modes.c',
    dependencies : [libstrapsim_dep, cmocka_dep],
    c_args : ['-DSOURCE_ROOT="' + meson.project_source_root() + '"']), env : test_env)
# Each percentile's worst over the stop (API version 5) against the summary.csv it writes.
test('api_worst_stop', executable('test_api_worst_stop', 'test_api_worst_stop.c',
    dependencies : [libstrapsim_dep, cmocka_dep],
    c_args : ['-DSOURCE_ROOT="' + meson.project_source_root() + '"']), env : test_env)
# Exact departures on several threads at once: the sequential answers (FFTW's planner lock).
test('api_threads', executable('test_api_threads', 'test_api_threads.c',
    dependencies : [libstrapsim_dep, cmocka_dep, threads_dep],
    c_args : ['-DSOURCE_ROOT="' + meson.project_source_root() + '"']), env : test_env,
  timeout : 600)
sh = find_program('sh')
test('cli', sh, args : [files('test_cli.sh'), strapsim.full_path(), meson.project_source_root()],
  depends : strapsim, timeout : 600)
test('metamorphic', sh,
  args : [files('test_metamorphic.sh'), strapsim.full_path(), meson.project_source_root()],
  depends : strapsim, timeout : 300)
test('report_fixes', sh,
  args : [files('test_report_fixes.sh'), strapsim.full_path(), meson.project_source_root()],
  depends : strapsim, timeout : 300)
test('allan_cli', sh,
  args : [files('test_allan_cli.sh'), strapsim.full_path(), meson.project_source_root()],
  depends : strapsim, timeout : 300)
test('log_roundtrip', sh,
  args : [files('test_log_roundtrip.sh'), strapsim.full_path(), meson.project_source_root()],
  depends : strapsim, timeout : 300)
test('budget_shoulder', executable('test_budget_shoulder', 'test_budget.c',
    dependencies : [mc_dep, cmocka_dep],
    c_args : ['-DSOURCE_ROOT="' + meson.project_source_root() + '"']),
  args : ['shoulder'], env : test_env, timeout : 600)
test('budget_filter', executable('test_budget_filter', 'test_budget.c',
    dependencies : [mc_dep, cmocka_dep],
    c_args : ['-DSOURCE_ROOT="' + meson.project_source_root() + '"']),
  args : ['filter'], env : test_env, timeout : 600)
test('budget_cli', sh,
  args : [files('test_budget_cli.sh'), strapsim.full_path(), meson.project_source_root()],
  depends : strapsim, timeout : 600)
test('library_cli', sh,
  args : [files('test_library_cli.sh'), strapsim.full_path(), meson.project_source_root()],
  depends : strapsim, timeout : 300)
test('imu_library', sh,
  args : [files('test_imu_library.sh'), strapsim.full_path(), meson.project_source_root()],
  depends : strapsim, timeout : 300)
test('set_cli', sh,
  args : [files('test_set_cli.sh'), strapsim.full_path(), meson.project_source_root()],
  depends : strapsim, timeout : 300)
test('compare_cli', sh,
  args : [files('test_compare_cli.sh'), strapsim.full_path(), meson.project_source_root()],
  depends : strapsim, timeout : 300)
test('predict_terms_cli', sh,
  args : [files('test_predict_terms_cli.sh'), strapsim.full_path(), meson.project_source_root()],
  depends : strapsim, timeout : 300)
test('options', sh, args : [files('test_options.sh'), strapsim.full_path()], depends : strapsim,
  timeout : 120)
test('run_json', sh,
  args : [files('test_run_json.sh'), strapsim.full_path(), meson.project_source_root()],
  depends : strapsim, timeout : 300)
test('progress', sh,
  args : [files('test_progress.sh'), strapsim.full_path(), meson.project_source_root()],
  depends : strapsim, timeout : 300)
test('odo_cli', sh,
  args : [files('test_odo_cli.sh'), strapsim.full_path(), meson.project_source_root()],
  depends : strapsim, timeout : 300)
test('gnss_cli', sh,
  args : [files('test_gnss_cli.sh'), strapsim.full_path(), meson.project_source_root()],
  depends : strapsim, timeout : 900)
test('gnss_heading', sh,
  args : [files('test_gnss_heading.sh'), strapsim.full_path(), meson.project_source_root()],
  depends : strapsim, timeout : 300)
test('gnss_sweep_cli', sh,
  args : [files('test_gnss_sweep_cli.sh'), strapsim.full_path(), meson.project_source_root()],
  depends : strapsim, timeout : 900)
test('gnss_resume', sh,
  args : [files('test_gnss_resume.sh'), strapsim.full_path(), meson.project_source_root()],
  depends : strapsim, timeout : 900)
test('ekf_tuning', sh,
  args : [files('test_ekf_tuning.sh'), strapsim.full_path(), meson.project_source_root()],
  depends : strapsim, timeout : 300)
test('ekf_library', sh,
  args : [files('test_ekf_library.sh'), strapsim.full_path(), meson.project_source_root()],
  depends : strapsim, timeout : 600)
test('aided_resume', sh,
  args : [files('test_aided_resume.sh'), strapsim.full_path(), meson.project_source_root()],
  depends : strapsim, timeout : 300)
test('generate_cli', sh, args : [files('test_generate_cli.sh'), strapsim.full_path()],
  depends : strapsim, timeout : 120)
test('handover_cli', sh,
  args : [files('test_handover_cli.sh'), strapsim.full_path(), meson.project_source_root()],
  depends : strapsim, timeout : 900)
test('modes_cli', sh,
  args : [files('test_modes_cli.sh'), strapsim.full_path(), meson.project_source_root()],
  depends : strapsim, timeout : 300)
test('ekf_budget_cli', sh,
  args : [files('test_ekf_budget_cli.sh'), strapsim.full_path(), meson.project_source_root()],
  depends : strapsim, timeout : 300)
test('cli_bad_input', sh,
  args : [files('test_cli_bad.sh'), strapsim.full_path(), meson.project_source_root()],
  depends : strapsim, timeout : 300)
# The stress scenes of scenarios/stress/ and their documented outcomes.
test('stress', sh,
  args : [files('test_stress.sh'), strapsim.full_path(), traj_make_stress.full_path(),
          meson.project_source_root()],
  depends : [strapsim, traj_make_stress], timeout : 600)
# Figures (gnuplot, xmllint); png_size reads a PNG's IHDR width and height.
png_size = executable('png_size', 'png_size.c')
# The units table of scenarios/README.md against the key table it documents.
units_doc = executable('units_doc', 'units_doc.c', dependencies : [ins_dep])
test('units_doc', python3, args : [files('test_units_doc.py'), units_doc.full_path(),
    meson.project_source_root() / 'scenarios' / 'README.md'], depends : [units_doc])
foreach part : ['run', 'others']
  test('plot_' + part, sh,
    args : [files('test_plot.sh'), strapsim.full_path(), png_size.full_path(),
            meson.project_source_root(), part],
    depends : [strapsim, png_size], timeout : 300)
endforeach
# The one-page HTML report (strapsim report, run --report): its numbers against the CSVs, and
# in headless Chromium (skipped, 77, without chromium).
foreach part : ['page', 'browser']
  test('report_' + part, python3,
    args : [files('test_report.py'), strapsim.full_path(), meson.project_source_root(), part],
    depends : strapsim, timeout : 300)
endforeach
test('write_errors_cli', sh,
  args : [files('test_write_errors.sh'), strapsim.full_path(), meson.project_source_root()],
  depends : strapsim, timeout : 120)
# Outputs: inputs never outputs, locks, staging, signals, /dev/full, limits.
test('outputs', sh,
  args : [files('test_outputs.sh'), strapsim.full_path(), meson.project_source_root()],
  depends : strapsim, timeout : 300)
# Hostile files: a huge trajectory under ulimit -v, stale temporaries, read-only dirs.
test('robust_files', sh,
  args : [files('test_robust_files.sh'), strapsim.full_path(), meson.project_source_root()],
  depends : strapsim, timeout : 120)
# What an output replaces: links followed, device nodes, FIFOs, directories refused.
test('output_targets', sh,
  args : [files('test_output_targets.sh'), strapsim.full_path(), meson.project_source_root()],
  depends : strapsim, timeout : 120)
# Sizes refused before they are allocated or read: imu --raw, run -n 1e9, covariance files.
test('memory_bounds', sh,
  args : [files('test_memory_bounds.sh'), strapsim.full_path(), meson.project_source_root()],
  depends : strapsim, timeout : 120)
# The EKF's consistency verdict and its tuning keys' refusals.
test('ekf_verdicts', sh,
  args : [files('test_ekf_verdicts.sh'), strapsim.full_path(), meson.project_source_root()],
  depends : strapsim, timeout : 120)
# Outputs never replace inputs named like them: compare -o DIR.
test('output_inputs', sh,
  args : [files('test_output_inputs.sh'), strapsim.full_path(), meson.project_source_root()],
  depends : strapsim, timeout : 120)
test('bad_run', sh,
  args : [files('test_bad_run.sh'), strapsim.full_path(), meson.project_source_root()],
  depends : strapsim, timeout : 120)
test('inputs', sh,
  args : [files('test_inputs.sh'), strapsim.full_path(), meson.project_source_root()],
  depends : strapsim, timeout : 300)
test('roundtrip', sh,
  args : [files('test_roundtrip.sh'), strapsim.full_path(), meson.project_source_root()],
  depends : strapsim, timeout : 120)
test('resume', sh,
  args : [files('test_resume.sh'), strapsim.full_path(), meson.project_source_root()],
  depends : strapsim, timeout : 300)
test('imu_export', sh,
  args : [files('test_imu_export.sh'), strapsim.full_path(), meson.project_source_root()],
  depends : strapsim, timeout : 120)
test('imu_vibration_export', python3, args : [files('test_imu_vibration_export.py'), strapsim.full_path(), meson.project_source_root()], depends : strapsim, timeout : 120)
test('allan_write_scene', sh,
  args : [files('test_allan_write_scene.sh'), strapsim.full_path(), meson.project_source_root()],
  depends : strapsim, timeout : 120)
test('allan_kalibr', sh,
  args : [files('test_allan_kalibr.sh'), strapsim.full_path(), meson.project_source_root()],
  depends : strapsim, timeout : 120)
test('imu_utils', sh, args : [files('test_imu_utils.sh'), strapsim.full_path(), meson.project_source_root()], depends : strapsim, timeout : 120)
test('allan_terms', sh,
  args : [files('test_allan_terms.sh'), strapsim.full_path(), meson.project_source_root()],
  depends : strapsim, timeout : 120)
test('tolerances', sh,
  args : [files('test_tolerances.sh'), strapsim.full_path(), meson.project_source_root()],
  depends : strapsim, timeout : 120)
test('allan_lot', sh,
  args : [files('test_allan_lot.sh'), strapsim.full_path(), meson.project_source_root()],
  depends : strapsim, timeout : 180)
test('allan_synth', sh,
  args : [files('test_allan_synth.sh'), strapsim.full_path(), meson.project_source_root()],
  depends : strapsim, timeout : 300)
test('gm_closed_form', sh,
  args : [files('test_gm_closed_form.sh'), strapsim.full_path(), meson.project_source_root()],
  depends : strapsim, timeout : 120)
test('gm_allan', sh,
  args : [files('test_gm_allan.sh'), strapsim.full_path(), meson.project_source_root()],
  depends : strapsim, timeout : 180)
test('budget_resume', sh,
  args : [files('test_budget_resume.sh'), strapsim.full_path(), meson.project_source_root()],
  depends : strapsim, timeout : 300)
test('resume_identity', sh,
  args : [files('test_resume_identity.sh'), strapsim.full_path(), meson.project_source_root()],
  depends : strapsim, timeout : 300)
test('signals', sh,
  args : [files('test_signals.sh'), strapsim.full_path(), meson.project_source_root()],
  depends : strapsim, timeout : 300, is_parallel : false)
# the library's part through Python: not in a sanitizer build (see the python tests below)
test('mixed_dirs', sh,
  args : [files('test_mixed_dirs.sh'), strapsim.full_path(), meson.project_source_root(),
    get_option('b_sanitize') == 'none' ? libstrapsim.get_shared_lib().full_path() : ''],
  depends : [strapsim, libstrapsim.get_shared_lib()], timeout : 300)
# no writer replaces a file the scene includes; the library's part through Python, as above
test('include_outputs', sh,
  args : [files('test_include_outputs.sh'), strapsim.full_path(), meson.project_source_root(),
    get_option('b_sanitize') == 'none' ? libstrapsim.get_shared_lib().full_path() : ''],
  depends : [strapsim, libstrapsim.get_shared_lib()], timeout : 120)
# The notes after run's table: one line where nothing clipped (test_run_notes.sh).
test('run_notes', sh,
  args : [files('test_run_notes.sh'), strapsim.full_path(), meson.project_source_root()],
  depends : strapsim, timeout : 120)
# run's note on a marginal or insufficient sample rate, as check judges it.
test('run_rate_note', sh,
  args : [files('test_run_rate_note.sh'), strapsim.full_path(), meson.project_source_root()],
  depends : strapsim, timeout : 120)
test('departure_cli', sh,
  args : [files('test_departure_cli.sh'), strapsim.full_path(), meson.project_source_root()],
  depends : strapsim, timeout : 300)
# ekf_gnss: the worst point over the stop from the outage, in every output (tests/test_stop_outputs.sh).
test('stop_outputs', sh,
  args : [files('test_stop_outputs.sh'), strapsim.full_path(), meson.project_source_root()],
  depends : strapsim, timeout : 300)
# ekf_gnss: SIGINT while run waits for its exact column stops it (tests/test_run_stop_exact.sh).
test('run_stop_exact', sh,
  args : [files('test_run_stop_exact.sh'), strapsim.full_path(), meson.project_source_root()],
  depends : strapsim, timeout : 900)
# run's exact column from the control variate's prediction: the same bits as its own.
test('run_exact_shared', sh,
  args : [files('test_run_exact_shared.sh'), strapsim.full_path(), meson.project_source_root()],
  depends : strapsim, timeout : 300)
test('stats_cli', sh,
  args : [files('test_stats_cli.sh'), strapsim.full_path(), meson.project_source_root()],
  depends : strapsim, timeout : 300)
# MPI (-Dmpi=enabled only): mpirun -np 1/2/4 gives the threaded run's CSVs byte for byte.
if mpi_dep.found()
  test('mpi', sh,
    args : [files('test_mpi.sh'), strapsim.full_path(), meson.project_source_root()],
    depends : strapsim, timeout : 600, is_parallel : false)
endif

# Fuzz targets: their corpus and kept crash inputs replayed; libFuzzer builds with -Dfuzz=true.
subdir('fuzz')

# Benchmarks print figures; they do not pass or fail:
#   meson test -C build --benchmark -v
# bench_scale: the speed figures (about 275 s of CPU); a quick run:
# build/tests/bench_scale SOURCE_ROOT 0.1
bench_scale = executable('bench_scale', 'bench_scale.c', dependencies : [mc_dep])
benchmark('scale', bench_scale, args : [meson.project_source_root()], timeout : 7200)
# Golden outputs of the scenes of tests/golden/: refactors keep these numbers.
test('golden', sh, args : [files('test_golden.sh'), strapsim.full_path(), meson.project_source_root()],
  depends : strapsim, timeout : 600)
# A term the pre-period removes (a turn-on bias) predicts 1 sigma 0, not '-'.
# The --json of every table command holds exactly the keys of doc/output.md.
# Each percentile's worst point over the stop against samples.csv's per-iteration errors.
test('worst_stop', python3, args : [files('test_worst_stop.py'), strapsim.full_path(),
    meson.project_source_root()], depends : strapsim, timeout : 300)
test('json_keys', python3, args : [files('test_json_keys.py'), strapsim.full_path(),
    meson.project_source_root()], depends : strapsim, timeout : 300)
test('predict_cancelled', python3, args : [files('test_predict_cancelled.py'), strapsim.full_path(),
    meson.project_source_root()], depends : strapsim, timeout : 120)
# Every repository file the code and the docs cite exists (doc/DESIGN.md,
# ins/NOISE.md, ...); the self-test plants missing ones in a scratch tree.
test('cited_files', sh, args : [files('test_cited_files.sh'), meson.project_source_root()])
test('cited_files_selftest', sh, args : [files('test_cited_files.sh'), '--self-test'])
# .ci/setup's test of dpkg-query's installed states (triggers-pending counts as
# installed) on sample outputs: no apt, no dpkg.
test('ci_setup_selftest', find_program('bash'),
  args : [meson.project_source_root() / '.ci' / 'setup', '--self-test'])
# The CI scripts parse (bash -n): a quoting slip in .ci/run stops CI at its
# last stages, after half an hour, and nothing lands.
test('ci_scripts_parse', find_program('bash'), args : ['-c',
    'for f in "$@"; do bash -n "$f" || exit 1; done', 'bash',
    meson.project_source_root() / '.ci' / 'run', meson.project_source_root() / '.ci' / 'setup',
    meson.project_source_root() / '.ci' / 'deb', meson.project_source_root() / 'tests' / 'fuzz' / 'run.sh'])

# The man pages (doc/man/), generated from --help: every option in its page.
test('man', python3, args : [files('test_man.py'), strapsim.full_path(),
    meson.project_build_root() / 'doc' / 'man'], depends : [strapsim] + man_pages)
test('man_selftest', python3, args : [files('test_man.py'), '--self-test'])
# The Python module (python/strapsim) over the build tree's libstrapsim.so,
# and the install: not in a sanitizer build (python3 cannot load a library
# built with ASan unless the runtime is preloaded; the C example would link
# without it), where the release build of .ci/run has run them.
if get_option('b_sanitize') == 'none'
python_env = environment()
python_env.set('STRAPSIM_LIB', libstrapsim.get_shared_lib().full_path())
python_env.set('PYTHONPATH', meson.project_source_root() / 'python')
test('python', python3, args : [files('test_python.py'), strapsim.full_path(),
    meson.project_source_root()], env : python_env,
  depends : [strapsim, libstrapsim.get_shared_lib()], timeout : 300)
# The same again as on a machine without the optional packages (the module
# reads CSVs into pandas DataFrames when it can import pandas, else into lists):
# tests/hide_modules/sitecustomize.py makes their imports fail, so both paths
# run wherever pandas and numpy are installed (.ci/setup installs them).
python_bare_env = environment()
python_bare_env.set('STRAPSIM_LIB', libstrapsim.get_shared_lib().full_path())
python_bare_env.set('PYTHONPATH', meson.project_source_root() / 'python',
  meson.current_source_dir() / 'hide_modules', separator : ':')
python_bare_env.set('STRAPSIM_HIDE_MODULES', 'pandas,numpy')
test('python_without_optional', python3, args : [files('test_python.py'),
    strapsim.full_path(), meson.project_source_root()], env : python_bare_env,
  depends : [strapsim, libstrapsim.get_shared_lib()], timeout : 300)
# Overrides, an IMU as a dict, sigma(t) as arrays: with numpy and hidden.
test('python_sweep', python3, args : [files('test_python_sweep.py'),
    meson.project_source_root()], env : python_env,
  depends : [libstrapsim.get_shared_lib()], timeout : 300)
test('python_sweep_without_optional', python3, args : [files('test_python_sweep.py'),
    meson.project_source_root()], env : python_bare_env,
  depends : [libstrapsim.get_shared_lib()], timeout : 300)
# Navigation mode ekf_gnss from Python against `strapsim run --json`, its refused cross-overs.
test('python_gnss', python3, args : [files('test_python_gnss.py'), strapsim.full_path(),
    meson.project_source_root()], env : python_env,
  depends : [strapsim, libstrapsim.get_shared_lib()], timeout : 300)
# compare, tradeoff and modes from Python against the commands' --json: with numpy and hidden.
test('python_tables', python3, args : [files('test_python_tables.py'), strapsim.full_path(),
    meson.project_source_root()], env : python_env,
  depends : [strapsim, libstrapsim.get_shared_lib()], timeout : 300)
test('python_tables_without_optional', python3, args : [files('test_python_tables.py'),
    strapsim.full_path(), meson.project_source_root()], env : python_bare_env,
  depends : [strapsim, libstrapsim.get_shared_lib()], timeout : 300)
# pip install ./python into venvs made in a scratch directory, offline; a sweep there.
test('python_venv', python3, args : [files('test_python_venv.py'),
    meson.project_source_root()], env : python_env,
  depends : [libstrapsim.get_shared_lib()], timeout : 300)
test('python_safety', python3, args : [files('test_python_safety.py'),
    meson.project_source_root()], env : python_env,
  depends : [libstrapsim.get_shared_lib()], timeout : 300)
# meson install into a temporary DESTDIR: the files, the default scene found
# from another directory, the C example (pkg-config) and the Python block.
test('install', sh, args : [files('test_install.sh'), meson.project_build_root(),
    meson.project_source_root(), get_option('prefix'), get_option('libdir'),
    python3.get_install_dir(), python3.full_path()],
  depends : [strapsim, libstrapsim.get_shared_lib(), libstrapsim.get_static_lib()] + man_pages,
  timeout : 300, is_parallel : false)
endif
# bench_cv: the control variate's figures (cost per iteration, time to a
# 0.5 % interval on 1 sigma cross, plain vs CV, both seed scenes and 1/f
# generators); about 3 minutes of CPU: build/tests/bench_cv SOURCE_ROOT [ITERATIONS]
bench_cv = executable('bench_cv', 'bench_cv.c', dependencies : [mc_dep])
benchmark('cv', bench_cv, args : [meson.project_source_root()], timeout : 3600)
# bench_modes: the navigation modes' figures (CPU ms per iteration of free inertial, dead reckoning and the
# EKF on both shipped ekf scenes, against the strap-down driver; the DR prediction's time);
# about 1 minute of CPU: build/tests/bench_modes SOURCE_ROOT [ITERATIONS]
bench_modes = executable('bench_modes', 'bench_modes.c', dependencies : [mc_dep])
benchmark('modes', bench_modes, args : [meson.project_source_root()], timeout : 3600)
# bench_gnss: the GNSS-aided drive's cost (CPU ms per iteration of free inertial, ekf and
# ekf_gnss on the 130 s drive; doc/gnss.md); about 1 minute of CPU:
# build/tests/bench_gnss SOURCE_ROOT [ITERATIONS]
bench_gnss = executable('bench_gnss', 'bench_gnss.c', dependencies : [mc_dep])
benchmark('gnss', bench_gnss, args : [meson.project_source_root()], timeout : 3600)
