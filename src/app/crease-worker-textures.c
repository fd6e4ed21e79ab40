/* SPDX-License-Identifier: GPL-3.0-or-later */
/* The worker's textures: a result's pictures as tiles over the target, made again only
 * where they changed. Runs on the worker thread. */
#include "config.h"

#include <string.h>

#include "crease-heat.h"
#include "crease-palette.h"
#include "crease-worker-private.h"

static void
mark_reduced (GdkTexture *texture, int reduction)
{
  if (texture != NULL && reduction > 1)
    crease_texture_set_reduction (texture, reduction);
}

void
crease_worker_bases_clear (TextureBases *b)
{
  g_clear_pointer (&b->target, crease_image_unref);
  g_clear_object (&b->target_texture);
  g_clear_object (&b->white);
  for (int i = 0; i < N_TILERS; i++)
    g_clear_pointer (&b->tilers[i], crease_tiler_free);
  memset (b->dirty, 0, sizeof b->dirty);
}

static void
dirty_add (Dirty *d, const CreaseRect *box)
{
  if (box->width > 0 && d->box.width == 0)
    d->box = *box;
  else if (box->width > 0)
    {
      int x0 = MIN (d->box.x, box->x), y0 = MIN (d->box.y, box->y);
      int x1 = MAX (d->box.x + d->box.width, box->x + box->width);
      int y1 = MAX (d->box.y + d->box.height, box->y + box->height);

      d->box = (CreaseRect) { x0, y0, x1 - x0, y1 - y0 };
    }
}

/* An output seen (@serial, its change @box); out of order or unnumbered: all of it. */
static void
dirty_note (Dirty *d, guint64 serial, const CreaseRect *box)
{
  if (serial != 0 && serial == d->serial)
    return;
  if (serial == 0 || serial != d->serial + 1)
    d->all = TRUE;
  else
    dirty_add (d, box);
  d->serial = serial;
}

/* The box to make again (NULL: all), and nothing left to make. */
static const CreaseRect *
dirty_take (Dirty *d, CreaseRect *box)
{
  gboolean all = d->all;

  *box = d->box;
  d->all = FALSE;
  d->box = (CreaseRect) { 0, 0, 0, 0 };
  return all ? NULL : box;
}

static CreaseTiler *
tiler_of (TextureBases *b, int slot)
{
  if (b->tilers[slot] == NULL)
    b->tilers[slot] = crease_tiler_new ();
  crease_tiler_set_stop (b->tilers[slot], b->stop, b->stop_data);
  return b->tilers[slot];
}

/* A box taken that was not made after all (stopped): to make next time, with what
 * changed since. */
static void
dirty_give_back (Dirty *d, const CreaseRect *taken)
{
  if (taken == NULL)
    d->all = TRUE;
  else
    dirty_add (d, taken);
}

static GdkTexture *
target_base (TextureBases *b, const CreaseResult *r, int reduction)
{
  if (b->target != r->target)
    {
      crease_worker_bases_clear (b);
      b->target = crease_image_ref (r->target);
      /* At full size, the target's view shows this very texture. */
      if (reduction > 1)
        {
          b->target_texture = crease_texture_from_image (r->target);
          mark_reduced (b->target_texture, reduction);
        }
      else
        b->target_texture = crease_texture_from_photo (r->target);
    }
  return b->target_texture;
}

static GdkTexture *
white_base (TextureBases *b, const CreaseResult *r, int reduction)
{
  if (b->white == NULL || b->white_width != r->frame_width || b->white_height != r->frame_height)
    {
      g_clear_object (&b->white);
      /* 8-bit, as a photo: at 12 MP a float zero plane and its ARGB map were 112 MB. */
      b->white = crease_texture_white (r->frame_width, r->frame_height);
      mark_reduced (b->white, reduction);
      b->white_width = r->frame_width;
      b->white_height = r->frame_height;
    }
  return b->white;
}

/* The result view shows the whole target: the te grid's picture over F_tn, or (@heat) its
 * heat map saturating at @scale over white. A method's tiler is told what changed
 * (@dirty), the others compare the picture with the last. */
