/* traj_yaml_guard.c - YAML depth and size limits (see traj_yaml_guard.h). */
#include "traj_yaml_guard.h"

#include <stdio.h>
#include <yaml.h>

/* +1 for the start of a collection, -1 for its end, 0 otherwise. */
static int depth_step(yaml_event_type_t type)
{
    if (type == YAML_SEQUENCE_START_EVENT || type == YAML_MAPPING_START_EVENT) {
        return 1;
    }
    if (type == YAML_SEQUENCE_END_EVENT || type == YAML_MAPPING_END_EVENT) {
        return -1;
    }
    return 0;
}

ins_status traj_yaml_guard(const unsigned char *buf, size_t len, unsigned long *line, char *why,
                           size_t why_size)
{
    yaml_parser_t parser;
    if (!yaml_parser_initialize(&parser)) {
        return INS_ERR_NOMEM;
    }
    yaml_parser_set_input_string(&parser, buf, len);
    ins_status st = INS_OK;
    int depth = 0;
    unsigned long events = 0;
    for (;;) {
        yaml_event_t ev;
        if (!yaml_parser_parse(&parser, &ev)) {
            break; /* a syntax error: the loader reports it */
        }
        yaml_event_type_t type = ev.type;
        unsigned long at = (unsigned long)ev.start_mark.line + 1u;
        yaml_event_delete(&ev);
        if (type == YAML_STREAM_END_EVENT) {
            break;
        }
        depth += depth_step(type);
        if (depth > TRAJ_YAML_MAX_DEPTH) {
            snprintf(why, why_size, "YAML nesting deeper than %d levels (expected at most %d)",
                     TRAJ_YAML_MAX_DEPTH, TRAJ_YAML_MAX_DEPTH);
        } else if (++events > TRAJ_YAML_MAX_EVENTS) {
            snprintf(why, why_size,
                     "more than %lu YAML nodes and collection ends (expected at most %lu)",
                     TRAJ_YAML_MAX_EVENTS, TRAJ_YAML_MAX_EVENTS);
        } else {
            continue;
        }
        *line = at;
        st = INS_ERR_INPUT;
        break;
    }
    yaml_parser_delete(&parser);
    return st;
}
