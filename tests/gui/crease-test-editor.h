/* SPDX-License-Identifier: GPL-3.0-or-later */
/* What crease-test-editor.c and crease-test-editor-widgets.c share. */
#pragma once

#include "crease-window.h"

typedef gboolean (*Match) (GtkWidget *widget, const char *key);

GtkWidget *find (GtkWidget *root, Match match, const char *key);
gboolean by_name (GtkWidget *widget, const char *name);
gboolean by_id (GtkWidget *widget, const char *id);
gboolean by_action (GtkWidget *widget, const char *action);
gboolean by_shown_label (GtkWidget *widget, const char *css_class);

gboolean append_bounds (GString *s, const char *key, GtkWidget *widget, GtkWidget *window);
void append_line (GString *s, const char *key, const char *value);
void append_drop_down_items (GString *s, const char *key, GtkWidget *drop_down);
void append_timeline (GString *s, GtkWidget *w);
void append_sequence (GString *s, GtkWidget *w);
char *dialog_text (CreaseWindow *window);
char *dialog_fields (CreaseWindow *window);
