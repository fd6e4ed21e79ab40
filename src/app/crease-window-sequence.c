/* SPDX-License-Identifier: GPL-3.0-or-later */
/* A source sequence as the window's source expression: Open Sequence…, its bar (the
 * neutral and key frames), the timeline over its frames, and its part of the project. */
#include "config.h"

#include <glib/gi18n.h>

#include "crease-error.h"
#include "crease-sequence-job.h"
#include "crease-window-private.h"

/* The source view's frames and the result's are shown at half size above this. */
#define SEQUENCE_FULL_SIZE 1000

struct _CreaseWindowSequence {
  CreaseSequenceSource *source;   /* the sequence opened last, or NULL */
  /* The frames put into the document, CreaseImage (a reference) -> index + 1: the
   * document is on the sequence while its source pair are two of them, which undo and
   * redo keep true. */
  GHashTable *frame_of;
  CreaseSequenceJob *job;
  /* A project waiting for its sequence. */
  char *project_path;
  CreaseProject *project;
  GPtrArray *problems;
  gboolean remember;
  GtkWidget *bar, *label, *neutral, *key, *progress, *stop;
  gboolean updating;              /* the spin buttons set by the window */
};

static CreaseWindowSequence *
state (CreaseWindow *self)
{
  return self->sequence;
}

/* The frame @role of the document is, or -1. */
static int
frame_of (CreaseWindow *self, CreaseRole role)
{
  CreaseImage *image = crease_document_get_image (self->doc, role);
  gpointer index = image ? g_hash_table_lookup (state (self)->frame_of, image) : NULL;

  return GPOINTER_TO_INT (index) - 1;
}

gboolean
_crease_window_sequence_active (CreaseWindow *self)
{
  return state (self)->source != NULL && frame_of (self, CREASE_ROLE_SN) >= 0
         && frame_of (self, CREASE_ROLE_SE) >= 0;
}

static void
remember_frame (CreaseWindow *self, CreaseImage *image, int index)
{
  g_hash_table_insert (state (self)->frame_of, crease_image_ref (image),
                       GINT_TO_POINTER (index + 1));
}

/* --- The bar --- */

static void
set_label (CreaseWindow *self, const char *text)
{
  gtk_label_set_text (GTK_LABEL (state (self)->label), text);
  gtk_widget_set_tooltip_text (state (self)->label, text);
}

/* What the bar says of the frame under the playhead. */
static void
say_frame (CreaseWindow *self, int frame)
{
  CreaseWindowSequence *st = state (self);
  int key = frame_of (self, CREASE_ROLE_SE);
  g_autofree char *name = g_path_get_basename (st->source->path);
  g_autofree char *text = NULL;

  if (frame < 0 || frame == key)
    /* Translators: a source sequence's name, its frame count and its key frame. */
    text = g_strdup_printf (_("%s, %d frames · the key frame %d shown: regions are painted "
                              "here"),
                            name, st->source->n_frames, key + 1);
  else
    text = g_strdup_printf (_("%s, %d frames · frame %d shown; regions and landmarks are "
                              "edited on the key frame %d"),
                            name, st->source->n_frames, frame + 1, key + 1);
  set_label (self, text);
}

static void
show_bar (CreaseWindow *self, gboolean loading)
{
  CreaseWindowSequence *st = state (self);
  gboolean active = _crease_window_sequence_active (self);

  gtk_widget_set_visible (st->bar, loading || active);
  gtk_widget_set_visible (st->stop, loading);
  gtk_widget_set_visible (st->progress, loading);
  gtk_widget_set_sensitive (st->neutral, active && !loading);
  gtk_widget_set_sensitive (st->key, active && !loading);
}

