/* SPDX-License-Identifier: GPL-3.0-or-later */
/* The export actions: the result shown (PNG/JPEG), the JSON report, a comparison sheet. */
#include "config.h"

#include <glib/gi18n.h>

#include "crease-error.h"
#include "crease-export.h"
#include "crease-tsan.h"
#include "crease-window-private.h"
#include "crease-window-project.h"

#define ALL_MAPPINGS (CREASE_METHOD_DAWF | CREASE_METHOD_ERI | CREASE_METHOD_VTC | CREASE_METHOD_MD)

static CreaseMethods
shown_method (CreaseWindow *self)
{
  return crease_result_view_shown_method (self->result_view);
}

/* The last result, if it is the exact one of what is on screen (not a drag preview). */
static const CreaseResult *
exact_result (CreaseWindow *self)
{
  const CreaseImage *tn = crease_document_get_image (self->doc, CREASE_ROLE_TN);
  const CreaseResult *r = self->result;

  for (int role = CREASE_ROLE_SN; role <= CREASE_ROLE_TN; role++)
    if (crease_document_get_image (self->doc, role) == NULL)
      {
        /* Waiting would not help (it said to wait for the result on the start page). */
        crease_window_show_message (self, _("Nothing to export yet: open the three photos "
                                             "first"), TRUE);
        return NULL;
      }
  if (r == NULL || tn == NULL || r->frame_width != tn->width || r->frame_height != tn->height
      || (r->methods & ALL_MAPPINGS) != ALL_MAPPINGS)
    {
      crease_window_show_message (self, _("Nothing to export yet: wait until the result is "
                                           "computed at full size"), TRUE);
      return NULL;
    }
  return r;
}

/* What one export writes, taken from the window when it starts: the document may change
 * while it is written. */
typedef struct {
  CreaseExportKind kind;
  char *path;
  CreaseResult *result;             /* sharing the window's images */
  CreaseMethods method;
  char *target_path;                /* the file F_tn came from, or NULL */
  CreaseImage *source_expression, *target_neutral;
  CreaseLandmarks *source_landmarks;
  int zoom_region;
  gboolean no_title;
  GApplication *app;                /* held while it is written: a quit waits for it */
} Export;

static void
export_free (Export *e)
{
  g_free (e->path);
  crease_result_free (e->result);
  g_free (e->target_path);
  g_clear_pointer (&e->source_expression, crease_image_unref);
  g_clear_pointer (&e->target_neutral, crease_image_unref);
  g_clear_pointer (&e->source_landmarks, crease_landmarks_free);
  if (e->app != NULL)
    {
      g_application_release (e->app);
      g_object_unref (e->app);
    }
  g_free (e);
}

static CreaseImage *
ref_image (CreaseImage *image)
{
  return image ? crease_image_ref (image) : NULL;
}

static Export *
export_snapshot (CreaseWindow *self, const CreaseResult *result, CreaseExportKind kind,
                 const char *path, gboolean no_title)
{
  Export *e = g_new0 (Export, 1);
  const CreaseLandmarks *se_landmarks = crease_document_get_landmarks (self->doc, CREASE_ROLE_SE);

  e->kind = kind;
  e->path = g_strdup (path);
  e->result = crease_result_share (result);
  e->method = shown_method (self);
  if (kind == CREASE_EXPORT_REPORT && e->method == CREASE_METHOD_WARP)
    e->method = CREASE_METHOD_DAWF;
  e->target_path = g_strdup (crease_document_get_path (self->doc, CREASE_ROLE_TN));
  e->source_expression = ref_image (crease_document_get_image (self->doc, CREASE_ROLE_SE));
  e->target_neutral = ref_image (crease_document_get_image (self->doc, CREASE_ROLE_TN));
  e->source_landmarks = se_landmarks ? crease_landmarks_copy (se_landmarks) : NULL;
  /* The zoom row shows the region selected for the brush, when it is painted. */
  e->zoom_region = crease_brush_tool_get_region (self->brush);
  e->no_title = no_title;
  if ((e->app = G_APPLICATION (gtk_window_get_application (GTK_WINDOW (self)))) != NULL)
    {
      g_object_ref (e->app);
      g_application_hold (e->app);
    }
  return e;
}

