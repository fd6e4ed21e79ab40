/* SPDX-License-Identifier: GPL-3.0-or-later */
/* doc/algorithm.md §5 region analysis: checks, distance transform, percentiles, lambda_r and
 * lambda_r(d). */
#pragma once

#include "crease-labels.h"

G_BEGIN_DECLS

/* doc/algorithm.md §5: for every pixel with label r > 0, the Euclidean distance to the nearest
 * pixel whose label is not r, pixels beyond the border counting as not r (an edge pixel has d =
 * 1); 0 for pixels outside BM. Exact, linear time. @dist has width * height floats. */
void crease_distance_transform (const CreaseLabels *labels, float *dist);

/* The labels an edit touched, and a box that holds every pixel they have now and had
 * before it: what the _some() functions below make again. */
typedef struct {
  gboolean in[CREASE_MAX_REGIONS];
  CreaseBox box;
} CreaseRegionSet;

/* crease_distance_transform() of the pixels of @set's labels only, and 0 at the unpainted
 * pixels of its box; the rest of @dist is left. A pixel's distance reads only the pixels
 * of its own label, so where the other labels have the pixels they had when @dist was
 * made, @dist is then crease_distance_transform()'s to the bit. */
void crease_distance_transform_some (const CreaseLabels *labels, const CreaseRegionSet *set,
                                     float *dist);

/* Percentile @p (0..100) of @values with linear interpolation between closest ranks
 * (numpy's default). Reorders @values. @n > 0. */
double crease_percentile (float *values, gsize n, double p);
/* crease_percentile() at @p_lo and at @p_hi into @lo and @hi, @values left as they are:
 * the same values (finite ones; a zero's sign may differ) from two passes over them,
 * counting their bits, not a selection over all of them. */
void crease_percentile_pair (const float *values, gsize n, double p_lo, double p_hi,
                             double *lo, double *hi);

/* The same, of @n doubles (timings), in single precision; @values is left as it is.
 * NaN when @n is 0. */
double crease_percentile_of (const double *values, gsize n, double p);

/* doc/algorithm.md §5: lambda_r = CE_t,r / CE_s,r with CE = P95 - P5 of @tn and @sn over region r,
 * for every r present in @labels (others left 1). Where CE_s,r < 1 grey level,
 * lambda_r = 1 and a warning naming the region is added to @warnings (nullable). */
void crease_region_lambdas (const CreaseLabels *labels, const float *sn, const float *tn,
                            double lambda[CREASE_MAX_REGIONS], GPtrArray *warnings);
/* The same for the regions of @set only (all when NULL), the others' lambda left; the
 * warning of each region made (or NULL) replaces @warnings[r]. */
void crease_region_lambdas_some (const CreaseLabels *labels, const float *sn, const float *tn,
                                 const CreaseRegionSet *set, double lambda[CREASE_MAX_REGIONS],
                                 char *warnings[CREASE_MAX_REGIONS]);

/* doc/algorithm.md §5: per pixel lambda(i,j) = lambda_r * sin(pi/2 * d/d0) for d <= d0, lambda_r
 * beyond; d0 = 0 turns attenuation off. 0 outside BM. @out has width * height floats. */
void crease_lambda_map (const CreaseLabels *labels, const float *dist,
                        const double lambda[CREASE_MAX_REGIONS], double d0, float *out);
/* The same for the pixels of @set's labels, and 0 at the unpainted pixels of its box; the
 * rest of @out is left. */
void crease_lambda_map_some (const CreaseLabels *labels, const float *dist,
                             const double lambda[CREASE_MAX_REGIONS], double d0,
                             const CreaseRegionSet *set, float *out);

G_END_DECLS