static GdkTexture *
tiled_texture (TextureBases *b, const CreaseWorkerReply *reply, CreaseImage *image,
               gboolean heat, double scale, int slot, Dirty *dirty)
{
  const CreaseResult *r = reply->result;
  CreaseTiler *tiler;
  GdkTexture *base, *texture;
  const CreaseRect *within = NULL;
  CreaseRect box;

  if (image == NULL || b->stopped)
    return NULL;
  base = heat ? white_base (b, r, reply->reduction) : target_base (b, r, reply->reduction);
  tiler = tiler_of (b, slot);
  if (dirty != NULL)
    within = dirty_take (dirty, &box);
  if (dirty != NULL && heat)
    texture = crease_tiler_heat_in (tiler, base, image, scale, r->frame_x, r->frame_y, within);
  else if (dirty != NULL)
    texture = crease_tiler_image_in (tiler, base, image, r->frame_x, r->frame_y, within);
  else if (heat)
    texture = crease_tiler_heat (tiler, base, image, scale, r->frame_x, r->frame_y);
  else
    texture = crease_tiler_image (tiler, base, image, r->frame_x, r->frame_y);
  if (texture == NULL && dirty != NULL)
    dirty_give_back (dirty, within);
  b->made += crease_tiler_get_made (tiler);
  b->stopped |= texture == NULL;
  return texture;
}

CreaseTextures
crease_texture_rgb (CreaseMethods method)
{
  switch (method)
    {
    case CREASE_METHOD_DAWF: return CREASE_TEXTURE_DAWF;
    case CREASE_METHOD_ERI: return CREASE_TEXTURE_ERI;
    case CREASE_METHOD_VTC: return CREASE_TEXTURE_VTC;
    case CREASE_METHOD_MD: return CREASE_TEXTURE_MD;
    case CREASE_METHOD_WARP:
    default: return 0;
    }
}

CreaseTextures
crease_texture_d_syn (CreaseMethods method)
{
  return (CreaseTextures) ((guint) crease_texture_rgb (method) * CREASE_TEXTURE_D_SYN);
}

void
crease_worker_build_textures (CreaseWorkerReply *reply, CreaseTextures textures, TextureBases *b)
{
  const CreaseResult *r = reply->result;
  double scale = 1;

  b->made = 0;
  if ((textures & CREASE_TEXTURE_HEAT) && r->d_src)
    {
      /* D_src in the regions, as the comparison sheet shows it; one scale for it and
       * every D_syn, so that they compare by colour. */
      g_autoptr (CreaseImage) in_regions = crease_heat_in_regions (r->d_src, r->labels, &scale);

      reply->heat_scale = scale;
      reply->d_src = tiled_texture (b, reply, in_regions, TRUE, scale, TILER_D_SRC, NULL);
      reply->textures |= CREASE_TEXTURE_HEAT;
    }
  for (int k = 0; k < CREASE_N_MAPPINGS; k++)
    {
      CreaseImage *rgb, *d_syn;

      crease_result_method (r, crease_mappings[k], &rgb, &d_syn, NULL, NULL);
      /* Seen whether made or not: a view shown later knows what changed since it was. */
      if (rgb)
        dirty_note (&b->dirty[TILER_RGB + k], r->out_serial[k], &r->out_changed[k]);
      if (d_syn)
        dirty_note (&b->dirty[TILER_D_SYN + k], r->out_serial[k], &r->out_changed[k]);
      if (rgb && (textures & crease_texture_rgb (crease_mappings[k])))
        {
          reply->mapped[k] = tiled_texture (b, reply, rgb, FALSE, 0, TILER_RGB + k,
                                            &b->dirty[TILER_RGB + k]);
          reply->textures |= crease_texture_rgb (crease_mappings[k]);
        }
      if (reply->d_src && d_syn && (textures & crease_texture_d_syn (crease_mappings[k])))
        {
          reply->d_syn[k] = tiled_texture (b, reply, d_syn, TRUE, scale, TILER_D_SYN + k,
                                           &b->dirty[TILER_D_SYN + k]);
          reply->textures |= crease_texture_d_syn (crease_mappings[k]);
        }
      mark_reduced (reply->mapped[k], reply->reduction);
      mark_reduced (reply->d_syn[k], reply->reduction);
    }
  if (r->warp && (textures & CREASE_TEXTURE_WARP))
    {
      reply->warp = tiled_texture (b, reply, r->warp, FALSE, 0, TILER_WARP, NULL);
      reply->textures |= CREASE_TEXTURE_WARP;
    }
  if ((textures & CREASE_TEXTURE_LABELS) && r->labels)
    {
      reply->textures |= CREASE_TEXTURE_LABELS;
      reply->labels = crease_tiler_labels (tiler_of (b, TILER_LABELS), r->labels, r->frame_x,
                                           r->frame_y, r->frame_width, r->frame_height);
      b->made += crease_tiler_get_made (b->tilers[TILER_LABELS]);
    }
  mark_reduced (reply->warp, reply->reduction);
  mark_reduced (reply->d_src, reply->reduction);
  mark_reduced (reply->labels, reply->reduction);
}

