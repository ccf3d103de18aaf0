/* libFuzzer target: the model reader. mf_model_fuzz_one (src/model/model.h) parses the input as a
 * model file and, when it is valid, checks that the rules accept it and that the model written
 * back (what `mfrod check` prints) reads again; it aborts on a mismatch. Built by scripts/fuzz.sh. */
#include "model/model.h"

#include <stddef.h>
#include <stdint.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    return mf_model_fuzz_one(data, size);
}
