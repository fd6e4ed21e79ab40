/* SPDX-License-Identifier: GPL-3.0-or-later */
/* The thread behind the timeline and Export Animation: one crease_animate() run per job,
 * or one crease_sequence_synth() over a source sequence. */
#include "config.h"

#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include "crease-animation-job.h"
#include "crease-decode.h"
#include "crease-error.h"
#include "crease-reduce.h"

struct _CreaseAnimationJob {
  gatomicrefcount refs;        /* the thread's and the owner's */
  CreaseInputs inputs;
  int reduction, n_frames;
  CreaseMethods method;
  CreaseAnimationSink sink;
  char *sequence_path;         /* a sequence's run: its frames, track and frames */
  CreaseTrack *track;
  CreaseSequenceFrames frames;
  CreaseAnimationProgress progress;
  CreaseAnimationDone done;
  gpointer data;
  GCancellable *cancellable;
  gboolean abandoned;          /* main thread only */
  int frames_done;             /* atomic */
  int progress_queued;         /* atomic: an idle is on its way */
  GError *error;
};

static void
job_unref (CreaseAnimationJob *job)
{
  if (!g_atomic_ref_count_dec (&job->refs))
    return;
  crease_inputs_clear (&job->inputs);
  g_free (job->sequence_path);
  g_clear_pointer (&job->track, crease_track_free);
  g_clear_object (&job->cancellable);
  g_clear_error (&job->error);
  g_free (job);
}

static gboolean
deliver_progress (gpointer data)
{
  CreaseAnimationJob *job = data;

  g_atomic_int_set (&job->progress_queued, 0);
  if (!job->abandoned && job->progress)
    job->progress (g_atomic_int_get (&job->frames_done), job->n_frames, job->data);
  return G_SOURCE_REMOVE;
}

static void
queue_progress (CreaseAnimationJob *job)
{
  if (g_atomic_int_compare_and_exchange (&job->progress_queued, 0, 1))
    {
      g_atomic_ref_count_inc (&job->refs);
      g_idle_add_full (G_PRIORITY_DEFAULT, deliver_progress, job, (GDestroyNotify) job_unref);
    }
}

static gboolean
on_frame (const guint8 *rgb, int width, int height, int index, gpointer data, GError **error)
{
  CreaseAnimationJob *job = data;

  if (!job->sink.frame (rgb, width, height, index, job->sink.data, error))
    return FALSE;
  g_atomic_int_set (&job->frames_done, index + 1);
  queue_progress (job);
  return TRUE;
}

static gboolean
deliver_done (gpointer data)
{
  CreaseAnimationJob *job = data;

  if (!job->abandoned)
    job->done (job->error, job->data);
  job->abandoned = TRUE;
  job_unref (job);   /* the owner's */
  return G_SOURCE_REMOVE;
}

/* The sequence's frames onto the target, on one pipeline (as crease-cli sequence). */
static gboolean
run_sequence (CreaseAnimationJob *job, CreasePipeline *pipeline)
{
  g_autoptr (CreaseSequence) sequence = crease_sequence_open_any (job->sequence_path,
                                                                  &job->error);
  CreaseSequenceStats stats;
  gboolean ok;

  if (sequence == NULL)
    return FALSE;
  if (crease_sequence_n_frames (sequence) != job->n_frames)
    {
      g_set_error (&job->error, CREASE_ERROR, CREASE_ERROR_FORMAT,
                   "%s has changed since it was opened: open the sequence again",
                   job->sequence_path);
      return FALSE;
    }
  ok = crease_sequence_synth (pipeline, sequence, job->track, &job->inputs, &job->frames,
                              job->method, on_frame, job, job->cancellable, &stats,
                              &job->error);
  crease_sequence_stats_clear (&stats);
  return ok;
}

