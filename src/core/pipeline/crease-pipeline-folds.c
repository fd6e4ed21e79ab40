/* SPDX-License-Identifier: GPL-3.0-or-later */
/* The pipeline's folds stage: D_folds of the source pair on its box (doc/algorithm.md §5a). */
#include "config.h"

#include <string.h>

#include "crease-pipeline-private.h"
#include "crease-folds.h"
#include "crease-parallel.h"

/* The box D_folds is filtered on (crease_folds_box()), found again only for a new region
 * map or IOD; width 0 when nothing is painted. */
static const CreaseRect *
run_folds_box (CreasePipeline *p, guint64 iod_key, double iod)
{
  guint64 keys[] = { p->labels_stage.out, iod_key };

  if (crease_stage_stale (&p->folds_box_stage, keys, 2))
    {
      if (!crease_folds_box (p->labels_te, iod, &p->folds_params, &p->folds_box))
        p->folds_box = (CreaseRect) { 0, 0, 0, 0 };
      crease_stage_produced (p, &p->folds_box_stage);
    }
  return p->folds_box.width > 0 ? &p->folds_box : NULL;
}

/* The te mesh is read only through the IOD: a dab that places the meshes again (each at
 * the same place) keeps D_folds. */
static double
folds_iod (const CreasePipeline *p, int width, int height, guint64 *key)
{
  double iod = p->aligned ? MIN (width, height) / 4.0
                          : crease_landmarks_iod (p->mesh_landmarks[CREASE_ROLE_TE]);

  memcpy (key, &iod, sizeof *key);
  return iod;
}

const CreaseRect *
crease_pipeline_folds_box (CreasePipeline *p)
{
  guint64 iod_key;
  double iod;

  if (p->detail_used != CREASE_DETAIL_FOLDS)
    return NULL;
  iod = folds_iod (p, p->labels_te->width, p->labels_te->height, &iod_key);
  return run_folds_box (p, iod_key, iod);
}

static gboolean
folds_read (const CreaseImage *plane, const Stage *stage, const guint64 *keys, gsize keys_size)
{
  return plane != NULL && stage->out != 0 && memcmp (stage->keys, keys, keys_size) == 0;
}

/* The current D_folds plane trades places with kept plane @k. */
static void
swap_folds (CreasePipeline *p, int k)
{
  CreaseImage *plane = p->se_folds;
  Stage stage = p->folds_stage;
  gboolean previewed = p->folds_previewed;
  guint64 read_on = p->folds_read_on;

  p->se_folds = p->folds_kept[k].plane;
  p->folds_stage = p->folds_kept[k].stage;
  p->folds_previewed = p->folds_kept[k].previewed;
  p->folds_read_on = p->folds_kept[k].read_on;
  p->folds_kept[k].plane = plane;
  p->folds_kept[k].stage = stage;
  p->folds_kept[k].previewed = previewed;
  p->folds_kept[k].read_on = read_on;
  p->folds_kept[k].used = p->clock;
}

/* Makes the whole plane that read @keys current when one is kept; else makes room for a
 * new one in p->se_folds (an empty slot, then a preview's, then the least recently used;
 * a plane filtered only for BM is not kept) and returns FALSE. */
static gboolean
find_folds (CreasePipeline *p, const guint64 *keys, gsize keys_size)
{
  int victim = 0;

  for (int k = 0; k < 2; k++)
    if (p->folds_kept[k].read_on == 0
        && folds_read (p->folds_kept[k].plane, &p->folds_kept[k].stage, keys, keys_size))
      {
        swap_folds (p, k);
        return TRUE;
      }
  if (p->se_folds == NULL || p->folds_stage.out == 0 || p->folds_previewed
      || p->folds_read_on != 0)
    return FALSE;
  for (int k = 1; k < 2; k++)
    {
      const CreaseFoldsKept *a = &p->folds_kept[k], *b = &p->folds_kept[victim];

      if ((a->plane == NULL) != (b->plane == NULL) ? a->plane == NULL
          : a->previewed != b->previewed ? a->previewed : a->used < b->used)
        victim = k;
    }
  swap_folds (p, victim);
  return FALSE;
}

