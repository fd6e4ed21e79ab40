/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Project files in the window: open, save, recent files, the changed mark, asking before
 * changes are lost, autosave and recovery. (Export is crease-window-export.c.) */
#include "config.h"

#include <glib/gi18n.h>
#include <string.h>

#include "crease-autosave.h"
#include "crease-demo.h"
#include "crease-document-project.h"
#include "crease-error.h"
#include "crease-window-private.h"
#include "crease-window-project.h"
#include "crease-writer.h"

struct _CreaseWindowProject {
  char *path;                 /* the .crease file, or NULL */
  gboolean keep_original;     /* opened with problems: Save asks for a new name */
  guint64 saved_revision;     /* the document's revision when opened or saved */
  gboolean loading;           /* our own load: not a "fresh document" */
  GSettings *settings;
  guint autosave_id;
  guint64 autosaved_revision; /* the last copy queued */
  CreaseWriter *writer;       /* saves and autosaves, off the main thread */
  CreaseAutosave *own;        /* this window's recovery copy, once one is written */
  CreaseAutosave *offered;    /* a copy a crash left, claimed to be offered here: neither
                                 restored nor declined, it is kept */
  gboolean offer_shown;       /* ... and the message offering it is on screen */
  gboolean autosave_failed;   /* said once */
  gboolean close_confirmed;
  void (*then) (CreaseWindow *window);   /* after the unsaved-changes question */
  char *then_path;
  char *problems;             /* what a damaged project lacked, kept above later messages */
  GtkWidget *question;        /* the unsaved-changes dialog, while it is open */
  gboolean relabelling;
};

static CreaseWindowProject *
state (CreaseWindow *self)
{
  return self->project;
}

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
static char *
display_name (CreaseWindow *self)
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

static void
update_title (CreaseWindow *self)
{
  g_autofree char *name = display_name (self);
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
  update_title (self);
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
  update_title (self);
}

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

static void
restart_autosave (CreaseWindow *self)
{
  CreaseWindowProject *st = state (self);
  int interval = st->settings ? g_settings_get_int (st->settings, "autosave-interval") : 60;

  g_clear_handle_id (&st->autosave_id, g_source_remove);
  if (interval > 0)
    st->autosave_id = g_timeout_add_seconds (interval, autosave_tick, self);
}

/* The recovery copy is for changes nobody saved: it goes once they are saved, dropped on
 * purpose, or there are none. */
static void
discard_autosave (CreaseWindow *self)
{
  if (state (self)->own)
    crease_autosave_queue_discard (state (self)->own, state (self)->writer);
  state (self)->autosaved_revision = 0;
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
      update_title (self);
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
      else
        _crease_window_hide_message (self);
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
  update_title (self);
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

static GtkFileFilter *
project_filter (void)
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
  g_autoptr (GtkFileFilter) filter = project_filter ();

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
      discard_autosave (self);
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
  name = display_name (self);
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

static void
restore_window_state (CreaseWindow *self)
{
  GSettings *settings = state (self)->settings;

  if (settings == NULL)
    return;
  gtk_window_set_default_size (GTK_WINDOW (self), MAX (g_settings_get_int (settings, "window-width"), 640),
                               MAX (g_settings_get_int (settings, "window-height"), 480));
  if (g_settings_get_boolean (settings, "window-maximized"))
    gtk_window_maximize (GTK_WINDOW (self));
}

static gboolean
on_close_request (GtkWindow *window, gpointer data)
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
      discard_autosave (self);
      return FALSE;
    }
  _crease_window_confirm_discard (self, close_now);
  return TRUE;
}

/* --- Actions --- */

static void
open_then_path (CreaseWindow *self)
{
  g_autofree char *path = g_steal_pointer (&state (self)->then_path);

  if (path)
    crease_window_open_project (self, path);
}

static void
open_asking (CreaseWindow *self, const char *path)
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
        open_asking (self, path);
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
  g_autoptr (GtkFileFilter) filter = project_filter ();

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
  open_asking (CREASE_WINDOW (widget), g_variant_get_string (param, NULL));
}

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
  discard_autosave (self);
  g_clear_pointer (&st->own, crease_autosave_free);
  st->own = g_steal_pointer (&st->offered);
  /* The copy stands in for the project it was made of: Save goes there. */
  g_free (st->path);
  st->path = g_steal_pointer (&origin);
  st->saved_revision = G_MAXUINT64;
  st->autosaved_revision = crease_document_get_revision (self->doc);
  update_title (self);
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
  gtk_widget_class_install_action (widget_class, "win.save", NULL, action_save);
  gtk_widget_class_install_action (widget_class, "win.save-as", NULL, action_save_as);
  gtk_widget_class_install_action (widget_class, "win.restore-autosave", NULL, action_restore);

  gtk_widget_class_add_binding_action (widget_class, GDK_KEY_o, GDK_CONTROL_MASK, "win.open-project", NULL);
  gtk_widget_class_add_binding_action (widget_class, GDK_KEY_s, GDK_CONTROL_MASK, "win.save", NULL);
  gtk_widget_class_add_binding_action (widget_class, GDK_KEY_s, GDK_CONTROL_MASK | GDK_SHIFT_MASK, "win.save-as", NULL);
  gtk_widget_class_add_binding_action (widget_class, GDK_KEY_S, GDK_CONTROL_MASK | GDK_SHIFT_MASK, "win.save-as", NULL);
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
  g_signal_connect (self, "close-request", G_CALLBACK (on_close_request), NULL);
  g_signal_connect (self, "result-shown", G_CALLBACK (on_result_shown), NULL);
  g_signal_connect (self->message_bar, "notify::text", G_CALLBACK (on_message_text), self);
  g_signal_connect (self->message_bar, "notify::revealed", G_CALLBACK (on_message_dismissed),
                    self);
  if (st->settings)
    {
      g_signal_connect_swapped (st->settings, "changed::autosave-interval",
                                G_CALLBACK (restart_autosave), self);
      g_signal_connect_swapped (st->settings, "changed::recent-files",
                                G_CALLBACK (_crease_window_rebuild_recent_menu), self);
    }
  if (st->settings)
    crease_brush_tool_set_radius (self->brush, g_settings_get_int (st->settings, "brush-size") / 2.0);
  restore_window_state (self);
  restart_autosave (self);
  _crease_window_rebuild_recent_menu (self);
  update_title (self);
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
