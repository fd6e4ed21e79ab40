/* SPDX-License-Identifier: GPL-3.0-or-later */
/* The mesh unit's segment predicates: orientation and crossing, strict or not. */
#include "config.h"

#include "crease-segments.h"

double
crease_cross3 (const CreasePoint *a, const CreasePoint *b, const CreasePoint *c)
{
  return (b->x - a->x) * (c->y - a->y) - (b->y - a->y) * (c->x - a->x);
}

/* Whether @u and @v lie on opposite sides of a line (@strict: neither on it). */
static gboolean
opposite (double u, double v, gboolean strict)
{
  if (strict)
    return (u > 0 && v < 0) || (u < 0 && v > 0);
  return (u > 0) != (v > 0);
}

gboolean
crease_segments_cross (const CreasePoint *a, const CreasePoint *b, const CreasePoint *c,
                       const CreasePoint *d, gboolean strict)
{
  return opposite (crease_cross3 (a, b, c), crease_cross3 (a, b, d), strict)
         && opposite (crease_cross3 (c, d, a), crease_cross3 (c, d, b), strict);
}