/* d = a - b on @n pixels, unrolled by four so that GCC's -O2 vectoriser takes it. */
static void
difference (float *restrict d, const float *restrict a, const float *restrict b, gsize n)
{
  gsize i = 0;

  for (; i + 4 <= n; i += 4)
    {
      d[i] = a[i] - b[i];
      d[i + 1] = a[i + 1] - b[i + 1];
      d[i + 2] = a[i + 2] - b[i + 2];
      d[i + 3] = a[i + 3] - b[i + 3];
    }
  for (; i < n; i++)
    d[i] = a[i] - b[i];
}

/* out += a on @n pixels. */
static void
add_plane (float *restrict out, const float *restrict a, gsize n)
{
  gsize i = 0;

  for (; i + 4 <= n; i += 4)
    {
      out[i] += a[i];
      out[i + 1] += a[i + 1];
      out[i + 2] += a[i + 2];
      out[i + 3] += a[i + 3];
    }
  for (; i < n; i++)
    out[i] += a[i];
}

/* out = (a - b) + b on @n pixels: sn + D_src where nothing is filtered, the same
 * operations as D_src made first and sn added to it. */
static void
unfiltered (float *restrict out, const float *restrict a, const float *restrict b, gsize n)
{
  gsize i = 0;

  for (; i + 4 <= n; i += 4)
    {
      out[i] = (a[i] - b[i]) + b[i];
      out[i + 1] = (a[i + 1] - b[i + 1]) + b[i + 1];
      out[i + 2] = (a[i + 2] - b[i + 2]) + b[i + 2];
      out[i + 3] = (a[i + 3] - b[i + 3]) + b[i + 3];
    }
  for (; i < n; i++)
    out[i] = (a[i] - b[i]) + b[i];
}

typedef struct {
  float *out, *d;
  const float *se, *sn;
  int width, height;
  const CreaseRect *box;   /* NULL: nothing filtered */
} FoldsRows;

/* The rows of piece @index: D_src into d on the box. */
static void
box_difference_job (guint index, guint n, gpointer data)
{
  const FoldsRows *j = data;
  const CreaseRect *b = j->box;
  int y0 = b->y + (int) ((gint64) b->height * index / n);
  int y1 = b->y + (int) ((gint64) b->height * (index + 1) / n);

  for (int y = y0; y < y1; y++)
    {
      gsize at = (gsize) y * j->width + b->x;

      difference (j->d + at, j->se + at, j->sn + at, b->width);
    }
}

/* The rows of piece @index: sn + D_folds, D_src where the box does not reach. */
static void
add_sn_job (guint index, guint n, gpointer data)
{
  const FoldsRows *j = data;
  const CreaseRect *b = j->box;
  int y0 = (int) ((gint64) j->height * index / n), y1 = (int) ((gint64) j->height * (index + 1) / n);

  for (int y = y0; y < y1; y++)
    {
      gsize row = (gsize) y * j->width;

      if (b == NULL || y < b->y || y >= b->y + b->height)
        {
          unfiltered (j->out + row, j->se + row, j->sn + row, j->width);
          continue;
        }
      unfiltered (j->out + row, j->se + row, j->sn + row, b->x);
      add_plane (j->out + row + b->x, j->sn + row + b->x, b->width);
      row += b->x + b->width;
      unfiltered (j->out + row, j->se + row, j->sn + row, j->width - b->x - b->width);
    }
}

/* The plane the methods read for F_se: F_se's own (the paper), or sn + D_folds
 * (doc/algorithm.md §5a) made on the painted pixels' box. The filter reads the region map
 * only through that box, so a dab or an erase inside it keeps D_folds as it is. A run of
 * DaWF alone (a drag's preview) reads it only on BM and next to it, and has it filtered
 * only for there when its planes are new (crease_folds_filter_box_kept()); such a plane
 * serves only runs that read no more of it, with the same BM. */
