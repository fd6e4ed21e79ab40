/* SPDX-License-Identifier: GPL-3.0-or-later */
/* What the project file's reader and writer share. */
#pragma once

#include <json-glib/json-glib.h>

#include "crease-project.h"

/* The JSON keys of the three photos, in CreaseInputs' role order. */
extern const char *const crease_project_role_key[3];

/* (transfer full) @name made absolute against @dir (nullable: the current folder) and
 * canonical, as g_canonicalize_filename(), with a leading "//" read as "/" as Linux reads
 * it. */
char *crease_project_canonical (const char *name, const char *dir);

/* Whether canonical @path is inside canonical @dir or below it, also once symbolic links
 * are followed. */
gboolean crease_project_in_folder (const char *path, const char *dir);

/* The "sequence" member of @root (crease-project-sequence.c): into @project, each problem
 * appended to @problems (nullable) as the other parts' are, naming @path. */
void crease_project_read_sequence (JsonObject *root, const char *path, const char *dir,
                                   CreaseProject *project, GPtrArray *problems);
/* Adds the "sequence" member of @project, relative to @dir; FALSE with @error set when its
 * name cannot be stored. */
gboolean crease_project_add_sequence (JsonBuilder *builder, const CreaseProject *project,
                                      const char *dir, GError **error);
/* The path of canonical @file relative to canonical directory @dir. */
char *crease_project_relative_path (const char *file, const char *dir);

/* (transfer full) The region map decoded from embedded PNG @png (crease-project-images.c),
 * or NULL with @error set. */
CreaseLabels *crease_project_labels_from_png (const guchar *png, gsize len, GError **error);
