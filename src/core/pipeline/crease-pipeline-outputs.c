/* SPDX-License-Identifier: GPL-3.0-or-later */
/* The pipeline's last stage: RGB images, difference planes and CorD of each method. */
#include "config.h"

#include <glib/gi18n-lib.h>

#include <math.h>
#include <string.h>

#include "crease-error.h"
#include "crease-parallel.h"
#include "crease-pipeline-private.h"

/* CorD, and CorD against the detail mapped: sn + D_folds in place of F_se under --detail
 * folds, eq. 7's own otherwise. Both on this thread: as two pool jobs of 0.3 ms they
 * waited for the pool's thread whenever the machine was busy. */
static void
cords (CreasePipeline *p, const float *yte, CreaseCord *cord, CreaseCord *cord0,
       CreaseCord *mapped)
{
  const float *sn = crease_image_plane (p->plane[CREASE_ROLE_SN], 0);
  const float *tn = crease_image_plane (p->plane[CREASE_ROLE_TN], 0);

  crease_cord (p->labels_te, sn, crease_image_plane (p->plane[CREASE_ROLE_SE], 0), tn, yte,
               cord, cord0);
  if (p->detail_used != CREASE_DETAIL_FOLDS || p->se_folds == NULL)
    *mapped = *cord;
  else
    crease_cord (p->labels_te, sn, crease_image_plane (p->se_folds, 0), tn, yte, mapped,
                 NULL);
}

static gboolean
unheld (const CreaseImage *image, const CreaseImage *like)
{
  return image && image->width == like->width && image->height == like->height
         && g_atomic_ref_count_compare ((gatomicrefcount *) &image->ref_count, 1);
}

/* An image the size of @like of @channels to write whole, in whichever of the last two
 * (@last, @spare) no result holds; @last becomes the spare. A drag changes the warp and
 * D_src on every move, and a new image each time cost its zeroing and page faults (13 MB
 * and 4 MB at 1040 x 1040) while the editor holds the result shown. */
static CreaseImage *
reused (CreaseImage **last, CreaseImage **spare, const CreaseImage *like, int channels)
{
  CreaseImage *out;

  if (unheld (*spare, like) && (*spare)->channels == channels)
    out = g_steal_pointer (spare);
  else if (unheld (*last, like) && (*last)->channels == channels)
    out = g_steal_pointer (last);
  else
    out = crease_image_new_unset (like->width, like->height, channels);
  if (*last != NULL)
    {
      g_clear_pointer (spare, crease_image_unref);
      *spare = g_steal_pointer (last);
    }
  return out;
}

static void
run_warp_rgb (CreasePipeline *p)
{
  const CreaseImage *tn = p->plane[CREASE_ROLE_TN];
  CreaseImage *rgb = reused (&p->warp_rgb, &p->warp_rgb_spare, tn, 3);

  crease_image_yuv_own_to_rgb_into (tn, rgb);
  p->warp_rgb = rgb;
}

/* D_src on @area, where a preview warped the sources; NaN elsewhere, which no view reads
 * (the heat map shows the regions only). */
static void
d_src_on (float *d, const float *se, const float *sn, int width, int height,
          const CreaseRect *area)
{
  for (int y = 0; y < height; y++)
    {
      gsize row = (gsize) y * width;

      if (y < area->y || y >= area->y + area->height)
        {
          for (int x = 0; x < width; x++)
            d[row + x] = NAN;
          continue;
        }
      for (int x = 0; x < area->x; x++)
        d[row + x] = NAN;
      for (int x = area->x; x < area->x + area->width; x++)
        d[row + x] = se[row + x] - sn[row + x];
      for (int x = area->x + area->width; x < width; x++)
        d[row + x] = NAN;
    }
}

typedef struct {
  float *d;
  const float *se, *sn;
  gsize n;
} DSrcJob;

static void
d_src_job (guint index, guint n_pieces, gpointer data)
{
  const DSrcJob *job = data;
  gsize end = job->n * (index + 1) / n_pieces;

  for (gsize i = job->n * index / n_pieces; i < end; i++)
    job->d[i] = job->se[i] - job->sn[i];
}

