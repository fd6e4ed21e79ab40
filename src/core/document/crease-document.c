/* SPDX-License-Identifier: GPL-3.0-or-later */
/* The edited document: three photos, landmarks, region map and names, parameters, undo. */
#include "config.h"

#include <glib/gi18n-lib.h>

#include <math.h>
#include <string.h>

#include "crease-document-private.h"
#include "crease-error.h"

G_DEFINE_FINAL_TYPE (CreaseDocument, crease_document, G_TYPE_OBJECT)

enum { PROP_0, PROP_CAN_UNDO, PROP_CAN_REDO, PROP_IN_GROUP, N_PROPS };
enum { CHANGED, LABELS_PAINTED, N_SIGNALS };

static GParamSpec *properties[N_PROPS];
static guint signals[N_SIGNALS];

void
crease_document_emit_painted (CreaseDocument *doc, int x, int y, int w, int h)
{
  g_signal_emit (doc, signals[LABELS_PAINTED], 0, x, y, w, h);
}

static void
change_free (gpointer data)
{
  Change *c = data;

  for (int i = 0; i < 2; i++)
    {
      g_clear_pointer (&c->image[i], crease_image_unref);
      g_clear_pointer (&c->landmarks[i], crease_landmarks_free);
      g_clear_pointer (&c->text[i], g_free);
      g_clear_pointer (&c->labels[i], crease_labels_free);
      g_clear_pointer (&c->patch[i], g_free);
    }
  g_free (c);
}

static void
step_free (gpointer data)
{
  Step *s = data;

  g_ptr_array_unref (s->changes);
  g_free (s->merge_tag);
  g_free (s);
}

static Step *
step_new (void)
{
  Step *s = g_new0 (Step, 1);

  s->changes = g_ptr_array_new_with_free_func (change_free);
  return s;
}

static void
reset_names (CreaseDocument *doc)
{
  for (int r = 1; r <= CREASE_DOCUMENT_MAX_REGIONS; r++)
    {
      g_free (doc->names[r]);
      doc->names[r] = g_strdup_printf ("Region %d", r);
    }
}

static void
notify_history (CreaseDocument *doc)
{
  g_object_notify_by_pspec (G_OBJECT (doc), properties[PROP_CAN_UNDO]);
  g_object_notify_by_pspec (G_OBJECT (doc), properties[PROP_CAN_REDO]);
}

void
crease_document_touch_labels (CreaseDocument *doc, const CreaseRect *box)
{
  CreaseRect *t = &doc->labels_touched;
  int x1, y1;

  if (box == NULL)
    {
      doc->labels_whole = TRUE;
      return;
    }
  if (box->width <= 0 || box->height <= 0)
    return;
  if (t->width <= 0)
    {
      *t = *box;
      return;
    }
  x1 = MAX (t->x + t->width, box->x + box->width);
  y1 = MAX (t->y + t->height, box->y + box->height);
  t->x = MIN (t->x, box->x);
  t->y = MIN (t->y, box->y);
  t->width = x1 - t->x;
  t->height = y1 - t->y;
}

void
crease_document_emit_changed (CreaseDocument *doc, CreaseChange what)
{
  doc->revision++;
  if (what & CREASE_CHANGE_LABELS)
    {
      gboolean known = !doc->labels_whole && doc->labels_touched.width > 0;

      doc->inputs.labels_stamp = crease_labels_stamp_new ();
      crease_labels_log_add (doc->labels_log, doc->inputs.labels_stamp,
                             known ? &doc->labels_touched : NULL);
      doc->labels_touched = (CreaseRect) { 0, 0, 0, 0 };
      doc->labels_whole = FALSE;
    }
  g_signal_emit (doc, signals[CHANGED], 0, (guint) what);
}

