/* SPDX-License-Identifier: GPL-3.0-or-later */
/* With CREASE_TEST_STATE=/path, the window writes a key=value file after each result is
 * painted: view geometries, transforms, landmarks and the CorD label, for the GUI test
 * to aim its pointer events. Pixels are for the test to read from a screenshot. */
#pragma once

#include <gtk/gtk.h>

G_BEGIN_DECLS

typedef struct _CreaseWindow CreaseWindow;

/* Called when a result (or an error) for @generation was handed to the window. */
void crease_test_hook_write (CreaseWindow *window, guint64 generation);

G_END_DECLS
