/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Saving the window's document: Save, Save As, autosave, asking before changes are lost,
 * closing the window (its size kept for the next). */
#include "config.h"

#include <glib/gi18n.h>

#include "crease-autosave.h"
#include "crease-document-project.h"
#include "crease-window-project-private.h"
#include "crease-writer.h"

/* --- Autosave --- */

/* What the document is now, for a write on the writer's thread: the project owns all it
 * holds (the region map shared, copied by whichever side writes it first). */
static CreaseProject *
snapshot (CreaseWindow *self)
{
  CreaseProject *project = crease_document_to_project (self->doc);

  _crease_window_sequence_fill_project (self, project);
  return project;
}

static void
autosave_failed (CreaseWindow *self, const GError *error)
{
  CreaseWindowProject *st = state (self);
  g_autofree char *text = NULL;

  if (st->autosave_failed)
    return;
  text = g_strdup_printf (_("Autosave failed, so a crash would lose your changes: %s"),
                          error->message);
  st->autosave_failed = TRUE;
  crease_window_show_message (self, text, TRUE);
}

static void
on_autosaved (const GError *error, gpointer data)
{
  CreaseWindow *self = data;

  /* (A window closed by an earlier job's "then" in the same flush is gone.) */
  if (error == NULL || self->project == NULL)
    return;
  state (self)->autosaved_revision = 0;
  autosave_failed (self, error);
}

static gboolean
autosave_tick (gpointer data)
{
  CreaseWindow *self = data;
  CreaseWindowProject *st = state (self);
  guint64 revision = crease_document_get_revision (self->doc);
  g_autoptr (GError) error = NULL;

  if (!_crease_window_is_modified (self) || revision == st->autosaved_revision)
    return G_SOURCE_CONTINUE;
  if (st->own == NULL)
    st->own = crease_autosave_new (&error);
  if (st->own == NULL)
    {
      autosave_failed (self, error);
      return G_SOURCE_CONTINUE;
    }
  st->autosaved_revision = revision;
  crease_autosave_queue_write (st->own, st->writer, snapshot (self), st->path, on_autosaved,
                               self);
  return G_SOURCE_CONTINUE;
}

void
_crease_window_restart_autosave (CreaseWindow *self)
{
  CreaseWindowProject *st = state (self);
  int interval = st->settings ? g_settings_get_int (st->settings, "autosave-interval") : 60;

  g_clear_handle_id (&st->autosave_id, g_source_remove);
  if (interval > 0)
    st->autosave_id = g_timeout_add_seconds (interval, autosave_tick, self);
}

/* The recovery copy is for changes nobody saved: it goes once they are saved, dropped on
 * purpose, or there are none. */
void
_crease_window_discard_autosave (CreaseWindow *self)
{
  if (state (self)->own)
    crease_autosave_queue_discard (state (self)->own, state (self)->writer);
  state (self)->autosaved_revision = 0;
}

/* --- Saving --- */

static void run_then (CreaseWindow *self);

typedef struct {
  CreaseWindow *window;
  char *path;
  guint64 revision;           /* of the snapshot written */
} Saving;

static void
saving_free (gpointer data)
{
  Saving *saving = data;

  g_free (saving->path);
  g_free (saving);
}

static void
on_saved (const GError *error, gpointer data)
{
  Saving *saving = data;
  CreaseWindow *self = saving->window;
  CreaseWindowProject *st = state (self);
  char *canonical;

  if (st == NULL)
    return;
  if (error != NULL)
    {
      g_autofree char *text = g_strdup_printf (_("Not saved: %s"), error->message);

      crease_window_show_message (self, text, TRUE);
      st->then = NULL;
      return;
    }
  /* @path may be st->path itself (Ctrl+S): make the new string before freeing the old. */
  canonical = g_canonicalize_filename (saving->path, NULL);
  g_free (st->path);
  st->path = canonical;
  st->keep_original = FALSE;
  _crease_window_remember_recent (self, st->path);
  st->saved_revision = saving->revision;
  /* The save discarded the copy; one queued after it is of changes made since. */
  st->autosaved_revision = 0;
  _crease_window_update_title (self);
  run_then (self);
}

/* Writes the document as it is now to @path on the writer's thread; once it is there,
 * it is the document's file and the pending "then" runs (dropped on a failure). */
static void
save_to (CreaseWindow *self, const char *path)
{
  Saving *saving = g_new0 (Saving, 1);

  saving->window = self;
  saving->path = g_strdup (path);
  saving->revision = crease_document_get_revision (self->doc);
  crease_autosave_queue_save (state (self)->own, state (self)->writer, snapshot (self), path,
                              on_saved, saving, saving_free);
}

