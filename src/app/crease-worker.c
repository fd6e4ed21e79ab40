/* SPDX-License-Identifier: GPL-3.0-or-later */
/* The pipeline worker thread: pending slot with generations, textures built off the main thread. */
#include "config.h"

#include <string.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include "crease-error.h"
#include "crease-heat.h"
#include "crease-palette.h"
#include "crease-reduce.h"
#include "crease-tiles.h"
#include "crease-tsan.h"
#include "crease-worker.h"

/* A request carries the region map as a change of the worker's own copy of it (Mirror):
 * the whole map (@labels_base 0), or, when the map's log (crease-labels-log.h) says what
 * changed since the map of @labels_base, only the pixels of @labels_box. So a brush dab
 * copies its own rectangle on the main thread, not the frame-sized map. */
typedef struct {
  CreaseInputs inputs;             /* .labels is borrowed from the worker's copy */
  gboolean has_labels;
  CreaseLabels *labels_data;       /* the whole map, or the patch of @labels_box, or NULL */
  CreaseRect labels_box;
  guint64 labels_base, labels_stamp;
  CreaseMethods methods;
  CreaseRunFlags flags;
  int reduction;
  CreaseTextures textures;
  guint64 generation;
  gint64 submitted_us;
  CreaseResult *pictures;          /* crease_worker_show(): the pictures of a result shown */
  guint64 shown;                   /* ... and its generation */
} Request;

struct _CreaseWorker {
  GThread *thread;
  GMutex lock;
  GCond cond;
  Request *pending;
  gboolean quit;
  gboolean running;
  GCancellable *cancellable;   /* of the job in flight */
  guint64 generation;
  GSource *delivery;           /* the undelivered reply, at most one */
  CreaseWorkerReply *undelivered;   /* ... its reply */
  Request *showing;            /* crease_worker_show()'s, not yet started */
  gint on_screen;              /* CreaseTextures, atomic */
  guint64 last_queued;         /* the generation of the last result queued */
  GArray *trash;               /* of Trash, freed on this thread */
  GMainContext *context;
  CreaseWorkerFunc func;
  gpointer data;
  guint64 sent_stamp;          /* the map of the last request (0: not known); under @lock */
  gint ahead;                  /* CreaseTextures to make while idle, atomic */
  /* The idle work: the pictures of the last result, for the textures made ahead of
   * being shown. Worker thread only. */
  CreaseResult *idle_pictures;
  guint64 idle_generation;
  int idle_reduction;
  CreaseTextures idle_built;   /* made of it (or asked for) so far */
  GCancellable *idle_cancellable;   /* of the idle work in flight; under @lock */
  CreaseTextures idle_making;  /* ... what it makes; under @lock */
  CreaseWorkerProbe probe;
  gpointer probe_data;
};

/* The worker thread's copy of the document's region map, brought up to date by each
 * request, and the changes it was given, for the pipelines' own copies. */
typedef struct {
  CreaseLabels *labels;
  guint64 stamp;
  CreaseLabelsLog *log;
} Mirror;

static void
request_free (Request *request)
{
  request->inputs.labels = NULL;
  crease_inputs_clear (&request->inputs);
  g_clear_pointer (&request->labels_data, crease_labels_free);
  g_clear_pointer (&request->pictures, crease_result_free);
  g_free (request);
}

static void
reply_free (gpointer data)
{
  CreaseWorkerReply *reply = data;

  g_clear_pointer (&reply->result, crease_result_free);
  g_clear_error (&reply->error);
  g_clear_pointer (&reply->folded, g_array_unref);
  for (int k = 0; k < CREASE_N_MAPPINGS; k++)
    {
      g_clear_object (&reply->mapped[k]);
      g_clear_object (&reply->d_syn[k]);
    }
  g_clear_object (&reply->warp);
  g_clear_object (&reply->d_src);
  g_clear_object (&reply->labels);
  g_free (reply);
}

static void
mark_reduced (GdkTexture *texture, int reduction)
{
  if (texture != NULL && reduction > 1)
    crease_texture_set_reduction (texture, reduction);
}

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

static void
texture_bases_clear (TextureBases *b)
{
  g_clear_pointer (&b->target, crease_image_unref);
  g_clear_object (&b->target_texture);
  g_clear_object (&b->white);
  for (int i = 0; i < N_TILERS; i++)
    g_clear_pointer (&b->tilers[i], crease_tiler_free);
  memset (b->dirty, 0, sizeof b->dirty);
}

static void
dirty_add (Dirty *d, const CreaseRect *box)
{
  if (box->width > 0 && d->box.width == 0)
    d->box = *box;
  else if (box->width > 0)
    {
      int x0 = MIN (d->box.x, box->x), y0 = MIN (d->box.y, box->y);
      int x1 = MAX (d->box.x + d->box.width, box->x + box->width);
      int y1 = MAX (d->box.y + d->box.height, box->y + box->height);

      d->box = (CreaseRect) { x0, y0, x1 - x0, y1 - y0 };
    }
}

