# One test program per module, plus end-to-end tests of the CLI.
# Each C test is a cmocka program; its expected values say where they come from.
test_env = environment()
test_env.set('STRAPSIM_SOURCE_ROOT', meson.project_source_root())

unit_tests = {
  'rng' : [ins_dep],
  'noise' : [ins_dep],
  'strapdown' : [ins_dep],
  'closed_form' : [ins_dep],
  'traj' : [traj_dep],
  'scene' : [mc_dep],
  'stats' : [mc_dep],
  'mc' : [mc_dep],
}
foreach name, deps : unit_tests
  exe = executable('test_' + name, 'test_' + name + '.c',
    dependencies : deps + [cmocka_dep],
    c_args : ['-DSOURCE_ROOT="' + meson.project_source_root() + '"'])
  test(name, exe, env : test_env, timeout : 600)
endforeach

sh = find_program('sh')
test('cli', sh, args : [files('test_cli.sh'), strapsim.full_path(), meson.project_source_root()],
  depends : strapsim, timeout : 600)
test('cli_bad_input', sh,
  args : [files('test_cli_bad.sh'), strapsim.full_path(), meson.project_source_root()],
  depends : strapsim, timeout : 300)

# Benchmarks print figures; they do not pass or fail:
#   meson test -C build --benchmark -v
bench_mc = executable('bench_mc', 'bench_mc.c', dependencies : [mc_dep])
benchmark('mc_in_lane_stop', bench_mc, args : [meson.project_source_root()], timeout : 1200)
