/* SPDX-License-Identifier: GPL-3.0-or-later */
/* The Preferences window, bound to the org.crease.Crease settings. */
#include "config.h"

#include <glib/gi18n.h>

#include "crease-preferences-dialog.h"

#define N_COLORS 8

struct _CreasePreferencesDialog {
  GtkWindow parent_instance;

  GtkAdjustment *d0_adjustment;
  GtkAdjustment *brush_adjustment;
  GtkAdjustment *autosave_adjustment;
  GtkBox *colors;
  GtkColorButton *color[N_COLORS];

  GSettings *settings;
  gboolean syncing;
};

G_DEFINE_FINAL_TYPE (CreasePreferencesDialog, crease_preferences_dialog, GTK_TYPE_WINDOW)

static void
load_colors (CreasePreferencesDialog *self)
{
  g_auto (GStrv) colors = g_settings_get_strv (self->settings, "overlay-colors");

  self->syncing = TRUE;
  for (int i = 0; i < N_COLORS && colors[i]; i++)
    {
      GdkRGBA c;

      if (gdk_rgba_parse (&c, colors[i]))
        gtk_color_chooser_set_rgba (GTK_COLOR_CHOOSER (self->color[i]), &c);
    }
  self->syncing = FALSE;
}

static void
on_color_set (CreasePreferencesDialog *self)
{
  char *colors[N_COLORS + 1] = { NULL };

  if (self->syncing)
    return;
  for (int i = 0; i < N_COLORS; i++)
    {
      GdkRGBA c;

      gtk_color_chooser_get_rgba (GTK_COLOR_CHOOSER (self->color[i]), &c);
      colors[i] = g_strdup_printf ("#%02x%02x%02x", (int) (c.red * 255 + 0.5),
                                   (int) (c.green * 255 + 0.5), (int) (c.blue * 255 + 0.5));
    }
  g_settings_set_strv (self->settings, "overlay-colors", (const char *const *) colors);
  for (int i = 0; i < N_COLORS; i++)
    g_free (colors[i]);
}

static void
action_reset (GtkWidget *widget, const char *name, GVariant *param)
{
  CreasePreferencesDialog *self = CREASE_PREFERENCES_DIALOG (widget);
  static const char *keys[] = { "default-d0", "brush-size", "overlay-colors", "autosave-interval" };

  for (guint i = 0; i < G_N_ELEMENTS (keys); i++)
    g_settings_reset (self->settings, keys[i]);
}

static void
crease_preferences_dialog_dispose (GObject *object)
{
  CreasePreferencesDialog *self = CREASE_PREFERENCES_DIALOG (object);

  if (self->settings)
    g_signal_handlers_disconnect_by_data (self->settings, self);
  g_clear_object (&self->settings);
  gtk_widget_dispose_template (GTK_WIDGET (self), CREASE_TYPE_PREFERENCES_DIALOG);
  G_OBJECT_CLASS (crease_preferences_dialog_parent_class)->dispose (object);
}

static void
crease_preferences_dialog_class_init (CreasePreferencesDialogClass *klass)
{
  GObjectClass *object_class = G_OBJECT_CLASS (klass);
  GtkWidgetClass *widget_class = GTK_WIDGET_CLASS (klass);

  object_class->dispose = crease_preferences_dialog_dispose;
  gtk_widget_class_set_template_from_resource (widget_class,
                                               "/org/crease/Crease/crease-preferences-dialog.ui");
  gtk_widget_class_bind_template_child (widget_class, CreasePreferencesDialog, d0_adjustment);
  gtk_widget_class_bind_template_child (widget_class, CreasePreferencesDialog, brush_adjustment);
  gtk_widget_class_bind_template_child (widget_class, CreasePreferencesDialog, autosave_adjustment);
  gtk_widget_class_bind_template_child (widget_class, CreasePreferencesDialog, colors);
  gtk_widget_class_install_action (widget_class, "prefs.reset", NULL, action_reset);
  gtk_widget_class_add_binding_action (widget_class, GDK_KEY_Escape, 0, "window.close", NULL);
}

static void
crease_preferences_dialog_init (CreasePreferencesDialog *self)
{
  gtk_widget_init_template (GTK_WIDGET (self));
  for (int i = 0; i < N_COLORS; i++)
    {
      g_autofree char *tip = g_strdup_printf (_("Colour of region %d"), i + 1);

      self->color[i] = GTK_COLOR_BUTTON (gtk_color_button_new ());
      gtk_widget_set_tooltip_text (GTK_WIDGET (self->color[i]), tip);
      g_signal_connect_swapped (self->color[i], "color-set", G_CALLBACK (on_color_set), self);
      gtk_box_append (self->colors, GTK_WIDGET (self->color[i]));
    }
}

GtkWidget *
crease_preferences_dialog_new (GtkWindow *parent, GSettings *settings)
{
  CreasePreferencesDialog *self;

  g_return_val_if_fail (G_IS_SETTINGS (settings), NULL);

  self = g_object_new (CREASE_TYPE_PREFERENCES_DIALOG, "transient-for", parent, NULL);
  self->settings = g_object_ref (settings);
  g_settings_bind (settings, "default-d0", self->d0_adjustment, "value", G_SETTINGS_BIND_DEFAULT);
  g_settings_bind (settings, "brush-size", self->brush_adjustment, "value", G_SETTINGS_BIND_DEFAULT);
  g_settings_bind (settings, "autosave-interval", self->autosave_adjustment, "value",
                   G_SETTINGS_BIND_DEFAULT);
  load_colors (self);
  g_signal_connect_swapped (settings, "changed::overlay-colors", G_CALLBACK (load_colors), self);
  return GTK_WIDGET (self);
}