void
crease_window_save_project (CreaseWindow *self, const char *path)
{
  g_return_if_fail (CREASE_IS_WINDOW (self) && path != NULL);

  state (self)->then = NULL;
  save_to (self, path);
}

GtkFileFilter *
_crease_window_project_filter (void)
{
  GtkFileFilter *filter = gtk_file_filter_new ();

  gtk_file_filter_set_name (filter, _("Crease projects"));
  gtk_file_filter_add_pattern (filter, "*.crease");
  return filter;
}

static void
on_save_as_response (GtkNativeDialog *dialog, int response, CreaseWindow *self)
{
  gboolean saving = FALSE;

  if (response == GTK_RESPONSE_ACCEPT)
    {
      g_autoptr (GFile) file = gtk_file_chooser_get_file (GTK_FILE_CHOOSER (dialog));
      g_autofree char *path = g_file_get_path (file);
      g_autofree char *named = NULL;

      _crease_window_remember_folder (self, file);
      if (path != NULL && !g_str_has_suffix (path, ".crease"))
        named = g_strconcat (path, ".crease", NULL);
      if (path == NULL)
        crease_window_show_message (self, _("Only local files can be saved"), TRUE);
      else
        save_to (self, named ? named : path);
      saving = path != NULL;
    }
  gtk_native_dialog_destroy (dialog);
  g_object_unref (dialog);
  if (!saving)
    state (self)->then = NULL;
  g_object_unref (self);
}

static void
save_as (CreaseWindow *self)
{
  CreaseWindowProject *st = state (self);
  GtkFileChooserNative *chooser;
  g_autoptr (GtkFileFilter) filter = _crease_window_project_filter ();

  chooser = gtk_file_chooser_native_new (_("Save the project"), GTK_WINDOW (self),
                                         GTK_FILE_CHOOSER_ACTION_SAVE, _("_Save"), _("_Cancel"));
  gtk_file_chooser_add_filter (GTK_FILE_CHOOSER (chooser), filter);
  if (st->path)
    {
      g_autofree char *dir = g_path_get_dirname (st->path);
      g_autofree char *base = g_path_get_basename (st->path);
      g_autoptr (GFile) folder = g_file_new_for_path (dir);

      gtk_file_chooser_set_current_folder (GTK_FILE_CHOOSER (chooser), folder, NULL);
      gtk_file_chooser_set_current_name (GTK_FILE_CHOOSER (chooser), base);
    }
  else
    {
      _crease_window_chooser_start (self, chooser);
      gtk_file_chooser_set_current_name (GTK_FILE_CHOOSER (chooser), _("Untitled.crease"));
    }
  g_signal_connect (chooser, "response", G_CALLBACK (on_save_as_response), g_object_ref (self));
  gtk_native_dialog_show (GTK_NATIVE_DIALOG (chooser));
}

/* Saves where the document came from, or asks for a name; runs the pending "then" once
 * saved. */
static void
save (CreaseWindow *self)
{
  CreaseWindowProject *st = state (self);

  if (st->path && !st->keep_original)
    save_to (self, st->path);
  else
    save_as (self);
}

/* --- Asking before changes are lost --- */

static void
run_then (CreaseWindow *self)
{
  CreaseWindowProject *st = state (self);
  void (*then) (CreaseWindow *) = st->then;

  st->then = NULL;
  if (then)
    then (self);
}

static void
on_discard_response (GtkDialog *dialog, int response, CreaseWindow *self)
{
  /* The window may close now, before the dialog is finalized: it must not point back. */
  state (self)->question = NULL;
  gtk_window_set_transient_for (GTK_WINDOW (dialog), NULL);
  gtk_window_destroy (GTK_WINDOW (dialog));
  switch (response)
    {
    case GTK_RESPONSE_ACCEPT:
      save (self);
      break;
    case GTK_RESPONSE_REJECT:
      _crease_window_discard_autosave (self);
      run_then (self);
      break;
    default:
      state (self)->then = NULL;
      break;
    }
  g_object_unref (self);
}