/* An output seen (@serial, its change @box); out of order or unnumbered: all of it. */
static void
dirty_note (Dirty *d, guint64 serial, const CreaseRect *box)
{
  if (serial != 0 && serial == d->serial)
    return;
  if (serial == 0 || serial != d->serial + 1)
    d->all = TRUE;
  else
    dirty_add (d, box);
  d->serial = serial;
}

/* The box to make again (NULL: all), and nothing left to make. */
static const CreaseRect *
dirty_take (Dirty *d, CreaseRect *box)
{
  gboolean all = d->all;

  *box = d->box;
  d->all = FALSE;
  d->box = (CreaseRect) { 0, 0, 0, 0 };
  return all ? NULL : box;
}

static CreaseTiler *
tiler_of (TextureBases *b, int slot)
{
  if (b->tilers[slot] == NULL)
    b->tilers[slot] = crease_tiler_new ();
  crease_tiler_set_stop (b->tilers[slot], b->stop, b->stop_data);
  return b->tilers[slot];
}

/* A box taken that was not made after all (stopped): to make next time, with what
 * changed since. */
static void
dirty_give_back (Dirty *d, const CreaseRect *taken)
{
  if (taken == NULL)
    d->all = TRUE;
  else
    dirty_add (d, taken);
}

static GdkTexture *
target_base (TextureBases *b, const CreaseResult *r, int reduction)
{
  if (b->target != r->target)
    {
      texture_bases_clear (b);
      b->target = crease_image_ref (r->target);
      b->target_texture = crease_texture_from_image (r->target);
      mark_reduced (b->target_texture, reduction);
    }
  return b->target_texture;
}

static GdkTexture *
white_base (TextureBases *b, const CreaseResult *r, int reduction)
{
  if (b->white == NULL || b->white_width != r->frame_width || b->white_height != r->frame_height)
    {
      g_autoptr (CreaseImage) zero = crease_image_new (r->frame_width, r->frame_height, 1);

      g_clear_object (&b->white);
      b->white = crease_texture_heat (zero, 1.0);
      mark_reduced (b->white, reduction);
      b->white_width = r->frame_width;
      b->white_height = r->frame_height;
    }
  return b->white;
}

/* The result view shows the whole target: the te grid's image over F_tn. A method's
 * tiler is told what changed (@dirty), the others compare the picture with the last. */
static GdkTexture *
maybe_texture (TextureBases *b, const CreaseWorkerReply *reply, CreaseImage *image, int slot,
               Dirty *dirty)
{
  const CreaseResult *r = reply->result;
  GdkTexture *base, *texture;
  CreaseRect box;

  if (image == NULL || b->stopped)
    return NULL;
  base = target_base (b, r, reply->reduction);
  if (dirty != NULL)
    {
      const CreaseRect *within = dirty_take (dirty, &box);

      texture = crease_tiler_image_in (tiler_of (b, slot), base, image, r->frame_x, r->frame_y,
                                       within);
      if (texture == NULL)
        dirty_give_back (dirty, within);
    }
  else
    texture = crease_tiler_image (tiler_of (b, slot), base, image, r->frame_x, r->frame_y);
  b->made += crease_tiler_get_made (b->tilers[slot]);
  b->stopped |= texture == NULL;
  return texture;
}

static GdkTexture *
heat_texture (TextureBases *b, const CreaseWorkerReply *reply, CreaseImage *image,
              double scale, int slot, Dirty *dirty)
{
  const CreaseResult *r = reply->result;
  GdkTexture *base, *texture;
  CreaseRect box;

  if (b->stopped)
    return NULL;
  base = white_base (b, r, reply->reduction);
  if (dirty != NULL)
    {
      const CreaseRect *within = dirty_take (dirty, &box);

      texture = crease_tiler_heat_in (tiler_of (b, slot), base, image, scale, r->frame_x,
                                      r->frame_y, within);
      if (texture == NULL)
        dirty_give_back (dirty, within);
    }
  else
    texture = crease_tiler_heat (tiler_of (b, slot), base, image, scale, r->frame_x, r->frame_y);
  b->made += crease_tiler_get_made (b->tilers[slot]);
  b->stopped |= texture == NULL;
  return texture;
}

CreaseTextures
crease_texture_rgb (CreaseMethods method)
{
  switch (method)
    {
    case CREASE_METHOD_DAWF: return CREASE_TEXTURE_DAWF;
    case CREASE_METHOD_ERI: return CREASE_TEXTURE_ERI;
    case CREASE_METHOD_VTC: return CREASE_TEXTURE_VTC;
    case CREASE_METHOD_MD: return CREASE_TEXTURE_MD;
    case CREASE_METHOD_WARP:
    default: return 0;
    }
}

