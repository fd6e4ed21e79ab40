/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Private to the mesh unit: orientation of three points and whether two segments cross. */
#pragma once

#include "crease-landmarks.h"

G_BEGIN_DECLS

/* Twice the signed area of @a @b @c: positive when they turn counter-clockwise in
 * crease_triangle_area()'s sense. */
double crease_cross3 (const CreasePoint *a, const CreasePoint *b, const CreasePoint *c);

/* Whether segment @a @b crosses segment @c @d. @strict: only at a point inside both
 * (touching or collinear is no crossing); else a point on the other segment's line
 * counts as on its negative side, so that touching may count as crossing. */
gboolean crease_segments_cross (const CreasePoint *a, const CreasePoint *b,
                                const CreasePoint *c, const CreasePoint *d,
                                gboolean strict);

G_END_DECLS
