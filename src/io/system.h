/* The result files of a system (io/system.c): result.json, history.csv, system.pvd, and each
 * line's one-line files in lines/NAME/ (docs/systems.md "Results"). */
#ifndef MF_IO_SYSTEM_H
#define MF_IO_SYSTEM_H

#include "solver/system.h"

#include <stdio.h>

/* The system's result document to a stream: MF_OK, or MF_EIO on a stream error. Every line's
 * recorded steps must be complete (mf_record_complete). */
int mf_system_write_json(const mf_system *y, FILE *f);

/* Every file of the system into dir (created if missing), each written whole or not at all. */
int mf_system_write_files(const mf_system *y, const char *dir, mf_error *err);

/* The tension where line l's end e is held at step st, and the angle of its pull below the
 * horizontal (degrees). */
void mf_system_line_end(const mf_sys_step *st, int l, int e, double *tension, double *angle);

#endif