CreaseTextures
crease_texture_d_syn (CreaseMethods method)
{
  return (CreaseTextures) ((guint) crease_texture_rgb (method) * CREASE_TEXTURE_D_SYN);
}

static void
build_textures (CreaseWorkerReply *reply, CreaseTextures textures, TextureBases *b)
{
  const CreaseResult *r = reply->result;
  double scale = 1;

  b->made = 0;
  if ((textures & CREASE_TEXTURE_HEAT) && r->d_src)
    {
      /* D_src in the regions, as the comparison sheet shows it; one scale for it and
       * every D_syn, so that they compare by colour. */
      g_autoptr (CreaseImage) in_regions = crease_heat_in_regions (r->d_src, r->labels, &scale);

      reply->heat_scale = scale;
      reply->d_src = heat_texture (b, reply, in_regions, scale, TILER_D_SRC, NULL);
      reply->textures |= CREASE_TEXTURE_HEAT;
    }
  for (int k = 0; k < CREASE_N_MAPPINGS; k++)
    {
      CreaseImage *rgb, *d_syn;

      crease_result_method (r, crease_mappings[k], &rgb, &d_syn, NULL, NULL);
      /* Seen whether made or not: a view shown later knows what changed since it was. */
      if (rgb)
        dirty_note (&b->dirty[TILER_RGB + k], r->out_serial[k], &r->out_changed[k]);
      if (d_syn)
        dirty_note (&b->dirty[TILER_D_SYN + k], r->out_serial[k], &r->out_changed[k]);
      if (rgb && (textures & crease_texture_rgb (crease_mappings[k])))
        {
          reply->mapped[k] = maybe_texture (b, reply, rgb, TILER_RGB + k, &b->dirty[TILER_RGB + k]);
          reply->textures |= crease_texture_rgb (crease_mappings[k]);
        }
      if (reply->d_src && d_syn && (textures & crease_texture_d_syn (crease_mappings[k])))
        {
          reply->d_syn[k] = heat_texture (b, reply, d_syn, scale, TILER_D_SYN + k,
                                          &b->dirty[TILER_D_SYN + k]);
          reply->textures |= crease_texture_d_syn (crease_mappings[k]);
        }
      mark_reduced (reply->mapped[k], reply->reduction);
      mark_reduced (reply->d_syn[k], reply->reduction);
    }
  if (r->warp && (textures & CREASE_TEXTURE_WARP))
    {
      reply->warp = maybe_texture (b, reply, r->warp, TILER_WARP, NULL);
      reply->textures |= CREASE_TEXTURE_WARP;
    }
  if ((textures & CREASE_TEXTURE_LABELS) && r->labels)
    {
      reply->textures |= CREASE_TEXTURE_LABELS;
      reply->labels = crease_tiler_labels (tiler_of (b, TILER_LABELS), r->labels, r->frame_x,
                                           r->frame_y, r->frame_width, r->frame_height);
      b->made += crease_tiler_get_made (b->tilers[TILER_LABELS]);
    }
  mark_reduced (reply->warp, reply->reduction);
  mark_reduced (reply->d_src, reply->reduction);
  mark_reduced (reply->labels, reply->reduction);
}

/* The pipelines of the worker thread: exact runs, and reduced previews. */
typedef struct {
  CreasePipeline *exact;
  CreasePipeline *preview;
  CreaseReducer *reducer;
  TextureBases exact_bases, preview_bases;
  Mirror mirror;
} Pipelines;

/* Brings the worker's copy of the map to @request's and lends it to its inputs. */
static void
unpack_labels (Mirror *m, Request *request)
{
  CreaseInputs *in = &request->inputs;

  if (!request->has_labels)
    {
      g_clear_pointer (&m->labels, crease_labels_free);
      m->stamp = 0;
      return;
    }
  if (request->labels_base == 0)
    {
      g_clear_pointer (&m->labels, crease_labels_free);
      m->labels = g_steal_pointer (&request->labels_data);
      /* The document's map: a copy of our own at once, here, so that the document
       * writes its next dab in place instead of copying the map on the main thread. */
      crease_labels_writable (&m->labels);
      if (request->labels_stamp != 0)
        crease_labels_log_add (m->log, request->labels_stamp, NULL);
    }
  else
    {
      /* submit() chose the base as the map held here by now. */
      g_warn_if_fail (m->labels != NULL && m->stamp == request->labels_base);
      if (request->labels_data != NULL)
        crease_labels_put (m->labels, request->labels_data, &request->labels_box);
      if (request->labels_stamp != request->labels_base)
        crease_labels_log_add (m->log, request->labels_stamp, &request->labels_box);
    }
  m->stamp = request->labels_stamp;
  in->labels = m->labels;
  in->labels_stamp = m->stamp;
  in->labels_log = m->stamp != 0 ? m->log : NULL;
}

