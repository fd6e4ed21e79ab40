/* SPDX-License-Identifier: GPL-3.0-or-later */
/* The Preferences window: default d0, brush size, region colours, autosave interval. */
#pragma once

#include <gtk/gtk.h>

G_BEGIN_DECLS

#define CREASE_TYPE_PREFERENCES_DIALOG (crease_preferences_dialog_get_type ())
G_DECLARE_FINAL_TYPE (CreasePreferencesDialog, crease_preferences_dialog, CREASE,
                      PREFERENCES_DIALOG, GtkWindow)

/* A dialog over @parent editing @settings (org.crease.Crease; a reference is taken). */
GtkWidget *crease_preferences_dialog_new (GtkWindow *parent, GSettings *settings);

G_END_DECLS
