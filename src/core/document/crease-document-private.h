/* SPDX-License-Identifier: GPL-3.0-or-later */
/* The document's instance struct and step machinery, shared by crease-document.c and
 * crease-document-paint.c. */
#pragma once

#include "crease-document.h"

G_BEGIN_DECLS

typedef enum { KIND_PHOTO, KIND_LANDMARKS, KIND_LABELS, KIND_MAP, KIND_PARAMS, KIND_NAME } Kind;

/* One change inside an undo step; index 0 is the state before, 1 after. */
typedef struct {
  Kind kind;
  int key;                        /* the role, or the region of a name */
  CreaseImage *image[2];
  CreaseLandmarks *landmarks[2];
  char *text[2];                  /* photo path or region name */
  /* Whole maps (a new map, or a new source photo): only the side not in the document, and
   * NULL for an empty map of the photo's size. */
  CreaseLabels *labels[2];
  int x, y, w, h;                 /* a painted patch ... */
  guint8 *patch[2];               /* ... w * h labels */
  CreaseParams params[2];
} Change;

/* The map as it was where the open step paints: each tile copied before its first
 * write, so that a stroke costs only what it touches. */
typedef struct {
  int width, height, tiles_x;
  guint8 **tiles;                 /* PAINT_TILE² labels each, NULL where not written */
  CreaseRect box;                 /* the tiles written */
} PaintBefore;

typedef struct {
  GPtrArray *changes;
  char *merge_tag;
} Step;

struct _CreaseDocument {
  GObject parent_instance;

  CreaseInputs inputs;
  char *path[3];
  char *names[CREASE_DOCUMENT_MAX_REGIONS + 1];
  guint64 revision;

  GPtrArray *undo;                /* of Step, oldest first */
  GPtrArray *redo;                /* of Step, next redo last */
  int depth;                      /* open steps, internal and the caller's groups */
  int user_depth;                 /* the caller's groups */
  Step *open;                     /* the step being built while depth > 0 */
  PaintBefore *labels_before;     /* where the open step painted, as it was */
  gboolean can_merge;             /* the top undo step may absorb a same-tag edit */
  /* inputs.labels_log: each change of the map and where it was. @labels_touched is what
   * the changes since the last emission touched, @labels_whole that one replaced it. */
  CreaseLabelsLog *labels_log;
  CreaseRect labels_touched;
  gboolean labels_whole;
};

/* Every edit runs between these: the changes it makes join the open undo step (the
 * caller's group, or one of its own). */
void crease_document_open_step (CreaseDocument *doc);
void crease_document_close_step (CreaseDocument *doc);
void crease_document_emit_changed (CreaseDocument *doc, CreaseChange what);
void crease_document_emit_painted (CreaseDocument *doc, int x, int y, int w, int h);
/* Says which part of the map the change being made writes (NULL: the whole map), for
 * the next emission of CREASE_CHANGE_LABELS. A change that says nothing is taken as
 * the whole map. */
void crease_document_touch_labels (CreaseDocument *doc, const CreaseRect *box);
/* Turns the painting done in the open step into one patch change of it. */
void crease_document_close_painting (CreaseDocument *doc);
void crease_paint_before_free (PaintBefore *before);
/* The document's map, to be written: copied first only when another holder shares it
 * (an undo step, a snapshot being saved). */
CreaseLabels *crease_document_writable_labels (CreaseDocument *doc);

G_END_DECLS
