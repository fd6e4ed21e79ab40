/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Private: geometric multigrid-preconditioned CG for the DaWF normal matrix of one component. */
#pragma once

#include <gio/gio.h>

#include "crease-labels.h"

G_BEGIN_DECLS

/* The normal matrix M = AᵀA of doc/algorithm.md §5 on one 8-connected component of BM: 2 per BM
 * neighbour and 1 per known neighbour on the diagonal, -2 per BM neighbour off it. Its
 * multigrid hierarchy (bilinear interpolation, Galerkin coarse stencils, symmetric
 * Gauss-Seidel, a CHOLMOD factor on the coarsest grid) is built once per mask. */
typedef struct _CreaseMultigrid CreaseMultigrid;

/* @bm: width * height, nonzero on BM; @pixels: the component's @n linear pixel indices.
 * Nothing is kept from the arguments.
 * Returns (transfer full), or NULL when the coarsest factorisation fails. */
CreaseMultigrid *crease_multigrid_new (const guint8 *bm, int width, int height,
                                       const int *pixels, int n);
/* The same, from @old (nullable), the hierarchy of a mask whose component had the same
 * pixels as @pixels outside @changed (a box of image pixels, inclusive; empty when the
 * two are the same): its coarse stencils that read nothing inside it are copied. The
 * hierarchy is a fresh build's to the bit. */
CreaseMultigrid *crease_multigrid_new_near (const guint8 *bm, int width, int height,
                                            const int *pixels, int n,
                                            const CreaseMultigrid *old, const CreaseBox *changed);
void crease_multigrid_free (CreaseMultigrid *mg);
/* The number of grids, the finest and the coarsest included. */
int crease_multigrid_levels (const CreaseMultigrid *mg);

/* Solves M x = b (both indexed like @pixels) by preconditioned CG from x = 0 until
 * ‖b - M x‖₂ <= @tolerance · ‖b‖₂. Returns the number of iterations, or -1 when
 * @max_iterations were not enough (x then holds the last iterate). Deterministic. */
int crease_multigrid_solve (CreaseMultigrid *mg, const double *b, double *x,
                            double tolerance, int max_iterations);
/* The same; with @warm from x = @x as given (the last solution of a nearby system), the
 * stop still relative to ‖b‖, so that the answer is as close as from 0 (0 iterations when
 * @x already meets it). @cancellable (nullable) is checked between cycles: -2 when it was
 * cancelled, @x then the last iterate. */
int crease_multigrid_solve_full (CreaseMultigrid *mg, const double *b, double *x, gboolean warm,
                                 GCancellable *cancellable, double tolerance,
                                 int max_iterations);

G_END_DECLS