void
_crease_window_sequence_update (CreaseWindow *self)
{
  CreaseWindowSequence *st = state (self);
  gboolean active;
  int n = CREASE_TIMELINE_FRAMES;
  double fps = CREASE_TIMELINE_FPS;

  if (st == NULL || self->timeline == NULL)
    return;
  active = _crease_window_sequence_active (self);
  if (active)
    {
      n = st->source->n_frames;
      fps = st->source->fps > 0 ? st->source->fps : CREASE_TIMELINE_FPS;
      st->updating = TRUE;
      gtk_spin_button_set_range (GTK_SPIN_BUTTON (st->neutral), 1, n);
      gtk_spin_button_set_range (GTK_SPIN_BUTTON (st->key), 1, n);
      gtk_spin_button_set_value (GTK_SPIN_BUTTON (st->neutral), frame_of (self, CREASE_ROLE_SN) + 1);
      gtk_spin_button_set_value (GTK_SPIN_BUTTON (st->key), frame_of (self, CREASE_ROLE_SE) + 1);
      st->updating = FALSE;
    }
  if (crease_timeline_n_frames (self->timeline) != n)
    crease_timeline_set_length (self->timeline, n, fps,
                                active ? frame_of (self, CREASE_ROLE_SE) : 0);
  if (active)
    _crease_window_sequence_moved (self, crease_timeline_frame (self->timeline));
  else
    crease_canvas_set_frame (self->canvas[CREASE_ROLE_SE], NULL);
  if (st->job == NULL)
    show_bar (self, FALSE);
}

void
_crease_window_sequence_moved (CreaseWindow *self, int frame)
{
  CreaseWindowSequence *st = state (self);
  gboolean other;

  if (st == NULL || !_crease_window_sequence_active (self))
    return;
  /* The brush paints on the key frame: it stays shown while the brush is the tool. */
  other = frame >= 0 && frame != frame_of (self, CREASE_ROLE_SE)
          && g_strcmp0 (self->tool, "brush") != 0;
  crease_canvas_set_frame (self->canvas[CREASE_ROLE_SE],
                           other ? st->source->pictures->pdata[frame] : NULL);
  say_frame (self, other ? frame : -1);
}

gboolean
_crease_window_sequence_fill_run (CreaseWindow *self, CreaseTimelineRun *run)
{
  CreaseWindowSequence *st = state (self);
  const CreaseImage *tn = crease_document_get_image (self->doc, CREASE_ROLE_TN);

  if (!_crease_window_sequence_active (self))
    return FALSE;
  run->sequence_path = st->source->path;
  run->track = st->source->track;
  run->frames.neutral = frame_of (self, CREASE_ROLE_SN);
  run->frames.key = frame_of (self, CREASE_ROLE_SE);
  run->shrink = tn && MAX (tn->width, tn->height) > SEQUENCE_FULL_SIZE ? 2 : 1;
  return TRUE;
}

/* --- The neutral and key frames --- */

static CreaseImage *
read_frame (CreaseWindow *self, int index)
{
  g_autoptr (GError) error = NULL;
  CreaseImage *image = crease_sequence_source_read (state (self)->source, index, &error);

  if (image == NULL)
    {
      g_autofree char *text = g_strdup_printf (_("Frame %d not read: %s"), index + 1,
                                               error->message);

      crease_window_show_message (self, text, TRUE);
      return NULL;
    }
  remember_frame (self, image, index);
  return image;
}

static void
on_neutral_changed (GtkSpinButton *spin, CreaseWindow *self)
{
  CreaseWindowSequence *st = state (self);
  int index = gtk_spin_button_get_value_as_int (spin) - 1;
  g_autoptr (CreaseImage) image = NULL;

  if (st->updating || !_crease_window_sequence_active (self)
      || index == frame_of (self, CREASE_ROLE_SN))
    return;
  image = read_frame (self, index);
  if (image)
    crease_document_set_photo (self->doc, CREASE_ROLE_SN, image,
                               st->source->track->smoothed[index], NULL, NULL);
  else
    _crease_window_sequence_update (self);
}

