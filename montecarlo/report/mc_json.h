/*
 * mc_json.h - the pieces of the --json outputs (predict, budget, run) on a
 * stdio stream: strings escaped as JSON requires, numbers with 10
 * significant digits and null for a value that is not finite (JSON has no
 * NaN or infinity).
 */
#ifndef MC_JSON_H
#define MC_JSON_H

#include <stdio.h>

/* mc_json_string - s as a JSON string: quotes, backslashes and control characters escaped. */
void mc_json_string(FILE *f, const char *s);

/* mc_json_number - v with %.10g, or null when v is not finite. */
void mc_json_number(FILE *f, double v);

/* mc_json_key_number - "key": v (mc_json_number), then tail (", " or "}" ...). */
void mc_json_key_number(FILE *f, const char *key, double v, const char *tail);

#endif