static void
run_shared_outputs (CreasePipeline *p)
{
  const CreaseImage *tn = p->plane[CREASE_ROLE_TN];
  gsize n = crease_image_n_pixels (tn);
  guint64 warp_keys[] = { p->plane_stage[CREASE_ROLE_TN].out };
  guint64 d_keys[] = { p->plane_stage[CREASE_ROLE_SN].out, p->plane_stage[CREASE_ROLE_SE].out };

  if (crease_stage_stale (&p->warp_rgb_stage, warp_keys, 1))
    {
      run_warp_rgb (p);
      crease_stage_produced (p, &p->warp_rgb_stage);
    }
  if (crease_stage_stale (&p->d_src_stage, d_keys, 2))
    {
      const float *se = crease_image_plane (p->plane[CREASE_ROLE_SE], 0);
      const float *sn = crease_image_plane (p->plane[CREASE_ROLE_SN], 0);
      CreaseImage *out = reused (&p->d_src, &p->d_src_spare, tn, 1);
      float *d = crease_image_plane (out, 0);

      if (p->sources_area.width > 0)
        d_src_on (d, se, sn, tn->width, tn->height, &p->sources_area);
      else
        {
          DSrcJob job = { d, se, sn, n };

          crease_parallel_for (crease_parallel_chunks (n), d_src_job, &job);
        }
      p->d_src = out;
      crease_stage_produced (p, &p->d_src_stage);
    }
}

/* doc/algorithm.md §15: Y_te with its lighting difference D_syn = Y_te - tn scaled by the
 * run's intensity, in p->y_scaled[@m]; @y itself at intensity 1. Outside BM, Y_te = tn. */
static const CreaseImage *
scaled_y (CreasePipeline *p, int m, const CreaseImage *y)
{
  const CreaseImage *tn = p->plane[CREASE_ROLE_TN];
  const guint32 *bm = (const guint32 *) p->bm_pixels->data;
  const float *py = crease_image_plane (y, 0), *pt = crease_image_plane (tn, 0);
  float a = (float) p->intensity, *out;

  if (p->intensity == 1.0)
    return y;
  out = crease_image_plane (crease_pipeline_writable (&p->y_scaled[m], y->width, y->height, 1), 0);
  memcpy (out, pt, crease_image_n_pixels (y) * sizeof (float));
  for (guint k = 0; k < p->bm_pixels->len; k++)
    out[bm[k]] = pt[bm[k]] + a * (py[bm[k]] - pt[bm[k]]);
  return p->y_scaled[m];
}

void
crease_pipeline_out_buffers_free (CreaseOutBuffer buffers[2])
{
  for (int b = 0; b < 2; b++)
    {
      g_clear_pointer (&buffers[b].rgb, crease_image_unref);
      g_clear_pointer (&buffers[b].d_syn, crease_image_unref);
      g_clear_pointer (&buffers[b].bm, g_array_unref);
      g_clear_pointer (&buffers[b].ys, g_array_unref);
    }
}

/* A new target: its outputs are written into new buffers. The old ones were kept as the
 * spares of a drag, but the first run of a new target writes while the editor still shows
 * the old one's result, so each method had a second buffer made then and kept for good
 * (65 MB at a face of 1040 x 1040, none of it made by a first target). A result that
 * shows them holds its own references. */
void
crease_pipeline_outputs_forget (CreasePipeline *p)
{
  g_clear_pointer (&p->warp_rgb, crease_image_unref);
  g_clear_pointer (&p->warp_rgb_spare, crease_image_unref);
  g_clear_pointer (&p->d_src, crease_image_unref);
  g_clear_pointer (&p->d_src_spare, crease_image_unref);
  crease_stage_invalidate (&p->warp_rgb_stage);
  crease_stage_invalidate (&p->d_src_stage);
  for (int m = 0; m < 4; m++)
    {
      crease_pipeline_out_buffers_free (p->out_buf[m]);
      p->out_rgb[m] = p->out_d_syn[m] = NULL;
      g_clear_pointer (&p->y_scaled[m], crease_image_unref);
      crease_stage_invalidate (&p->out_stage[m]);
    }
}

/* A buffer of method @m that no result holds: the one not written last when it is free,
 * else a new one that holds the warp alone. A result holds the other while the next run
 * writes this one, so a drag or a stroke rewrites only what changed, in pages already
 * mapped. */
