/* SPDX-License-Identifier: GPL-3.0-or-later */
/* The Export Animation dialog and its export: crease_animate() frames into an encoder of
 * src/media on the animation job's thread, through CreaseOutputs' temporary and rename. */
#include "config.h"

#include <string.h>

#include <glib/gi18n.h>

#include "crease-animation-dialog.h"
#include "crease-animation-job.h"
#include "crease-encode.h"
#include "crease-error.h"
#include "crease-reduce.h"
#include "crease-window-private.h"

#define FPS_MAX 120   /* crease-cli animate's */

typedef struct {
  CreaseAnimationFormat format;
  const char *name;         /* translatable */
  const char *extension;    /* "" for a folder */
} Format;

static const Format formats[] = {
#if HAVE_ANIMATE
  { CREASE_ANIMATION_WEBM, N_("WebM (VP9)"), ".webm" },
  { CREASE_ANIMATION_MP4, N_("MP4 (H.264)"), ".mp4" },
  { CREASE_ANIMATION_GIF, N_("GIF"), ".gif" },
#endif
  { CREASE_ANIMATION_PNG_FOLDER, N_("PNG frames (a folder)"), "" },
};

static const int sizes[] = { 1, 2, 4 };

/* The dialog's state; a reference is held by a running export, so that it outlives the
 * window it fills. */
typedef struct {
  CreaseWindow *window;     /* weak: the dialog is destroyed with it */
  GtkWidget *dialog, *format, *frames, *fps_spin, *size, *file, *progress, *status, *export,
            *cancel;
  gboolean alive;           /* the widgets are there */
  CreaseAnimationJob *job;
  gboolean close_after;     /* closed while exporting: closes once the job has stopped */
  char *path;               /* what is being exported */
  int n_frames;
  double fps;
  int width, height;        /* the frames' size, set by the job's thread before it ends */
} Dialog;

static void
dialog_clear (gpointer data)
{
  Dialog *d = data;

  g_free (d->path);
}

static void
dialog_unref (Dialog *d)
{
  g_rc_box_release_full (d, dialog_clear);
}

/* --- The export, on the job's thread --- */

typedef struct {
  Dialog *dialog;           /* a reference */
  CreaseOutputs *outputs;
  int id;
  CreaseAnimationFormat format;
  CreaseEncoder *encoder;
} Sink;

static gboolean
sink_frame (const guint8 *rgb, int width, int height, int index, gpointer data,
            GError **error)
{
  Sink *s = data;

  if (s->encoder == NULL)
    {
      s->dialog->width = width;
      s->dialog->height = height;
      s->encoder = crease_encoder_new (s->dialog->path, s->format, width, height,
                                       s->dialog->fps, error);
    }
  return s->encoder && crease_encoder_add (s->encoder, rgb, error);
}

static gboolean
sink_finish (gpointer data, GError **error)
{
  Sink *s = data;

  return crease_encoder_finish (s->encoder, s->outputs, s->id, 1, error)
         && crease_outputs_commit (s->outputs, error);
}

/* An encoder not finished and outputs not committed remove what they wrote. */
static void
sink_free (gpointer data)
{
  Sink *s = data;

  g_clear_pointer (&s->encoder, crease_encoder_free);
  crease_outputs_free (s->outputs);
  dialog_unref (s->dialog);
  g_free (s);
}

/* --- The dialog --- */

static void
set_status (Dialog *d, const char *text, gboolean error)
{
  gtk_label_set_text (GTK_LABEL (d->status), text);
  if (error)
    gtk_widget_add_css_class (d->status, "error");
  else
    gtk_widget_remove_css_class (d->status, "error");
}

static void
set_exporting (Dialog *d, gboolean exporting)
{
  GtkWidget *fields[] = { d->format, d->frames, d->fps_spin, d->size, d->file, d->export };

  for (guint i = 0; i < G_N_ELEMENTS (fields); i++)
    gtk_widget_set_sensitive (fields[i], !exporting);
  /* A sequence's frames are its own, at the target's size. */
  if (_crease_window_sequence_active (d->window))
    {
      gtk_widget_set_sensitive (d->frames, FALSE);
      gtk_widget_set_sensitive (d->size, FALSE);
    }
  gtk_widget_set_visible (d->progress, exporting);
  gtk_button_set_label (GTK_BUTTON (d->cancel), exporting ? _("_Stop") : _("_Close"));
}

