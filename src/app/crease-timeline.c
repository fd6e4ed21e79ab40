/* SPDX-License-Identifier: GPL-3.0-or-later */
/* The timeline: the frames made once on a thread, shown as they come, played or scrubbed. */
#include "config.h"

#include <glib/gi18n.h>

#include "crease-animation-job.h"
#include "crease-palette.h"
#include "crease-reduce.h"
#include "crease-timeline.h"

/* The frames the job has made, handed from its thread to the main one. */
typedef struct {
  gatomicrefcount refs;
  GMutex lock;
  GPtrArray *textures;        /* of GdkTexture, in order */
} Shelf;

static Shelf *
shelf_new (void)
{
  Shelf *shelf = g_new0 (Shelf, 1);

  g_atomic_ref_count_init (&shelf->refs);
  g_mutex_init (&shelf->lock);
  shelf->textures = g_ptr_array_new_with_free_func (g_object_unref);
  return shelf;
}

static void
shelf_unref (Shelf *shelf)
{
  if (!g_atomic_ref_count_dec (&shelf->refs))
    return;
  g_ptr_array_unref (shelf->textures);
  g_mutex_clear (&shelf->lock);
  g_free (shelf);
}

struct _CreaseTimeline {
  GtkWidget *play, *scale, *label;
  CreaseTimelineInputs inputs;
  CreaseTimelineShow show;
  CreaseTimelineMoved moved;
  gpointer data;
  int n_frames;
  double fps;
  CreaseAnimationJob *job;
  Shelf *shelf;               /* what the job fills */
  GPtrArray *frames;          /* n_frames slots, NULL until made; NULL before any job */
  int made;                   /* slots filled */
  gboolean playing;           /* asked to play (playback goes over the frames made) */
  guint tick;
  gboolean moving;            /* the playhead moved by playback, not by the user */
  gboolean failed;            /* the label says why there are no frames */
};

/* The sink on the job's thread: each frame a texture; the animation's way back reuses
 * the way out's. */
typedef struct {
  Shelf *shelf;
  int reduction, shrink, n_frames;
  gboolean mirror;
} Sink;

static GdkTexture *
frame_texture (const guint8 *rgb, int width, int height, const Sink *s)
{
  g_autoptr (CreaseImage) image = crease_image_new (width, height, 3);
  gsize n = (gsize) width * height;
  GdkTexture *texture;

  for (gsize i = 0; i < n; i++)
    for (int c = 0; c < 3; c++)
      image->data[c * n + i] = rgb[3 * i + c];
  if (s->shrink > 1)
    {
      g_autoptr (CreaseImage) small = crease_image_reduce (image, s->shrink);

      texture = crease_texture_from_image (small);
    }
  else
    texture = crease_texture_from_image (image);
  if (s->reduction * s->shrink > 1)
    crease_texture_set_reduction (texture, s->reduction * s->shrink);
  return texture;
}

static gboolean
sink_frame (const guint8 *rgb, int width, int height, int index, gpointer data,
            GError **error)
{
  Sink *s = data;
  int mirror = s->n_frames - 1 - index;
  GdkTexture *texture = NULL;

  g_mutex_lock (&s->shelf->lock);
  if (s->mirror && mirror < index && mirror < (int) s->shelf->textures->len)
    texture = g_object_ref (g_ptr_array_index (s->shelf->textures, mirror));
  g_mutex_unlock (&s->shelf->lock);
  if (texture == NULL)
    texture = frame_texture (rgb, width, height, s);
  g_mutex_lock (&s->shelf->lock);
  g_ptr_array_add (s->shelf->textures, texture);
  g_mutex_unlock (&s->shelf->lock);
  return TRUE;
}

static void
sink_free (gpointer data)
{
  Sink *s = data;

  shelf_unref (s->shelf);
  g_free (s);
}

static void
set_label (CreaseTimeline *self, const char *text)
{
  gtk_label_set_text (GTK_LABEL (self->label), text);
}

static void
set_idle_label (CreaseTimeline *self)
{
  g_autofree char *idle = g_strdup_printf (_("%d frames"), self->n_frames);

  set_label (self, idle);
  gtk_widget_set_tooltip_text (self->label, NULL);
  self->failed = FALSE;
}