void
_crease_window_confirm_discard (CreaseWindow *self, void (*then) (CreaseWindow *window))
{
  GtkWidget *dialog;
  g_autofree char *name = NULL;

  /* Asked already (Ctrl+Q while the question is up): the same question, the new goal. */
  state (self)->then = then;
  if (state (self)->question)
    {
      gtk_window_present (GTK_WINDOW (state (self)->question));
      return;
    }
  if (!_crease_window_is_modified (self))
    {
      run_then (self);
      return;
    }
  name = _crease_window_display_name (self);
  dialog = gtk_message_dialog_new (GTK_WINDOW (self), GTK_DIALOG_MODAL | GTK_DIALOG_DESTROY_WITH_PARENT,
                                   GTK_MESSAGE_QUESTION, GTK_BUTTONS_NONE,
                                   _("Save the changes to “%s”?"), name);
  gtk_message_dialog_format_secondary_text (GTK_MESSAGE_DIALOG (dialog),
                                            _("If you don’t save, your changes are lost."));
  gtk_dialog_add_button (GTK_DIALOG (dialog), _("_Cancel"), GTK_RESPONSE_CANCEL);
  gtk_widget_add_css_class (gtk_dialog_add_button (GTK_DIALOG (dialog), _("_Discard"),
                                                   GTK_RESPONSE_REJECT),
                            "destructive-action");
  gtk_dialog_add_button (GTK_DIALOG (dialog), _("_Save"), GTK_RESPONSE_ACCEPT);
  gtk_dialog_set_default_response (GTK_DIALOG (dialog), GTK_RESPONSE_ACCEPT);
  gtk_window_set_title (GTK_WINDOW (dialog), _("Unsaved changes"));
  g_signal_connect (dialog, "response", G_CALLBACK (on_discard_response), g_object_ref (self));
  state (self)->question = dialog;
  gtk_window_present (GTK_WINDOW (dialog));
}

static void
close_now (CreaseWindow *self)
{
  state (self)->close_confirmed = TRUE;
  gtk_window_close (GTK_WINDOW (self));
}

/* The size it had when last closed is where the next window starts. */
static void
save_window_state (CreaseWindow *self)
{
  GSettings *settings = state (self)->settings;
  int width, height;

  if (settings == NULL)
    return;
  gtk_window_get_default_size (GTK_WINDOW (self), &width, &height);
  g_settings_set_boolean (settings, "window-maximized", gtk_window_is_maximized (GTK_WINDOW (self)));
  if (!gtk_window_is_maximized (GTK_WINDOW (self)) && width > 0 && height > 0)
    {
      g_settings_set_int (settings, "window-width", width);
      g_settings_set_int (settings, "window-height", height);
    }
}

void
_crease_window_restore_size (CreaseWindow *self)
{
  GSettings *settings = state (self)->settings;

  if (settings == NULL)
    return;
  gtk_window_set_default_size (GTK_WINDOW (self), MAX (g_settings_get_int (settings, "window-width"), 640),
                               MAX (g_settings_get_int (settings, "window-height"), 480));
  if (g_settings_get_boolean (settings, "window-maximized"))
    gtk_window_maximize (GTK_WINDOW (self));
}

gboolean
_crease_window_on_close_request (GtkWindow *window, gpointer data)
{
  CreaseWindow *self = CREASE_WINDOW (window);

  /* A save in flight ends first, and says how it went, before "changed" is asked. Its
   * "then" may close the window itself. */
  crease_writer_flush (state (self)->writer);
  if (self->project == NULL || gtk_widget_in_destruction (GTK_WIDGET (self)))
    return TRUE;

  if (state (self)->close_confirmed || !_crease_window_is_modified (self))
    save_window_state (self);
  if (state (self)->close_confirmed)
    return FALSE;
  if (!_crease_window_is_modified (self))
    {
      _crease_window_discard_autosave (self);
      return FALSE;
    }
  _crease_window_confirm_discard (self, close_now);
  return TRUE;
}

/* --- Actions --- */

static void
action_save (GtkWidget *widget, const char *name, GVariant *param)
{
  state (CREASE_WINDOW (widget))->then = NULL;
  save (CREASE_WINDOW (widget));
}

static void
action_save_as (GtkWidget *widget, const char *name, GVariant *param)
{
  state (CREASE_WINDOW (widget))->then = NULL;
  save_as (CREASE_WINDOW (widget));
}

void
_crease_window_save_class_init (GtkWidgetClass *widget_class)
{
  gtk_widget_class_install_action (widget_class, "win.save", NULL, action_save);
  gtk_widget_class_install_action (widget_class, "win.save-as", NULL, action_save_as);
  gtk_widget_class_add_binding_action (widget_class, GDK_KEY_s, GDK_CONTROL_MASK, "win.save", NULL);
  gtk_widget_class_add_binding_action (widget_class, GDK_KEY_s, GDK_CONTROL_MASK | GDK_SHIFT_MASK, "win.save-as", NULL);
  gtk_widget_class_add_binding_action (widget_class, GDK_KEY_S, GDK_CONTROL_MASK | GDK_SHIFT_MASK, "win.save-as", NULL);
}
