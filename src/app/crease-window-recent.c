/* SPDX-License-Identifier: GPL-3.0-or-later */
/* The recent projects: the settings' list (URIs, newest first) and its menu. */
#include "config.h"

#include "crease-window-private.h"
#include "crease-window-project.h"

#define MAX_RECENT 10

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
