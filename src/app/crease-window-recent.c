/* SPDX-License-Identifier: GPL-3.0-or-later */
/* The recent projects: the settings' list (URIs, newest first) and its menu. */
#include "config.h"

#include "crease-window-private.h"
#include "crease-window-project.h"

#define MAX_RECENT 10
#define MAX_ON_START 5

/* The start page's list: a flat button per recent project, under its heading. */
static void
rebuild_start_recent (CreaseWindow *self, char **uris)
{
  GtkWidget *heading = gtk_widget_get_first_child (self->start_recent);
  GtkWidget *child;
  int shown = 0;

  while ((child = gtk_widget_get_next_sibling (heading)) != NULL)
    gtk_box_remove (GTK_BOX (self->start_recent), child);
  for (int i = 0; uris && uris[i] && shown < MAX_ON_START; i++)
    {
      g_autofree char *path = g_filename_from_uri (uris[i], NULL, NULL);
      g_autofree char *label = NULL;
      GtkWidget *button;

      /* Only what can still be opened: a list to start from, not a history. */
      if (path == NULL || !g_file_test (path, G_FILE_TEST_IS_REGULAR))
        continue;
      label = g_filename_display_basename (path);
      button = gtk_button_new_with_label (label);
      gtk_widget_add_css_class (button, "flat");
      gtk_widget_set_tooltip_text (button, path);
      gtk_actionable_set_action_name (GTK_ACTIONABLE (button), "win.open-recent");
      gtk_actionable_set_action_target_value (GTK_ACTIONABLE (button),
                                              g_variant_new_string (path));
      gtk_box_append (GTK_BOX (self->start_recent), button);
      shown++;
    }
  gtk_widget_set_visible (self->start_recent, shown > 0);
}

void
_crease_window_rebuild_recent_menu (CreaseWindow *self)
{
  GSettings *settings = crease_window_get_settings (self);
  g_auto (GStrv) uris = settings ? g_settings_get_strv (settings, "recent-files") : NULL;

  if (self->recent_menu == NULL)
    return;
  g_menu_remove_all (self->recent_menu);
  for (int i = 0; uris && uris[i]; i++)
    {
      g_autofree char *path = g_filename_from_uri (uris[i], NULL, NULL);
      g_autofree char *label = NULL;
      g_autoptr (GMenuItem) item = NULL;

      if (path == NULL)
        continue;
      label = g_filename_display_basename (path);
      item = g_menu_item_new (label, NULL);
      g_menu_item_set_action_and_target_value (item, "win.open-recent",
                                               g_variant_new_string (path));
      g_menu_append_item (self->recent_menu, item);
    }
  gtk_widget_action_set_enabled (GTK_WIDGET (self), "win.open-recent",
                                 uris != NULL && uris[0] != NULL);
  rebuild_start_recent (self, uris);
}

void
_crease_window_remember_recent (CreaseWindow *self, const char *path)
{
  GSettings *settings = crease_window_get_settings (self);
  g_autofree char *uri = g_filename_to_uri (path, NULL, NULL);
  g_auto (GStrv) old = NULL;
  g_autoptr (GStrvBuilder) builder = g_strv_builder_new ();
  g_auto (GStrv) now = NULL;
  int n = 1;

  if (settings == NULL || uri == NULL)
    return;
  old = g_settings_get_strv (settings, "recent-files");
  g_strv_builder_add (builder, uri);
  for (int i = 0; old[i] && n < MAX_RECENT; i++)
    if (g_strcmp0 (old[i], uri) != 0)
      {
        g_strv_builder_add (builder, old[i]);
        n++;
      }
  now = g_strv_builder_end (builder);
  g_settings_set_strv (settings, "recent-files", (const char *const *) now);
}
