#!/usr/bin/env python3
"""The default example through the Python binding (python/mfrod.py): the elastic catenary of
examples/catenary.yaml (or the model file given as argument), solved, its reactions printed.
Analytic (Irvine): H = 3377.2596 N, V = 5000 N.
    MFROD_LIB=build/libmfrod.so python3 examples/api/catenary.py"""
import os
import sys

here = os.path.dirname(os.path.abspath(__file__))
try:
    import mfrod
except ImportError:  # run from a source checkout: the module is in python/
    sys.path.insert(0, os.path.join(here, os.pardir, os.pardir, "python"))
    import mfrod

path = sys.argv[1] if len(sys.argv) > 1 else os.path.join(here, os.pardir, "catenary.yaml")
try:
    solver = mfrod.Model.open(path).solve()
except mfrod.Error as e:
    sys.exit("%s: error: %s" % (e.where, e.message))
if not solver.converged:
    print("%s: error: %s" % (solver.error.where, solver.error.message), file=sys.stderr)
if solver.nsteps == 0:
    sys.exit(2)
start, end = solver.reactions(-1)
nodes = solver.nodes(-1)
print("mfrod %s: %d nodes, %d step%s" % (mfrod.library_version(), len(nodes["s"]), solver.nsteps,
                                        "" if solver.nsteps == 1 else "s"))
print("reaction at start  [%.10g, %.10g, %.10g]" % tuple(start))
print("reaction at end    [%.10g, %.10g, %.10g]" % tuple(end))
print("horizontal tension %.10g" % -start[0])
sys.exit(0 if solver.converged else 2)
