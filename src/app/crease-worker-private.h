/* SPDX-License-Identifier: GPL-3.0-or-later */
/* The worker's textures (crease-worker-textures.c), shared with the worker thread. */
#pragma once

#include "crease-tiles.h"
#include "crease-worker.h"

/* The frame-sized textures the te-grid images are drawn over, made once: F_tn's own,
 * and the heat maps' white (a difference of 0). Kept per pipeline (exact, preview), whose
 * targets differ in size. Each kind of picture has its tiler: a result makes again only
 * the tiles whose pixels changed since the last one, and a result whose picture is the
 * same (a d0 step leaves ERI, VTC, MD and the warp alone) shows the same texture. */
enum {
  TILER_RGB = 0,
  TILER_D_SYN = CREASE_N_MAPPINGS,
  TILER_WARP = 2 * CREASE_N_MAPPINGS,
  TILER_D_SRC,
  TILER_LABELS,
  N_TILERS
};

/* What a method's picture changed since its tiler last made it, from the pipeline's
 * output numbers (CreaseResult.out_serial): the boxes of every output since, or all. */
typedef struct {
  guint64 serial;           /* of the last output seen */
  gboolean all;
  CreaseRect box;           /* width 0: nothing */
} Dirty;

typedef struct {
  CreaseImage *target;      /* a reference, so that the key cannot be reused */
  GdkTexture *target_texture;
  int white_width, white_height;
  GdkTexture *white;
  CreaseTiler *tilers[N_TILERS];
  Dirty dirty[N_TILERS];    /* of the methods' RGB and D_syn tilers */
  guint made;               /* tiles made for the last result */
  CreaseTilerStop stop;     /* of the idle work (a texture made ahead), else NULL */
  gpointer stop_data;
  gboolean stopped;         /* ... and it stopped it */
} TextureBases;

/* Drops every texture and tiler of @b. */
void crease_worker_bases_clear (TextureBases *b);
/* Makes the textures @textures of @reply's result, from the tiles @b keeps. */
void crease_worker_build_textures (CreaseWorkerReply *reply, CreaseTextures textures,
                                   TextureBases *b);
/* The outline of @mask (nullable) on the te grid at (@frame_x, @frame_y) of a target
 * @reduction times smaller than the one shown; NULL when it holds no pixel. */
CreaseMouthOutline *crease_worker_mouth_outline (const CreaseLabels *mask, int frame_x,
                                                 int frame_y, int reduction);