/* Another key frame: the regions go with it, carried as the frames' are. */
static void
on_key_changed (GtkSpinButton *spin, CreaseWindow *self)
{
  CreaseWindowSequence *st = state (self);
  int index = gtk_spin_button_get_value_as_int (spin) - 1, old = frame_of (self, CREASE_ROLE_SE);
  CreaseLandmarks **track = st->source->track->smoothed;
  const CreaseLabels *labels = crease_document_get_labels (self->doc);
  g_autoptr (CreaseImage) image = NULL;
  g_autoptr (CreaseLabels) carried = NULL;
  g_autoptr (GError) error = NULL;

  if (st->updating || !_crease_window_sequence_active (self) || index == old)
    return;
  image = read_frame (self, index);
  if (image && labels && crease_labels_any (labels))
    carried = crease_sequence_carry_labels (labels, track[old], track[index], image->width,
                                            image->height, &error);
  if (image == NULL || (labels && crease_labels_any (labels) && carried == NULL))
    {
      if (error)
        crease_window_show_message (self, error->message, TRUE);
      _crease_window_sequence_update (self);
      return;
    }
  crease_document_begin_group (self->doc);
  crease_document_set_photo (self->doc, CREASE_ROLE_SE, image, track[index], NULL, NULL);
  if (carried)
    crease_document_set_labels (self->doc, carried, NULL);
  crease_document_end_group (self->doc);
  crease_timeline_set_frame (self->timeline, index);
}

/* --- Reading a sequence --- */

static void
on_load_progress (int done, int n, gpointer data)
{
  CreaseWindow *self = data;
  CreaseWindowSequence *st = state (self);
  g_autofree char *text = n == 0 ? g_strdup (_("Reading the sequence…"))
                          : g_strdup_printf (_("Reading the sequence: landmarks of frame %d "
                                               "of %d…"), MIN (done + 1, n), n);

  set_label (self, text);
  gtk_progress_bar_set_fraction (GTK_PROGRESS_BAR (st->progress), n ? (double) done / n : 0);
  gtk_progress_bar_set_text (GTK_PROGRESS_BAR (st->progress), text);
}

static void
start_job (CreaseWindow *self, const char *path, int neutral, int key,
           CreaseSequenceJobDone done)
{
  CreaseWindowSequence *st = state (self);
  const CreaseLandmarks *tn = crease_document_get_landmarks (self->doc, CREASE_ROLE_TN);
  gboolean forehead = tn != NULL && tn->n == CREASE_N_FULL;

  if (st->project && st->project->landmarks[CREASE_ROLE_TN])
    forehead = st->project->landmarks[CREASE_ROLE_TN]->n == CREASE_N_FULL;
  if (st->job)
    crease_sequence_job_abandon (st->job);
  st->job = crease_sequence_job_start (path, neutral, key, forehead, on_load_progress, done,
                                       self);
  on_load_progress (0, 0, self);
  show_bar (self, TRUE);
}

/* Takes @source over as the window's sequence. */
static void
adopt_source (CreaseWindow *self, CreaseSequenceSource *source)
{
  CreaseWindowSequence *st = state (self);

  g_hash_table_remove_all (st->frame_of);
  crease_sequence_source_free (st->source);
  st->source = source;
  remember_frame (self, source->neutral_image, source->neutral);
  remember_frame (self, source->key_image, source->key);
}

static void
on_opened (CreaseSequenceSource *source, const GError *error, gpointer data)
{
  CreaseWindow *self = data;
  CreaseWindowSequence *st = state (self);
  CreaseLandmarks **track;

  st->job = NULL;
  show_bar (self, FALSE);
  if (source == NULL)
    {
      g_autofree char *text = g_strdup_printf (_("Sequence not opened: %s"), error->message);

      if (!g_error_matches (error, G_IO_ERROR, G_IO_ERROR_CANCELLED))
        crease_window_show_message (self, text, TRUE);
      _crease_window_sequence_update (self);
      return;
    }
  adopt_source (self, source);
  track = source->track->smoothed;
  crease_document_begin_group (self->doc);
  crease_document_set_photo (self->doc, CREASE_ROLE_SN, source->neutral_image,
                             track[source->neutral], NULL, NULL);
  crease_document_set_photo (self->doc, CREASE_ROLE_SE, source->key_image,
                             track[source->key], NULL, NULL);
  crease_document_end_group (self->doc);
  _crease_window_sequence_update (self);
}