static void
on_progress (int done, int n, gpointer data)
{
  Dialog *d = data;
  g_autofree char *text = NULL;

  if (!d->alive)
    return;
  text = done == 0 ? g_strdup (_("Running the method…"))
                   : g_strdup_printf (_("Frame %d of %d"), done, n);
  gtk_progress_bar_set_fraction (GTK_PROGRESS_BAR (d->progress), (double) done / n);
  gtk_progress_bar_set_text (GTK_PROGRESS_BAR (d->progress), text);
}

static void
on_done (const GError *error, gpointer data)
{
  Dialog *d = data;

  d->job = NULL;
  if (d->alive && d->close_after)
    gtk_window_destroy (GTK_WINDOW (d->dialog));
  else if (d->alive)
    {
      set_exporting (d, FALSE);
      if (error == NULL)
        {
          g_autofree char *text = g_strdup_printf (_("Exported %s: %d frames at %g fps, %d × %d"),
                                                   d->path, d->n_frames, d->fps, d->width,
                                                   d->height);

          crease_window_show_message (d->window, text, FALSE);
          gtk_window_destroy (GTK_WINDOW (d->dialog));
        }
      else if (g_error_matches (error, G_IO_ERROR, G_IO_ERROR_CANCELLED))
        set_status (d, _("Stopped: nothing was written"), FALSE);
      else
        {
          g_autofree char *text = g_strdup_printf (_("Not exported: %s"), error->message);

          set_status (d, text, TRUE);
        }
    }
  dialog_unref (d);
}

/* The format chosen in the drop-down. */
static const Format *
chosen_format (Dialog *d)
{
  guint i = gtk_drop_down_get_selected (GTK_DROP_DOWN (d->format));

  /* GTK_INVALID_LIST_POSITION when nothing is selected. */
  return &formats[i < G_N_ELEMENTS (formats) ? i : 0];
}

/* The file name with its extension made the format's (a folder's has none). */
static void
on_format (Dialog *d)
{
  const char *text = gtk_editable_get_text (GTK_EDITABLE (d->file));
  g_autofree char *base = g_path_get_basename (text);
  g_autofree char *dir = g_path_get_dirname (text);
  g_autofree char *name = NULL;
  g_autofree char *path = NULL;
  char *dot = strrchr (base, '.');

  if (*text == '\0')
    return;
  if (dot != NULL && dot != base)
    *dot = '\0';
  name = g_strconcat (base, chosen_format (d)->extension, NULL);
  path = g_build_filename (dir, name, NULL);
  gtk_editable_set_text (GTK_EDITABLE (d->file), path);
}

/* The outputs, with the photos as inputs that must not be overwritten. */
static CreaseOutputs *
make_outputs (Dialog *d, gboolean folder, int *id, GError **error)
{
  CreaseDocument *doc = crease_window_get_document (d->window);
  g_autoptr (CreaseOutputs) outputs = crease_outputs_new ();

  for (int r = 0; r < 3; r++)
    if (crease_document_get_path (doc, r) != NULL)
      crease_outputs_add_input (outputs, crease_document_get_path (doc, r),
                                _(crease_role_name (r)));
  *id = crease_outputs_add_written (outputs, d->path, _("the animation"), folder, error);
  return *id < 0 ? NULL : g_steal_pointer (&outputs);
}

static gboolean
check_format (Dialog *d, CreaseAnimationFormat *format, GError **error)
{
  const Format *want = chosen_format (d);

  if (!crease_animation_format (d->path, format, error))
    return FALSE;
  if (*format == want->format)
    return TRUE;
  if (*want->extension != '\0')
    g_set_error (error, CREASE_ERROR, CREASE_ERROR_FAILED,
                 _("“%s” does not end in %s: change the name or pick its format"), d->path,
                 want->extension);
  else
    g_set_error (error, CREASE_ERROR, CREASE_ERROR_FAILED,
                 _("“%s” is not a folder name: PNG frames go into a folder, a name without "
                   "an extension"), d->path);
  return FALSE;
}

