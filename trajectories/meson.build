# trajectories/: the trajectory type, CSV reader/writer, maneuver generator.
traj_inc = include_directories('.')
traj_lib = static_library('traj',
  'traj_csv.c',
  'traj_gen.c',
  'traj_gen_core.c',
  dependencies : [ins_dep])
traj_dep = declare_dependency(link_with : traj_lib, include_directories : traj_inc,
  dependencies : [ins_dep])

# traj_make writes the shipped trajectory files from the generator:
#   build/trajectories/traj_make trajectories/
traj_make = executable('traj_make', 'traj_make.c', dependencies : [traj_dep])
