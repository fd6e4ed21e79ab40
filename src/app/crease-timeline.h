/* SPDX-License-Identifier: GPL-3.0-or-later */
/* The timeline under the source expression: the animation's frames (neutral -> expression
 * -> back, as crease-cli animate makes them) or a source sequence's frames onto the
 * target (as crease-cli sequence makes them), play/pause and scrubbing. The result view
 * shows the frame under the playhead once it is made; the trough fills as they are. */
#pragma once

#include <gtk/gtk.h>

#include "crease-pipeline.h"
#include "crease-sequence.h"

G_BEGIN_DECLS

#define CREASE_TIMELINE_FRAMES 48   /* crease-cli animate's default */
#define CREASE_TIMELINE_FPS 24

typedef struct _CreaseTimeline CreaseTimeline;

/* What to make the frames of. */
typedef struct {
  CreaseInputs inputs;        /* cleared by the timeline */
  CreaseMethods method;
  int reduction;              /* the animation: its inputs reduced so many times */
  /* A sequence's run instead, when sequence_path is set (transfer none, both): */
  const char *sequence_path;
  const CreaseTrack *track;
  CreaseSequenceFrames frames;
  int shrink;                 /* its frames are shown reduced so many times (1, 2) */
} CreaseTimelineRun;

/* Fills @run (crease_inputs_init'ed) with what to make, or returns FALSE (saying why)
 * when nothing can run yet. */
typedef gboolean (*CreaseTimelineInputs) (gpointer data, CreaseTimelineRun *run);
/* The frame to show over the result (transfer none), or NULL: the result itself. */
typedef void (*CreaseTimelineShow) (gpointer data, GdkTexture *frame);
/* The playhead is at @frame (from 0), or -1 when the frames were dropped. */
typedef void (*CreaseTimelineMoved) (gpointer data, int frame);

/* Builds the timeline's controls into @box. */
CreaseTimeline *crease_timeline_new (GtkBox *box, CreaseTimelineInputs inputs,
                                     CreaseTimelineShow show, CreaseTimelineMoved moved,
                                     gpointer data);
void crease_timeline_free (CreaseTimeline *timeline);
/* The document or what is shown changed: the frames are dropped (made again on the next
 * play or scrub), playback stops and the result is shown again. */
void crease_timeline_drop (CreaseTimeline *timeline);
/* @n_frames frames at @fps (the animation's CREASE_TIMELINE_FRAMES, or a sequence's):
 * the frames are dropped and the playhead goes to @frame. */
void crease_timeline_set_length (CreaseTimeline *timeline, int n_frames, double fps,
                                 int frame);
int crease_timeline_n_frames (CreaseTimeline *timeline);
double crease_timeline_fps (CreaseTimeline *timeline);
gboolean crease_timeline_playing (CreaseTimeline *timeline);
/* The frame under the playhead (from 0), and whether the frames are all made. */
int crease_timeline_frame (CreaseTimeline *timeline);
gboolean crease_timeline_ready (CreaseTimeline *timeline);
/* Moves the playhead to @frame, as a user would. */
void crease_timeline_set_frame (CreaseTimeline *timeline, int frame);

G_END_DECLS