/* A preview ran on reduced inputs: its landmarks and repairs back in full-size pixels
 * (moved_iod needs no change); an input point no repair moved is the document's own,
 * which the views compare it with to ring the repaired ones. */
static void
expand_geometry (CreaseResult *result, const CreaseInputs *in, int reduction)
{
  if (result->landmarks_te)
    crease_landmarks_expand (result->landmarks_te, reduction);
  for (int i = 0; i < 3; i++)
    if (result->landmarks_used[i] && in->landmarks[i]
        && in->landmarks[i]->n == result->landmarks_used[i]->n)
      crease_landmarks_expand_from (result->landmarks_used[i], in->landmarks[i], reduction);
    else if (result->landmarks_used[i])
      crease_landmarks_expand (result->landmarks_used[i], reduction);
  for (guint k = 0; k < result->repairs->len; k++)
    g_array_index (result->repairs, CreaseRepair, k).moved_px *= reduction;
}

static TextureBases *
bases_of (Pipelines *pipelines, int reduction)
{
  return reduction > 1 ? &pipelines->preview_bases : &pipelines->exact_bases;
}

static CreaseWorkerReply *
run_request (Pipelines *pipelines, Request *request, CreaseTextures on_screen,
             GCancellable *cancellable)
{
  CreaseWorkerReply *reply = g_new0 (CreaseWorkerReply, 1);
  CreasePipeline *pipeline = pipelines->exact;
  CreaseInputs reduced;
  const CreaseInputs *in = &request->inputs;
  gint64 run_start;
  int factor;

  reply->generation = reply->answers = request->generation;
  reply->flags = request->flags;
  reply->submitted_us = request->submitted_us;
  reply->reduction = 1;
  crease_inputs_init (&reduced);
  /* A small face previews less reduced, or not at all: never under the IOD limit. */
  factor = crease_reduction_for (in, request->reduction);
  if ((request->flags & CREASE_RUN_PREVIEW) && factor > 1)
    {
      crease_reducer_reduce (pipelines->reducer, in, factor, &reduced);
      in = &reduced;
      pipeline = pipelines->preview;
      reply->reduction = factor;
    }
  run_start = g_get_monotonic_time ();
  reply->result = crease_pipeline_run (pipeline, in, request->methods, request->flags,
                                       cancellable, &reply->error);
  crease_inputs_clear (&reduced);
  if (reply->result != NULL)
    {
      gint64 start = g_get_monotonic_time ();

      /* What the run spent outside its stages: comparing and copying the inputs (the
       * region map is frame-sized), checks, the result's assembly. */
      crease_result_add_timing (reply->result, "unstaged",
                                MAX (0.0, (start - run_start) / 1000.0
                                          - crease_result_total_ms (reply->result)));

      build_textures (reply, request->textures | on_screen, bases_of (pipelines, reply->reduction));
      /* In the result's timings, so that its total is all the worker did for it. */
      crease_result_add_timing (reply->result, "textures",
                                (g_get_monotonic_time () - start) / 1000.0);
      g_debug ("textures: %u tiles made in %.2f ms", pipeline == pipelines->exact
               ? pipelines->exact_bases.made : pipelines->preview_bases.made,
               (g_get_monotonic_time () - start) / 1000.0);
      if (reply->reduction > 1)
        expand_geometry (reply->result, &request->inputs, reply->reduction);
    }
  else if (g_error_matches (reply->error, CREASE_ERROR, CREASE_ERROR_FOLD))
    {
      const GArray *folded = crease_pipeline_folded (pipeline, &reply->folded_role);

      if (folded != NULL)
        {
          reply->folded = g_array_sized_new (FALSE, FALSE, sizeof (int), folded->len);
          g_array_append_vals (reply->folded, folded->data, folded->len);
        }
    }
  reply->finished_us = g_get_monotonic_time ();
  return reply;
}

/* crease_worker_show()'s request: the textures of the result shown, unless a newer one
 * (@newest) has been made since, which brings the view's textures itself. */
static CreaseWorkerReply *
show_request (Pipelines *pipelines, Request *request, CreaseTextures on_screen, guint64 newest)
{
  CreaseWorkerReply *reply = g_new0 (CreaseWorkerReply, 1);
  gint64 start = g_get_monotonic_time ();

  reply->generation = request->shown;
  reply->answers = request->generation;
  reply->textures_only = TRUE;
  reply->reduction = request->reduction;
  reply->submitted_us = request->submitted_us;
  if (request->shown >= newest)
    {
      reply->result = request->pictures;
      build_textures (reply, request->textures | on_screen, bases_of (pipelines, reply->reduction));
      reply->result = NULL;
      g_debug ("textures of a view shown: %u tiles made in %.2f ms",
               bases_of (pipelines, reply->reduction)->made,
               (g_get_monotonic_time () - start) / 1000.0);
    }
  reply->finished_us = g_get_monotonic_time ();
  return reply;
}

