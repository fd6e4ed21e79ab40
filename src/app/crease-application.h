/* SPDX-License-Identifier: GPL-3.0-or-later */
/* The application: command line (photos, --version), about, quit, style. */
#pragma once

#include <gtk/gtk.h>

G_BEGIN_DECLS

#define CREASE_TYPE_APPLICATION (crease_application_get_type ())
G_DECLARE_FINAL_TYPE (CreaseApplication, crease_application, CREASE, APPLICATION, GtkApplication)

CreaseApplication *crease_application_new (void);

G_END_DECLS
