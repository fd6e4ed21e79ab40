/* SPDX-License-Identifier: GPL-3.0-or-later */
/* The pipeline worker thread: pending slot with generations, textures built off the main thread. */
#include "config.h"

#include <string.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include "crease-error.h"
#include "crease-reduce.h"
#include "crease-tiles.h"
#include "crease-tsan.h"
#include "crease-worker.h"
#include "crease-worker-private.h"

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
  /* The exact pipeline's factorisation made while idle (crease_pipeline_factorise_idle),
   * after an exact result; under @lock. */
  GCancellable *factorise_cancellable;
  gboolean factorise_wanted;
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
  g_clear_pointer (&reply->mouth, crease_mouth_outline_free);
  g_free (reply);
}

/* The pipelines of the worker thread: exact runs, and reduced previews. */
typedef struct {
  CreasePipeline *exact;
  CreasePipeline *preview;
  CreaseReducer *reducer;
  TextureBases exact_bases, preview_bases;
  Mirror mirror;
} Pipelines;

/* Brings the worker's copy of the map to @request's and lends it to its inputs. The
 * exact pipeline shares it (crease_pipeline_share_labels()): told before each write. */
static void
unpack_labels (Mirror *m, CreasePipeline *exact, Request *request)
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
        {
          crease_pipeline_labels_will_change (exact, m->labels, &request->labels_box);
          crease_labels_put (m->labels, request->labels_data, &request->labels_box);
        }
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

      crease_worker_build_textures (reply, request->textures | on_screen,
                                    bases_of (pipelines, reply->reduction));
      /* In the result's timings, so that its total is all the worker did for it. */
      crease_result_add_timing (reply->result, "textures",
                                (g_get_monotonic_time () - start) / 1000.0);
      g_debug ("textures: %u tiles made in %.2f ms", pipeline == pipelines->exact
               ? pipelines->exact_bases.made : pipelines->preview_bases.made,
               (g_get_monotonic_time () - start) / 1000.0);
      if (reply->reduction > 1)
        expand_geometry (reply->result, &request->inputs, reply->reduction);
      reply->mouth = crease_worker_mouth_outline (reply->result->mouth_mask,
                                                  reply->result->frame_x,
                                                  reply->result->frame_y, reply->reduction);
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
      crease_worker_build_textures (reply, request->textures | on_screen,
                                    bases_of (pipelines, reply->reduction));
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
  crease_worker_build_textures (reply, textures, b);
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

/* Called with the lock held, with no request pending: a re-solve's factorisation, on a
 * thread of its own; the next request stops it (crease_worker_submit()). */
static void
factorise_idle (CreaseWorker *self, Pipelines *pipelines)
{
  self->factorise_wanted = FALSE;
  g_clear_object (&self->factorise_cancellable);
  self->factorise_cancellable = g_cancellable_new ();
  crease_pipeline_factorise_idle (pipelines->exact, self->factorise_cancellable);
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

  crease_pipeline_share_labels (pipelines.exact);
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

      if (self->factorise_wanted && self->pending == NULL && !self->quit)
        factorise_idle (self, &pipelines);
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

      unpack_labels (&pipelines.mirror, pipelines.exact, request);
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
              self->factorise_wanted = !(reply->flags & CREASE_RUN_PREVIEW);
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
  crease_worker_bases_clear (&pipelines.exact_bases);
  crease_worker_bases_clear (&pipelines.preview_bases);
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
  if (self->factorise_cancellable)
    g_cancellable_cancel (self->factorise_cancellable);
  g_cond_signal (&self->cond);
  crease_mutex_unlock (&self->lock);
  g_thread_join (self->thread);
  g_clear_object (&self->factorise_cancellable);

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
  /* An edit waits for no texture made ahead: that stops within a tile. Nor for the
   * factorisation, on its own thread: stopped before its next component. */
  if (self->idle_cancellable)
    g_cancellable_cancel (self->idle_cancellable);
  if (self->factorise_cancellable)
    g_cancellable_cancel (self->factorise_cancellable);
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
