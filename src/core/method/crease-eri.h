/* SPDX-License-Identifier: GPL-3.0-or-later */
/* doc/algorithm.md §6: the Expression Ratio Image baseline. */
#pragma once

#include "crease-labels.h"

G_BEGIN_DECLS

/* Gaussian blur of a @width x @height plane, sigma @sigma, kernel truncated at 4 sigma,
 * borders replicated; sigma = 0 copies. @in and @out may not alias. */
void crease_gaussian_blur (const float *in, float *out, int width, int height, double sigma);
/* The same blur at the pixels of @part alone (inside the plane, @sigma > 0), each value
 * the whole blur's to the bit; @out's other pixels are left as they are. */
void crease_gaussian_blur_part (const float *in, float *out, int width, int height,
                                double sigma, const CreaseBox *part);

/* doc/algorithm.md §6: Y_te = tn * (blur(se) + eps) / (blur(sn) + eps) on BM, tn elsewhere. */
void crease_eri (const CreaseLabels *labels, const float *sn, const float *se, const float *tn,
                 double sigma, double epsilon, float *y_out);

/* The ratio (blur(se) + eps) / (blur(sn) + eps) of crease_eri () on BM, 1 elsewhere and
 * where the denominator is 0: what ERI multiplies tn by, for its rivals (VTC, MD). */
void crease_ratio (const CreaseLabels *labels, const float *sn, const float *se, double sigma,
                   double epsilon, float *ratio);

G_END_DECLS