static void
crease_document_finalize (GObject *object)
{
  CreaseDocument *doc = CREASE_DOCUMENT (object);

  crease_inputs_clear (&doc->inputs);
  for (int i = 0; i < 3; i++)
    g_free (doc->path[i]);
  for (int r = 0; r <= CREASE_DOCUMENT_MAX_REGIONS; r++)
    g_free (doc->names[r]);
  g_ptr_array_unref (doc->undo);
  g_ptr_array_unref (doc->redo);
  g_clear_pointer (&doc->open, step_free);
  g_clear_pointer (&doc->labels_before, crease_paint_before_free);
  crease_labels_log_free (doc->labels_log);

  G_OBJECT_CLASS (crease_document_parent_class)->finalize (object);
}

static void
crease_document_get_property (GObject *object, guint prop_id, GValue *value, GParamSpec *pspec)
{
  CreaseDocument *doc = CREASE_DOCUMENT (object);

  switch (prop_id)
    {
    case PROP_CAN_UNDO:
      g_value_set_boolean (value, crease_document_can_undo (doc));
      break;
    case PROP_CAN_REDO:
      g_value_set_boolean (value, crease_document_can_redo (doc));
      break;
    case PROP_IN_GROUP:
      g_value_set_boolean (value, crease_document_in_group (doc));
      break;
    default:
      G_OBJECT_WARN_INVALID_PROPERTY_ID (object, prop_id, pspec);
    }
}

static void
crease_document_class_init (CreaseDocumentClass *klass)
{
  GObjectClass *object_class = G_OBJECT_CLASS (klass);

  object_class->finalize = crease_document_finalize;
  object_class->get_property = crease_document_get_property;

  properties[PROP_CAN_UNDO] = g_param_spec_boolean ("can-undo", NULL, NULL, FALSE,
                                                    G_PARAM_READABLE | G_PARAM_STATIC_STRINGS);
  properties[PROP_CAN_REDO] = g_param_spec_boolean ("can-redo", NULL, NULL, FALSE,
                                                    G_PARAM_READABLE | G_PARAM_STATIC_STRINGS);
  properties[PROP_IN_GROUP] = g_param_spec_boolean ("in-group", NULL, NULL, FALSE,
                                                    G_PARAM_READABLE | G_PARAM_STATIC_STRINGS);
  g_object_class_install_properties (object_class, N_PROPS, properties);

  signals[CHANGED] = g_signal_new ("changed", G_TYPE_FROM_CLASS (klass), G_SIGNAL_RUN_LAST,
                                   0, NULL, NULL, NULL, G_TYPE_NONE, 1, G_TYPE_UINT);
  signals[LABELS_PAINTED] = g_signal_new ("labels-painted", G_TYPE_FROM_CLASS (klass),
                                          G_SIGNAL_RUN_LAST, 0, NULL, NULL, NULL,
                                          G_TYPE_NONE, 4, G_TYPE_INT, G_TYPE_INT,
                                          G_TYPE_INT, G_TYPE_INT);
}

static void
crease_document_init (CreaseDocument *doc)
{
  crease_inputs_init (&doc->inputs);
  doc->labels_log = crease_labels_log_new ();
  doc->inputs.labels_log = doc->labels_log;
  doc->undo = g_ptr_array_new_with_free_func (step_free);
  doc->redo = g_ptr_array_new_with_free_func (step_free);
  reset_names (doc);
}

CreaseDocument *
crease_document_new (void)
{
  return g_object_new (CREASE_TYPE_DOCUMENT, NULL);
}

static void
ensure_labels (CreaseDocument *doc)
{
  CreaseImage *se = doc->inputs.image[CREASE_ROLE_SE];

  if (se != NULL && doc->inputs.labels == NULL)
    doc->inputs.labels = crease_labels_new (se->width, se->height);
}

/* What an undo record keeps of @labels (taken): nothing for an empty map of @se's size,
 * which ensure_labels() makes again. */