void
crease_mouth_outline_free (CreaseMouthOutline *outline)
{
  if (outline == NULL)
    return;
  cairo_surface_destroy (outline->tint);
  g_array_unref (outline->edges);
  g_free (outline);
}

static void
add_edge (GArray *edges, double x0, double y0, double x1, double y1)
{
  float e[4] = { (float) x0, (float) y0, (float) x1, (float) y1 };

  g_array_append_vals (edges, e, 4);
}

/* The edges of each mask pixel that borders no mask pixel; pixel (x, y) covers
 * [x - 0.5, x + 0.5] of the image, a reduced one k of them. */
static void
outline_edges (CreaseMouthOutline *m, const CreaseLabels *mask, int frame_x, int frame_y,
               int x0, int y0, int x1, int y1)
{
  int W = mask->width, H = mask->height, k = m->scale;
  int stride = cairo_image_surface_get_stride (m->tint);
  guchar *data = cairo_image_surface_get_data (m->tint);

  for (int y = y0; y <= y1; y++)
    for (int x = x0; x <= x1; x++)
      {
        const guint8 *p = mask->data + (gsize) y * W + x;
        double left = (frame_x + x) * k - 0.5, top = (frame_y + y) * k - 0.5;

        if (!*p)
          continue;
        data[(y - y0) * stride + (x - x0)] = 0xff;
        if (x == 0 || !p[-1])
          add_edge (m->edges, left, top, left, top + k);
        if (x == W - 1 || !p[1])
          add_edge (m->edges, left + k, top, left + k, top + k);
        if (y == 0 || !p[-W])
          add_edge (m->edges, left, top, left + k, top);
        if (y == H - 1 || !p[W])
          add_edge (m->edges, left, top + k, left + k, top + k);
      }
  cairo_surface_mark_dirty (m->tint);
}

CreaseMouthOutline *
crease_worker_mouth_outline (const CreaseLabels *mask, int frame_x, int frame_y, int reduction)
{
  CreaseMouthOutline *m;
  int x0, y0, x1 = -1, y1 = -1;

  if (mask == NULL)
    return NULL;
  x0 = mask->width;
  y0 = mask->height;
  for (int y = 0; y < mask->height; y++)
    for (int x = 0; x < mask->width; x++)
      if (mask->data[(gsize) y * mask->width + x])
        {
          x0 = MIN (x0, x);
          y0 = MIN (y0, y);
          x1 = MAX (x1, x);
          y1 = MAX (y1, y);
        }
  if (x1 < 0)
    return NULL;
  m = g_new0 (CreaseMouthOutline, 1);
  m->tint = cairo_image_surface_create (CAIRO_FORMAT_A8, x1 - x0 + 1, y1 - y0 + 1);
  m->edges = g_array_new (FALSE, FALSE, sizeof (float));
  m->scale = MAX (1, reduction);
  m->x = (frame_x + x0) * m->scale;
  m->y = (frame_y + y0) * m->scale;
  outline_edges (m, mask, frame_x, frame_y, x0, y0, x1, y1);
  return m;
}