/* Asked before each tile of the idle work: any new request stops it. */
static gboolean
idle_stop (gpointer data)
{
  CreaseWorker *self = data;
  CreaseWorkerProbe probe;
  gpointer probe_data;

  crease_mutex_lock (&self->lock);
  probe = self->probe;
  probe_data = self->probe_data;
  crease_mutex_unlock (&self->lock);
  if (probe != NULL)
    probe (self->idle_generation, probe_data);
  return g_cancellable_is_cancelled (self->idle_cancellable);
}

/* The idle work: @textures of the last result, made before they are shown (a Flip's),
 * as crease_worker_show() would make them. NULL when a request stopped it. */
static CreaseWorkerReply *
idle_request (CreaseWorker *self, Pipelines *pipelines, CreaseTextures textures)
{
  CreaseWorkerReply *reply = g_new0 (CreaseWorkerReply, 1);
  TextureBases *b = bases_of (pipelines, self->idle_reduction);
  gint64 start = g_get_monotonic_time ();

  reply->generation = reply->answers = self->idle_generation;
  reply->textures_only = TRUE;
  reply->ahead = TRUE;
  reply->reduction = self->idle_reduction;
  reply->submitted_us = start;
  reply->result = self->idle_pictures;
  b->stop = idle_stop;
  b->stop_data = self;
  b->stopped = FALSE;
  build_textures (reply, textures, b);
  b->stop = NULL;
  b->stop_data = NULL;
  reply->result = NULL;
  reply->finished_us = g_get_monotonic_time ();
  g_debug ("textures made ahead: %u tiles in %.2f ms%s", b->made,
           (reply->finished_us - start) / 1000.0, b->stopped ? ", stopped" : "");
  if (b->stopped)
    g_clear_pointer (&reply, reply_free);
  return reply;
}

typedef struct {
  CreaseWorker *worker;
  CreaseWorkerReply *reply;
} Delivery;

typedef struct {
  gpointer data;
  GDestroyNotify free_func;
} Trash;

/* Called with the lock held; drops it while freeing. */
static void
empty_trash (CreaseWorker *self)
{
  while (self->trash->len > 0)
    {
      Trash t = g_array_index (self->trash, Trash, self->trash->len - 1);

      g_array_set_size (self->trash, self->trash->len - 1);
      crease_mutex_unlock (&self->lock);
      t.free_func (t.data);
      crease_mutex_lock (&self->lock);
    }
}

void
crease_worker_discard (CreaseWorker *self, gpointer data, GDestroyNotify free_func)
{
  Trash t = { data, free_func };

  if (data == NULL)
    return;
  crease_mutex_lock (&self->lock);
  g_array_append_val (self->trash, t);
  g_cond_signal (&self->cond);
  crease_mutex_unlock (&self->lock);
}

static void
delivery_free (gpointer data)
{
  Delivery *d = data;

  reply_free (d->reply);
  g_free (d);
}

static gboolean
deliver (gpointer data)
{
  Delivery *d = data;
  CreaseWorker *self;

  crease_tsan_acquire (d);
  self = d->worker;
  crease_mutex_lock (&self->lock);
  if (self->delivery == g_main_current_source ())
    {
      g_clear_pointer (&self->delivery, g_source_unref);
      self->undelivered = NULL;
    }
  crease_mutex_unlock (&self->lock);
  self->func (d->reply, self->data);
  return G_SOURCE_REMOVE;
}

/* A textures-only @from into the undelivered @into: its textures when it is of the same
 * result (a view shown since), else only what it answers. */
static void
merge_reply (CreaseWorkerReply *into, CreaseWorkerReply *from)
{
  into->answers = MAX (into->answers, from->answers);
  into->ahead = into->ahead && from->ahead;
  if (from->generation != into->generation)
    return;
  for (int k = 0; k < CREASE_N_MAPPINGS; k++)
    {
      if (from->mapped[k])
        g_set_object (&into->mapped[k], from->mapped[k]);
      if (from->d_syn[k])
        g_set_object (&into->d_syn[k], from->d_syn[k]);
    }
  if (from->warp)
    g_set_object (&into->warp, from->warp);
  if (from->d_src)
    {
      g_set_object (&into->d_src, from->d_src);
      into->heat_scale = from->heat_scale;
    }
  if (from->labels)
    g_set_object (&into->labels, from->labels);
  into->textures |= from->textures;
}