static CreaseLabels *
kept_labels (CreaseLabels *labels, const CreaseImage *se)
{
  if (labels != NULL && se != NULL && labels->width == se->width
      && labels->height == se->height && !crease_labels_any (labels))
    g_clear_pointer (&labels, crease_labels_free);
  return labels;
}

void
crease_document_load (CreaseDocument *doc, const CreaseInputs *inputs)
{
  g_return_if_fail (CREASE_IS_DOCUMENT (doc));
  g_return_if_fail (inputs != NULL);

  crease_inputs_clear (&doc->inputs);
  crease_inputs_copy (inputs, &doc->inputs);
  doc->inputs.labels_log = doc->labels_log;
  ensure_labels (doc);
  for (int i = 0; i < 3; i++)
    g_clear_pointer (&doc->path[i], g_free);
  reset_names (doc);
  g_ptr_array_set_size (doc->undo, 0);
  g_ptr_array_set_size (doc->redo, 0);
  doc->can_merge = FALSE;
  crease_document_emit_changed (doc, CREASE_CHANGE_ALL);
  notify_history (doc);
}

const CreaseInputs *
crease_document_get_inputs (CreaseDocument *doc)
{
  g_return_val_if_fail (CREASE_IS_DOCUMENT (doc), NULL);
  return &doc->inputs;
}

CreaseImage *
crease_document_get_image (CreaseDocument *doc, CreaseRole role)
{
  g_return_val_if_fail (CREASE_IS_DOCUMENT (doc), NULL);
  g_return_val_if_fail (role < CREASE_ROLE_TE, NULL);
  return doc->inputs.image[role];
}

const CreaseLandmarks *
crease_document_get_landmarks (CreaseDocument *doc, CreaseRole role)
{
  g_return_val_if_fail (CREASE_IS_DOCUMENT (doc), NULL);
  g_return_val_if_fail (role < CREASE_ROLE_TE, NULL);
  return doc->inputs.landmarks[role];
}

const CreaseLabels *
crease_document_get_labels (CreaseDocument *doc)
{
  g_return_val_if_fail (CREASE_IS_DOCUMENT (doc), NULL);
  return doc->inputs.labels;
}

const CreaseParams *
crease_document_get_params (CreaseDocument *doc)
{
  g_return_val_if_fail (CREASE_IS_DOCUMENT (doc), NULL);
  return &doc->inputs.params;
}

const char *
crease_document_get_path (CreaseDocument *doc, CreaseRole role)
{
  g_return_val_if_fail (CREASE_IS_DOCUMENT (doc), NULL);
  g_return_val_if_fail (role < CREASE_ROLE_TE, NULL);
  return doc->path[role];
}

guint64
crease_document_get_revision (CreaseDocument *doc)
{
  g_return_val_if_fail (CREASE_IS_DOCUMENT (doc), 0);
  return doc->revision;
}

/* --- Building undo steps --- */

/* The change of @kind and @key in the open step, created with the current state as its
 * "before" when new. */
static Change *
open_change (CreaseDocument *doc, Kind kind, int key, gboolean *is_new)
{
  Change *c;

  for (guint i = 0; i < doc->open->changes->len; i++)
    {
      c = g_ptr_array_index (doc->open->changes, i);
      if (c->kind == kind && c->key == key)
        {
          *is_new = FALSE;
          return c;
        }
    }
  c = g_new0 (Change, 1);
  c->kind = kind;
  c->key = key;
  g_ptr_array_add (doc->open->changes, c);
  *is_new = TRUE;
  return c;
}

void
crease_document_open_step (CreaseDocument *doc)
{
  if (doc->depth++ == 0)
    doc->open = step_new ();
}

void
crease_document_close_step (CreaseDocument *doc)
{
  Step *step;

  if (--doc->depth > 0)
    return;
  crease_document_close_painting (doc);
  step = g_steal_pointer (&doc->open);
  if (step->changes->len == 0)
    {
      step_free (step);
      return;
    }
  g_ptr_array_add (doc->undo, step);
  g_ptr_array_set_size (doc->redo, 0);
  doc->can_merge = step->merge_tag != NULL;
  notify_history (doc);
}

