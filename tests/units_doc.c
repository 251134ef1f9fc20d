/*
 * units_doc.c - prints the table of scene keys per quantity (the "Units"
 * section of scenarios/README.md) from the one key table: each row of
 * ins_noise_kinds[] that has a key gives its quantity and, per sensor, the
 * keys "<quantity>_<suffix>" of the units it accepts (ins_unit_table.h),
 * canonical first. With --suffixes: every suffix of ins_unit_table[] and
 * its factor to SI (%.17g), one a line, which the worked table of factors
 * must cover and agree with. tests/test_units_doc.py compares the committed README with
 * this output, so that the doc cannot drift from what the reader accepts.
 *
 *   build/tests/units_doc              the table, Markdown
 *   build/tests/units_doc --suffixes   the suffixes of the unit table, their factors
 */
#include <stdio.h>
#include <string.h>

#include "ins_noise_kinds.h"
#include "ins_unit_table.h"

/* The keys of sensor s of kind k, "`arw_mdps_rthz`, `arw_dps_rthz`", or "–" when it has none. */
static void keys_of(const ins_noise_kind *k, ins_sensor s, char *out, size_t cap)
{
    const ins_kind_sensor *ks = &k->sensor[s];
    out[0] = '\0';
    if (ks->quantity == NULL) {
        snprintf(out, cap, "–");
        return;
    }
    for (size_t i = 0; i < ins_kind_sensor_n_units(ks); ++i) {
        char key[64];
        const size_t l = strlen(out);
        snprintf(out + l, cap - l, "%s`%s`", i ? ", " : "",
                 ins_kind_sensor_key(ks, i, key, sizeof key));
    }
}

/* The label of kind k: "ARW / VRW" when the sensors' labels differ, else the one label. */
static void label_of(const ins_noise_kind *k, char *out, size_t cap)
{
    const ins_kind_sensor *g = &k->sensor[INS_SENSOR_GYRO], *a = &k->sensor[INS_SENSOR_ACCEL];
    if (g->quantity != NULL && a->quantity != NULL && strcmp(g->label, a->label) != 0) {
        snprintf(out, cap, "%s / %s", g->label, a->label);
    } else {
        snprintf(out, cap, "%s", g->quantity != NULL ? g->label : a->label);
    }
}

static void print_table(void)
{
    printf("| quantity (kind) | gyro keys | accel keys |\n|---|---|---|\n");
    for (int i = 0; i < INS_N_KINDS; ++i) {
        const ins_noise_kind *k = &ins_noise_kinds[i];
        if (k->sensor[INS_SENSOR_GYRO].quantity == NULL &&
            k->sensor[INS_SENSOR_ACCEL].quantity == NULL) {
            continue; /* read through another row's key (the second misalignment) */
        }
        char label[64], gyro[512], accel[512];
        label_of(k, label, sizeof label);
        keys_of(k, INS_SENSOR_GYRO, gyro, sizeof gyro);
        keys_of(k, INS_SENSOR_ACCEL, accel, sizeof accel);
        printf("| %s (`%s`) | %s | %s |\n", label, k->name, gyro, accel);
    }
}

int main(int argc, char **argv)
{
    if (argc == 2 && strcmp(argv[1], "--suffixes") == 0) {
        for (int u = INS_UNIT_NONE + 1; u < INS_N_UNITS; ++u) {
            printf("%s %.17g\n", ins_unit_table[u].suffix, ins_unit_table[u].si_per_unit);
        }
        return 0;
    }
    if (argc != 1) {
        fprintf(stderr, "usage: units_doc [--suffixes]\n");
        return 2;
    }
    print_table();
    return 0;
}