/* Called with the lock held. A reply not yet delivered is replaced: latest wins; a
 * textures-only one is merged into it instead. */
static void
queue_delivery (CreaseWorker *self, CreaseWorkerReply *reply)
{
  Delivery *d;

  if (self->undelivered != NULL && reply->textures_only)
    {
      merge_reply (self->undelivered, reply);
      reply_free (reply);
      return;
    }
  if (self->undelivered != NULL)
    reply->answers = MAX (reply->answers, self->undelivered->answers);
  d = g_new0 (Delivery, 1);

  d->worker = self;
  d->reply = reply;
  /* deliver() runs where the main context dispatches it, an order TSan does not see. */
  crease_tsan_release (d);
  if (self->delivery != NULL)
    {
      g_source_destroy (self->delivery);
      g_source_unref (self->delivery);
    }
  self->delivery = g_idle_source_new ();
  /* Above GDK_PRIORITY_REDRAW: a default idle would wait behind redraws during a drag. */
  g_source_set_priority (self->delivery, G_PRIORITY_HIGH_IDLE);
  g_source_set_callback (self->delivery, deliver, d, delivery_free);
  g_source_set_static_name (self->delivery, "[crease] worker reply");
  g_source_attach (self->delivery, self->context);
  self->undelivered = reply;
}

static gboolean
is_cancelled (const GError *error)
{
  return g_error_matches (error, G_IO_ERROR, G_IO_ERROR_CANCELLED);
}

static CreaseResult *pictures_of (const CreaseResult *r);

/* Called with the lock held. What the idle work would make now: the textures a Flip
 * shows next (crease_worker_set_ahead()), of the last result, not made yet. */
static CreaseTextures
idle_wanted (CreaseWorker *self)
{
  CreaseTextures ahead = (CreaseTextures) g_atomic_int_get (&self->ahead);
  CreaseTextures d_syn = 0, wanted;

  if (self->idle_pictures == NULL)
    return 0;
  for (int k = 0; k < CREASE_N_MAPPINGS; k++)
    d_syn |= crease_texture_d_syn (crease_mappings[k]);
  wanted = ahead & ~self->idle_built & ~CREASE_TEXTURE_LABELS;
  /* A D_syn is made on the scale of D_src's heat map, made with it. */
  if (wanted & d_syn)
    wanted |= ahead & CREASE_TEXTURE_HEAT;
  return wanted;
}

/* Called with the lock held; drops it while working. */
static void
run_idle (CreaseWorker *self, Pipelines *pipelines)
{
  CreaseTextures wanted = idle_wanted (self);
  CreaseWorkerReply *reply;

  if (wanted == 0)
    return;
  self->idle_cancellable = g_cancellable_new ();
  self->idle_making = wanted;
  crease_mutex_unlock (&self->lock);
  reply = idle_request (self, pipelines, wanted);
  crease_mutex_lock (&self->lock);
  self->idle_making = 0;
  g_clear_object (&self->idle_cancellable);
  if (reply == NULL)
    return;
  self->idle_built |= wanted;
  if (reply->textures != 0 && !self->quit)
    queue_delivery (self, reply);
  else
    reply_free (reply);
}

/* Called with the lock held, as @reply of a run asked with @built is queued: the idle
 * work is now of its result (none for a preview's, whose views are not kept). Returns
 * the pictures it replaces, to be freed without the lock. */
static CreaseResult *
idle_follow (CreaseWorker *self, const CreaseWorkerReply *reply, CreaseTextures built)
{
  CreaseResult *old = self->idle_pictures;

  self->idle_pictures = reply->result != NULL && !(reply->flags & CREASE_RUN_PREVIEW)
                        ? pictures_of (reply->result) : NULL;
  self->idle_generation = reply->generation;
  self->idle_reduction = reply->reduction;
  self->idle_built = built;
  return old;
}

