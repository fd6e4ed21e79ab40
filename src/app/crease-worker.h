/* SPDX-License-Identifier: GPL-3.0-or-later */
/* The pipeline on one long-lived thread: one pending-request slot, latest wins, results
 * and their textures handed to the main thread at high idle priority. */
#pragma once

#include <gtk/gtk.h>

#include "crease-pipeline.h"

G_BEGIN_DECLS

/* What textures a reply brings: the RGB result of a mapping (one bit each), the warp, the
 * heat maps (D_src in the regions, and D_syn of each mapping whose D_SYN bit is set, on
 * one scale) and the region map. */
typedef enum {
  CREASE_TEXTURE_DAWF = 1 << 0,
  CREASE_TEXTURE_ERI = 1 << 1,
  CREASE_TEXTURE_WARP = 1 << 2,
  CREASE_TEXTURE_HEAT = 1 << 3,     /* d_src */
  CREASE_TEXTURE_LABELS = 1 << 4,   /* the region map on the te grid */
  CREASE_TEXTURE_VTC = 1 << 5,
  CREASE_TEXTURE_MD = 1 << 6,
  CREASE_TEXTURE_D_SYN = 1 << 8,    /* shifted by the RGB bit's place: crease_texture_d_syn () */
} CreaseTextures;

/* The RGB bit of one mapping (@method one of crease_mappings), and its D_syn bit. */
CreaseTextures crease_texture_rgb (CreaseMethods method);
CreaseTextures crease_texture_d_syn (CreaseMethods method);

/* The mouth filled from the source (doc/algorithm.md §10) as the result view draws it,
 * made on the worker: its mask's bounding box as an A8 surface (the tint) whose pixel
 * (0, 0) is image pixel (@x, @y), each @scale image pixels wide, and its outline as pixel
 * edges (four floats each: two ends, in image pixels). */
typedef struct {
  cairo_surface_t *tint;
  int x, y, scale;
  GArray *edges;
} CreaseMouthOutline;

void crease_mouth_outline_free (CreaseMouthOutline *outline);

typedef struct {
  guint64 generation;       /* of the result (a textures-only reply: of the result shown) */
  guint64 answers;          /* the newest request this reply answers */
  gboolean textures_only;   /* crease_worker_show(): textures, no result */
  gboolean ahead;           /* ... made while idle, unasked (crease_worker_set_ahead()) */
  CreaseTextures textures;  /* the textures it brings */
  CreaseRunFlags flags;
  int reduction;            /* 1, or the factor a preview was reduced by */
  gint64 submitted_us;      /* g_get_monotonic_time() at submit */
  gint64 finished_us;       /* ... when the result and textures were ready */
  CreaseResult *result;     /* NULL on failure */
  GError *error;
  CreaseRole folded_role;   /* with @folded, after CREASE_ERROR_FOLD */
  GArray *folded;           /* of int landmark indices, or NULL */
  GdkTexture *mapped[CREASE_N_MAPPINGS];   /* by crease_mapping_index () */
  GdkTexture *d_syn[CREASE_N_MAPPINGS];
  GdkTexture *warp, *d_src;
  double heat_scale;        /* grey levels at which the heat maps saturate (in the regions) */
  GdkTexture *labels;
  CreaseMouthOutline *mouth;   /* of the result's mouth mask, NULL when none was filled */
} CreaseWorkerReply;

/* Called on the main thread; @reply (transfer none) is freed after it returns, so steal
 * what you keep (e.g. g_steal_pointer (&reply->result)). */
typedef void (*CreaseWorkerFunc) (CreaseWorkerReply *reply, gpointer data);

typedef struct _CreaseWorker CreaseWorker;

CreaseWorker *crease_worker_new (CreaseWorkerFunc func, gpointer data);
/* Cancels the job in flight, joins the thread and drops any undelivered reply. */
void crease_worker_free (CreaseWorker *worker);

/* Queues a run on a copy of @inputs (a whole region map is shared, and copied on the
 * worker's thread: its holder copies it before writing while it is shared), replacing
 * any request not yet started. An EXACT
 * request also cancels the job in flight; a PREVIEW one lets it finish, so a drag keeps
 * showing results. A PREVIEW runs on the inputs reduced @reduction times (1, 2, 4: what
 * the result view can show at its zoom), on a pipeline of its own, so its caches stay
 * apart from the exact runs'. Returns the request's generation. */
guint64 crease_worker_submit (CreaseWorker *worker, const CreaseInputs *inputs,
                              CreaseMethods methods, CreaseRunFlags flags, int reduction,
                              CreaseTextures textures);
/* The textures the result view shows now: every result and every crease_worker_show()
 * brings these, whatever its request asked (the view may change while a run is under way). */
void crease_worker_set_on_screen (CreaseWorker *worker, CreaseTextures textures);
/* Queues making @textures of @result, the result of @generation shown on the main thread
 * (a view that was not on screen when it came), replacing such a request not yet started;
 * it goes before any pending run. The reply is textures-only, for @generation; when a newer
 * result has been made since, it brings none. @result's pictures are shared by reference.
 * Returns the request's own generation (the reply's @answers). */
guint64 crease_worker_show (CreaseWorker *worker, const CreaseResult *result, guint64 generation,
                            int reduction, CreaseTextures textures);
/* The textures a Flip would show next. Once idle after a result with their methods (a
 * release's run of every method), the worker makes them, as crease_worker_show() would,
 * and sends them as a textures-only reply marked @ahead, which answers no request. Any
 * request stops that work within a tile (a show of what it makes lets it finish). */
void crease_worker_set_ahead (CreaseWorker *worker, CreaseTextures textures);
/* For tests: called on the worker thread before each tile of that idle work, with the
 * generation of the result it is for. */
typedef void (*CreaseWorkerProbe) (guint64 generation, gpointer data);
void crease_worker_set_idle_probe (CreaseWorker *worker, CreaseWorkerProbe probe, gpointer data);
/* Frees @data with @free_func on the worker thread: a full-size result is tens of
 * megabytes whose release (unmapping) would stall the main loop. */
void crease_worker_discard (CreaseWorker *worker, gpointer data, GDestroyNotify free_func);

G_END_DECLS
