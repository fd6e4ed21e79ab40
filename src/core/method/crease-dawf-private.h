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

/* How many components hold a CHOLMOD factor. */
int crease_dawf_solver_factors (const CreaseDawfSolver *solver);

/* For tests: called on the thread of crease_dawf_solver_factorise_idle() as it starts
 * component @k of @n (a blocking hook holds that one in the making), and with @k = @n when
 * it ends. Read when the work starts. */
typedef void (*CreaseDawfIdleHook) (int k, int n, gpointer data);
void crease_dawf_set_idle_hook (CreaseDawfIdleHook hook, gpointer data);

G_END_DECLS
