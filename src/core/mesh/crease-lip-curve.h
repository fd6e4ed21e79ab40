/* SPDX-License-Identifier: GPL-3.0-or-later */
/* doc/algorithm.md §3 and §9: the lips' edges as curves through their landmarks. */
#pragma once

#include "crease-landmarks.h"

G_BEGIN_DECLS

/* The two outer lip arcs, corner to corner in the landmarks' order: 0 the upper
 * (48-54), 1 the lower (54-59, 48). Returns the indices and their count in @n. */
const int *crease_lip_outer_arc (int arc, int *n);
#define CREASE_LIP_N_OUTER_ARCS 2

/* The point at @u in [0, 1] of the segment from landmark index[k] to index[k + 1] of
 * the centripetal Catmull-Rom curve through the @n landmarks @index, its knots spaced
 * by the positions @knots, as a blend sum w[j] * P[which[j]] of four landmarks (the
 * arc's ends are continued by reflection). The blend is linear in the points P: with
 * P = @knots it is that curve, and on any other image the same blend is a smooth
 * curve through that image's landmarks. */
void crease_lip_curve_blend (const CreasePoint *knots, const int *index, int n, int k,
                             double u, int which[4], double w[4]);

/* The blend applied to @points. */
CreasePoint crease_lip_curve_apply (const CreasePoint *points, const int which[4],
                                    const double w[4]);

/* The mouth's opening as the result draws it (doc/algorithm.md §9, §10): the closed
 * ring of the two inner lip arcs (60-64 above, 64-67, 60 below), each the centripetal
 * Catmull-Rom curve through its landmarks with knots spaced by @knots, applied to
 * @points, @per_segment points on each of the 8 segments from 60 round to 67 into @out
 * (room for 8 * @per_segment). Returns the number of points. */
int crease_lip_inner_ring (const CreasePoint *knots, const CreasePoint *points,
                           int per_segment, CreasePoint *out);
#define CREASE_LIP_INNER_SEGMENTS 8

G_END_DECLS
