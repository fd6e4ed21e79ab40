/* SPDX-License-Identifier: GPL-3.0-or-later */
/* doc/algorithm.md §5a: the fold-shaped part of D_src (elongated ridges and valleys plus the
 * smooth shading change), without the isotropic texture change (dots, stubble, blotches). */
#pragma once

#include "crease-image.h"
#include "crease-labels.h"

G_BEGIN_DECLS

/* The filter's scales in units of the IOD (so that a 600 px and a 4000 px photo of the
 * same face are filtered alike) and its gate. */
typedef struct {
  double smooth_iod;     /* σ of the smooth part L = G * D */
  double gradient_iod;   /* σ of the blur before the gradients of the structure tensor */
  double tensor_iod;     /* ρ, the structure tensor's integration σ */
  double along_iod;      /* σ of the smoothing along the fold's direction */
  double keep_lo;        /* where the smoothing along keeps less of the band's energy */
  double keep_hi;        /* than lo, nothing is kept; more than hi, all (a smoothstep) */
} CreaseFoldsParams;

void crease_folds_params_init (CreaseFoldsParams *params);

/* D_folds of @d (width × height, D_src on the te grid) into @out: on crease_folds_box(),
 * L + w · S, with L the smooth part, S the rest smoothed along its local orientation (the
 * structure tensor's), and w the share of the rest's local energy that S keeps; @d itself
 * elsewhere (where the solve does not read it). @iod in pixels of this grid. @out may not
 * alias @d. */
void crease_folds_filter (const float *d, int width, int height, const CreaseLabels *labels,
                          double iod, const CreaseFoldsParams *params, float *out);

/* The box crease_folds_filter() filters for @labels: their painted pixels' box widened by
 * the filter's reach, rounded out to a grid of cells of IOD / 4 and clamped to the grid;
 * FALSE when nothing is painted. The filter
 * reads @labels only through it, so a cached D_folds stays exact while it is unchanged. */
gboolean crease_folds_box (const CreaseLabels *labels, double iod,
                           const CreaseFoldsParams *params, CreaseRect *box);

/* crease_folds_filter() on @area (from crease_folds_box(); NULL when nothing is painted). */
void crease_folds_filter_box (const float *d, int width, int height, const CreaseRect *area,
                              double iod, const CreaseFoldsParams *params, float *out);

/* The filter's scratch planes, kept from one filtering to the next by a caller that filters
 * often (a drag): fresh planes cost more to fault in than some of the steps cost. */
typedef struct {
  float *planes;
  gsize len;        /* floats */
  guint8 *need;     /* the pixels the smoothing along is needed on */
  gsize need_len;
  /* The region map's pixels @need was made from (on need_area, widened by need_r): a
   * drag's previews read the same BM, whose need is then made once. */
  guint8 *need_of;
  CreaseRect need_area;
  int need_r;
  CreaseBox painted;  /* the painted pixels' box in need_area */
} CreaseFoldsScratch;

void crease_folds_scratch_clear (CreaseFoldsScratch *scratch);

/* crease_folds_filter_box() with its planes in @scratch (grown as needed): the same bytes.
 * With @read (a map of width × height, or NULL), the output is the same bytes only on its
 * painted pixels and their eight neighbours, all that DaWF and CorD read of it; the steps
 * whose values reach those pixels only from near them (the direction and the smoothing
 * along, most of the cost) run only there, and the rest of @area is left as it comes. */
void crease_folds_filter_box_kept (const float *d, int width, int height,
                                   const CreaseRect *area, double iod,
                                   const CreaseFoldsParams *params, const CreaseLabels *read,
                                   CreaseFoldsScratch *scratch, float *out);

/* crease_folds_filter_box_kept() on @area alone: @d is read and @out written only there
 * (@area not NULL), the same bytes there. */
void crease_folds_filter_box_into (const float *d, int width, int height,
                                   const CreaseRect *area, double iod,
                                   const CreaseFoldsParams *params, const CreaseLabels *read,
                                   CreaseFoldsScratch *scratch, float *out);

G_END_DECLS