static void
on_chosen (GtkNativeDialog *dialog, int response, CreaseWindow *self)
{
  g_autoptr (GFile) file = NULL;
  g_autofree char *path = NULL;

  if (response == GTK_RESPONSE_ACCEPT)
    file = gtk_file_chooser_get_file (GTK_FILE_CHOOSER (dialog));
  g_object_unref (dialog);
  if (file == NULL || (path = g_file_get_path (file)) == NULL)
    return;
  _crease_window_remember_folder (self, file);
  /* A frame chosen stands for the folder of frames it is in. */
  if (!g_file_test (path, G_FILE_TEST_IS_DIR)
      && (g_str_has_suffix (path, ".png") || g_str_has_suffix (path, ".PNG")
          || g_str_has_suffix (path, ".jpg") || g_str_has_suffix (path, ".jpeg")
          || g_str_has_suffix (path, ".JPG")))
    {
      char *dir = g_path_get_dirname (path);

      g_free (path);
      path = dir;
    }
  start_job (self, path, 0, 0, on_opened);
}

static void
action_open_sequence (GtkWidget *widget, const char *name, GVariant *param)
{
  CreaseWindow *self = CREASE_WINDOW (widget);
  g_autoptr (GError) error = NULL;
  GtkFileChooserNative *chooser;
  GtkFileFilter *filter;

  if (!crease_sequence_job_available (&error))
    {
      crease_window_show_message (self, error->message, TRUE);
      return;
    }
  chooser = gtk_file_chooser_native_new (_("Open a sequence: a video, or a frame of a folder "
                                           "of frames"), GTK_WINDOW (self),
                                         GTK_FILE_CHOOSER_ACTION_OPEN, _("_Open"), NULL);
  filter = gtk_file_filter_new ();
  gtk_file_filter_set_name (filter, _("Videos and frames"));
  gtk_file_filter_add_mime_type (filter, "video/*");
  gtk_file_filter_add_mime_type (filter, "image/png");
  gtk_file_filter_add_mime_type (filter, "image/jpeg");
  gtk_file_chooser_add_filter (GTK_FILE_CHOOSER (chooser), filter);
  g_object_unref (filter);
  _crease_window_chooser_start (self, chooser);
  gtk_native_dialog_set_modal (GTK_NATIVE_DIALOG (chooser), TRUE);
  g_signal_connect (chooser, "response", G_CALLBACK (on_chosen), self);
  gtk_native_dialog_show (GTK_NATIVE_DIALOG (chooser));
}

static void
on_stop (GtkButton *button, CreaseWindow *self)
{
  if (state (self)->job)
    crease_sequence_job_cancel (state (self)->job);
}

/* --- Projects --- */

void
_crease_window_sequence_fill_project (CreaseWindow *self, CreaseProject *project)
{
  CreaseWindowSequence *st = state (self);

  if (!_crease_window_sequence_active (self))
    return;
  g_free (project->sequence_path);
  project->sequence_path = g_strdup (st->source->path);
  project->sequence_neutral = frame_of (self, CREASE_ROLE_SN);
  project->sequence_key = frame_of (self, CREASE_ROLE_SE);
  g_clear_pointer (&project->image_path[CREASE_ROLE_SN], g_free);
  g_clear_pointer (&project->image_path[CREASE_ROLE_SE], g_free);
}

/* The project's source pair from @source, into @sources: the frames with their smoothed
 * landmarks, the map when it fits the key frame. */
