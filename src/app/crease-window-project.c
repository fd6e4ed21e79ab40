/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Project files in the window: opening, recent files, the title and its changed mark,
 * recovery after a crash, the project state's set-up. (Saving, autosave and asking before
 * changes are lost are crease-window-save.c; export is crease-window-export.c.) */
#include "config.h"

#include <glib/gi18n.h>

#include "crease-autosave.h"
#include "crease-document-project.h"
#include "crease-window-project-private.h"
#include "crease-writer.h"

/* --- Title and the changed mark --- */

const char *
_crease_window_get_project_path (CreaseWindow *self)
{
  return state (self)->path;
}

gboolean
_crease_window_is_modified (CreaseWindow *self)
{
  return self->doc && crease_document_get_revision (self->doc) != state (self)->saved_revision;
}

/* Its file's name; "Demo" when no photo is from a file; NULL on the start page. */
char *
_crease_window_display_name (CreaseWindow *self)
{
  gboolean open = FALSE, from_file = FALSE;

  if (state (self)->path)
    return g_filename_display_basename (state (self)->path);
  for (CreaseRole r = CREASE_ROLE_SN; r <= CREASE_ROLE_TN; r++)
    {
      open |= crease_document_get_image (self->doc, r) != NULL;
      from_file |= crease_document_get_path (self->doc, r) != NULL;
    }
  if (!open && !_crease_window_is_modified (self))
    return NULL;
  /* Translators: the built-in demo as a document, in the title: "Demo — Crease". */
  return g_strdup (from_file || !open ? _("Unsaved document") : _("Demo"));
}

void
_crease_window_update_title (CreaseWindow *self)
{
  g_autofree char *name = _crease_window_display_name (self);
  g_autofree char *title = NULL;

  if (name == NULL)
    title = g_strdup ("Crease");
  else if (_crease_window_is_modified (self))
    /* Translators: the window title of a changed document: "• face.crease — Crease". */
    title = g_strdup_printf (_("• %s — Crease"), name);
  else
    title = g_strdup_printf (_("%s — Crease"), name);
  if (g_strcmp0 (title, gtk_window_get_title (GTK_WINDOW (self))) == 0)
    return;
  gtk_window_set_title (GTK_WINDOW (self), title);
}

static void
mark_saved (CreaseWindow *self)
{
  state (self)->saved_revision = crease_document_get_revision (self->doc);
  _crease_window_update_title (self);
}

void
_crease_window_mark_unchanged (CreaseWindow *self)
{
  mark_saved (self);
}

static void
on_doc_changed (CreaseDocument *doc, guint what, CreaseWindow *self)
{
  CreaseWindowProject *st = state (self);

  /* A whole new document with no history (the demo, a new window) starts unchanged and
   * unnamed; our own project loads set their state themselves. */
  if (what == CREASE_CHANGE_ALL && !st->loading && !crease_document_can_undo (doc)
      && !crease_document_can_redo (doc))
    {
      g_clear_pointer (&st->path, g_free);
      st->keep_original = FALSE;
      st->saved_revision = crease_document_get_revision (doc);
    }
  _crease_window_update_title (self);
}

/* --- Messages with an action button --- */

static void
show_message_with_action (CreaseWindow *self, const char *text, gboolean error,
                          const char *label, const char *action)
{
  crease_window_show_message (self, text, error);
  crease_message_bar_set_action (self->message_bar, label, action);
}

static void
on_message_text (CreaseMessageBar *bar, GParamSpec *pspec, CreaseWindow *self)
{
  CreaseWindowProject *st = state (self);
  const char *text = crease_message_bar_get_text (bar);

  if (st->relabelling)
    return;
  /* Another message replaces the offer (an old copy not offered stays untouched, to be
   * offered at the next start). */
  st->offer_shown = FALSE;
  /* The first run of a damaged project fails for what it lacks (no landmarks): what the
   * file lacked stays said above it until dismissed. */
  if (st->problems && !g_str_has_prefix (text, st->problems))
    {
      g_autofree char *both = g_strconcat (st->problems, "\n", text, NULL);

      st->relabelling = TRUE;
      crease_message_bar_show (bar, both, crease_message_bar_is_error (bar));
      st->relabelling = FALSE;
    }
}

static void
on_result_shown (CreaseWindow *self, guint64 generation, gpointer data)
{
  g_clear_pointer (&state (self)->problems, g_free);
}

/* --- Opening --- */