/* The frame under the playhead, or NULL while it is not made. */
static GdkTexture *
frame_at (CreaseTimeline *self, int frame)
{
  return self->frames && frame < (int) self->frames->len ? self->frames->pdata[frame] : NULL;
}

static void
show_position (CreaseTimeline *self)
{
  int frame = crease_timeline_frame (self);
  g_autofree char *text = NULL;

  if (self->frames == NULL)
    return;
  if (self->made < self->n_frames)
    /* Translators: the playhead's frame while the frames are made: "Frame 3 / 12 (5 made)". */
    text = g_strdup_printf (_("Frame %d / %d (%d made)"), frame + 1, self->n_frames,
                            self->made);
  else
    text = g_strdup_printf (_("Frame %d / %d"), frame + 1, self->n_frames);
  set_label (self, text);
  self->show (self->data, frame_at (self, frame));
}

static void
set_play_icon (CreaseTimeline *self)
{
  gtk_button_set_icon_name (GTK_BUTTON (self->play), self->playing
                            ? "media-playback-pause-symbolic"
                            : "media-playback-start-symbolic");
  gtk_widget_set_tooltip_text (self->play, self->playing ? _("Pause (Space)")
                                                         : _("Play the animation (Space)"));
}

static gboolean
on_tick (gpointer data)
{
  CreaseTimeline *self = data;
  int next = (crease_timeline_frame (self) + 1) % self->n_frames;

  /* Playback waits at the last frame made for the next one. */
  if (frame_at (self, next) == NULL)
    return G_SOURCE_CONTINUE;
  self->moving = TRUE;
  gtk_range_set_value (GTK_RANGE (self->scale), next);
  self->moving = FALSE;
  return G_SOURCE_CONTINUE;
}

static void
start_ticking (CreaseTimeline *self)
{
  if (self->tick == 0 && self->playing && self->made > 0)
    self->tick = g_timeout_add ((guint) (1000 / self->fps), on_tick, self);
}

/* Takes the frames the job has put on the shelf. */
static void
take_frames (CreaseTimeline *self)
{
  int before = self->made;

  if (self->shelf == NULL || self->frames == NULL)
    return;
  g_mutex_lock (&self->shelf->lock);
  while (self->made < (int) self->shelf->textures->len && self->made < self->n_frames)
    {
      self->frames->pdata[self->made] = g_object_ref (self->shelf->textures->pdata[self->made]);
      self->made++;
    }
  g_mutex_unlock (&self->shelf->lock);
  gtk_range_set_fill_level (GTK_RANGE (self->scale), self->made - 1);
  if (self->made > before)
    {
      show_position (self);
      start_ticking (self);
    }
}

static void
on_progress (int done, int n, gpointer data)
{
  CreaseTimeline *self = data;

  take_frames (self);
  if (self->made == 0)
    {
      g_autofree char *text = done == 0 ? g_strdup (_("Making frames: running the method…"))
                              : g_strdup_printf (_("Making frames… %d / %d"), done, n);

      set_label (self, text);
    }
}

static void
on_done (const GError *error, gpointer data)
{
  CreaseTimeline *self = data;

  self->job = NULL;
  take_frames (self);
  g_clear_pointer (&self->shelf, shelf_unref);
  if (error == NULL && self->made == self->n_frames)
    {
      show_position (self);
      return;
    }
  g_clear_handle_id (&self->tick, g_source_remove);
  if (self->frames)
    self->show (self->data, NULL);
  g_clear_pointer (&self->frames, g_ptr_array_unref);
  self->made = 0;
  gtk_range_set_fill_level (GTK_RANGE (self->scale), -1);
  self->playing = FALSE;
  set_play_icon (self);
  set_idle_label (self);
  if (error && !g_error_matches (error, G_IO_ERROR, G_IO_ERROR_CANCELLED))
    {
      g_autofree char *text = g_strdup_printf (_("No frames: %s"), error->message);

      set_label (self, text);
      gtk_widget_set_tooltip_text (self->label, error->message);
      self->failed = TRUE;
    }
}

