/*
 * traj_yaml_guard.h - nesting-depth and size limits on a YAML text, checked
 * while driving libyaml's event parser, before the document is loaded
 * (100 000 nested levels took 50 s inside libyaml, whose scanner
 * is quadratic in the flow depth; an unclosed flow sequence of 1 MiB more
 * than 120 s). The scene reader (montecarlo/scene/mc_scene.c, with its
 * imu:/initial: files) and the maneuver reader (traj_maneuver.c) call it on
 * their whole file; the parse stops at the first level or event over the
 * limit, so a hostile file costs at most TRAJ_YAML_MAX_EVENTS events of
 * depth at most TRAJ_YAML_MAX_DEPTH.
 */
#ifndef TRAJ_YAML_GUARD_H
#define TRAJ_YAML_GUARD_H

#include "ins_status.h"

#include <stddef.h>

/* Deepest nesting of mappings and sequences accepted: a scene is 3 levels
 * deep (imu.gyro.key: [x, y, z] is 4); 64 leaves room for any hand-written
 * file. */
#define TRAJ_YAML_MAX_DEPTH 64
/* Most parser events (scalars, aliases, starts and ends of collections)
 * accepted in one file: the largest shipped scene has a few hundred; a
 * 1 MiB file of one-character flow items would have 500 000. */
#define TRAJ_YAML_MAX_EVENTS 100000ul

/*
 * traj_yaml_guard - check buf (len bytes) against the two limits.
 * Returned: INS_OK when within them, and also on a YAML syntax error (the
 * loader then reports it in its own words); INS_ERR_INPUT with *line (1-based
 * line of the offending event) and why ("nesting deeper than 64 levels
 * (expected at most 64)", ...; no file name, no line) when over one;
 * INS_ERR_NOMEM when libyaml cannot start.
 */
ins_status traj_yaml_guard(const unsigned char *buf, size_t len, unsigned long *line, char *why,
                           size_t why_size);

#endif
