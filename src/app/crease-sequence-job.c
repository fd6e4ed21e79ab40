/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Reading a source sequence for the editor on its own thread: crease_sequence_track() with
 * the detector, a picture of each frame on the way. */
#include "config.h"

#include <glib/gi18n.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include "crease-decode.h"
#include "crease-error.h"
#include "crease-palette.h"
#include "crease-reduce.h"
#include "crease-sequence-job.h"
#if HAVE_DETECT
#include "crease-detect.h"
#endif

/* The source view's pictures of a larger frame are made at half size. */
#define PICTURE_FULL_SIZE 1000

struct _CreaseSequenceJob {
  gatomicrefcount refs;        /* the thread's and the owner's */
  char *path;
  int neutral, key;
  gboolean forehead;
  CreaseSequenceJobProgress progress;
  CreaseSequenceJobDone done;
  gpointer data;
  GCancellable *cancellable;
  gboolean abandoned;          /* main thread only */
  int frames_done, n_frames;   /* atomic */
  int progress_queued;         /* atomic */
  CreaseSequenceSource *source;
  GError *error;
};

void
crease_sequence_source_free (CreaseSequenceSource *source)
{
  if (source == NULL)
    return;
  g_free (source->path);
  g_clear_pointer (&source->track, crease_track_free);
  g_clear_pointer (&source->pictures, g_ptr_array_unref);
  g_clear_pointer (&source->neutral_image, crease_image_unref);
  g_clear_pointer (&source->key_image, crease_image_unref);
  g_free (source);
}

CreaseImage *
crease_sequence_source_read (const CreaseSequenceSource *source, int index, GError **error)
{
  g_autoptr (CreaseSequence) sequence = crease_sequence_open_any (source->path, error);

  if (sequence == NULL)
    return NULL;
  if (crease_sequence_n_frames (sequence) != source->n_frames)
    {
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_FORMAT,
                   _("%s has changed since it was opened: open the sequence again"),
                   source->path);
      return NULL;
    }
  return crease_sequence_read (sequence, index, error);
}

gboolean
crease_sequence_job_available (GError **error)
{
#if HAVE_DETECT
  return TRUE;
#else
  g_set_error_literal (error, CREASE_ERROR, CREASE_ERROR_UNSUPPORTED,
                       _("A sequence needs automatic landmarks on every frame, and this "
                         "Crease was built without dlib: install libdlib-dev and "
                         "libdlib-data, then rebuild with -Ddetect=enabled"));
  return FALSE;
#endif
}

static void
job_unref (CreaseSequenceJob *job)
{
  if (!g_atomic_ref_count_dec (&job->refs))
    return;
  g_free (job->path);
  g_clear_object (&job->cancellable);
  g_clear_pointer (&job->source, crease_sequence_source_free);
  g_clear_error (&job->error);
  g_free (job);
}

static gboolean
deliver_progress (gpointer data)
{
  CreaseSequenceJob *job = data;

  g_atomic_int_set (&job->progress_queued, 0);
  if (!job->abandoned && job->progress)
    job->progress (g_atomic_int_get (&job->frames_done), g_atomic_int_get (&job->n_frames),
                   job->data);
  return G_SOURCE_REMOVE;
}

static void
queue_progress (CreaseSequenceJob *job)
{
  if (g_atomic_int_compare_and_exchange (&job->progress_queued, 0, 1))
    {
      g_atomic_ref_count_inc (&job->refs);
      g_idle_add_full (G_PRIORITY_DEFAULT, deliver_progress, job, (GDestroyNotify) job_unref);
    }
}

#if HAVE_DETECT
static GdkTexture *
picture (const CreaseImage *frame)
{
  GdkTexture *texture;
  g_autoptr (CreaseImage) half = NULL;

  if (MAX (frame->width, frame->height) <= PICTURE_FULL_SIZE)
    return crease_texture_from_image (frame);
  half = crease_image_reduce (frame, 2);
  texture = crease_texture_from_image (half);
  crease_texture_set_reduction (texture, 2);
  return texture;
}
#endif