static CreaseAnimationJob *
start_job (CreaseTimeline *self, CreaseTimelineRun *run, Sink *s)
{
  CreaseAnimationSink sink = { sink_frame, NULL, sink_free, s };

  if (run->sequence_path)
    return crease_animation_job_start_sequence (run->sequence_path, run->track, &run->frames,
                                                &run->inputs, run->method, &sink,
                                                on_progress, on_done, self);
  return crease_animation_job_start (&run->inputs, run->reduction, run->method,
                                     self->n_frames, &sink, on_progress, on_done, self);
}

/* Makes the frames, unless they are made or being made. */
static void
make_frames (CreaseTimeline *self)
{
  CreaseTimelineRun run = { .method = CREASE_METHOD_DAWF, .reduction = 1, .shrink = 1 };
  Sink *s;

  if (self->frames || self->job)
    return;
  crease_inputs_init (&run.inputs);
  if (!self->inputs (self->data, &run))
    {
      crease_inputs_clear (&run.inputs);
      self->playing = FALSE;
      set_play_icon (self);
      return;
    }
  s = g_new0 (Sink, 1);
  s->shelf = shelf_new ();
  s->reduction = run.sequence_path ? 1 : MAX (1, run.reduction);
  s->shrink = run.sequence_path ? MAX (1, run.shrink) : 1;
  s->n_frames = self->n_frames;
  s->mirror = run.sequence_path == NULL;
  self->shelf = s->shelf;
  g_atomic_ref_count_inc (&self->shelf->refs);
  self->frames = g_ptr_array_new_full (self->n_frames, g_object_unref);
  g_ptr_array_set_size (self->frames, self->n_frames);
  self->made = 0;
  gtk_range_set_fill_level (GTK_RANGE (self->scale), -1);
  set_label (self, _("Making frames…"));
  self->job = start_job (self, &run, s);
  crease_inputs_clear (&run.inputs);
}

static void
toggle (CreaseTimeline *self)
{
  self->playing = !self->playing;
  set_play_icon (self);
  if (!self->playing)
    g_clear_handle_id (&self->tick, g_source_remove);
  else
    {
      make_frames (self);
      start_ticking (self);
    }
}

static void
on_value_changed (GtkRange *range, CreaseTimeline *self)
{
  /* The user took the playhead: playback stops where it is put. */
  if (!self->moving && self->playing)
    toggle (self);
  make_frames (self);
  show_position (self);
  if (self->moved)
    self->moved (self->data, crease_timeline_frame (self));
}

static gboolean
on_key (GtkEventControllerKey *keys, guint keyval, guint keycode, GdkModifierType state,
        CreaseTimeline *self)
{
  if (keyval != GDK_KEY_space || (state & (GDK_CONTROL_MASK | GDK_ALT_MASK)))
    return FALSE;
  toggle (self);
  return TRUE;
}

