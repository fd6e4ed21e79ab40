/* SPDX-License-Identifier: GPL-3.0-or-later */
/* An animation made on a thread of its own: crease_animate() on a copy of the inputs,
 * each frame handed to a sink on that thread, progress and the end told on the main one. */
#pragma once

#include <gio/gio.h>

#include "crease-animate.h"
#include "crease-sequence.h"

G_BEGIN_DECLS

typedef struct _CreaseAnimationJob CreaseAnimationJob;

/* What receives the frames, on the job's thread: @frame is crease_animate()'s callback;
 * @finish (nullable) runs after the last frame, on that thread (an encoder's flush and
 * the atomic commit); @free (nullable) frees @data there, whatever the outcome. */
typedef struct {
  CreaseFrameFunc frame;
  gboolean (*finish) (gpointer data, GError **error);
  GDestroyNotify free;
  gpointer data;
} CreaseAnimationSink;

/* On the main thread: @done frames of @n made (0 while the one pipeline run lasts). */
typedef void (*CreaseAnimationProgress) (int done, int n, gpointer data);
/* On the main thread, once, after the sink was freed: @error NULL on success, else why
 * (G_IO_ERROR_CANCELLED after crease_animation_job_cancel()). The job is freed after it
 * returns. */
typedef void (*CreaseAnimationDone) (const GError *error, gpointer data);

/* Starts making @n_frames frames of @method from a copy of @inputs reduced @reduction
 * times (1, 2, 4). Returns the job, which lives until @done has been called, or until
 * crease_animation_job_abandon(). */
CreaseAnimationJob *crease_animation_job_start (const CreaseInputs *inputs, int reduction,
                                                CreaseMethods method, int n_frames,
                                                const CreaseAnimationSink *sink,
                                                CreaseAnimationProgress progress,
                                                CreaseAnimationDone done, gpointer data);
/* Starts making the target's sequence (crease_sequence_synth()): every frame of the
 * sequence at @path (read again on the job's thread) with the smoothed landmarks of
 * @track (copied), neutral and key @frames, onto @target's TN with its landmarks,
 * parameters and the regions painted on the key frame. */
CreaseAnimationJob *crease_animation_job_start_sequence (const char *path,
                                                         const CreaseTrack *track,
                                                         const CreaseSequenceFrames *frames,
                                                         const CreaseInputs *target,
                                                         CreaseMethods method,
                                                         const CreaseAnimationSink *sink,
                                                         CreaseAnimationProgress progress,
                                                         CreaseAnimationDone done,
                                                         gpointer data);
/* Stops it between frames; @done is still called, with G_IO_ERROR_CANCELLED. */
void crease_animation_job_cancel (CreaseAnimationJob *job);
/* Stops it and calls nothing any more: for an owner that goes away. */
void crease_animation_job_abandon (CreaseAnimationJob *job);

G_END_DECLS
