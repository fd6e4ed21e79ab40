/* SPDX-License-Identifier: GPL-3.0-or-later */
/* A source sequence read on a thread of its own for the editor: every frame's landmarks
 * detected and smoothed over time as crease-cli sequence does (crease_sequence_track()),
 * a picture of every frame for the source view, and the neutral and key frames. */
#pragma once

#include <gtk/gtk.h>

#include "crease-sequence.h"

G_BEGIN_DECLS

typedef struct {
  char *path;                 /* the folder of frames or the video */
  int n_frames, width, height;
  double fps;                 /* 0 when the sequence does not say (a folder) */
  CreaseTrack *track;         /* the smoothed landmarks */
  GPtrArray *pictures;        /* of GdkTexture, one per frame, reduced when large */
  int neutral, key;           /* from 0, within the sequence */
  CreaseImage *neutral_image, *key_image;
} CreaseSequenceSource;

void crease_sequence_source_free (CreaseSequenceSource *source);

/* Frame @index of @source's sequence, read again (a video is decoded up to it): (transfer
 * full), or NULL with @error set. */
CreaseImage *crease_sequence_source_read (const CreaseSequenceSource *source, int index,
                                          GError **error);

typedef struct _CreaseSequenceJob CreaseSequenceJob;

/* On the main thread: @done frames of @n read and their landmarks detected. */
typedef void (*CreaseSequenceJobProgress) (int done, int n, gpointer data);
/* On the main thread, once: @source (transfer full) or NULL with @error (cancelled:
 * G_IO_ERROR_CANCELLED). */
typedef void (*CreaseSequenceJobDone) (CreaseSequenceSource *source, const GError *error,
                                       gpointer data);

/* TRUE when this build can read sequences in the editor (it has dlib); else FALSE with
 * @error saying what to install. */
gboolean crease_sequence_job_available (GError **error);

/* Starts reading @path, wanting frames @neutral and @key (from 0; clamped to the
 * sequence), with 79 landmarks when @forehead. */
CreaseSequenceJob *crease_sequence_job_start (const char *path, int neutral, int key,
                                              gboolean forehead,
                                              CreaseSequenceJobProgress progress,
                                              CreaseSequenceJobDone done, gpointer data);
/* Stops it between frames; @done is still called, with G_IO_ERROR_CANCELLED. */
void crease_sequence_job_cancel (CreaseSequenceJob *job);
/* Stops it and calls nothing any more. */
void crease_sequence_job_abandon (CreaseSequenceJob *job);

G_DEFINE_AUTOPTR_CLEANUP_FUNC (CreaseSequenceSource, crease_sequence_source_free)

G_END_DECLS
