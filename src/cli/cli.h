/* What the command line's files share (src/cli/): the commands beyond solve and check (sweep's
 * is src/sweep/'s), and the
 * check that standard output took everything written to it. */
#ifndef MF_CLI_H
#define MF_CLI_H

/* `mfrod import FORMAT FILE [-o MODEL.yaml]` (import.c). Returns the exit status. */
int mf_cli_import(int argc, char **argv);

/* `mfrod sweep MODEL.yaml [CASES.csv] ...` (src/sweep/sweep.c, a client of the public API like
 * this folder). Returns the exit status. */
int mf_sweep_main(int argc, char **argv);

/* The printed summary of a solved system (summary_system.c): points, bodies, each line's end
 * tensions and extremes, and where the files are. */
#include "mfrod.h"
void mf_cli_print_system(const mf_model_handle *m, const mf_solver_handle *s, const char *dir);

/* An error estimate as the summary prints it: "%.2g", or "none" when there is no honest one
 * (not finite: every component below what the estimate can see, or none computed), into buf. */
const char *mf_cli_estimate(double v, char buf[32]);

/* 0 when everything printed on standard output reached it; else 1, the reason on standard
 * error (a full disk, a closed pipe: the output is not what was meant, so the exit says so). */
int mf_cli_stdout_status(void);

#endif