void
crease_document_begin_group (CreaseDocument *doc)
{
  g_return_if_fail (CREASE_IS_DOCUMENT (doc));

  crease_document_open_step (doc);
  if (doc->user_depth++ == 0)
    g_object_notify_by_pspec (G_OBJECT (doc), properties[PROP_IN_GROUP]);
}

void
crease_document_end_group (CreaseDocument *doc)
{
  g_return_if_fail (CREASE_IS_DOCUMENT (doc));
  g_return_if_fail (doc->user_depth > 0);

  crease_document_close_step (doc);
  if (--doc->user_depth == 0)
    {
      notify_history (doc);
      g_object_notify_by_pspec (G_OBJECT (doc), properties[PROP_IN_GROUP]);
    }
}

gboolean
crease_document_in_group (CreaseDocument *doc)
{
  g_return_val_if_fail (CREASE_IS_DOCUMENT (doc), FALSE);
  return doc->user_depth > 0;
}

/* --- Edits --- */

static void
rescale_labels (CreaseDocument *doc, int width, int height)
{
  CreaseLabels *old = doc->inputs.labels;
  CreaseLabels *map = crease_labels_new (width, height);

  for (int y = 0; y < height; y++)
    for (int x = 0; x < width; x++)
      {
        int sx = MIN ((int) ((x + 0.5) * old->width / width), old->width - 1);
        int sy = MIN ((int) ((y + 0.5) * old->height / height), old->height - 1);

        map->data[(gsize) y * width + x] = old->data[(gsize) sy * old->width + sx];
      }
  crease_labels_free (old);
  doc->inputs.labels = map;
}

gboolean
crease_document_set_photo (CreaseDocument *doc, CreaseRole role, CreaseImage *image,
                           const CreaseLandmarks *landmarks, const char *path, GError **error)
{
  Change *c;
  gboolean is_new;
  CreaseChange what = CREASE_CHANGE_PHOTO | CREASE_CHANGE_LANDMARKS;

  g_return_val_if_fail (CREASE_IS_DOCUMENT (doc), FALSE);
  g_return_val_if_fail (role < CREASE_ROLE_TE, FALSE);
  g_return_val_if_fail (image != NULL, FALSE);

  if (landmarks != NULL
      && !crease_landmarks_check (landmarks, image->width, image->height,
                                  _(crease_role_name (role)), error))
    return FALSE;

  crease_document_open_step (doc);
  c = open_change (doc, KIND_PHOTO, role, &is_new);
  if (is_new)
    {
      if (doc->inputs.image[role])
        c->image[0] = crease_image_ref (doc->inputs.image[role]);
      if (doc->inputs.landmarks[role])
        c->landmarks[0] = crease_landmarks_copy (doc->inputs.landmarks[role]);
      c->text[0] = g_strdup (doc->path[role]);
      if (role == CREASE_ROLE_SE && doc->inputs.labels)
        c->labels[0] = kept_labels (crease_labels_ref (doc->inputs.labels),
                                    doc->inputs.image[CREASE_ROLE_SE]);
    }

  g_clear_pointer (&doc->inputs.image[role], crease_image_unref);
  doc->inputs.image[role] = crease_image_ref (image);
  g_clear_pointer (&doc->inputs.landmarks[role], crease_landmarks_free);
  if (landmarks)
    doc->inputs.landmarks[role] = crease_landmarks_copy (landmarks);
  g_free (doc->path[role]);
  doc->path[role] = g_strdup (path);
  if (role == CREASE_ROLE_SE)
    {
      CreaseLabels *labels = doc->inputs.labels;

      if (labels && (labels->width != image->width || labels->height != image->height))
        rescale_labels (doc, image->width, image->height);
      ensure_labels (doc);
      what |= CREASE_CHANGE_LABELS;
    }

  g_clear_pointer (&c->image[1], crease_image_unref);
  c->image[1] = crease_image_ref (image);
  g_clear_pointer (&c->landmarks[1], crease_landmarks_free);
  if (landmarks)
    c->landmarks[1] = crease_landmarks_copy (landmarks);
  g_free (c->text[1]);
  c->text[1] = g_strdup (path);
  /* A photo replaces the map wholesale: painting earlier in this step is inside it. */
  g_clear_pointer (&doc->labels_before, crease_paint_before_free);

  crease_document_emit_changed (doc, what);
  crease_document_close_step (doc);
  return TRUE;
}

