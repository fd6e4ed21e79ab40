/* SPDX-License-Identifier: GPL-3.0-or-later */
/* doc/algorithm.md §9: how smooth the result's lip lines are, the target's lips seen
 * through the warp. */
#pragma once

#include "crease-mesh.h"

G_BEGIN_DECLS

typedef struct {
  /* The largest turning of the result's lip lines beyond the target's own at the same
   * point, in degrees, over the four lip arcs (outer and inner, upper and lower); 0 when
   * the warp turns them nowhere more than the target's lips turn. */
  double kink_deg;
  int kink_near;     /* the landmark nearest to that point */
  double turn_deg;   /* the largest turning of the result's lip lines */
} CreaseLipLine;

/* The scale of the turning, in eye distances: the angle between the chords to the
 * points this far along the curve on either side. */
#define CREASE_LIP_LINE_SCALE 0.02

/* Measures @to's lip lines: the outer lip arcs of @from's landmarks (a centripetal
 * Catmull-Rom curve through the landmarks of each arc, from corner to corner) carried
 * point by point through the piecewise affine map of @from's mesh onto @to's (the map
 * the result's pixels are sampled by, inverted); the inner arcs as the result draws the
 * opening: when @opening_drawn (the result fills the opened mouth), the curve through
 * each image's inner-lip landmarks (crease_lip_inner_ring()'s, knots from @from), else
 * their polygons. @iod is @from's eye distance. Returns FALSE (and @line's figures NAN)
 * when a sampled point lies in no triangle of @from. */
gboolean crease_lip_line_measure (const CreaseTopology *topology, const CreaseMesh *from,
                                  const CreaseMesh *to, double iod, gboolean opening_drawn,
                                  CreaseLipLine *line);

/* The turning of a curve of @n points at arc length @h either side of each point, in
 * degrees, into @turn (NAN where the curve is shorter than @h on a side). */
void crease_lip_line_turning (const CreasePoint *curve, int n, double h, double *turn);

G_END_DECLS