static void
start_export (Dialog *d)
{
  const char *text = gtk_editable_get_text (GTK_EDITABLE (d->file));
  CreaseAnimationSink sink = { sink_frame, sink_finish, sink_free, NULL };
  CreaseTimelineRun run = { .shrink = 1 };
  g_autoptr (GError) error = NULL;
  CreaseInputs inputs;
  CreaseMethods method;
  CreaseAnimationFormat format;
  CreaseOutputs *outputs;
  Sink *s;
  int id, factor;

  if (d->job != NULL)
    return;
  if (*text == '\0')
    {
      set_status (d, _("Not exported: choose the file to export to"), TRUE);
      return;
    }
  g_free (d->path);
  d->path = g_canonicalize_filename (text, NULL);
  d->n_frames = gtk_spin_button_get_value_as_int (GTK_SPIN_BUTTON (d->frames));
  d->fps = gtk_spin_button_get_value (GTK_SPIN_BUTTON (d->fps_spin));
  if (!check_format (d, &format, &error)
      || (outputs = make_outputs (d, format == CREASE_ANIMATION_PNG_FOLDER, &id, &error)) == NULL)
    {
      g_autofree char *message = g_strdup_printf (_("Not exported: %s"), error->message);

      set_status (d, message, TRUE);
      return;
    }
  crease_inputs_init (&inputs);
  if (!_crease_window_animation_inputs (d->window, &inputs, &method))
    {
      crease_outputs_free (outputs);
      set_status (d, _("Not exported: the editor's message bar says why"), TRUE);
      return;
    }
  if (_crease_window_sequence_fill_run (d->window, &run))
    d->n_frames = run.track->n_frames;
  factor = crease_reduction_for (&inputs,
                                 sizes[gtk_drop_down_get_selected (GTK_DROP_DOWN (d->size))]);
  s = g_new0 (Sink, 1);
  s->dialog = g_rc_box_acquire (d);
  s->outputs = outputs;
  s->id = id;
  s->format = format;
  sink.data = s;
  set_status (d, "", FALSE);
  set_exporting (d, TRUE);
  on_progress (0, d->n_frames, d);
  if (run.sequence_path)
    d->job = crease_animation_job_start_sequence (run.sequence_path, run.track, &run.frames,
                                                  &inputs, method, &sink, on_progress,
                                                  on_done, g_rc_box_acquire (d));
  else
    d->job = crease_animation_job_start (&inputs, factor, method, d->n_frames, &sink,
                                         on_progress, on_done, g_rc_box_acquire (d));
  crease_inputs_clear (&inputs);
}

static gboolean
on_close_request (GtkWindow *window, Dialog *d)
{
  if (d->job == NULL)
    return FALSE;
  d->close_after = TRUE;
  crease_animation_job_cancel (d->job);
  return TRUE;
}

static void
on_cancel (Dialog *d)
{
  if (d->job != NULL)
    crease_animation_job_cancel (d->job);
  else
    gtk_window_destroy (GTK_WINDOW (d->dialog));
}

static void
on_destroy (Dialog *d)
{
  d->alive = FALSE;
  g_object_set_data (G_OBJECT (d->window), "crease-animation-dialog", NULL);
  if (d->job != NULL)
    crease_animation_job_cancel (d->job);
}

static void
on_chosen (GtkNativeDialog *chooser, int response, Dialog *d)
{
  if (response == GTK_RESPONSE_ACCEPT && d->alive)
    {
      g_autoptr (GFile) file = gtk_file_chooser_get_file (GTK_FILE_CHOOSER (chooser));
      g_autofree char *path = g_file_get_path (file);

      _crease_window_remember_folder (d->window, file);
      if (path)
        gtk_editable_set_text (GTK_EDITABLE (d->file), path);
    }
  gtk_native_dialog_destroy (chooser);
  g_object_unref (chooser);
  dialog_unref (d);
}

static void
on_choose (Dialog *d)
{
  GtkFileChooserNative *chooser;
  g_autofree char *base = g_path_get_basename (gtk_editable_get_text (GTK_EDITABLE (d->file)));

  chooser = gtk_file_chooser_native_new (_("Export the animation"), GTK_WINDOW (d->dialog),
                                         GTK_FILE_CHOOSER_ACTION_SAVE, _("_Choose"),
                                         _("_Cancel"));
  _crease_window_chooser_start (d->window, chooser);
  gtk_file_chooser_set_current_name (GTK_FILE_CHOOSER (chooser), base);
  g_signal_connect (chooser, "response", G_CALLBACK (on_chosen), g_rc_box_acquire (d));
  gtk_native_dialog_show (GTK_NATIVE_DIALOG (chooser));
}

static void
attach_row (GtkGrid *grid, int row, const char *text, GtkWidget *field)
{
  GtkWidget *label = gtk_label_new_with_mnemonic (text);

  gtk_label_set_xalign (GTK_LABEL (label), 1);
  gtk_label_set_mnemonic_widget (GTK_LABEL (label), field);
  gtk_widget_set_hexpand (field, TRUE);
  gtk_grid_attach (grid, label, 0, row, 1, 1);
  gtk_grid_attach (grid, field, 1, row, 1, 1);
}

