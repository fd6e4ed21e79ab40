/* SPDX-License-Identifier: GPL-3.0-or-later */
/* The probe of doc/algorithm.md §5a (tests/folds-probe.c). */
#pragma once

#include "crease-pipeline-private.h"

G_BEGIN_DECLS

typedef struct {
  CreaseInputs in;
  CreaseImage *se;          /* F_se as loaded */
  float *ridges, *texture;  /* the additions on F_se's grid */
} Probe;

typedef struct {
  double projection, correlation, texture;
} Figures;

/* The paper's three runs, made once. */
typedef struct {
  float *both, *tex, *rid;
} Paper;

/* The source's pair, with the additions made, onto @target; every λ 1, no flow, the
 * target's lips, luma: the map is linear for --detail all. */
void probe_load (Probe *pr, const char *source, const char *target);
void probe_clear (Probe *pr);
/* The te grid's size, from a warp-only run. */
gsize probe_grid_size (Probe *pr, CreasePipeline *p);
/* D_syn of DaWF with F_se plus the chosen additions. */
float *probe_run (Probe *pr, CreasePipeline *p, CreaseDetailMode detail, gboolean ridges,
                  gboolean texture);
void paper_run (Probe *pr, CreasePipeline *p, Paper *paper);
void paper_clear (Paper *paper);
/* --detail folds against the paper, over the @n pixels of the te grid. */
Figures probe_figures (Probe *pr, CreasePipeline *p, const Paper *paper, gsize n);

G_END_DECLS