gboolean
crease_document_set_labels (CreaseDocument *doc, const CreaseLabels *labels, GError **error)
{
  CreaseImage *se;
  Change *c;
  gboolean is_new;

  g_return_val_if_fail (CREASE_IS_DOCUMENT (doc), FALSE);
  g_return_val_if_fail (labels != NULL, FALSE);

  se = doc->inputs.image[CREASE_ROLE_SE];
  if (se == NULL || se->width != labels->width || se->height != labels->height)
    {
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_SIZE_MISMATCH,
                   _("The region map is %d×%d but the source expression photo is %d×%d: "
                   "paint or load a map of the photo's size"),
                   labels->width, labels->height, se ? se->width : 0, se ? se->height : 0);
      return FALSE;
    }
  crease_document_open_step (doc);
  /* Painting earlier in this step is inside the whole-map change. */
  crease_document_close_painting (doc);
  c = open_change (doc, KIND_MAP, 0, &is_new);
  if (is_new && doc->inputs.labels)
    c->labels[0] = kept_labels (g_steal_pointer (&doc->inputs.labels), se);
  g_clear_pointer (&doc->inputs.labels, crease_labels_free);
  doc->inputs.labels = crease_labels_copy (labels);
  crease_document_emit_changed (doc, CREASE_CHANGE_LABELS);
  g_signal_emit (doc, signals[LABELS_PAINTED], 0, 0, 0, labels->width, labels->height);
  crease_document_close_step (doc);
  return TRUE;
}

void
crease_document_set_landmarks (CreaseDocument *doc, CreaseRole role,
                               const CreaseLandmarks *landmarks)
{
  Change *c;
  gboolean is_new;

  g_return_if_fail (CREASE_IS_DOCUMENT (doc));
  g_return_if_fail (role < CREASE_ROLE_TE);

  crease_document_open_step (doc);
  c = open_change (doc, KIND_LANDMARKS, role, &is_new);
  if (is_new && doc->inputs.landmarks[role])
    c->landmarks[0] = crease_landmarks_copy (doc->inputs.landmarks[role]);
  g_clear_pointer (&doc->inputs.landmarks[role], crease_landmarks_free);
  g_clear_pointer (&c->landmarks[1], crease_landmarks_free);
  if (landmarks)
    {
      doc->inputs.landmarks[role] = crease_landmarks_copy (landmarks);
      c->landmarks[1] = crease_landmarks_copy (landmarks);
    }
  crease_document_emit_changed (doc, CREASE_CHANGE_LANDMARKS);
  crease_document_close_step (doc);
}