static void
project_sources (CreaseWindow *self, CreaseSequenceSource *source, CreaseInputs *sources)
{
  CreaseWindowSequence *st = state (self);
  const CreaseLabels *labels = st->project->labels;

  sources->image[CREASE_ROLE_SN] = crease_image_ref (source->neutral_image);
  sources->image[CREASE_ROLE_SE] = crease_image_ref (source->key_image);
  sources->landmarks[CREASE_ROLE_SN] = crease_landmarks_copy (source->track->smoothed[source->neutral]);
  sources->landmarks[CREASE_ROLE_SE] = crease_landmarks_copy (source->track->smoothed[source->key]);
  if (labels && labels->width == source->width && labels->height == source->height)
    sources->labels = crease_labels_copy (labels);
  else if (labels)
    g_ptr_array_add (st->problems,
                     g_error_new (CREASE_ERROR, CREASE_ERROR_SIZE_MISMATCH,
                                  _("“%s”: the region map is %d × %d and the sequence's "
                                    "frames %d × %d; it is left out"), st->project_path,
                                  labels->width, labels->height, source->width,
                                  source->height));
  if (source->neutral != st->project->sequence_neutral
      || source->key != st->project->sequence_key)
    g_ptr_array_add (st->problems,
                     g_error_new (CREASE_ERROR, CREASE_ERROR_FORMAT,
                                  _("“%s”: the sequence has %d frames, fewer than its neutral "
                                    "or key frame; the last frame is used"),
                                  st->project_path, source->n_frames));
}

static void
on_project_sequence (CreaseSequenceSource *source, const GError *error, gpointer data)
{
  CreaseWindow *self = data;
  CreaseWindowSequence *st = state (self);
  CreaseInputs sources;
  g_autofree char *path = g_steal_pointer (&st->project_path);

  st->job = NULL;
  show_bar (self, FALSE);
  crease_inputs_init (&sources);
  if (source == NULL)
    g_ptr_array_add (st->problems,
                     g_error_new (CREASE_ERROR, CREASE_ERROR_IO,
                                  _("“%s”: the source sequence was not read (%s); its frames "
                                    "are left out"), path, error->message));
  else
    {
      st->project_path = g_strdup (path);
      project_sources (self, source, &sources);
      g_clear_pointer (&st->project_path, g_free);
      adopt_source (self, source);
    }
  _crease_window_open_read_with (self, path, g_steal_pointer (&st->project),
                                 g_steal_pointer (&st->problems), st->remember,
                                 source ? &sources : NULL);
  crease_inputs_clear (&sources);
  _crease_window_sequence_update (self);
}

gboolean
_crease_window_sequence_open_project (CreaseWindow *self, const char *path,
                                      CreaseProject *project, GPtrArray *problems,
                                      gboolean remember)
{
  CreaseWindowSequence *st = state (self);
  g_autoptr (GError) error = NULL;

  if (project->sequence_path == NULL)
    return FALSE;
  if (!crease_sequence_job_available (&error))
    {
      g_ptr_array_add (problems, g_error_new (CREASE_ERROR, CREASE_ERROR_UNSUPPORTED,
                                              "“%s”: %s", path, error->message));
      return FALSE;
    }
  g_free (st->project_path);
  st->project_path = g_strdup (path);
  g_clear_pointer (&st->project, crease_project_free);
  st->project = project;
  g_clear_pointer (&st->problems, g_ptr_array_unref);
  st->problems = problems;
  st->remember = remember;
  start_job (self, project->sequence_path, project->sequence_neutral, project->sequence_key,
             on_project_sequence);
  return TRUE;
}

/* --- Setup --- */

static GtkWidget *
frame_spin (CreaseWindow *self, GtkBox *bar, const char *label, const char *name,
            const char *tooltip, GCallback changed)
{
  GtkWidget *title = gtk_label_new_with_mnemonic (label);
  GtkWidget *spin = gtk_spin_button_new_with_range (1, 2, 1);

  gtk_widget_set_name (spin, name);
  gtk_widget_set_tooltip_text (spin, tooltip);
  gtk_label_set_mnemonic_widget (GTK_LABEL (title), spin);
  gtk_box_append (bar, title);
  gtk_box_append (bar, spin);
  g_signal_connect (spin, "value-changed", changed, self);
  return spin;
}