static gpointer
job_thread (gpointer data)
{
  CreaseAnimationJob *job = data;
  g_autoptr (CreasePipeline) pipeline = crease_pipeline_new ();
  CreaseInputs reduced;
  CreaseAnimateStats stats;
  gboolean ok = TRUE;

  /* Below the editor's own work, as the pipeline worker is. */
  setpriority (PRIO_PROCESS, (id_t) syscall (SYS_gettid), 10);
  crease_inputs_init (&reduced);
  if (job->sequence_path)
    ok = run_sequence (job, pipeline);
  else if (job->reduction > 1)
    {
      g_autoptr (CreaseReducer) reducer = crease_reducer_new ();

      crease_reducer_reduce (reducer, &job->inputs, job->reduction, &reduced);
    }
  else
    crease_inputs_copy (&job->inputs, &reduced);
  if (job->sequence_path == NULL)
    ok = crease_animate (pipeline, &reduced, job->method, job->n_frames, on_frame, job,
                         job->cancellable, &stats, NULL, &job->error);
  ok = ok && (job->sink.finish == NULL || job->sink.finish (job->sink.data, &job->error));
  if (!ok && job->error == NULL)
    g_set_error_literal (&job->error, G_IO_ERROR, G_IO_ERROR_FAILED, "failed");
  if (job->sink.free)
    job->sink.free (job->sink.data);
  crease_inputs_clear (&reduced);
  g_idle_add (deliver_done, job);
  job_unref (job);   /* the thread's */
  return NULL;
}

/* A job with the caller's reference and the thread's, on a copy of @inputs. */
static CreaseAnimationJob *
job_new (const CreaseInputs *inputs, int reduction, CreaseMethods method, int n_frames,
         const CreaseAnimationSink *sink, CreaseAnimationProgress progress,
         CreaseAnimationDone done, gpointer data)
{
  CreaseAnimationJob *job = g_new0 (CreaseAnimationJob, 1);

  g_atomic_ref_count_init (&job->refs);
  g_atomic_ref_count_inc (&job->refs);
  crease_inputs_init (&job->inputs);
  crease_inputs_copy (inputs, &job->inputs);
  job->reduction = MAX (1, reduction);
  job->method = method;
  job->n_frames = n_frames;
  job->sink = *sink;
  job->progress = progress;
  job->done = done;
  job->data = data;
  job->cancellable = g_cancellable_new ();
  return job;
}

CreaseAnimationJob *
crease_animation_job_start (const CreaseInputs *inputs, int reduction, CreaseMethods method,
                            int n_frames, const CreaseAnimationSink *sink,
                            CreaseAnimationProgress progress, CreaseAnimationDone done,
                            gpointer data)
{
  CreaseAnimationJob *job = job_new (inputs, reduction, method, n_frames, sink, progress,
                                     done, data);

  /* Not joined: the last of the two references frees the job, on either thread. */
  g_thread_unref (g_thread_new ("crease-animation", job_thread, job));
  return job;
}

void
crease_animation_job_cancel (CreaseAnimationJob *job)
{
  g_cancellable_cancel (job->cancellable);
}

void
crease_animation_job_abandon (CreaseAnimationJob *job)
{
  g_cancellable_cancel (job->cancellable);
  job->abandoned = TRUE;
}

CreaseAnimationJob *
crease_animation_job_start_sequence (const char *path, const CreaseTrack *track,
                                     const CreaseSequenceFrames *frames,
                                     const CreaseInputs *target, CreaseMethods method,
                                     const CreaseAnimationSink *sink,
                                     CreaseAnimationProgress progress,
                                     CreaseAnimationDone done, gpointer data)
{
  CreaseAnimationJob *job = job_new (target, 1, method, track->n_frames, sink, progress,
                                     done, data);

  job->sequence_path = g_strdup (path);
  /* The smoothed landmarks, copied: the window keeps its own. */
  job->track = crease_track_new (track->smoothed, track->n_frames);
  job->frames = *frames;
  g_thread_unref (g_thread_new ("crease-sequence-run", job_thread, job));
  return job;
}
