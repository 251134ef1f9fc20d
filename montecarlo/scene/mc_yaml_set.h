/*
 * mc_yaml_set.h - one `--set KEY=VALUE` override applied to a loaded libyaml
 * document, before the scene reader walks it (mc_scene_read_set).
 *
 * The override is grafted into the document tree, so that the reader checks
 * the value exactly as it checks the file's own values: KEY is a dotted path
 * of mapping keys ("imu.gyro.bis_dph"), VALUE is YAML text parsed on its
 * own ("20", "[10, 10, 20]", "'text'"), copied with its tags and styles.
 * Every node the override creates or replaces (and the key it sits under)
 * is marked with the line `mark_line` (0-based, as libyaml's marks), which
 * the reader turns into a "--set KEY:" message.
 */
#ifndef MC_YAML_SET_H
#define MC_YAML_SET_H

#include <stddef.h>
#include <yaml.h>

/* What mc_yaml_set did with one override. */
typedef enum mc_yaml_set_result {
    MC_YAML_SET_APPLIED = 0, /* the value is in the document */
    MC_YAML_SET_DEFERRED,    /* a key on the way holds a text (`imu: FILE`): the override
                                belongs to the document that text names, if any */
    MC_YAML_SET_BAD,         /* refused; why holds the reason */
    MC_YAML_SET_NOMEM        /* out of memory; the document may hold part of it */
} mc_yaml_set_result;

/*
 * mc_yaml_set_check_key - 1 when key is dotted names ([A-Za-z0-9_]+ joined
 * by single dots), else 0.
 */
int mc_yaml_set_check_key(const char *key, size_t len);

/*
 * mc_yaml_set - set the dotted key (len bytes at key) in doc to the YAML
 * text value: missing mappings on the way are created (also under a null
 * value: `imu:` with nothing after it), an existing value is replaced. A
 * key on the way whose value is a sequence, or a document whose root is not
 * a mapping, is refused; so is a value that is not one YAML document.
 */
mc_yaml_set_result mc_yaml_set(yaml_document_t *doc, const char *key, size_t len, const char *value,
                               unsigned long mark_line, char *why, size_t why_size);

#endif