void
_crease_window_sequence_class_init (GtkWidgetClass *widget_class)
{
  gtk_widget_class_install_action (widget_class, "win.open-sequence", NULL,
                                   action_open_sequence);
  gtk_widget_class_add_binding_action (widget_class, GDK_KEY_o,
                                       GDK_CONTROL_MASK | GDK_SHIFT_MASK, "win.open-sequence",
                                       NULL);
  gtk_widget_class_add_binding_action (widget_class, GDK_KEY_O,
                                       GDK_CONTROL_MASK | GDK_SHIFT_MASK, "win.open-sequence",
                                       NULL);
}

void
_crease_window_sequence_init (CreaseWindow *self)
{
  CreaseWindowSequence *st = g_new0 (CreaseWindowSequence, 1);
  GtkWidget *parent = gtk_widget_get_parent (self->timeline_box);
  GtkBox *bar = GTK_BOX (gtk_box_new (GTK_ORIENTATION_HORIZONTAL, 6));

  self->sequence = st;
  st->frame_of = g_hash_table_new_full (NULL, NULL, (GDestroyNotify) crease_image_unref, NULL);
  /* Two rows: the frames and the reading's progress, then what is shown. */
  st->bar = gtk_box_new (GTK_ORIENTATION_VERTICAL, 2);
  gtk_widget_set_margin_start (st->bar, 4);
  gtk_widget_set_margin_end (st->bar, 4);
  gtk_widget_set_margin_bottom (st->bar, 2);
  gtk_box_append (GTK_BOX (st->bar), GTK_WIDGET (bar));
  st->label = gtk_label_new (NULL);
  gtk_widget_set_name (st->label, "sequence-label");
  gtk_label_set_ellipsize (GTK_LABEL (st->label), PANGO_ELLIPSIZE_END);
  gtk_label_set_xalign (GTK_LABEL (st->label), 0);
  gtk_widget_add_css_class (st->label, "dim-label");
  gtk_box_append (GTK_BOX (st->bar), st->label);
  st->neutral = frame_spin (self, bar, _("_Neutral"), "sequence-neutral",
                            _("The frame that is the source neutral"),
                            G_CALLBACK (on_neutral_changed));
  st->key = frame_spin (self, bar, _("_Key"), "sequence-key",
                        _("The key frame: shown in the source expression view when you paint, "
                          "its regions carried to every frame"),
                        G_CALLBACK (on_key_changed));
  st->progress = gtk_progress_bar_new ();
  gtk_widget_set_name (st->progress, "sequence-progress");
  gtk_progress_bar_set_show_text (GTK_PROGRESS_BAR (st->progress), TRUE);
  gtk_progress_bar_set_ellipsize (GTK_PROGRESS_BAR (st->progress), PANGO_ELLIPSIZE_END);
  gtk_widget_set_hexpand (st->progress, TRUE);
  gtk_widget_set_valign (st->progress, GTK_ALIGN_CENTER);
  gtk_box_append (bar, st->progress);
  st->stop = gtk_button_new_with_mnemonic (_("_Stop"));
  gtk_widget_set_name (st->stop, "sequence-stop");
  g_signal_connect (st->stop, "clicked", G_CALLBACK (on_stop), self);
  gtk_box_append (bar, st->stop);
  gtk_widget_set_visible (st->bar, FALSE);
  gtk_box_insert_child_after (GTK_BOX (parent), st->bar, self->timeline_box);
}

void
_crease_window_sequence_dispose (CreaseWindow *self)
{
  CreaseWindowSequence *st = state (self);

  if (st == NULL)
    return;
  if (st->job)
    crease_sequence_job_abandon (st->job);
  crease_sequence_source_free (st->source);
  g_hash_table_unref (st->frame_of);
  g_free (st->project_path);
  crease_project_free (st->project);
  g_clear_pointer (&st->problems, g_ptr_array_unref);
  g_free (st);
  self->sequence = NULL;
}
