/* SPDX-License-Identifier: GPL-3.0-or-later */
/* doc/algorithm.md §5 DaWF wrinkle mapping: assembly of the normal equations, cached Cholesky,
 * solve. */
#pragma once

#include <gio/gio.h>

#include "crease-labels.h"

G_BEGIN_DECLS

/* The factorised system for one region map. AᵀA depends only on BM (the set of pixels
 * with label > 0), so a solver is reused while BM stays the same: across landmark moves,
 * parameter changes and brush strokes that only relabel BM pixels. Each 8-connected
 * component of BM is an independent system. Not thread-safe: one solve at a time. */
typedef struct _CreaseDawfSolver CreaseDawfSolver;

/* Assembles AᵀA for every component of BM in @labels and factorises it (CHOLMOD,
 * symbolic + numeric). Fails with CREASE_ERROR_REGIONS when BM is empty, or when a
 * component has no known neighbour (e.g. a region covering the whole image: no unique
 * solution), naming the region and saying to leave some unpainted pixels around it.
 * Returns (transfer full) or NULL. */
CreaseDawfSolver *crease_dawf_solver_new (const CreaseLabels *labels, GError **error);
void crease_dawf_solver_free (CreaseDawfSolver *solver);
/* For an edit: as crease_dawf_solver_new(), but the components of @previous (same grid)
 * whose pixels are unchanged are taken from it, factor or multigrid hierarchy and last
 * solution; @previous keeps only what was not taken. With @iterative the components built
 * anew use multigrid, no factorisation (a brush stroke: each dab changes one region, whose
 * factorisation would cost more than its solve), each starting from @previous's solution
 * once warm starts are on. */
CreaseDawfSolver *crease_dawf_solver_new_from (const CreaseLabels *labels,
                                               CreaseDawfSolver *previous, gboolean iterative,
                                               GError **error);
/* With @warm, multigrid solves start from the component's last solution instead of 0:
 * fewer cycles during a drag or stroke, to the same tolerance. Off by default, so that a
 * run's result does not depend on the runs before it. */
void crease_dawf_solver_set_warm_starts (CreaseDawfSolver *solver, gboolean warm);
/* With @factorise, a multigrid component of at most 25 000 unknowns that must be solved
 * is factorised by CHOLMOD first and keeps the factor (and its hierarchy, for the next
 * edit's build): for a solver reused across runs, whose BM stays while d0, lambda or the
 * landmarks change. Off by default: a cold run keeps multigrid. */
void crease_dawf_solver_set_factorise (CreaseDawfSolver *solver, gboolean factorise);
/* For the editor once idle: factorises, on a thread of its own and largest first, the
 * multigrid components that a re-solve with factorise set would factorise, and returns at
 * once. Each later solve takes the factors made by then (factorise set or not), and solves
 * a component still in the making by multigrid rather than wait or factorise it twice.
 * @cancellable (nullable) stops the work before its next component; an edit that builds
 * a component anew, or the solver freed, lets go of its factor. */
void crease_dawf_solver_factorise_idle (CreaseDawfSolver *solver, GCancellable *cancellable);
/* The solves that follow check @cancellable (nullable, not referenced: unset it before it
 * goes) between multigrid cycles and between components, and fail with
 * G_IO_ERROR_CANCELLED once it is cancelled; the solver stays usable. */
void crease_dawf_solver_set_cancellable (CreaseDawfSolver *solver, GCancellable *cancellable);

/* TRUE when @labels has the same size and BM as the map the solver was built for. */
gboolean crease_dawf_solver_matches (const CreaseDawfSolver *solver, const CreaseLabels *labels);
gsize crease_dawf_solver_unknowns (const CreaseDawfSolver *solver);
int crease_dawf_solver_components (const CreaseDawfSolver *solver);

/* doc/algorithm.md §5 eqs. 3-6. @sn, @se, @tn: Y planes on the solver's grid; @lambda: per-pixel
 * lambda(i,j) (crease_lambda_map), read on BM only. Writes Y_te into @y_out: tn outside
 * BM, the least-squares solution on BM. All arrays width * height floats. A component
 * whose right-hand side is one of its last two solved, to the bit, is given that solution
 * again (the same a solve would give: a multigrid solution found warm is not given to a
 * solve from 0). */
gboolean crease_dawf_solve (CreaseDawfSolver *solver, const float *sn, const float *se,
                            const float *tn, const float *lambda, float *y_out,
                            GError **error);
/* The same, writing @y_out on BM alone: off BM it holds @tn already (a solve of the same
 * BM and tn wrote it), and the 4 bytes a pixel of the whole grid are not copied again. */
gboolean crease_dawf_solve_on_bm (CreaseDawfSolver *solver, const float *sn, const float *se,
                                  const float *tn, const float *lambda, float *y_out,
                                  GError **error);

G_DEFINE_AUTOPTR_CLEANUP_FUNC (CreaseDawfSolver, crease_dawf_solver_free)

G_END_DECLS
