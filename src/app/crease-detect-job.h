/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Automatic landmarks and suggested regions as jobs on GTask threads: inputs copied (or
 * referenced: images are immutable), results owned by the job. */
#pragma once

#include <gtk/gtk.h>

#include "crease-document.h"
#include "crease-suggest.h"

G_BEGIN_DECLS

/* TRUE when built with dlib (HAVE_DETECT). */
gboolean crease_detect_available (void);

typedef struct {
  /* Inputs: the photos to detect on (NULL: skip that role). */
  CreaseImage *image[3];
  gboolean forehead;            /* 79 points instead of 68 */
  /* Results, per role detected: landmarks, or an error. */
  CreaseLandmarks *landmarks[3];
  int n_faces[3];
  GError *error[3];
} CreaseDetectJob;

/* Returns (transfer full) a job detecting on the photos of @doc selected by @roles (a
 * bit per CreaseRole), with the forehead points when any of @doc's landmark sets has
 * them, so that all three keep one count. */
CreaseDetectJob *crease_detect_job_new (CreaseDocument *doc, guint roles);
void crease_detect_job_free (CreaseDetectJob *job);

/* Runs @job (transfer full) on a thread; the model is loaded there on first use. */
void crease_detect_job_run_async (CreaseDetectJob *job, GCancellable *cancellable,
                                  GAsyncReadyCallback callback, gpointer data);
/* Returns (transfer full) the finished job, or NULL when cancelled (@error set). */
CreaseDetectJob *crease_detect_job_finish (GAsyncResult *result, GError **error);

typedef struct {
  /* Inputs */
  CreaseImage *sn, *se;
  CreaseLandmarks *sn_landmarks, *se_landmarks;
  /* Results */
  CreaseSuggestion *suggestion;
  GdkTexture *fill;             /* region colours where suggested */
  GdkTexture *edges;            /* the same on the regions' borders only */
} CreaseSuggestJob;

/* Returns (transfer full) a job on @doc's source pair, or NULL with @error set when a
 * photo or its landmarks are missing (a message naming what to do). */
CreaseSuggestJob *crease_suggest_job_new (CreaseDocument *doc, GError **error);
void crease_suggest_job_free (CreaseSuggestJob *job);
void crease_suggest_job_run_async (CreaseSuggestJob *job, GCancellable *cancellable,
                                   GAsyncReadyCallback callback, gpointer data);
/* Returns (transfer full) the finished job with its suggestion, or NULL with @error set
 * (cancelled, or no suggestion: no change found, bad landmarks). */
CreaseSuggestJob *crease_suggest_job_finish (GAsyncResult *result, GError **error);

/* Returns (transfer full) a map keeping only the pixels of @labels within @width pixels
 * (Chebyshev) of a pixel of another label: the regions' outlines, for display. */
CreaseLabels *crease_labels_edges (const CreaseLabels *labels, int width);

G_DEFINE_AUTOPTR_CLEANUP_FUNC (CreaseDetectJob, crease_detect_job_free)
G_DEFINE_AUTOPTR_CLEANUP_FUNC (CreaseSuggestJob, crease_suggest_job_free)

G_END_DECLS
