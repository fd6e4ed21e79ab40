/* SPDX-License-Identifier: GPL-3.0-or-later */
/* The result view's content: two methods compared (any two of DaWF, ERI, VTC and MD;
 * DaWF and ERI at first), either one, the warp only, a split of the two with a divider,
 * an in-place flip between them, and D_src | D_syn heat maps (doc/algorithm.md §7). */
#pragma once

#include "crease-canvas.h"
#include "crease-worker.h"

G_BEGIN_DECLS

typedef enum {
  CREASE_RESULT_FIRST,    /* the pair's first method */
  CREASE_RESULT_SECOND,   /* its second */
  CREASE_RESULT_WARP,
  CREASE_RESULT_SPLIT,
  CREASE_RESULT_DIFFERENCE,
} CreaseResultMode;

typedef struct _CreaseResultView CreaseResultView;

CreaseResultView *crease_result_view_new (CreaseCanvas *canvas);
void crease_result_view_free (CreaseResultView *view);

/* Takes the textures of @reply (leaves the rest). A mode whose textures are not of the
 * result shown (they were not asked for) keeps the pictures on screen until they come. */
void crease_result_view_take (CreaseResultView *view, CreaseWorkerReply *reply);
void crease_result_view_clear (CreaseResultView *view);
/* Marks the picture out of date (dimmed, with @reason, nullable: current again). */
void crease_result_view_set_stale (CreaseResultView *view, const char *reason);
/* The reason given (shown over the picture, or instead of it), or NULL when current. */
const char *crease_result_view_get_stale (CreaseResultView *view);

void crease_result_view_set_mode (CreaseResultView *view, CreaseResultMode mode);
CreaseResultMode crease_result_view_get_mode (CreaseResultView *view);
/* First <-> second in place: swaps the method shown (and the split's sides). */
void crease_result_view_flip (CreaseResultView *view);
gboolean crease_result_view_flipped (CreaseResultView *view);
/* The two methods compared (each one of crease_mappings). */
void crease_result_view_set_pair (CreaseResultView *view, CreaseMethods first,
                                  CreaseMethods second);
/* The method whose picture is shown (the split's left one; WARP in Warp mode). */
CreaseMethods crease_result_view_shown_method (CreaseResultView *view);
void crease_result_view_set_overlay (CreaseResultView *view, gboolean visible, double opacity);
/* The mouth filled from the source (doc/algorithm.md §10) in the result shown, as the
 * worker outlined it (transfer full; nullable: none was filled). */
void crease_result_view_take_mouth (CreaseResultView *view, CreaseMouthOutline *outline);
/* Its outline and a light tint over the result, when asked for. */
void crease_result_view_set_mouth_visible (CreaseResultView *view, gboolean visible);
/* TRUE when the mouth is drawn now: asked for, a mouth filled, the result current (not
 * out of date) and a mode that shows the result's picture (every one but Diff). */
gboolean crease_result_view_mouth_shown (CreaseResultView *view);

/* A frame of the timeline (nullable: none) shown instead of the mode's picture, whole,
 * without the region overlay or the mouth. */
void crease_result_view_set_frame (CreaseResultView *view, GdkTexture *frame);
gboolean crease_result_view_frame_shown (CreaseResultView *view);

/* The textures on screen in the current mode: all a run or crease_worker_show() makes. */
CreaseTextures crease_result_view_needs_now (CreaseResultView *view);
/* ... and those a Flip would put on screen next. */
CreaseTextures crease_result_view_needs_flipped (CreaseResultView *view);
CreaseMethods crease_result_view_shown_methods (CreaseResultView *view);
/* TRUE when the textures the current mode needs are of the result shown. */
gboolean crease_result_view_complete (CreaseResultView *view);
/* A short description of what is on screen, e.g. "DaWF | ERI": of the mode whose
 * pictures are drawn (a mode whose textures are being made is said once they come). */
const char *crease_result_view_describe (CreaseResultView *view);

CreaseResultMode crease_result_mode_from_string (const char *name);
const char *crease_result_mode_to_string (CreaseResultMode mode);

G_DEFINE_AUTOPTR_CLEANUP_FUNC (CreaseResultView, crease_result_view_free)

G_END_DECLS