static GtkWidget *
named (GtkWidget *widget, const char *name)
{
  gtk_widget_set_name (widget, name);
  return widget;
}

static GtkWidget *
format_list (void)
{
  GtkStringList *list = gtk_string_list_new (NULL);

  for (guint i = 0; i < G_N_ELEMENTS (formats); i++)
    gtk_string_list_append (list, _(formats[i].name));
  return gtk_drop_down_new (G_LIST_MODEL (list), NULL);
}

static GtkWidget *
size_list (CreaseWindow *window)
{
  const CreaseImage *tn = crease_document_get_image (crease_window_get_document (window),
                                                     CREASE_ROLE_TN);
  static const char *names[] = { N_("Full size, %d × %d"), N_("Half size, %d × %d"),
                                 N_("Quarter size, %d × %d") };
  GtkStringList *list = gtk_string_list_new (NULL);

  for (guint i = 0; i < G_N_ELEMENTS (sizes); i++)
    {
      int w = tn ? (tn->width + sizes[i] - 1) / sizes[i] : 0;
      int h = tn ? (tn->height + sizes[i] - 1) / sizes[i] : 0;
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wformat-nonliteral"
      g_autofree char *text = g_strdup_printf (_(names[i]), w, h);
#pragma GCC diagnostic pop

      gtk_string_list_append (list, text);
    }
  return gtk_drop_down_new (G_LIST_MODEL (list), NULL);
}

/* Beside the target photo, or where the last chooser went. */
static char *
default_path (CreaseWindow *window)
{
  const char *tn = crease_document_get_path (crease_window_get_document (window),
                                             CREASE_ROLE_TN);
  g_autofree char *dir = window->last_folder ? g_strdup (window->last_folder)
                         : tn ? g_path_get_dirname (tn) : g_strdup (g_get_home_dir ());
  g_autofree char *name = g_strconcat ("animation", formats[0].extension, NULL);

  return g_build_filename (dir, name, NULL);
}

static GtkWidget *
file_row (Dialog *d)
{
  GtkWidget *box = gtk_box_new (GTK_ORIENTATION_HORIZONTAL, 6);
  GtkWidget *choose = named (gtk_button_new_with_mnemonic (_("C_hoose…")), "animation-choose");
  g_autofree char *path = default_path (d->window);

  d->file = named (gtk_entry_new (), "animation-file");
  gtk_editable_set_text (GTK_EDITABLE (d->file), path);
  gtk_entry_set_activates_default (GTK_ENTRY (d->file), TRUE);
  gtk_widget_set_hexpand (d->file, TRUE);
  gtk_box_append (GTK_BOX (box), d->file);
  gtk_box_append (GTK_BOX (box), choose);
  g_signal_connect_swapped (choose, "clicked", G_CALLBACK (on_choose), d);
  return box;
}

static GtkWidget *
button_row (Dialog *d)
{
  GtkWidget *box = gtk_box_new (GTK_ORIENTATION_HORIZONTAL, 6);

  d->cancel = named (gtk_button_new_with_mnemonic (_("_Close")), "animation-cancel");
  d->export = named (gtk_button_new_with_mnemonic (_("_Export")), "animation-export");
  gtk_widget_add_css_class (d->export, "suggested-action");
  gtk_widget_set_halign (box, GTK_ALIGN_END);
  gtk_box_append (GTK_BOX (box), d->cancel);
  gtk_box_append (GTK_BOX (box), d->export);
  g_signal_connect_swapped (d->cancel, "clicked", G_CALLBACK (on_cancel), d);
  g_signal_connect_swapped (d->export, "clicked", G_CALLBACK (start_export), d);
  return box;
}

