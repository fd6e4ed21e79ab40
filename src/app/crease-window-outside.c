/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Asking before a project's photos outside its folder are read: a shared project could
 * otherwise make the editor read any image the user can read. */
#include "config.h"

#include <glib/gi18n.h>

#include "crease-project.h"
#include "crease-window-private.h"

typedef struct {
  char *path;
  CreaseProject *project;
  GPtrArray *problems;
  gboolean remember;
  CreaseOutsideAnswered go;
} Pending;

static void
pending_free (gpointer data)
{
  Pending *p = data;

  g_free (p->path);
  g_clear_pointer (&p->project, crease_project_free);
  g_clear_pointer (&p->problems, g_ptr_array_unref);
  g_free (p);
}

static void
on_outside_response (GtkDialog *dialog, int response, CreaseWindow *self)
{
  Pending *p = g_object_steal_data (G_OBJECT (dialog), "crease-pending");

  gtk_window_set_transient_for (GTK_WINDOW (dialog), NULL);
  gtk_window_destroy (GTK_WINDOW (dialog));
  if (response == GTK_RESPONSE_ACCEPT)
    p->go (self, p->path, g_steal_pointer (&p->project), g_steal_pointer (&p->problems),
           p->remember);
  else
    {
      g_autofree char *name = g_filename_display_basename (p->path);
      g_autofree char *text = g_strdup_printf (_("“%s” was not opened: its photos outside "
                                                 "its folder were not read. The document "
                                                 "is unchanged."), name);

      crease_window_show_message (self, text, FALSE);
    }
  pending_free (p);
  g_object_unref (self);
}

/* "“p.crease” names photos outside its folder “/dir”:" and one line for each. */
static char *
outside_text (const char *path, const CreaseProject *project)
{
  g_autofree char *file = g_canonicalize_filename (path, NULL);
  g_autofree char *dir = g_path_get_dirname (file);
  g_autofree char *folder = g_filename_display_name (dir);
  g_autofree char *name = g_filename_display_basename (path);
  GString *s = g_string_new (NULL);

  g_string_append_printf (s, _("“%s” names photos outside its folder “%s”:"), name, folder);
  for (int role = 0; role < 3; role++)
    if (project->outside[role])
      {
        g_autofree char *photo = g_filename_display_name (project->image_path[role]);

        g_string_append_c (s, '\n');
        g_string_append_printf (s, _("• the %s photo “%s”"), _(crease_role_name (role)), photo);
      }
  if (project->sequence_outside)
    {
      g_autofree char *sequence = g_filename_display_name (project->sequence_path);

      g_string_append_c (s, '\n');
      g_string_append_printf (s, _("• the source sequence “%s”"), sequence);
    }
  g_string_append (s, "\n\n");
  g_string_append (s, _("A project from someone else could make Crease read any image you "
                        "can read and copy it into the result. Open it only if you trust "
                        "it."));
  return g_string_free (s, FALSE);
}

void
_crease_window_ask_outside (CreaseWindow *self, const char *path, CreaseProject *project,
                            GPtrArray *problems, gboolean remember, CreaseOutsideAnswered go)
{
  g_autofree char *text = outside_text (path, project);
  Pending *p = g_new0 (Pending, 1);
  GtkWidget *dialog;

  p->path = g_strdup (path);
  p->project = project;
  p->problems = problems;
  p->remember = remember;
  p->go = go;
  dialog = gtk_message_dialog_new (GTK_WINDOW (self),
                                   GTK_DIALOG_MODAL | GTK_DIALOG_DESTROY_WITH_PARENT,
                                   GTK_MESSAGE_WARNING, GTK_BUTTONS_NONE,
                                   _("Open photos from outside the project's folder?"));
  gtk_message_dialog_format_secondary_text (GTK_MESSAGE_DIALOG (dialog), "%s", text);
  gtk_dialog_add_button (GTK_DIALOG (dialog), _("_Cancel"), GTK_RESPONSE_CANCEL);
  gtk_dialog_add_button (GTK_DIALOG (dialog), _("_Open Anyway"), GTK_RESPONSE_ACCEPT);
  gtk_dialog_set_default_response (GTK_DIALOG (dialog), GTK_RESPONSE_CANCEL);
  gtk_window_set_title (GTK_WINDOW (dialog), _("Photos outside the project"));
  /* Freed with the dialog when the window closes unanswered. */
  g_object_set_data_full (G_OBJECT (dialog), "crease-pending", p, pending_free);
  g_signal_connect (dialog, "response", G_CALLBACK (on_outside_response), g_object_ref (self));
  gtk_window_present (GTK_WINDOW (dialog));
}
