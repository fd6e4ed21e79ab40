/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Private: the DaWF solver with its direct/iterative switch exposed, for tests and benchmarks. */
#pragma once

#include "crease-dawf.h"

G_BEGIN_DECLS

/* As crease_dawf_solver_new(), but components of more than @direct_limit unknowns are
 * solved by multigrid-preconditioned CG instead of a CHOLMOD factor: G_MAXSIZE forces
 * the direct path everywhere, 0 the iterative one. */
CreaseDawfSolver *crease_dawf_solver_new_full (const CreaseLabels *labels,
                                               gsize direct_limit, GError **error);

/* How many components the last solve gave a kept solution of the same right-hand side
 * instead of solving. */
int crease_dawf_solver_reused (const CreaseDawfSolver *solver);

/* For each pixel of the grid, the first pixel (raster order) of its component; -1 off BM. */
void crease_dawf_solver_first_pixels (const CreaseDawfSolver *solver, int *out);

G_END_DECLS
