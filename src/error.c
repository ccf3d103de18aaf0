/* Error records (include/mfrod.h): the one place where messages are formatted. */
#include "mfrod.h"

#include <stdarg.h>
#include <stdio.h>

int mf_error_set(mf_error *err, int code, const char *fmt, ...)
{
    if (err) {
        va_list ap;
        va_start(ap, fmt);
        err->code = code;
        vsnprintf(err->message, sizeof err->message, fmt, ap);
        va_end(ap);
    }
    return code;
}

int mf_error_at(mf_error *err, int code, const char *file, int line, int col, const char *fmt, ...)
{
    if (err) {
        va_list ap;
        va_start(ap, fmt);
        err->code = code;
        if (line > 0 && col > 0)
            snprintf(err->where, sizeof err->where, "%s:%d:%d", file ? file : "", line, col);
        else if (line > 0)
            snprintf(err->where, sizeof err->where, "%s:%d", file ? file : "", line);
        else
            snprintf(err->where, sizeof err->where, "%s", file ? file : "");
        vsnprintf(err->message, sizeof err->message, fmt, ap);
        va_end(ap);
    }
    return code;
}