/* crease_sequence_track()'s detector: the frame's landmarks, and its picture on the way. */
static CreaseLandmarks *
detect_frame (const CreaseImage *frame, int index, gpointer data, GError **error)
{
#if HAVE_DETECT
  CreaseSequenceJob *job = data;
  g_autoptr (GError) local = NULL;
  CreaseDetector *detector = crease_detector_get_default (error);
  CreaseLandmarks *landmarks;

  if (detector == NULL)
    return NULL;
  landmarks = crease_detector_detect (detector, frame, job->forehead, NULL, &local);
  if (landmarks == NULL)
    {
      g_set_error (error, local->domain, local->code, _("Frame %d of %s: %s"), index + 1,
                   job->path, local->message);
      return NULL;
    }
  g_ptr_array_add (job->source->pictures, picture (frame));
  g_atomic_int_set (&job->frames_done, index + 1);
  queue_progress (job);
  return landmarks;
#else
  crease_sequence_job_available (error);
  return NULL;
#endif
}

static gboolean
run (CreaseSequenceJob *job)
{
  CreaseSequenceSource *src = job->source;
  g_autoptr (CreaseSequence) sequence = crease_sequence_open_any (job->path, &job->error);

  if (sequence == NULL || !crease_sequence_job_available (&job->error))
    return FALSE;
  src->n_frames = crease_sequence_n_frames (sequence);
  g_atomic_int_set (&job->n_frames, src->n_frames);
  crease_sequence_size (sequence, &src->width, &src->height);
  src->fps = crease_sequence_fps (sequence);
  src->neutral = CLAMP (job->neutral, 0, src->n_frames - 1);
  src->key = CLAMP (job->key, 0, src->n_frames - 1);
  queue_progress (job);
  src->track = crease_sequence_track (sequence, detect_frame, job, CREASE_TRACK_SMOOTH_DEFAULT,
                                      job->cancellable, &job->error);
  if (src->track == NULL)
    return FALSE;
  src->neutral_image = crease_sequence_read (sequence, src->neutral, &job->error);
  src->key_image = src->neutral_image && src->key != src->neutral
                   ? crease_sequence_read (sequence, src->key, &job->error)
                   : src->neutral_image ? crease_image_ref (src->neutral_image) : NULL;
  return src->key_image != NULL;
}

static gboolean
deliver_done (gpointer data)
{
  CreaseSequenceJob *job = data;

  if (!job->abandoned)
    job->done (job->error ? NULL : g_steal_pointer (&job->source), job->error, job->data);
  job->abandoned = TRUE;
  job_unref (job);   /* the owner's */
  return G_SOURCE_REMOVE;
}

static gpointer
job_thread (gpointer data)
{
  CreaseSequenceJob *job = data;

  /* Below the editor's own work, as the pipeline worker is. */
  setpriority (PRIO_PROCESS, (id_t) syscall (SYS_gettid), 10);
  if (!run (job) && job->error == NULL)
    g_set_error_literal (&job->error, G_IO_ERROR, G_IO_ERROR_FAILED, "failed");
  g_idle_add (deliver_done, job);
  job_unref (job);   /* the thread's */
  return NULL;
}

CreaseSequenceJob *
crease_sequence_job_start (const char *path, int neutral, int key, gboolean forehead,
                           CreaseSequenceJobProgress progress, CreaseSequenceJobDone done,
                           gpointer data)
{
  CreaseSequenceJob *job = g_new0 (CreaseSequenceJob, 1);

  g_atomic_ref_count_init (&job->refs);
  g_atomic_ref_count_inc (&job->refs);
  job->path = g_strdup (path);
  job->neutral = neutral;
  job->key = key;
  job->forehead = forehead;
  job->progress = progress;
  job->done = done;
  job->data = data;
  job->cancellable = g_cancellable_new ();
  job->source = g_new0 (CreaseSequenceSource, 1);
  job->source->path = g_strdup (path);
  job->source->pictures = g_ptr_array_new_with_free_func (g_object_unref);
  g_thread_unref (g_thread_new ("crease-sequence", job_thread, job));
  return job;
}

void
crease_sequence_job_cancel (CreaseSequenceJob *job)
{
  g_cancellable_cancel (job->cancellable);
}

void
crease_sequence_job_abandon (CreaseSequenceJob *job)
{
  g_cancellable_cancel (job->cancellable);
  job->abandoned = TRUE;
}
