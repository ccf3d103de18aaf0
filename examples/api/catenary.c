/* The default example through the public C API alone (include/mfrod.h): the elastic catenary of
 * examples/catenary.yaml, from a string, solved and its reactions printed. With a model file as
 * argument it solves that instead. Analytic (Irvine): H = 3377.2596 N, V = 5000 N.
 *   cc catenary.c $(pkg-config --cflags --libs mfrod) -o catenary && ./catenary */
#include <mfrod.h>

#include <stdio.h>

static const char catenary_yaml[] = "title: Catenary between two supports\n"
                                    "rod:\n"
                                    "  length: 100.0\n"
                                    "  EI: 0.0\n"
                                    "  EA: 1.0e7\n"
                                    "  weight: 100.0\n"
                                    "ends:\n"
                                    "  start:\n"
                                    "    position: [0, 0, 0]\n"
                                    "  end:\n"
                                    "    position: [80, 0, 0]\n"
                                    "discretization:\n"
                                    "  nodes: 41\n"
                                    "analysis:\n"
                                    "  steps: 1\n"
                                    "output:\n"
                                    "  samples: 101\n";

static int report(const mf_error *err)
{
    fprintf(stderr, "%s: error: %s\n", err->where[0] ? err->where : "catenary", err->message);
    return 1;
}

int main(int argc, char **argv)
{
    mf_error err;
    mf_model_handle *model = argc > 1 ? mf_model_open(argv[1], &err)
                                      : mf_model_from_string(catenary_yaml, "catenary.yaml", &err);
    if (!model) return report(&err);
    mf_solver_handle *solver = mf_solver_create(model, &err);
    mf_model_destroy(model); /* the solver has its own copy */
    if (!solver) return report(&err);

    int status = 1;
    int rc = mf_solver_solve(solver, &err);
    if (rc != MF_OK) {
        report(&err);
        status = rc == MF_ENOCONVERGE ? 2 : 1;
    }
    int nsteps = mf_solver_nsteps(solver, &err);
    double start[3], end[3];
    mf_field_view nodes;
    if (nsteps > 0 && mf_solver_reactions(solver, nsteps - 1, start, end, &err) == MF_OK &&
        mf_solver_nodes(solver, nsteps - 1, &nodes, &err) == MF_OK) {
        printf("mfrod %s: %d nodes, %d step%s\n", mf_version(), nodes.n, nsteps,
               nsteps == 1 ? "" : "s");
        printf("reaction at start  [%.10g, %.10g, %.10g]\n", start[0], start[1], start[2]);
        printf("reaction at end    [%.10g, %.10g, %.10g]\n", end[0], end[1], end[2]);
        printf("horizontal tension %.10g\n", -start[0]);
        printf("sag at mid-span    %.10g\n", -nodes.z[nodes.n / 2]);
        if (rc == MF_OK) status = 0;
    } else if (rc == MF_OK) {
        report(&err);
    }
    mf_solver_destroy(solver);
    return status;
}