static char *
problems_text (const char *path, GPtrArray *problems)
{
  g_autofree char *name = g_filename_display_basename (path);
  GString *s = g_string_new (NULL);

  g_string_append_printf (s, _("“%s” opened with problems; what could be read is kept, and "
                               "the file is left as it is (Save asks for a new name):"), name);
  for (guint i = 0; i < problems->len; i++)
    g_string_append_printf (s, "\n• %s", ((GError *) problems->pdata[i])->message);
  return g_string_free (s, FALSE);
}

void
_crease_window_open_read_with (CreaseWindow *self, const char *path, CreaseProject *project_in,
                               GPtrArray *problems_in, gboolean remember,
                               const CreaseInputs *sources)
{
  CreaseWindowProject *st = state (self);
  g_autoptr (GPtrArray) problems = problems_in;
  g_autoptr (CreaseProject) project = project_in;
  g_autoptr (GString) warnings = g_string_new (NULL);
  CreaseInputs inputs;
  char *canonical;

  crease_inputs_init (&inputs);
  crease_project_open_photos (project, &inputs, problems);
  if (crease_project_is_demo (project))
    _crease_window_fill_demo (project, &inputs, problems, path);
  for (int role = 0; sources && role < 2; role++)
    {
      g_clear_pointer (&inputs.image[role], crease_image_unref);
      g_clear_pointer (&inputs.landmarks[role], crease_landmarks_free);
      inputs.image[role] = crease_image_ref (sources->image[role]);
      inputs.landmarks[role] = crease_landmarks_copy (sources->landmarks[role]);
    }
  if (sources && sources->labels)
    {
      g_clear_pointer (&inputs.labels, crease_labels_free);
      inputs.labels = crease_labels_copy (sources->labels);
    }

  for (int role = 0; role < 3; role++)
    if (inputs.image[role] != NULL && inputs.image[role]->warning != NULL)
      g_string_append_printf (warnings, "%s%s", warnings->len ? "\n" : "",
                              inputs.image[role]->warning);
  g_clear_pointer (&st->problems, g_free);
  st->loading = TRUE;
  crease_window_load_inputs (self, &inputs);
  crease_document_adopt_project (self->doc, project);
  st->loading = FALSE;
  crease_inputs_clear (&inputs);

  canonical = g_canonicalize_filename (path, NULL);   /* before st->path may go */
  g_free (st->path);
  st->path = canonical;
  st->keep_original = problems->len > 0;
  if (remember)
    _crease_window_remember_recent (self, st->path);
  if (problems->len > 0)
    {
      g_autofree char *text = problems_text (path, problems);

      /* What is in the window is not what is in the file. */
      st->saved_revision = G_MAXUINT64;
      _crease_window_update_title (self);
      if (warnings->len > 0)
        {
          char *both = g_strconcat (text, "\n", warnings->str, NULL);

          g_free (text);
          text = both;
        }
      crease_window_show_message (self, text, TRUE);
      st->problems = g_steal_pointer (&text);
    }
  else
    {
      mark_saved (self);
      /* A photo that is used but not whole stays said above later messages, as a
       * damaged project's problems do. */
      if (warnings->len > 0)
        {
          crease_window_show_message (self, warnings->str, TRUE);
          st->problems = g_strdup (warnings->str);
        }
      else if (self->message_kind != CREASE_MESSAGE_CHECK)
        _crease_window_hide_message (self);   /* what the load's checks said stays */
    }
}

/* The rest of opening @project_in, read from @path (both taken over). */
static void
open_read (CreaseWindow *self, const char *path, CreaseProject *project_in,
           GPtrArray *problems_in, gboolean remember)
{
  if (!_crease_window_sequence_open_project (self, path, project_in, problems_in, remember))
    _crease_window_open_read_with (self, path, project_in, problems_in, remember, NULL);
}

/* Photos outside the project's folder are read only once the user agreed
 * (@allow_outside: a recovery copy, whose photos all lie outside the cache). */
static gboolean
open_project (CreaseWindow *self, const char *path, gboolean remember, gboolean allow_outside)
{
  GPtrArray *problems = g_ptr_array_new_with_free_func ((GDestroyNotify) g_error_free);
  g_autoptr (GError) error = NULL;
  CreaseProject *project = crease_project_load (path, problems, &error);

  if (project == NULL)
    {
      g_autofree char *text = g_strdup_printf (_("Not opened: %s. The document is unchanged."),
                                               error->message);

      crease_window_show_message (self, text, TRUE);
      g_ptr_array_unref (problems);
      return FALSE;
    }
  if (!allow_outside && crease_project_has_outside (project))
    _crease_window_ask_outside (self, path, project, problems, remember, open_read);
  else
    open_read (self, path, project, problems, remember);
  return TRUE;
}