static CreaseOutBuffer *
free_buffer (CreasePipeline *p, int m)
{
  const CreaseImage *tn = p->plane[CREASE_ROLE_TN];
  CreaseOutBuffer *buf = NULL;

  for (int b = 0; b < 2 && buf == NULL; b++)
    if (p->out_buf[m][b].rgb != p->out_rgb[m] && unheld (p->out_buf[m][b].rgb, tn)
        && unheld (p->out_buf[m][b].d_syn, tn))
      buf = &p->out_buf[m][b];
  for (int b = 0; b < 2 && buf == NULL; b++)
    if (p->out_buf[m][b].rgb == p->out_rgb[m] && unheld (p->out_buf[m][b].rgb, tn)
        && unheld (p->out_buf[m][b].d_syn, tn))
      buf = &p->out_buf[m][b];
  if (buf != NULL)
    return buf;
  buf = &p->out_buf[m][p->out_buf[m][0].rgb == p->out_rgb[m] && p->out_rgb[m] ? 1 : 0];
  g_clear_pointer (&buf->rgb, crease_image_unref);
  g_clear_pointer (&buf->d_syn, crease_image_unref);
  /* warp_stamp 0: update_buffer() copies the warp into the whole of both */
  buf->rgb = crease_image_new_unset (tn->width, tn->height, 3);
  buf->d_syn = crease_image_new_unset (tn->width, tn->height, 1);
  buf->warp_stamp = 0;
  return buf;
}

static void
put_warp (CreasePipeline *p, CreaseOutBuffer *buf, guint32 i, gsize n)
{
  for (int c = 0; c < 3; c++)
    buf->rgb->data[c * n + i] = p->warp_rgb->data[c * n + i];
  buf->d_syn->data[i] = 0.0f;
}

typedef struct {
  CreaseOutBuffer *buf;
  const CreaseImage *warp;
  gsize n;
  int planes;     /* 3: RGB alone; 4: D_syn's zeros too */
} WarpCopy;

/* The warp into a buffer whole, a plane a piece (RGB's three, D_syn's zeros) on the pool:
 * on a cold aligned map these 5.6 MB of writes were a serial 0.3 ms. */
static void
warp_copy_job (guint index, guint n_pieces, gpointer data)
{
  WarpCopy *c = data;
  gsize bytes = c->n * sizeof (float);

  for (guint k = index; k < (guint) c->planes; k += n_pieces)
    if (k < 3)
      memcpy (c->buf->rgb->data + k * c->n, c->warp->data + k * c->n, bytes);
    else
      memset (c->buf->d_syn->data, 0, bytes);
}

/* Brings @buf to Y_te @y on BM: the pixels that left BM get the warp back, and only the
 * pixels of BM whose Y (to the bit) or warp changed are converted again. */
