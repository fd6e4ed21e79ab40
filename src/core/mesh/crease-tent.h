/* SPDX-License-Identifier: GPL-3.0-or-later */
/* doc/algorithm.md §13: the tent geometry, Crease's deformation-transfer alternative to
 * eq. 1's per-part box scaling (step 4 of doc/algorithm.md §2). */
#pragma once

#include "crease-landmarks.h"

G_BEGIN_DECLS

/* V_te from V_sn, V_se, V_tn (one size, 68 or 79) by the tent transfer of
 * doc/algorithm.md §13: each landmark's one-ring deformation sn -> se (in the unified
 * frames, the head registered away as in §2) applied to the target's one-ring edges, and
 * the positions solved from all of them by one sparse least-squares system (CHOLMOD),
 * the stable points' centroid kept where V_tn has it. Tents with too few measurable
 * source edges keep their shape across the missing direction and add a warning to
 * @warnings (nullable). Fails as crease_transfer () on unusable sets, and with
 * CREASE_ERROR_FAILED when the system cannot be solved. Closed contours are held apart as
 * crease_transfer () holds them. Returns (transfer full) in F_tn
 * image coordinates. */
CreaseLandmarks *crease_tent_transfer (const CreaseLandmarks *sn, const CreaseLandmarks *se,
                                       const CreaseLandmarks *tn, GPtrArray *warnings,
                                       GError **error);

/* The landmark triangulation the tents are taken from (Delaunay of @tn, corner triangles
 * left out): @n_edges pairs (i < j) of landmark indices, (transfer full, g_free). */
int *crease_tent_edges (const CreaseLandmarks *tn, int *n_edges);

G_END_DECLS