static GtkWidget *
build (Dialog *d)
{
  GtkGrid *grid = GTK_GRID (gtk_grid_new ());
  int row = 0;

  gtk_grid_set_row_spacing (grid, 8);
  gtk_grid_set_column_spacing (grid, 12);
  g_object_set (grid, "margin-start", 18, "margin-end", 18, "margin-top", 18,
                "margin-bottom", 18, NULL);
  d->format = named (format_list (), "animation-format");
  attach_row (grid, row++, _("_Format"), d->format);
  if (!HAVE_ANIMATE)
    {
      GtkWidget *hint = gtk_label_new (_("WebM, MP4 and GIF need FFmpeg's and giflib's "
                                         "libraries: install libavcodec-dev, "
                                         "libavformat-dev, libavutil-dev, libswscale-dev and "
                                         "libgif-dev (build-aux/install-deps) and build "
                                         "Crease again."));

      gtk_label_set_wrap (GTK_LABEL (hint), TRUE);
      gtk_label_set_max_width_chars (GTK_LABEL (hint), 50);
      gtk_label_set_xalign (GTK_LABEL (hint), 0);
      gtk_widget_add_css_class (hint, "dim-label");
      gtk_grid_attach (grid, hint, 1, row++, 1, 1);
    }
  d->frames = named (gtk_spin_button_new_with_range (CREASE_ANIMATE_MIN_FRAMES,
                                                     CREASE_ANIMATE_MAX_FRAMES, 1),
                     "animation-frames");
  gtk_spin_button_set_value (GTK_SPIN_BUTTON (d->frames), CREASE_TIMELINE_FRAMES);
  attach_row (grid, row++, _("F_rames"), d->frames);
  d->fps_spin = named (gtk_spin_button_new_with_range (1, FPS_MAX, 1), "animation-fps");
  gtk_spin_button_set_value (GTK_SPIN_BUTTON (d->fps_spin), CREASE_TIMELINE_FPS);
  attach_row (grid, row++, _("Frames a _second"), d->fps_spin);
  d->size = named (size_list (d->window), "animation-size");
  attach_row (grid, row++, _("Si_ze"), d->size);
  attach_row (grid, row++, _("F_ile"), file_row (d));
  d->progress = named (gtk_progress_bar_new (), "animation-progress");
  gtk_progress_bar_set_show_text (GTK_PROGRESS_BAR (d->progress), TRUE);
  gtk_widget_set_visible (d->progress, FALSE);
  gtk_grid_attach (grid, d->progress, 0, row++, 2, 1);
  d->status = named (gtk_label_new (""), "animation-status");
  gtk_label_set_wrap (GTK_LABEL (d->status), TRUE);
  gtk_label_set_max_width_chars (GTK_LABEL (d->status), 60);
  gtk_label_set_xalign (GTK_LABEL (d->status), 0);
  gtk_grid_attach (grid, d->status, 0, row++, 2, 1);
  gtk_grid_attach (grid, button_row (d), 0, row++, 2, 1);
  g_signal_connect_swapped (d->format, "notify::selected", G_CALLBACK (on_format), d);
  return GTK_WIDGET (grid);
}

void
crease_animation_dialog_show (CreaseWindow *window)
{
  GtkWidget *open = g_object_get_data (G_OBJECT (window), "crease-animation-dialog");
  Dialog *d;

  if (open != NULL)
    {
      gtk_window_present (GTK_WINDOW (open));
      return;
    }
  d = g_rc_box_new0 (Dialog);
  d->window = window;
  d->alive = TRUE;
  d->dialog = named (gtk_window_new (), "animation-dialog");
  gtk_window_set_title (GTK_WINDOW (d->dialog), _("Export Animation"));
  gtk_window_set_transient_for (GTK_WINDOW (d->dialog), GTK_WINDOW (window));
  gtk_window_set_modal (GTK_WINDOW (d->dialog), TRUE);
  gtk_window_set_destroy_with_parent (GTK_WINDOW (d->dialog), TRUE);
  gtk_window_set_resizable (GTK_WINDOW (d->dialog), FALSE);
  gtk_window_set_child (GTK_WINDOW (d->dialog), build (d));
  if (_crease_window_sequence_active (window))
    {
      gtk_spin_button_set_value (GTK_SPIN_BUTTON (d->frames),
                                 crease_timeline_n_frames (window->timeline));
      gtk_spin_button_set_value (GTK_SPIN_BUTTON (d->fps_spin),
                                 crease_timeline_fps (window->timeline));
      gtk_widget_set_sensitive (d->frames, FALSE);
      gtk_widget_set_sensitive (d->size, FALSE);
    }
  gtk_window_set_default_widget (GTK_WINDOW (d->dialog), d->export);
  g_object_set_data (G_OBJECT (window), "crease-animation-dialog", d->dialog);
  g_object_set_data_full (G_OBJECT (d->dialog), "crease-dialog", d,
                          (GDestroyNotify) dialog_unref);
  g_signal_connect (d->dialog, "close-request", G_CALLBACK (on_close_request), d);
  g_signal_connect_swapped (d->dialog, "destroy", G_CALLBACK (on_destroy), d);
  gtk_window_present (GTK_WINDOW (d->dialog));
}