void
crease_document_set_params (CreaseDocument *doc, const CreaseParams *params,
                            const char *merge_tag)
{
  Change *c;
  gboolean is_new;

  g_return_if_fail (CREASE_IS_DOCUMENT (doc));
  g_return_if_fail (params != NULL);

  if (merge_tag != NULL && doc->depth == 0 && doc->can_merge && doc->undo->len > 0)
    {
      Step *top = g_ptr_array_index (doc->undo, doc->undo->len - 1);

      if (g_strcmp0 (top->merge_tag, merge_tag) == 0 && top->changes->len == 1)
        {
          c = g_ptr_array_index (top->changes, 0);
          c->params[1] = *params;
          doc->inputs.params = *params;
          crease_document_emit_changed (doc, CREASE_CHANGE_PARAMS);
          return;
        }
    }

  crease_document_open_step (doc);
  if (doc->depth == 1 && merge_tag != NULL)
    doc->open->merge_tag = g_strdup (merge_tag);
  c = open_change (doc, KIND_PARAMS, 0, &is_new);
  if (is_new)
    c->params[0] = doc->inputs.params;
  c->params[1] = *params;
  doc->inputs.params = *params;
  crease_document_emit_changed (doc, CREASE_CHANGE_PARAMS);
  crease_document_close_step (doc);
}

const char *
crease_document_get_region_name (CreaseDocument *doc, int region)
{
  g_return_val_if_fail (CREASE_IS_DOCUMENT (doc), NULL);
  g_return_val_if_fail (region >= 1 && region <= CREASE_DOCUMENT_MAX_REGIONS, NULL);
  return doc->names[region];
}

void
crease_document_set_region_name (CreaseDocument *doc, int region, const char *name)
{
  Change *c;
  gboolean is_new;

  g_return_if_fail (CREASE_IS_DOCUMENT (doc));
  g_return_if_fail (region >= 1 && region <= CREASE_DOCUMENT_MAX_REGIONS);
  g_return_if_fail (name != NULL);

  if (g_strcmp0 (doc->names[region], name) == 0)
    return;
  crease_document_open_step (doc);
  c = open_change (doc, KIND_NAME, region, &is_new);
  if (is_new)
    c->text[0] = g_strdup (doc->names[region]);
  g_free (c->text[1]);
  c->text[1] = g_strdup (name);
  g_free (doc->names[region]);
  doc->names[region] = g_strdup (name);
  crease_document_emit_changed (doc, CREASE_CHANGE_NAMES);
  crease_document_close_step (doc);
}

/* --- Undo and redo --- */

CreaseLabels *
crease_document_writable_labels (CreaseDocument *doc)
{
  return crease_labels_writable (&doc->inputs.labels);
}

static void
put_patch (CreaseDocument *doc, const Change *c, int side)
{
  CreaseLabels *labels = doc->inputs.labels;

  if (labels == NULL || c->x + c->w > labels->width || c->y + c->h > labels->height)
    return;
  labels = crease_document_writable_labels (doc);
  for (int j = 0; j < c->h; j++)
    memcpy (labels->data + (gsize) (c->y + j) * labels->width + c->x,
            c->patch[side] + (gsize) j * c->w, c->w);
  crease_document_touch_labels (doc, &(CreaseRect) { c->x, c->y, c->w, c->h });
  g_signal_emit (doc, signals[LABELS_PAINTED], 0, c->x, c->y, c->w, c->h);
}

/* Puts the map of @side of @c into the document, and keeps @was, the map it held, as the
 * other side. A change keeps the map of one side only, the one not in the document: each
 * step is undone or redone from the state it left, so the document holds the other. */
static void
swap_labels (CreaseDocument *doc, Change *c, int side, CreaseLabels *was)
{
  CreaseInputs *in = &doc->inputs;

  crease_document_touch_labels (doc, NULL);
  in->labels = g_steal_pointer (&c->labels[side]);
  g_clear_pointer (&c->labels[1 - side], crease_labels_free);
  c->labels[1 - side] = was;
  ensure_labels (doc);
  if (in->labels)
    g_signal_emit (doc, signals[LABELS_PAINTED], 0, 0, 0, in->labels->width,
                   in->labels->height);
}

static CreaseLabels *
take_labels (CreaseDocument *doc)
{
  return kept_labels (g_steal_pointer (&doc->inputs.labels),
                      doc->inputs.image[CREASE_ROLE_SE]);
}

