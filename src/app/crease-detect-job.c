/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Automatic landmarks (dlib, when built with it) and suggested regions on GTask threads. */
#include "config.h"

#include <glib/gi18n.h>

#include "crease-detect-job.h"
#include "crease-error.h"
#include "crease-palette.h"
#include "crease-tsan.h"
#if HAVE_DETECT
#include "crease-detect.h"
#endif

gboolean
crease_detect_available (void)
{
  return HAVE_DETECT;
}

/* --- Both jobs, on a thread of GTask's pool --- */

/* Runs @thread on @job for @task (taken over), its source tag already set. */
static void
run_job (GTask *task_in, gpointer job, GTaskThreadFunc thread)
{
  g_autoptr (GTask) task = task_in;

  g_task_set_task_data (task, job, NULL);
  /* GTask's thread pool and its return to the main context order nothing TSan sees. */
  crease_tsan_release (task);
  g_task_run_in_thread (task, thread);
}

static gpointer
finish_job (GAsyncResult *result, gpointer tag, GError **error)
{
  GTask *task = G_TASK (result);

  g_return_val_if_fail (g_task_get_source_tag (task) == tag, NULL);
  crease_tsan_acquire (task);
  return g_task_propagate_pointer (task, error);
}

/* --- Landmarks --- */

CreaseDetectJob *
crease_detect_job_new (CreaseDocument *doc, guint roles)
{
  CreaseDetectJob *job = g_new0 (CreaseDetectJob, 1);

  for (int r = 0; r < 3; r++)
    {
      const CreaseLandmarks *lm = crease_document_get_landmarks (doc, r);
      CreaseImage *image = crease_document_get_image (doc, r);

      if (lm != NULL && lm->n == CREASE_N_FULL)
        job->forehead = TRUE;
      if ((roles & (1u << r)) && image != NULL)
        job->image[r] = crease_image_ref (image);
    }
  return job;
}

void
crease_detect_job_free (CreaseDetectJob *job)
{
  if (job == NULL)
    return;
  for (int r = 0; r < 3; r++)
    {
      g_clear_pointer (&job->image[r], crease_image_unref);
      g_clear_pointer (&job->landmarks[r], crease_landmarks_free);
      g_clear_error (&job->error[r]);
    }
  g_free (job);
}

static void
detect_thread (GTask *task, gpointer source, gpointer data, GCancellable *cancellable)
{
  CreaseDetectJob *job = data;
#if HAVE_DETECT
  g_autoptr (GError) error = NULL;
  /* The first call reads the 100 MB model (a second or two): here, off the main loop. */
  CreaseDetector *detector;

  crease_tsan_acquire (task);
  detector = crease_detector_get_default (&error);

  for (int r = 0; r < 3; r++)
    {
      if (job->image[r] == NULL || g_cancellable_is_cancelled (cancellable))
        continue;
      if (detector == NULL)
        job->error[r] = g_error_copy (error);
      else
        job->landmarks[r] = crease_detector_detect (detector, job->image[r], job->forehead,
                                                    &job->n_faces[r], &job->error[r]);
    }
#else
  crease_tsan_acquire (task);
  for (int r = 0; r < 3; r++)
    if (job->image[r] != NULL)
      job->error[r] = g_error_new_literal (CREASE_ERROR, CREASE_ERROR_UNSUPPORTED,
                                           _("Automatic landmarks need dlib: install "
                                             "libdlib-data and rebuild with -Ddetect=enabled"));
#endif
  /* Cancelled, the task frees the job itself (its check-cancellable default). */
  crease_tsan_release (task);
  g_task_return_pointer (task, job, (GDestroyNotify) crease_detect_job_free);
}

void
crease_detect_job_run_async (CreaseDetectJob *job, GCancellable *cancellable,
                             GAsyncReadyCallback callback, gpointer data)
{
  GTask *task = g_task_new (NULL, cancellable, callback, data);

  g_task_set_source_tag (task, crease_detect_job_run_async);
  run_job (task, job, detect_thread);
}

CreaseDetectJob *
crease_detect_job_finish (GAsyncResult *result, GError **error)
{
  return finish_job (result, crease_detect_job_run_async, error);
}

/* --- Suggested regions --- */