/* Reads only @e: runs on any thread. */
static gboolean
export_write (const Export *e, GError **error)
{
  CreaseSheet sheet = {
    .source_expression = e->source_expression,
    .source_landmarks = e->source_landmarks,
    .target_neutral = e->target_neutral,
    .result = e->result,
    .zoom_region = e->zoom_region,
    .no_title = e->no_title,
  };

  switch (e->kind)
    {
    case CREASE_EXPORT_RESULT:
      return crease_export_result (e->result, e->method, e->path, e->target_path, error);
    case CREASE_EXPORT_REPORT:
      return crease_export_report (e->result, e->method, e->path, error);
    case CREASE_EXPORT_SHEET:
      return crease_export_sheet (&sheet, e->path, error);
    }
  g_return_val_if_reached (FALSE);
}

static void
say_exported (CreaseWindow *self, const char *path, const GError *error)
{
  g_autofree char *text = error ? g_strdup_printf (_("Not exported: %s"), error->message)
                                : g_strdup_printf (_("Exported %s"), path);

  crease_window_show_message (self, text, error != NULL);
}

/* One export at a time: the actions wait while one is written. */
static void
update_actions (CreaseWindow *self)
{
  static const char *const actions[] = { "win.export-result", "win.export-report",
                                         "win.export-sheet" };

  for (guint i = 0; i < G_N_ELEMENTS (actions); i++)
    gtk_widget_action_set_enabled (GTK_WIDGET (self), actions[i], self->exporting == NULL);
}

static void
export_thread (GTask *task, gpointer source, gpointer data, GCancellable *cancellable)
{
  GError *error = NULL;
  gboolean ok;

  crease_tsan_acquire (task);
  ok = export_write (data, &error);
  crease_tsan_release (task);
  if (ok)
    g_task_return_boolean (task, TRUE);
  else
    g_task_return_error (task, error);
}

static void
on_exported (GObject *source, GAsyncResult *result, gpointer data)
{
  CreaseWindow *self = data;
  const Export *e = g_task_get_task_data (G_TASK (result));
  g_autoptr (GError) error = NULL;

  crease_tsan_acquire (result);
  g_task_propagate_boolean (G_TASK (result), &error);
  g_clear_pointer (&self->exporting, g_free);
  /* A window closed meanwhile says nothing: the file was written all the same. */
  if (self->project != NULL)
    {
      update_actions (self);
      say_exported (self, e->path, error);
    }
  g_object_unref (self);
}

gboolean
crease_window_export_file (CreaseWindow *self, CreaseExportKind kind, const char *path,
                           gboolean no_title)
{
  const CreaseResult *result;
  g_autofree char *text = NULL;
  GTask *task;

  g_return_val_if_fail (CREASE_IS_WINDOW (self) && path != NULL, FALSE);

  if (self->exporting != NULL)
    {
      text = g_strdup_printf (_("Still exporting %s: export again once it is written"),
                              self->exporting);
      crease_window_show_message (self, text, TRUE);
      return FALSE;
    }
  if ((result = exact_result (self)) == NULL)
    return FALSE;
  task = g_task_new (NULL, NULL, on_exported, g_object_ref (self));
  g_task_set_task_data (task, export_snapshot (self, result, kind, path, no_title),
                        (GDestroyNotify) export_free);
  self->exporting = g_strdup (path);
  update_actions (self);
  text = g_strdup_printf (_("Exporting %s…"), path);
  crease_window_show_message (self, text, FALSE);
  crease_tsan_release (task);
  g_task_run_in_thread (task, export_thread);
  g_object_unref (task);
  return TRUE;
}

