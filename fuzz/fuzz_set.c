/* libFuzzer target: the --set path. The input is split at its first NUL or newline into one
 * KEY=VALUE override (as given to `mfrod solve --set`) and a model text; the model is parsed with
 * the override applied and freed. Any input must give a model or an error, never a crash or a
 * leak. With no separator the whole input is the override and the model is a fixed valid one. */
#include "model/model.h"

#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static const char fallback[] = "rod: {length: 100, EI: 10, EA: 1.0e7, weight: 100}\n"
                               "ends:\n"
                               "  start: {position: [0, 0, 0]}\n"
                               "  end: {position: [80, 0, 0]}\n"
                               "point_loads: [{s: 50, force: [0, 0, -500]}]\n"
                               "stages: [{steps: 2, set: {ends.end.position: [90, 0, 0]}}]\n";

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    size_t cut = 0;
    while (cut < size && data[cut] != '\0' && data[cut] != '\n')
        cut++;
    char *set = malloc(cut + 1);
    if (!set) return 0;
    memcpy(set, data, cut);
    set[cut] = '\0';
    /* The model text in a buffer of its exact size, so that a read past its end is caught. */
    const char *text = fallback;
    size_t len = sizeof fallback - 1;
    char *copy = NULL;
    if (cut < size) {
        len = size - cut - 1;
        copy = malloc(len ? len : 1);
        if (!copy) {
            free(set);
            return 0;
        }
        memcpy(copy, data + cut + 1, len);
        text = copy;
    }
    const char *sets[1] = {set};
    mf_error err;
    mf_model *m = mf_model_parse(text, len, "fuzz.yaml", 1, sets, &err);
    if (m) {
        /* What the reader accepted the rules accept, and a copy frees cleanly. */
        if (mf_model_validate(m, &err) != MF_OK) abort();
        mf_model_free(mf_model_copy(m));
    } else if (err.code == MF_OK || err.message[0] == '\0') {
        abort(); /* a refusal must say why */
    }
    mf_model_free(m);
    free(copy);
    free(set);
    return 0;
}