CreaseSuggestJob *
crease_suggest_job_new (CreaseDocument *doc, GError **error)
{
  CreaseImage *sn = crease_document_get_image (doc, CREASE_ROLE_SN);
  CreaseImage *se = crease_document_get_image (doc, CREASE_ROLE_SE);
  const CreaseLandmarks *sn_lm = crease_document_get_landmarks (doc, CREASE_ROLE_SN);
  const CreaseLandmarks *se_lm = crease_document_get_landmarks (doc, CREASE_ROLE_SE);
  CreaseSuggestJob *job;

  if (sn == NULL || se == NULL)
    {
      g_set_error_literal (error, CREASE_ERROR, CREASE_ERROR_FAILED,
                           _("Suggesting regions needs the source neutral and source "
                             "expression photos: open them first"));
      return NULL;
    }
  if (sn_lm == NULL || se_lm == NULL)
    {
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_LANDMARKS,
                   _("Suggesting regions needs landmarks on the %s photo: detect them "
                     "(Ctrl+D) or place them with three clicks in its view"),
                   _(crease_role_name (sn_lm == NULL ? CREASE_ROLE_SN : CREASE_ROLE_SE)));
      return NULL;
    }
  job = g_new0 (CreaseSuggestJob, 1);
  job->sn = crease_image_ref (sn);
  job->se = crease_image_ref (se);
  job->sn_landmarks = crease_landmarks_copy (sn_lm);
  job->se_landmarks = crease_landmarks_copy (se_lm);
  return job;
}

void
crease_suggest_job_free (CreaseSuggestJob *job)
{
  if (job == NULL)
    return;
  g_clear_pointer (&job->sn, crease_image_unref);
  g_clear_pointer (&job->se, crease_image_unref);
  g_clear_pointer (&job->sn_landmarks, crease_landmarks_free);
  g_clear_pointer (&job->se_landmarks, crease_landmarks_free);
  g_clear_pointer (&job->suggestion, crease_suggestion_free);
  g_clear_object (&job->fill);
  g_clear_object (&job->edges);
  g_free (job);
}

/* TRUE when (x, y) and every pixel within @w of it in its row have its label. */
static gboolean
row_same (const CreaseLabels *l, int x, int y, int w)
{
  const guint8 *row = l->data + (gsize) y * l->width;

  for (int i = MAX (x - w, 0); i <= MIN (x + w, l->width - 1); i++)
    if (row[i] != row[x])
      return FALSE;
  return TRUE;
}

CreaseLabels *
crease_labels_edges (const CreaseLabels *labels, int width)
{
  int W = labels->width, H = labels->height;
  CreaseLabels *edges = crease_labels_new (W, H);
  g_autofree guint8 *same = g_malloc ((gsize) W * H);

  /* Separable: the square of radius @width around p holds p's label only when each of
   * its rows does (row_same) and has p's label at p's column. */
  for (int y = 0; y < H; y++)
    for (int x = 0; x < W; x++)
      same[(gsize) y * W + x] = row_same (labels, x, y, width);
  for (int y = 0; y < H; y++)
    for (int x = 0; x < W; x++)
      {
        gsize p = (gsize) y * W + x;
        gboolean interior = TRUE;

        if (labels->data[p] == 0)
          continue;
        for (int j = MAX (y - width, 0); j <= MIN (y + width, H - 1) && interior; j++)
          interior = same[(gsize) j * W + x] && labels->data[(gsize) j * W + x] == labels->data[p];
        if (!interior)
          edges->data[p] = labels->data[p];
      }
  return edges;
}

static void
suggest_thread (GTask *task, gpointer source, gpointer data, GCancellable *cancellable)
{
  CreaseSuggestJob *job = data;
  GError *error = NULL;
  g_autoptr (CreaseLabels) edges = NULL;

  crease_tsan_acquire (task);
  job->suggestion = crease_suggest_regions (job->sn, job->sn_landmarks, job->se,
                                            job->se_landmarks, NULL, &error);
  if (job->suggestion == NULL)
    {
      crease_suggest_job_free (job);
      crease_tsan_release (task);
      g_task_return_error (task, error);
      return;
    }
  /* Outlines about 1 px wide on screen at the usual fit of a 1350 px photo. */
  edges = crease_labels_edges (job->suggestion->labels,
                               MAX (1, (job->se->width + job->se->height) / 900));
  job->fill = crease_texture_from_labels (job->suggestion->labels);
  job->edges = crease_texture_from_labels (edges);
  crease_tsan_release (task);
  g_task_return_pointer (task, job, (GDestroyNotify) crease_suggest_job_free);
}

void
crease_suggest_job_run_async (CreaseSuggestJob *job, GCancellable *cancellable,
                              GAsyncReadyCallback callback, gpointer data)
{
  GTask *task = g_task_new (NULL, cancellable, callback, data);

  g_task_set_source_tag (task, crease_suggest_job_run_async);
  run_job (task, job, suggest_thread);
}

CreaseSuggestJob *
crease_suggest_job_finish (GAsyncResult *result, GError **error)
{
  return finish_job (result, crease_suggest_job_run_async, error);
}