static void
update_buffer (CreasePipeline *p, CreaseOutBuffer *buf, const CreaseImage *y)
{
  const CreaseImage *tn = p->plane[CREASE_ROLE_TN];
  const guint32 *bm = (const guint32 *) p->bm_pixels->data, *old;
  const float *py = crease_image_plane (y, 0), *pt = crease_image_plane (tn, 0), *old_y;
  gsize n = crease_image_n_pixels (tn), n_old, i = 0;
  g_autoptr (GArray) changed = g_array_new (FALSE, FALSE, sizeof (guint32));
  GArray *ys;
  guint32 *to, n_changed = 0;
  float *out_y;

  if (buf->bm == NULL)
    {
      buf->bm = g_array_new (FALSE, FALSE, sizeof (guint32));
      buf->ys = g_array_new (FALSE, FALSE, sizeof (float));
    }
  if (buf->warp_stamp != p->warp_rgb_stage.out || buf->colour != (int) p->colour_used)
    {
      /* A buffer written before (warp_stamp not 0) has D_syn 0 off its BM: only its BM is
       * zeroed (a drag's every move), and the new BM is written below. */
      WarpCopy copy = { buf, p->warp_rgb, n, buf->warp_stamp != 0 ? 3 : 4 };

      crease_parallel_for (crease_parallel_chunks (n) > 1 ? copy.planes : 1, warp_copy_job, &copy);
      if (copy.planes == 3)
        for (guint k = 0; k < buf->bm->len; k++)
          buf->d_syn->data[g_array_index (buf->bm, guint32, k)] = 0.0f;
      g_array_set_size (buf->bm, 0);
      g_array_set_size (buf->ys, 0);
      buf->warp_stamp = p->warp_rgb_stage.out;
      buf->colour = p->colour_used;
    }
  old = (const guint32 *) buf->bm->data;
  old_y = (const float *) buf->ys->data;
  n_old = buf->bm->len;
  /* Written through pointers: a g_array_append_val() a pixel was most of this loop. */
  ys = g_array_sized_new (FALSE, FALSE, sizeof (float), p->bm_pixels->len);
  g_array_set_size (ys, p->bm_pixels->len);
  g_array_set_size (changed, p->bm_pixels->len);
  to = (guint32 *) changed->data;
  out_y = (float *) ys->data;
  for (guint k = 0; k < p->bm_pixels->len; k++)
    {
      guint32 at = bm[k];
      gboolean same = FALSE;

      for (; i < n_old && old[i] < at; i++)
        put_warp (p, buf, old[i], n);
      if (i < n_old && old[i] == at)
        same = memcmp (&old_y[i++], &py[at], sizeof (float)) == 0;
      if (!same)
        {
          to[n_changed++] = at;
          buf->d_syn->data[at] = py[at] - pt[at];
        }
      out_y[k] = py[at];
    }
  for (; i < n_old; i++)
    put_warp (p, buf, old[i], n);
  crease_image_yuv_to_rgb_full_at (y, tn, to, n_changed,
                                   p->colour_used == CREASE_COLOUR_KEEP_CHROMA, buf->rgb);
  g_array_set_size (buf->bm, 0);
  g_array_append_vals (buf->bm, p->bm_pixels->data, p->bm_pixels->len);
  g_array_unref (buf->ys);
  buf->ys = ys;
}

/* The bounding box of te-grid pixels added in ascending index order. */
typedef struct {
  int width, row, y;
  CreaseRect box;
} BoxScan;

static void
box_add (BoxScan *s, guint32 at)
{
  int x;

  while (at >= (guint32) (s->row + s->width))
    {
      s->row += s->width;
      s->y++;
    }
  x = (int) at - s->row;
  if (s->box.width == 0)
    s->box = (CreaseRect) { x, s->y, 1, 1 };
  else
    {
      int x0 = MIN (s->box.x, x), x1 = MAX (s->box.x + s->box.width, x + 1);

      s->box = (CreaseRect) { x0, s->box.y, x1 - x0, s->y + 1 - s->box.y };
    }
}

/* Where method @m's next output, Y_te @py on BM, differs from its last (@last, NULL:
 * none): the pixels whose Y changed to the bit, or that entered or left BM; all of the
 * te grid under another warp. */
static CreaseRect
changed_box (CreasePipeline *p, const CreaseOutBuffer *last, const float *py)
{
  const CreaseImage *tn = p->plane[CREASE_ROLE_TN];
  const guint32 *bm = (const guint32 *) p->bm_pixels->data, *old;
  const float *old_y;
  BoxScan s = { tn->width, 0, 0, { 0, 0, 0, 0 } };
  guint i = 0, j = 0, n_old;

  if (last == NULL || last->bm == NULL || last->warp_stamp != p->warp_rgb_stage.out
      || last->colour != (int) p->colour_used)
    return (CreaseRect) { 0, 0, tn->width, tn->height };
  old = (const guint32 *) last->bm->data;
  old_y = (const float *) last->ys->data;
  n_old = last->bm->len;
  while (i < p->bm_pixels->len || j < n_old)
    {
      guint32 a = i < p->bm_pixels->len ? bm[i] : G_MAXUINT32, b = j < n_old ? old[j] : G_MAXUINT32;

      if (a != b || memcmp (&old_y[j], &py[a], sizeof (float)) != 0)
        box_add (&s, MIN (a, b));
      i += a <= b;
      j += b <= a;
    }
  return s.box;
}

static CreaseOutBuffer *
last_output (CreasePipeline *p, int m)
{
  for (int b = 0; b < 2; b++)
    if (p->out_rgb[m] != NULL && p->out_buf[m][b].rgb == p->out_rgb[m])
      return &p->out_buf[m][b];
  return NULL;
}