static gpointer
worker_thread (gpointer data)
{
  CreaseWorker *self = data;
  Pipelines pipelines = { crease_pipeline_new (), crease_pipeline_new (), crease_reducer_new () };

  pipelines.mirror.log = crease_labels_log_new ();

  /* Below the interface in the scheduler: the main loop must win the CPU. */
  setpriority (PRIO_PROCESS, (id_t) syscall (SYS_gettid), 10);

  crease_mutex_lock (&self->lock);
  for (;;)
    {
      Request *request;
      GCancellable *cancellable;
      CreaseWorkerReply *reply;
      CreaseTextures asked;
      CreaseResult *replaced = NULL;

      while (self->pending == NULL && self->showing == NULL && self->trash->len == 0
             && !self->quit && idle_wanted (self) == 0)
        crease_cond_wait (&self->cond, &self->lock);
      empty_trash (self);
      if (self->quit)
        break;
      if (self->showing != NULL)
        {
          guint64 newest = self->last_queued;

          /* A few milliseconds, before any run: a view shown waits for no run. */
          request = g_steal_pointer (&self->showing);
          asked = request->textures | (CreaseTextures) g_atomic_int_get (&self->on_screen);
          crease_mutex_unlock (&self->lock);
          reply = show_request (&pipelines, request, asked, newest);
          if (request->shown >= newest && request->shown == self->idle_generation)
            self->idle_built |= asked;
          request_free (request);
          crease_mutex_lock (&self->lock);
          queue_delivery (self, reply);
          continue;
        }
      if (self->pending == NULL)
        {
          /* Last: any request waits for no idle work, and stops it (idle_stop). */
          run_idle (self, &pipelines);
          continue;
        }
      request = g_steal_pointer (&self->pending);
      cancellable = g_cancellable_new ();
      self->cancellable = g_object_ref (cancellable);
      self->running = TRUE;
      crease_mutex_unlock (&self->lock);

      unpack_labels (&pipelines.mirror, request);
      asked = request->textures | (CreaseTextures) g_atomic_int_get (&self->on_screen);
      reply = run_request (&pipelines, request, asked, cancellable);
      request_free (request);

      crease_mutex_lock (&self->lock);
      self->running = FALSE;
      g_clear_object (&self->cancellable);
      if (self->quit || g_cancellable_is_cancelled (cancellable) || is_cancelled (reply->error))
        reply_free (reply);
      else
        {
          if (reply->result != NULL)
            {
              self->last_queued = reply->generation;
              replaced = idle_follow (self, reply, asked);
            }
          queue_delivery (self, reply);
        }
      g_object_unref (cancellable);
      if (replaced != NULL)
        {
          crease_mutex_unlock (&self->lock);
          crease_result_free (replaced);
          crease_mutex_lock (&self->lock);
        }
    }
  crease_mutex_unlock (&self->lock);
  g_clear_pointer (&self->idle_pictures, crease_result_free);
  texture_bases_clear (&pipelines.exact_bases);
  texture_bases_clear (&pipelines.preview_bases);
  crease_pipeline_free (pipelines.exact);
  crease_pipeline_free (pipelines.preview);
  crease_reducer_free (pipelines.reducer);
  g_clear_pointer (&pipelines.mirror.labels, crease_labels_free);
  crease_labels_log_free (pipelines.mirror.log);
  return NULL;
}

CreaseWorker *
crease_worker_new (CreaseWorkerFunc func, gpointer data)
{
  CreaseWorker *self = g_new0 (CreaseWorker, 1);

  g_mutex_init (&self->lock);
  g_cond_init (&self->cond);
  self->func = func;
  self->data = data;
  self->context = g_main_context_ref_thread_default ();
  self->trash = g_array_new (FALSE, FALSE, sizeof (Trash));
  self->thread = g_thread_new ("crease-worker", worker_thread, self);
  return self;
}

void
crease_worker_free (CreaseWorker *self)
{
  if (self == NULL)
    return;

  crease_mutex_lock (&self->lock);
  self->quit = TRUE;
  if (self->cancellable)
    g_cancellable_cancel (self->cancellable);
  if (self->idle_cancellable)
    g_cancellable_cancel (self->idle_cancellable);
  g_cond_signal (&self->cond);
  crease_mutex_unlock (&self->lock);
  g_thread_join (self->thread);

  if (self->delivery != NULL)
    {
      g_source_destroy (self->delivery);
      g_source_unref (self->delivery);
    }
  g_clear_pointer (&self->pending, request_free);
  g_clear_pointer (&self->showing, request_free);
  for (guint i = 0; i < self->trash->len; i++)
    g_array_index (self->trash, Trash, i).free_func (g_array_index (self->trash, Trash, i).data);
  g_array_unref (self->trash);
  g_main_context_unref (self->context);
  g_mutex_clear (&self->lock);
  g_cond_clear (&self->cond);
  g_free (self);
}

/* Called with the lock held. The patch of what changed since the map the worker's copy
 * will hold when it takes @request: the replaced pending request's start, else the last
 * request's map. FALSE when the log cannot tell: the whole map is to be sent. */
static gboolean
pack_patch (CreaseWorker *self, const CreaseInputs *in, Request *request)
{
  guint64 base = self->pending ? self->pending->labels_base : self->sent_stamp;
  CreaseRect box;

  if (!crease_labels_log_since (in->labels_log, base, in->labels_stamp, &box))
    return FALSE;
  request->labels_base = base;
  request->labels_box = box;
  if (box.width > 0)
    request->labels_data = crease_labels_crop (in->labels, &box);
  return TRUE;
}