gboolean
crease_window_open_project (CreaseWindow *self, const char *path)
{
  return open_project (self, path, TRUE, FALSE);
}

/* --- Actions --- */

static void
open_then_path (CreaseWindow *self)
{
  g_autofree char *path = g_steal_pointer (&state (self)->then_path);

  if (path)
    crease_window_open_project (self, path);
}

void
_crease_window_open_project_asking (CreaseWindow *self, const char *path)
{
  g_free (state (self)->then_path);
  state (self)->then_path = g_strdup (path);
  _crease_window_confirm_discard (self, open_then_path);
}

static void
on_open_response (GtkNativeDialog *dialog, int response, CreaseWindow *self)
{
  if (response == GTK_RESPONSE_ACCEPT)
    {
      g_autoptr (GFile) file = gtk_file_chooser_get_file (GTK_FILE_CHOOSER (dialog));
      g_autofree char *path = g_file_get_path (file);

      _crease_window_remember_folder (self, file);
      if (path)
        _crease_window_open_project_asking (self, path);
      else
        crease_window_show_message (self, _("Only local files can be opened"), TRUE);
    }
  gtk_native_dialog_destroy (dialog);
  g_object_unref (dialog);
  g_object_unref (self);
}

static void
action_open_project (GtkWidget *widget, const char *name, GVariant *param)
{
  CreaseWindow *self = CREASE_WINDOW (widget);
  GtkFileChooserNative *chooser;
  g_autoptr (GtkFileFilter) filter = _crease_window_project_filter ();

  chooser = gtk_file_chooser_native_new (_("Open a project"), GTK_WINDOW (self),
                                         GTK_FILE_CHOOSER_ACTION_OPEN, _("_Open"), _("_Cancel"));
  gtk_file_chooser_add_filter (GTK_FILE_CHOOSER (chooser), filter);
  _crease_window_chooser_start (self, chooser);
  g_signal_connect (chooser, "response", G_CALLBACK (on_open_response), g_object_ref (self));
  gtk_native_dialog_show (GTK_NATIVE_DIALOG (chooser));
}

static void
action_open_recent (GtkWidget *widget, const char *name, GVariant *param)
{
  _crease_window_open_project_asking (CREASE_WINDOW (widget), g_variant_get_string (param, NULL));
}

/* --- Recovery --- */

static void
restore_now (CreaseWindow *self)
{
  CreaseWindowProject *st = state (self);
  g_autofree char *copy = NULL;
  g_autofree char *origin = NULL;

  if (st->offered == NULL)
    return;
  copy = g_strdup (crease_autosave_get_path (st->offered));
  crease_autosave_find (st->offered, &origin, NULL);
  if (!open_project (self, copy, FALSE, TRUE))
    return;
  /* The copy becomes this window's own: its next autosave replaces it. */
  _crease_window_discard_autosave (self);
  g_clear_pointer (&st->own, crease_autosave_free);
  st->own = g_steal_pointer (&st->offered);
  /* The copy stands in for the project it was made of: Save goes there. */
  g_free (st->path);
  st->path = g_steal_pointer (&origin);
  st->saved_revision = G_MAXUINT64;
  st->autosaved_revision = crease_document_get_revision (self->doc);
  _crease_window_update_title (self);
}

static void
action_restore (GtkWidget *widget, const char *name, GVariant *param)
{
  /* The document on screen is not the one offered back: it may need saving first (while
   * the offer stands, saving or discarding it leaves the copy alone). */
  _crease_window_confirm_discard (CREASE_WINDOW (widget), restore_now);
}

static void
on_message_dismissed (CreaseMessageBar *bar, GParamSpec *pspec, CreaseWindow *self)
{
  /* Dismissing the offer declines it: the old copy goes. */
  if (!crease_message_bar_get_revealed (bar))
    {
      if (state (self)->offer_shown && state (self)->offered)
        {
          crease_autosave_discard (state (self)->offered);
          g_clear_pointer (&state (self)->offered, crease_autosave_free);
        }
      state (self)->offer_shown = FALSE;
      g_clear_pointer (&state (self)->problems, g_free);
    }
}