/* RGB, D_syn and CorD of one method. Outside BM, Y_te = tn exactly (doc/algorithm.md §5,
 * eq. 4), so the RGB there is the warp's and D_syn is 0. */
static void
run_method_outputs (CreasePipeline *p, int m, const CreaseImage *y, guint64 y_stamp)
{
  guint64 keys[] = { y_stamp, p->warp_rgb_stage.out, p->labels_stage.out, p->d_src_stage.out,
                     p->colour_used, crease_pipeline_intensity_key (p) };
  CreaseOutBuffer *buf;
  const float *py;

  if (!crease_stage_stale (&p->out_stage[m], keys, 6) && p->out_rgb[m] && p->out_d_syn[m])
    return;
  y = scaled_y (p, m, y);
  py = crease_image_plane (y, 0);
  p->out_changed[m] = changed_box (p, last_output (p, m), py);
  p->out_serial[m]++;
  buf = free_buffer (p, m);
  update_buffer (p, buf, y);
  p->out_rgb[m] = buf->rgb;
  p->out_d_syn[m] = buf->d_syn;
  cords (p, py, &p->out_cord[m], &p->out_cord0[m], &p->out_cord_mapped[m]);
  crease_stage_produced (p, &p->out_stage[m]);
}

static void
note_output (const CreasePipeline *p, int m, CreaseMethods method, CreaseResult *result)
{
  int k = crease_mapping_index (method);

  result->out_serial[k] = p->out_serial[m];
  result->out_changed[k] = p->out_changed[m];
}

void
crease_pipeline_run_outputs (CreasePipeline *p, CreaseResult *result)
{
  gint64 start = g_get_monotonic_time ();

  run_shared_outputs (p);
  result->warp = crease_image_ref (p->warp_rgb);
  result->d_src = crease_image_ref (p->d_src);
  if (result->methods & CREASE_METHOD_DAWF)
    {
      run_method_outputs (p, 0, p->y_dawf, p->dawf_stage.out);
      result->dawf = crease_image_ref (p->out_rgb[0]);
      result->d_syn_dawf = crease_image_ref (p->out_d_syn[0]);
      result->cord_dawf = p->out_cord[0];
      result->cord0_dawf = p->out_cord0[0];
      result->cord_mapped_dawf = p->out_cord_mapped[0];
      note_output (p, 0, CREASE_METHOD_DAWF, result);
    }
  if (result->methods & CREASE_METHOD_ERI)
    {
      run_method_outputs (p, 1, p->y_eri, p->eri_stage.out);
      result->eri = crease_image_ref (p->out_rgb[1]);
      result->d_syn_eri = crease_image_ref (p->out_d_syn[1]);
      result->cord_eri = p->out_cord[1];
      result->cord0_eri = p->out_cord0[1];
      result->cord_mapped_eri = p->out_cord_mapped[1];
      note_output (p, 1, CREASE_METHOD_ERI, result);
    }
  if (result->methods & CREASE_METHOD_VTC)
    {
      run_method_outputs (p, 2, p->y_vtc, p->vtc_stage.out);
      result->vtc = crease_image_ref (p->out_rgb[2]);
      result->d_syn_vtc = crease_image_ref (p->out_d_syn[2]);
      result->cord_vtc = p->out_cord[2];
      result->cord0_vtc = p->out_cord0[2];
      result->cord_mapped_vtc = p->out_cord_mapped[2];
      note_output (p, 2, CREASE_METHOD_VTC, result);
    }
  if (result->methods & CREASE_METHOD_MD)
    {
      run_method_outputs (p, 3, p->y_md, p->md_stage.out);
      result->md = crease_image_ref (p->out_rgb[3]);
      result->d_syn_md = crease_image_ref (p->out_d_syn[3]);
      result->cord_md = p->out_cord[3];
      result->cord0_md = p->out_cord0[3];
      result->cord_mapped_md = p->out_cord_mapped[3];
      note_output (p, 3, CREASE_METHOD_MD, result);
    }
  result->labels = crease_labels_ref (p->labels_te);
  if (p->landmarks_te && !p->aligned)
    result->landmarks_te = crease_landmarks_copy (p->landmarks_te);
  crease_result_add_timing (result, "compose", crease_ms_since (start));
}