/* Puts the @side (0 before, 1 after) of @c into the document; returns what changed. */
static CreaseChange
apply_change (CreaseDocument *doc, Change *c, int side)
{
  CreaseInputs *in = &doc->inputs;
  CreaseLabels *was = NULL;

  switch (c->kind)
    {
    case KIND_PHOTO:
      if (c->key == CREASE_ROLE_SE)
        was = take_labels (doc);
      g_clear_pointer (&in->image[c->key], crease_image_unref);
      if (c->image[side])
        in->image[c->key] = crease_image_ref (c->image[side]);
      g_clear_pointer (&in->landmarks[c->key], crease_landmarks_free);
      if (c->landmarks[side])
        in->landmarks[c->key] = crease_landmarks_copy (c->landmarks[side]);
      g_free (doc->path[c->key]);
      doc->path[c->key] = g_strdup (c->text[side]);
      if (c->key != CREASE_ROLE_SE)
        return CREASE_CHANGE_PHOTO | CREASE_CHANGE_LANDMARKS;
      swap_labels (doc, c, side, was);
      return CREASE_CHANGE_PHOTO | CREASE_CHANGE_LANDMARKS | CREASE_CHANGE_LABELS;
    case KIND_LANDMARKS:
      g_clear_pointer (&in->landmarks[c->key], crease_landmarks_free);
      if (c->landmarks[side])
        in->landmarks[c->key] = crease_landmarks_copy (c->landmarks[side]);
      return CREASE_CHANGE_LANDMARKS;
    case KIND_LABELS:
      put_patch (doc, c, side);
      return CREASE_CHANGE_LABELS;
    case KIND_MAP:
      swap_labels (doc, c, side, take_labels (doc));
      return CREASE_CHANGE_LABELS;
    case KIND_PARAMS:
      in->params = c->params[side];
      return CREASE_CHANGE_PARAMS;
    case KIND_NAME:
      g_free (doc->names[c->key]);
      doc->names[c->key] = g_strdup (c->text[side]);
      return CREASE_CHANGE_NAMES;
    default:
      g_assert_not_reached ();
    }
}

gboolean
crease_document_can_undo (CreaseDocument *doc)
{
  g_return_val_if_fail (CREASE_IS_DOCUMENT (doc), FALSE);
  return doc->undo->len > 0 && doc->depth == 0;
}

gboolean
crease_document_can_redo (CreaseDocument *doc)
{
  g_return_val_if_fail (CREASE_IS_DOCUMENT (doc), FALSE);
  return doc->redo->len > 0 && doc->depth == 0;
}

/* Moves the last step of @from to @to, applying its @side. */
static gboolean
move_step (CreaseDocument *doc, GPtrArray *from, GPtrArray *to, int side)
{
  Step *step;
  CreaseChange what = 0;

  if (from->len == 0 || doc->depth > 0)
    return FALSE;
  step = g_ptr_array_steal_index (from, from->len - 1);
  if (side == 0)
    for (guint i = step->changes->len; i-- > 0;)
      what |= apply_change (doc, g_ptr_array_index (step->changes, i), 0);
  else
    for (guint i = 0; i < step->changes->len; i++)
      what |= apply_change (doc, g_ptr_array_index (step->changes, i), 1);
  g_ptr_array_add (to, step);
  doc->can_merge = FALSE;
  crease_document_emit_changed (doc, what);
  notify_history (doc);
  return TRUE;
}

gboolean
crease_document_undo (CreaseDocument *doc)
{
  g_return_val_if_fail (CREASE_IS_DOCUMENT (doc), FALSE);
  return move_step (doc, doc->undo, doc->redo, 0);
}

gboolean
crease_document_redo (CreaseDocument *doc)
{
  g_return_val_if_fail (CREASE_IS_DOCUMENT (doc), FALSE);
  return move_step (doc, doc->redo, doc->undo, 1);
}