guint64
crease_worker_submit (CreaseWorker *self, const CreaseInputs *inputs, CreaseMethods methods,
                      CreaseRunFlags flags, int reduction, CreaseTextures textures)
{
  Request *request = g_new0 (Request, 1);
  guint64 generation;
  CreaseInputs rest = *inputs;
  gboolean patched;

  g_return_val_if_fail (self != NULL, 0);

  rest.labels = NULL;
  crease_inputs_copy (&rest, &request->inputs);
  request->has_labels = inputs->labels != NULL;
  request->labels_stamp = inputs->labels_stamp;
  request->methods = methods | CREASE_METHOD_WARP;
  request->flags = flags;
  request->reduction = CLAMP (reduction, 1, 8);
  request->textures = textures;
  request->submitted_us = g_get_monotonic_time ();

  crease_mutex_lock (&self->lock);
  patched = inputs->labels == NULL || pack_patch (self, inputs, request);
  if (!patched)
    {
      /* A whole map is right whatever the worker holds by then: shared, and copied on
       * the worker (unpack_labels), not here. */
      request->labels_data = crease_labels_ref (inputs->labels);
    }
  self->sent_stamp = inputs->labels ? inputs->labels_stamp : 0;
  generation = request->generation = ++self->generation;
  g_clear_pointer (&self->pending, request_free);
  self->pending = request;
  if (!(flags & CREASE_RUN_PREVIEW) && self->cancellable)
    g_cancellable_cancel (self->cancellable);
  /* An edit waits for no texture made ahead: that stops within a tile. */
  if (self->idle_cancellable)
    g_cancellable_cancel (self->idle_cancellable);
  g_cond_signal (&self->cond);
  crease_mutex_unlock (&self->lock);
  return generation;
}

void
crease_worker_set_on_screen (CreaseWorker *self, CreaseTextures textures)
{
  g_atomic_int_set (&self->on_screen, (gint) textures);
}

/* New references to @r's pictures and what placing them needs: nothing is copied. */
static CreaseResult *
pictures_of (const CreaseResult *r)
{
  CreaseResult *p = crease_result_new ();
  CreaseImage *const *from[] = { &r->target, &r->warp, &r->dawf, &r->eri, &r->vtc, &r->md,
                                 &r->d_src, &r->d_syn_dawf, &r->d_syn_eri, &r->d_syn_vtc,
                                 &r->d_syn_md };
  CreaseImage **to[] = { &p->target, &p->warp, &p->dawf, &p->eri, &p->vtc, &p->md, &p->d_src,
                         &p->d_syn_dawf, &p->d_syn_eri, &p->d_syn_vtc, &p->d_syn_md };

  p->width = r->width;
  p->height = r->height;
  p->frame_x = r->frame_x;
  p->frame_y = r->frame_y;
  p->frame_width = r->frame_width;
  p->frame_height = r->frame_height;
  p->methods = r->methods;
  memcpy (p->out_serial, r->out_serial, sizeof p->out_serial);
  memcpy (p->out_changed, r->out_changed, sizeof p->out_changed);
  for (guint i = 0; i < G_N_ELEMENTS (to); i++)
    *to[i] = *from[i] ? crease_image_ref (*from[i]) : NULL;
  p->labels = r->labels ? crease_labels_ref (r->labels) : NULL;
  return p;
}

guint64
crease_worker_show (CreaseWorker *self, const CreaseResult *result, guint64 generation,
                    int reduction, CreaseTextures textures)
{
  Request *request = g_new0 (Request, 1);
  guint64 answer;

  g_return_val_if_fail (self != NULL && result != NULL, 0);
  request->pictures = pictures_of (result);
  request->shown = generation;
  request->reduction = reduction;
  request->textures = textures;
  request->submitted_us = g_get_monotonic_time ();
  crease_mutex_lock (&self->lock);
  answer = request->generation = ++self->generation;
  g_clear_pointer (&self->showing, request_free);
  self->showing = request;
  /* Idle work making the view shown goes on: the request then finds it made. */
  if (self->idle_cancellable && (textures & self->idle_making) == 0)
    g_cancellable_cancel (self->idle_cancellable);
  g_cond_signal (&self->cond);
  crease_mutex_unlock (&self->lock);
  return answer;
}

void
crease_worker_set_ahead (CreaseWorker *self, CreaseTextures textures)
{
  if ((CreaseTextures) g_atomic_int_get (&self->ahead) == textures)
    return;
  crease_mutex_lock (&self->lock);
  g_atomic_int_set (&self->ahead, (gint) textures);
  g_cond_signal (&self->cond);
  crease_mutex_unlock (&self->lock);
}

void
crease_worker_set_idle_probe (CreaseWorker *self, CreaseWorkerProbe probe, gpointer data)
{
  crease_mutex_lock (&self->lock);
  self->probe = probe;
  self->probe_data = data;
  crease_mutex_unlock (&self->lock);
}