const CreaseImage *
crease_pipeline_run_folds (CreasePipeline *p, CreaseResult *result)
{
  const CreaseImage *sn = p->plane[CREASE_ROLE_SN], *se = p->plane[CREASE_ROLE_SE];
  gint64 start = g_get_monotonic_time ();
  gsize n = crease_image_n_pixels (se);
  const CreaseRect *box;
  guint64 iod_key;
  const float *sn_y, *se_y;
  float *out, *d;
  double iod;
  gboolean kept, bm_only, widened;
  FoldsRows rows;

  if (p->detail_used != CREASE_DETAIL_FOLDS)
    return se;
  iod = folds_iod (p, se->width, se->height, &iod_key);
  box = run_folds_box (p, iod_key, iod);
  guint64 keys[] = { p->plane_stage[CREASE_ROLE_SN].out, p->plane_stage[CREASE_ROLE_SE].out,
                     iod_key,
                     (guint64) (guint32) p->folds_box.x << 32 | (guint32) p->folds_box.y,
                     (guint64) (guint32) p->folds_box.width << 32 | (guint32) p->folds_box.height };
  /* Only for new planes (a drag): after a dab that moved the box, a whole filtering
   * still serves the dabs after it. */
  bm_only = p->folds_bm_only && p->folds_stage.out != 0
            && memcmp (p->folds_stage.keys, keys, 3 * sizeof (guint64)) != 0;
  kept = folds_read (p->se_folds, &p->folds_stage, keys, sizeof keys);
  /* A whole filtering serves every run; one for BM only, a run on the same BM that
   * reads no more. */
  if (kept && (p->folds_read_on == 0
               || (p->folds_bm_only && p->folds_read_on == p->labels_stage.out)))
    return p->se_folds;
  if (!kept && find_folds (p, keys, sizeof keys))
    return p->se_folds;
  /* A plane filtered for BM only, filtered whole for the same BM, is the same on every
   * pixel the runs before read: what they made from it stays. */
  widened = kept && !bm_only && p->folds_read_on == p->labels_stage.out;
  memcpy (p->folds_stage.keys, keys, sizeof keys);
  p->folds_previewed = p->previewing;
  d = crease_pipeline_floats (&p->folds_d, &p->folds_d_len, n);
  sn_y = crease_image_plane (sn, 0);
  se_y = crease_image_plane (se, 0);
  out = crease_image_plane (crease_pipeline_writable (&p->se_folds, se->width, se->height, 1), 0);
  rows = (FoldsRows) { out, d, se_y, sn_y, se->width, se->height, box };
  /* The filter reads D_src and writes D_folds on the box alone. */
  if (box != NULL)
    {
      crease_parallel_for (MIN (crease_parallel_chunks ((gsize) box->width * box->height),
                                (guint) box->height), box_difference_job, &rows);
      crease_folds_filter_box_into (d, se->width, se->height, box, iod, &p->folds_params,
                                    bm_only ? p->labels_te : NULL, &p->folds_scratch, out);
    }
  crease_parallel_for (MIN (crease_parallel_chunks (n), (guint) se->height), add_sn_job, &rows);
  p->folds_read_on = bm_only ? p->labels_stage.out : 0;
  if (!widened)
    crease_stage_produced (p, &p->folds_stage);
  crease_result_add_timing (result, "folds", crease_ms_since (start));
  return p->se_folds;
}

/* New photos: no D_folds made reads them (their planes have new stamps), and the current
 * one would be kept at the next filtering. */
void
crease_pipeline_folds_forget (CreasePipeline *p)
{
  g_clear_pointer (&p->se_folds, crease_image_unref);
  crease_stage_invalidate (&p->folds_stage);
  p->folds_previewed = FALSE;
  p->folds_read_on = 0;
  for (int k = 0; k < 2; k++)
    {
      g_clear_pointer (&p->folds_kept[k].plane, crease_image_unref);
      crease_stage_invalidate (&p->folds_kept[k].stage);
    }
}

void
crease_pipeline_set_folds_params (CreasePipeline *p, const CreaseFoldsParams *params)
{
  p->folds_params = *params;
  crease_stage_invalidate (&p->folds_box_stage);
  crease_stage_invalidate (&p->folds_stage);
  for (int k = 0; k < 2; k++)
    crease_stage_invalidate (&p->folds_kept[k].stage);
}