gboolean
crease_window_offer_recovery (CreaseWindow *self)
{
  CreaseWindowProject *st = state (self);
  g_autofree char *origin = NULL;
  g_autoptr (GDateTime) when = NULL;
  g_autofree char *clock = NULL, *text = NULL;

  if (st->offered == NULL)
    st->offered = crease_autosave_claim_orphan ();
  if (st->offered == NULL || !crease_autosave_find (st->offered, &origin, &when))
    return FALSE;
  clock = g_date_time_format (when, "%x %X");
  if (origin)
    {
      g_autofree char *name = g_filename_display_basename (origin);

      text = g_strdup_printf (_("Crease did not close properly: unsaved changes to “%s” from "
                                "%s can be restored."), name, clock);
    }
  else
    text = g_strdup_printf (_("Crease did not close properly: an unsaved document from %s "
                              "can be restored."), clock);
  show_message_with_action (self, text, FALSE, _("_Restore"), "win.restore-autosave");
  st->offer_shown = TRUE;
  return TRUE;
}

/* --- Setup --- */

GSettings *
crease_window_get_settings (CreaseWindow *self)
{
  return state (self)->settings;
}

static GSettings *
settings_new (void)
{
  GSettingsSchemaSource *source = g_settings_schema_source_get_default ();
  g_autoptr (GSettingsSchema) schema = source
    ? g_settings_schema_source_lookup (source, APPLICATION_ID, TRUE) : NULL;

  /* Uninstalled and without GSETTINGS_SCHEMA_DIR the editor still runs, on defaults. */
  return schema ? g_settings_new (APPLICATION_ID) : NULL;
}

void
_crease_window_project_class_init (GtkWidgetClass *widget_class)
{
  gtk_widget_class_install_action (widget_class, "win.open-project", NULL, action_open_project);
  gtk_widget_class_install_action (widget_class, "win.open-recent", "s", action_open_recent);
  _crease_window_save_class_init (widget_class);
  gtk_widget_class_install_action (widget_class, "win.restore-autosave", NULL, action_restore);

  gtk_widget_class_add_binding_action (widget_class, GDK_KEY_o, GDK_CONTROL_MASK, "win.open-project", NULL);
  _crease_window_export_class_init (widget_class);
}

void
_crease_window_project_init (CreaseWindow *self)
{
  CreaseWindowProject *st = g_new0 (CreaseWindowProject, 1);

  self->project = st;
  st->settings = settings_new ();
  st->writer = crease_writer_new ();
  st->saved_revision = crease_document_get_revision (self->doc);
  g_signal_connect (self->doc, "changed", G_CALLBACK (on_doc_changed), self);
  g_signal_connect (self, "close-request", G_CALLBACK (_crease_window_on_close_request), NULL);
  g_signal_connect (self, "result-shown", G_CALLBACK (on_result_shown), NULL);
  g_signal_connect (self->message_bar, "notify::text", G_CALLBACK (on_message_text), self);
  g_signal_connect (self->message_bar, "notify::revealed", G_CALLBACK (on_message_dismissed),
                    self);
  if (st->settings)
    {
      g_signal_connect_swapped (st->settings, "changed::autosave-interval",
                                G_CALLBACK (_crease_window_restart_autosave), self);
      g_signal_connect_swapped (st->settings, "changed::recent-files",
                                G_CALLBACK (_crease_window_rebuild_recent_menu), self);
    }
  if (st->settings)
    crease_brush_tool_set_radius (self->brush, g_settings_get_int (st->settings, "brush-size") / 2.0);
  _crease_window_restore_size (self);
  _crease_window_restart_autosave (self);
  _crease_window_rebuild_recent_menu (self);
  _crease_window_update_title (self);
}

void
_crease_window_project_dispose (CreaseWindow *self)
{
  CreaseWindowProject *st = self->project;

  if (st == NULL)
    return;
  g_clear_handle_id (&st->autosave_id, g_source_remove);
  /* Quitting waits for a write in flight; what it would say then is dropped. */
  g_clear_pointer (&st->writer, crease_writer_free);
  /* Released: a copy still there is offered at the next start. */
  g_clear_pointer (&st->own, crease_autosave_free);
  g_clear_pointer (&st->offered, crease_autosave_free);
  if (st->settings)
    g_signal_handlers_disconnect_by_data (st->settings, self);
  if (self->doc)
    g_signal_handlers_disconnect_by_func (self->doc, on_doc_changed, self);
  g_clear_object (&st->settings);
  g_free (st->path);
  g_free (st->then_path);
  g_free (st->problems);
  g_free (st);
  self->project = NULL;
}
