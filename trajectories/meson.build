# trajectories/: the trajectory type, CSV reader/writer, maneuver generator.
traj_inc = include_directories('.')
traj_lib = static_library('traj',
  'traj.c',
  'traj_csv.c',
  'traj_gen.c',
  'traj_gen_core.c',
  'traj_gen_stress.c',
  'traj_gen_profile.c',
  'traj_gen_vehicle.c',
  'traj_maneuver.c',
  'traj_library.c',
  'traj_import.c',
  'traj_geo.c',
  'traj_nav.c',
  'traj_odo.c',
  'traj_stats.c',
  'traj_yaml_guard.c',
  'traj_steps.c',
  dependencies : [ins_dep, yaml_dep])
traj_dep = declare_dependency(link_with : traj_lib, include_directories : traj_inc,
  dependencies : [ins_dep, yaml_dep])

# traj_make writes the shipped trajectory files from the generator:
#   build/trajectories/traj_make trajectories/
traj_make = executable('traj_make', 'traj_make.c', dependencies : [traj_dep])

# traj_make_stress writes the stress trajectories of scenarios/stress/:
#   build/trajectories/traj_make_stress trajectories/stress/        (the shipped ones)
#   build/trajectories/traj_make_stress --all DIR                   (also the 10 kHz one)
traj_make_stress = executable('traj_make_stress', 'traj_make_stress.c', dependencies : [traj_dep])
