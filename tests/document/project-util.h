/* SPDX-License-Identifier: GPL-3.0-or-later */
/* What the project file tests share: a tree of photos, a full project, comparisons. */
#pragma once

#include "crease-project.h"

G_BEGIN_DECLS

/* The size of the tree's photos. */
#define W 40
#define H 30
#define PROBLEM(array, k) ((GError *) (array)->pdata[k])

/* A temporary tree: ROOT/proj/a.png, ROOT/proj/photos/b.png, ROOT/common/c.png; the
 * project is ROOT/proj/p.crease. */
typedef struct {
  char *root;
  char *project;
  char *image[3];
} Tree;

/* A @width × @height PNG of a fixed pattern at @path. */
void write_image (const char *path, int width, int height);
void tree_init (Tree *t);
/* Removes the tree from the disk and frees @t's paths. */
void tree_clear (Tree *t);
/* (transfer full) A project of @t's photos with every field set, hard ones included:
 * coordinates that need 17 digits, names with quotes and control characters. */
CreaseProject *full_project (const Tree *t);
/* (transfer full) full_project() with the source pair from a sequence: ROOT/proj/clip, a
 * folder of three frames, the neutral its frame 2 and the key frame 3 (1, 2 from 0). */
CreaseProject *sequence_project (const Tree *t);
void assert_same_params (const CreaseParams *a, const CreaseParams *b);
void assert_same_landmarks (const CreaseLandmarks *a, const CreaseLandmarks *b);
void assert_same_project (const CreaseProject *a, const CreaseProject *b);
/* (transfer full) An empty array of GError problems. */
GPtrArray *problems_new (void);
void print_problems (GPtrArray *problems);
/* (transfer full) The project at @path; asserts that it loads with no problem. */
CreaseProject *load_clean (const char *path);
/* Saves @p to @path, asserting success and strict JSON. */
void save_ok (const CreaseProject *p, const char *path);
/* (transfer full) The contents of @path. */
char *read_text (const char *path);
/* For g_ptr_array_sort() of file names. */
int compare_names (gconstpointer a, gconstpointer b);

G_END_DECLS