static void
image_only_method (CreasePipeline *p, int m, const CreaseImage *y, CreaseImage **rgb,
                   CreaseCord *cord, CreaseCord *cord0, CreaseCord *mapped)
{
  const CreaseImage *tn = p->plane[CREASE_ROLE_TN];

  y = scaled_y (p, m, y);

  *rgb = crease_image_yuv_to_rgb_full (y, tn, p->colour_used == CREASE_COLOUR_KEEP_CHROMA);
  cords (p, crease_image_plane (y, 0), cord, cord0, mapped);
}

/* CREASE_RUN_IMAGE_ONLY: each image converted whole, once; nothing kept for a next run. */
void
crease_pipeline_run_image_only_outputs (CreasePipeline *p, CreaseMethods asked, CreaseResult *result)
{
  gint64 start = g_get_monotonic_time ();

  if (asked & CREASE_METHOD_WARP)
    {
      run_shared_outputs (p);
      result->warp = crease_image_ref (p->warp_rgb);
    }
  if (result->methods & CREASE_METHOD_DAWF)
    image_only_method (p, 0, p->y_dawf, &result->dawf, &result->cord_dawf, &result->cord0_dawf,
                       &result->cord_mapped_dawf);
  if (result->methods & CREASE_METHOD_ERI)
    image_only_method (p, 1, p->y_eri, &result->eri, &result->cord_eri, &result->cord0_eri,
                       &result->cord_mapped_eri);
  if (result->methods & CREASE_METHOD_VTC)
    image_only_method (p, 2, p->y_vtc, &result->vtc, &result->cord_vtc, &result->cord0_vtc,
                       &result->cord_mapped_vtc);
  if (result->methods & CREASE_METHOD_MD)
    image_only_method (p, 3, p->y_md, &result->md, &result->cord_md, &result->cord0_md,
                       &result->cord_mapped_md);
  result->labels = crease_labels_ref (p->labels_te);
  if (p->landmarks_te && !p->aligned)
    result->landmarks_te = crease_landmarks_copy (p->landmarks_te);
  crease_result_add_timing (result, "compose", crease_ms_since (start));
}

/* The first pixel of @n in @y (of the @at indices when not NULL) that is not finite, or -1. */
static gssize
first_not_finite (const CreaseImage *y, const guint32 *at, gsize n)
{
  const float *py = crease_image_plane (y, 0);

  for (gsize k = 0; k < n; k++)
    if (!isfinite (py[at ? at[k] : k]))
      return at ? at[k] : k;
  return -1;
}

/* A non-finite Y_te would be written as black or magenta pixels beside a CorD of NaN:
 * inside the parameter ranges it cannot happen, so it is an error, never an output.
 * Method @m's Y of stamp @stamp is checked once. Off BM, DaWF's Y is the TN plane (the
 * solve copies it there): once that plane is known finite, only BM is read. */
gboolean
crease_pipeline_check_finite (CreasePipeline *p, int m, const CreaseImage *y, guint64 stamp,
                              const char *method, GError **error)
{
  const CreaseImage *tn = p->plane[CREASE_ROLE_TN];
  guint64 tn_stamp = p->plane_stage[CREASE_ROLE_TN].out;
  gssize bad;

  if (stamp != 0 && p->finite_stamp[m] == stamp)
    return TRUE;
  if (m == 0 && p->finite_tn != tn_stamp
      && first_not_finite (tn, NULL, crease_image_n_pixels (tn)) < 0)
    p->finite_tn = tn_stamp;
  if (m == 0 && p->finite_tn == tn_stamp)
    bad = first_not_finite (y, (const guint32 *) p->bm_pixels->data, p->bm_pixels->len);
  else
    bad = first_not_finite (y, NULL, crease_image_n_pixels (y));
  if (bad >= 0)
    {
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_FAILED,
                   _("%s gave a value that is not a finite number at pixel (%d, %d): "
                   "bring the parameters closer to their defaults"), method,
                   (int) (bad % y->width), (int) (bad / y->width));
      return FALSE;
    }
  p->finite_stamp[m] = stamp;
  return TRUE;
}