CreaseTimeline *
crease_timeline_new (GtkBox *box, CreaseTimelineInputs inputs, CreaseTimelineShow show,
                     CreaseTimelineMoved moved, gpointer data)
{
  CreaseTimeline *self = g_new0 (CreaseTimeline, 1);
  GtkEventController *keys = gtk_event_controller_key_new ();

  self->inputs = inputs;
  self->show = show;
  self->moved = moved;
  self->data = data;
  self->n_frames = CREASE_TIMELINE_FRAMES;
  self->fps = CREASE_TIMELINE_FPS;
  self->play = gtk_button_new ();
  gtk_widget_set_name (self->play, "timeline-play");
  set_play_icon (self);
  self->scale = gtk_scale_new_with_range (GTK_ORIENTATION_HORIZONTAL, 0,
                                          CREASE_TIMELINE_FRAMES - 1, 1);
  gtk_widget_set_name (self->scale, "timeline-scale");
  gtk_scale_set_draw_value (GTK_SCALE (self->scale), FALSE);
  gtk_range_set_round_digits (GTK_RANGE (self->scale), 0);
  /* The trough fills up to the last frame made. */
  gtk_range_set_show_fill_level (GTK_RANGE (self->scale), TRUE);
  gtk_range_set_restrict_to_fill_level (GTK_RANGE (self->scale), FALSE);
  gtk_range_set_fill_level (GTK_RANGE (self->scale), -1);
  gtk_widget_set_hexpand (self->scale, TRUE);
  gtk_widget_set_tooltip_text (self->scale, _("The frames: drag to see one; the trough fills "
                                              "as they are made"));
  self->label = gtk_label_new (NULL);
  gtk_widget_set_name (self->label, "timeline-label");
  gtk_label_set_width_chars (GTK_LABEL (self->label), 16);
  gtk_label_set_xalign (GTK_LABEL (self->label), 0);
  gtk_label_set_ellipsize (GTK_LABEL (self->label), PANGO_ELLIPSIZE_END);
  set_idle_label (self);
  gtk_box_append (box, self->play);
  gtk_box_append (box, self->scale);
  gtk_box_append (box, self->label);
  g_signal_connect_swapped (self->play, "clicked", G_CALLBACK (toggle), self);
  g_signal_connect (self->scale, "value-changed", G_CALLBACK (on_value_changed), self);
  /* Space on any of the timeline's controls plays or pauses, before the button or the
   * scale sees it. */
  gtk_event_controller_set_propagation_phase (keys, GTK_PHASE_CAPTURE);
  g_signal_connect (keys, "key-pressed", G_CALLBACK (on_key), self);
  gtk_widget_add_controller (GTK_WIDGET (box), keys);
  return self;
}

void
crease_timeline_drop (CreaseTimeline *self)
{
  /* Every edit drops the frames: with none, there is nothing to reset (and each tooltip
   * set asks the display server where the pointer is). */
  if (self->job == NULL && self->shelf == NULL && self->frames == NULL && !self->playing
      && self->tick == 0 && !self->failed)
    return;
  if (self->job)
    crease_animation_job_abandon (self->job);
  self->job = NULL;
  g_clear_pointer (&self->shelf, shelf_unref);
  if (self->frames)
    self->show (self->data, NULL);
  g_clear_pointer (&self->frames, g_ptr_array_unref);
  self->made = 0;
  gtk_range_set_fill_level (GTK_RANGE (self->scale), -1);
  g_clear_handle_id (&self->tick, g_source_remove);
  self->playing = FALSE;
  set_play_icon (self);
  set_idle_label (self);
}

void
crease_timeline_set_length (CreaseTimeline *self, int n_frames, double fps, int frame)
{
  crease_timeline_drop (self);
  self->n_frames = MAX (2, n_frames);
  self->fps = CLAMP (fps, 1, 120);
  set_idle_label (self);
  self->moving = TRUE;
  gtk_range_set_range (GTK_RANGE (self->scale), 0, self->n_frames - 1);
  gtk_range_set_value (GTK_RANGE (self->scale), CLAMP (frame, 0, self->n_frames - 1));
  self->moving = FALSE;
  if (self->moved)
    self->moved (self->data, crease_timeline_frame (self));
}

void
crease_timeline_free (CreaseTimeline *self)
{
  if (self == NULL)
    return;
  if (self->job)
    crease_animation_job_abandon (self->job);
  g_clear_pointer (&self->shelf, shelf_unref);
  g_clear_pointer (&self->frames, g_ptr_array_unref);
  g_clear_handle_id (&self->tick, g_source_remove);
  g_free (self);
}

int
crease_timeline_n_frames (CreaseTimeline *self)
{
  return self->n_frames;
}

double
crease_timeline_fps (CreaseTimeline *self)
{
  return self->fps;
}

gboolean
crease_timeline_playing (CreaseTimeline *self)
{
  return self->playing && self->made > 0;
}

int
crease_timeline_frame (CreaseTimeline *self)
{
  return (int) gtk_range_get_value (GTK_RANGE (self->scale));
}

gboolean
crease_timeline_ready (CreaseTimeline *self)
{
  return self->frames != NULL && self->made == self->n_frames;
}

void
crease_timeline_set_frame (CreaseTimeline *self, int frame)
{
  gtk_range_set_value (GTK_RANGE (self->scale), CLAMP (frame, 0, self->n_frames - 1));
}
