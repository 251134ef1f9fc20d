/* mc_json.c - JSON strings and numbers on a stdio stream (see mc_json.h). */
#include "mc_json.h"

#include <math.h>

void mc_json_string(FILE *f, const char *s)
{
    fputc('"', f);
    for (const unsigned char *c = (const unsigned char *)s; *c != '\0'; ++c) {
        if (*c == '"' || *c == '\\') {
            fprintf(f, "\\%c", *c);
        } else if (*c < 0x20) {
            fprintf(f, "\\u%04x", *c);
        } else {
            fputc(*c, f);
        }
    }
    fputc('"', f);
}

void mc_json_number(FILE *f, double v)
{
    if (isfinite(v)) {
        fprintf(f, "%.10g", v);
    } else {
        fputs("null", f);
    }
}

void mc_json_key_number(FILE *f, const char *key, double v, const char *tail)
{
    fprintf(f, "\"%s\": ", key);
    mc_json_number(f, v);
    fputs(tail, f);
}