static void
on_export_response (GtkNativeDialog *dialog, int response, CreaseWindow *self)
{
  CreaseExportKind kind = GPOINTER_TO_INT (g_object_get_data (G_OBJECT (dialog), "kind"));

  if (response == GTK_RESPONSE_ACCEPT)
    {
      g_autoptr (GFile) file = gtk_file_chooser_get_file (GTK_FILE_CHOOSER (dialog));
      g_autofree char *path = g_file_get_path (file);
      gboolean no_title = kind == CREASE_EXPORT_SHEET
                          && g_strcmp0 (gtk_file_chooser_get_choice (GTK_FILE_CHOOSER (dialog),
                                                                     "title"), "false") == 0;

      _crease_window_remember_folder (self, file);
      if (path == NULL)
        {
          g_autoptr (GError) error = g_error_new_literal (CREASE_ERROR, CREASE_ERROR_IO,
                                                          _("Only local files can be saved"));

          say_exported (self, NULL, error);
        }
      else
        crease_window_export_file (self, kind, path, no_title);
    }
  gtk_native_dialog_destroy (dialog);
  g_object_unref (dialog);
  g_object_unref (self);
}

static void
export (CreaseWindow *self, CreaseExportKind kind)
{
  static const char *names[] = { "result.png", "report.json", "comparison.pdf" };
  static const char *titles[] = { N_("Export the result"), N_("Export the report"),
                                  N_("Export a comparison sheet") };
  GtkFileChooserNative *chooser;

  if (exact_result (self) == NULL)
    return;
  chooser = gtk_file_chooser_native_new (_(titles[kind]), GTK_WINDOW (self),
                                         GTK_FILE_CHOOSER_ACTION_SAVE, _("_Export"), _("_Cancel"));
  _crease_window_chooser_start (self, chooser);
  gtk_file_chooser_set_current_name (GTK_FILE_CHOOSER (chooser), names[kind]);
  g_object_set_data (G_OBJECT (chooser), "kind", GINT_TO_POINTER (kind));
  if (kind == CREASE_EXPORT_SHEET)
    {
      /* A boolean choice: the sheet's title line, which a paper's caption replaces. */
      gtk_file_chooser_add_choice (GTK_FILE_CHOOSER (chooser), "title",
                                   _("Title line on the sheet"), NULL, NULL);
      gtk_file_chooser_set_choice (GTK_FILE_CHOOSER (chooser), "title", "true");
    }
  g_signal_connect (chooser, "response", G_CALLBACK (on_export_response), g_object_ref (self));
  gtk_native_dialog_show (GTK_NATIVE_DIALOG (chooser));
}

static void
action_export_result (GtkWidget *widget, const char *name, GVariant *param)
{
  export (CREASE_WINDOW (widget), CREASE_EXPORT_RESULT);
}

static void
action_export_report (GtkWidget *widget, const char *name, GVariant *param)
{
  export (CREASE_WINDOW (widget), CREASE_EXPORT_REPORT);
}

static void
action_export_sheet (GtkWidget *widget, const char *name, GVariant *param)
{
  export (CREASE_WINDOW (widget), CREASE_EXPORT_SHEET);
}

void
_crease_window_export_class_init (GtkWidgetClass *widget_class)
{
  gtk_widget_class_install_action (widget_class, "win.export-result", NULL, action_export_result);
  gtk_widget_class_install_action (widget_class, "win.export-report", NULL, action_export_report);
  gtk_widget_class_install_action (widget_class, "win.export-sheet", NULL, action_export_sheet);

  gtk_widget_class_add_binding_action (widget_class, GDK_KEY_e, GDK_CONTROL_MASK, "win.export-result", NULL);
  gtk_widget_class_add_binding_action (widget_class, GDK_KEY_e, GDK_CONTROL_MASK | GDK_SHIFT_MASK, "win.export-sheet", NULL);
  gtk_widget_class_add_binding_action (widget_class, GDK_KEY_E, GDK_CONTROL_MASK | GDK_SHIFT_MASK, "win.export-sheet", NULL);
}
