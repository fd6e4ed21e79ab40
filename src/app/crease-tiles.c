/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Result pictures as grids of tile textures: made on the worker, only changed tiles anew. */
#include "config.h"

#include <math.h>
#include <string.h>

#include "crease-palette.h"
#include "crease-tiles.h"

#define TILE CREASE_TILE_SIZE
#define MAX_LEVELS CREASE_PYRAMID_MAX_LEVELS
/* Level pixels of its neighbours each tile holds around its own: a bilinear sample by
 * its edge, even half a device pixel beyond it, reads what the whole picture's would. */
#define APRON 2
/* Grid pixels around a tile whose values reach its levels and its border. */
#define REACH (APRON << (MAX_LEVELS - 1))

typedef struct {
  cairo_surface_t *surface;
  GdkTexture *texture;      /* made on demand, on the main thread (GPU renderers) */
  int x, y;                 /* the surface's pixel (0, 0) in this level of the grid */
} TileLevel;

typedef struct {
  gatomicrefcount refs;
  int x0, y0, x1, y1;       /* its own pixels of the grid, at level 0 */
  TileLevel level[MAX_LEVELS];
} Tile;

typedef struct {
  int x, y, width, height;  /* the grid's place in the frame */
  int frame_width, frame_height;
  int cols, rows, n_levels;
  Tile **tiles;             /* cols × rows; NULL: transparent */
} Grid;

typedef enum { SOURCE_IMAGE, SOURCE_HEAT, SOURCE_LABELS } SourceKind;

/* What a grid is made from, placed at (@sx, @sy) of it; the grid is transparent
 * elsewhere. */
typedef struct {
  SourceKind kind;
  CreaseImage *image;
  CreaseLabels *labels;
  double scale;
  int sx, sy, sw, sh;
  int channels;
} Source;

struct _CreaseTiler {
  Source last;
  GdkTexture *base;
  Grid grid;                              /* .tiles: the last call's */
  gboolean placed;
  GdkTexture *texture;                    /* the last call's */
  guint made;
  CreaseTilerStop stop;                   /* asked before each tile, or NULL */
  gpointer stop_data;
};

static Tile *
tile_ref (Tile *tile)
{
  if (tile != NULL)
    g_atomic_ref_count_inc (&tile->refs);
  return tile;
}

static void
tile_unref (Tile *tile)
{
  if (tile == NULL || !g_atomic_ref_count_dec (&tile->refs))
    return;
  for (int k = 0; k < MAX_LEVELS; k++)
    {
      g_clear_pointer (&tile->level[k].surface, cairo_surface_destroy);
      g_clear_object (&tile->level[k].texture);
    }
  g_free (tile);
}

static void
grid_free (gpointer data)
{
  Grid *g = data;

  for (int i = 0; i < g->cols * g->rows; i++)
    tile_unref (g->tiles[i]);
  g_free (g->tiles);
  g_free (g);
}

/* Level @k's size of a side of @n pixels, and a tile side [@a, @b) in it. */
static int
level_size (int n, int k)
{
  for (int i = 0; i < k; i++)
    n = (n + 1) / 2;
  return n;
}

static void
level_span (int a, int b, int n, int k, int *s, int *e)
{
  *s = a >> k;
  *e = b == n ? level_size (n, k) : b >> k;
}

CreaseTiler *
crease_tiler_new (void)
{
  return g_new0 (CreaseTiler, 1);
}

static void
source_clear (Source *s)
{
  g_clear_pointer (&s->image, crease_image_unref);
  g_clear_pointer (&s->labels, crease_labels_free);
}

static void
tiler_reset (CreaseTiler *t)
{
  for (int i = 0; i < t->grid.cols * t->grid.rows; i++)
    tile_unref (t->grid.tiles[i]);
  g_clear_pointer (&t->grid.tiles, g_free);
  t->grid.cols = t->grid.rows = 0;
  t->placed = FALSE;
}

void
crease_tiler_free (CreaseTiler *t)
{
  if (t == NULL)
    return;
  tiler_reset (t);
  source_clear (&t->last);
  g_clear_object (&t->base);
  g_clear_object (&t->texture);
  g_free (t);
}

void
crease_tiler_set_stop (CreaseTiler *t, CreaseTilerStop stop, gpointer data)
{
  t->stop = stop;
  t->stop_data = data;
}

guint
crease_tiler_get_made (CreaseTiler *t)
{
  return t->made;
}

/* @n pixels of row @gy of the grid from @gx. */
static void
source_row (const Source *s, int gx, int gy, int n, guint32 *out)
{
  int y = gy - s->sy, a = MAX (gx, s->sx), b = MIN (gx + n, s->sx + s->sw);

  if (y < 0 || y >= s->sh || a >= b)
    {
      memset (out, 0, (gsize) n * sizeof (guint32));
      return;
    }
  /* transparent only where the source is not: a drag remakes every pixel of every tile */
  memset (out, 0, (gsize) (a - gx) * sizeof (guint32));
  memset (out + (b - gx), 0, (gsize) (gx + n - b) * sizeof (guint32));
  if (s->kind == SOURCE_IMAGE)
    crease_image_row_argb (s->image, a - s->sx, y, b - a, out + (a - gx));
  else if (s->kind == SOURCE_HEAT)
    crease_heat_row_argb (s->image, s->scale, a - s->sx, y, b - a, out + (a - gx));
  else
    crease_labels_row_argb (s->labels, a - s->sx, y, b - a, out + (a - gx));
}

/* TRUE when @s and @old (of the same size and place) are the same in the grid's
 * [@x0, @x1) × [@y0, @y1). */
static gboolean
source_same (const Source *s, const Source *old, int x0, int y0, int x1, int y1)
{
  int a = MAX (x0, s->sx) - s->sx, b = MIN (x1, s->sx + s->sw) - s->sx;
  int top = MAX (y0, s->sy) - s->sy, bottom = MIN (y1, s->sy + s->sh) - s->sy;

  for (int y = top; y < bottom && a < b; y++)
    if (s->kind == SOURCE_LABELS)
      {
        gsize at = (gsize) y * s->sw + a;

        if (memcmp (s->labels->data + at, old->labels->data + at, b - a) != 0)
          return FALSE;
      }
    else if (crease_image_is_compact (s->image) || crease_image_is_compact (old->image))
      {
        /* a compact image against a float one is taken as changed: redrawn */
        if (!crease_image_is_compact (s->image) || !crease_image_is_compact (old->image)
            || memcmp (crease_image_compact_row (s->image, y) + 3 * (gsize) a,
                       crease_image_compact_row (old->image, y) + 3 * (gsize) a,
                       3 * (gsize) (b - a)) != 0)
          return FALSE;
      }
    else
      for (int c = 0; c < s->image->channels; c++)
        {
          const float *p = crease_image_plane (s->image, c) + (gsize) y * s->sw + a;
          const float *q = crease_image_plane (old->image, c) + (gsize) y * s->sw + a;

          if (memcmp (p, q, (gsize) (b - a) * sizeof (float)) != 0)
            return FALSE;
        }
  return TRUE;
}

/* TRUE when no pixel of the source reaches tile (@c, @r): it is transparent at every
 * level. */
static gboolean
out_of_reach (const CreaseTiler *t, const Source *s, int c, int r)
{
  int x0 = c * TILE - REACH, y0 = r * TILE - REACH;
  int x1 = (c + 1) * TILE + REACH, y1 = (r + 1) * TILE + REACH;

  return x1 <= s->sx || y1 <= s->sy || x0 >= s->sx + s->sw || y0 >= s->sy + s->sh;
}

/* The grid pixels [x0, x1) × [y0, y1) that changed in a tile; empty: x0 >= x1. */
typedef struct {
  int x0, y0, x1, y1;
} Box;

/* Tile (@c, @r)'s own pixels in level @k of the grid. */
static void
core_span (const Grid *g, int c, int r, int k, int *xs, int *xe, int *ys, int *ye)
{
  level_span (c * TILE, MIN ((c + 1) * TILE, g->width), g->width, k, xs, xe);
  level_span (r * TILE, MIN ((r + 1) * TILE, g->height), g->height, k, ys, ye);
}

static void
free_pixels (void *data)
{
  g_free (data);
}

/* An ARGB32 surface whose pixels are not cleared: a tile's are all written, its own
 * and its border (a transparent neighbour's part cleared by fill_border). */
static cairo_surface_t *
surface_new (int width, int height)
{
  static const cairo_user_data_key_t pixels_key;
  int stride = cairo_format_stride_for_width (CAIRO_FORMAT_ARGB32, width);
  guchar *data = g_malloc ((gsize) stride * MAX (height, 1));
  cairo_surface_t *surface = cairo_image_surface_create_for_data (data, CAIRO_FORMAT_ARGB32,
                                                                  width, height, stride);

  cairo_surface_set_user_data (surface, &pixels_key, data, free_pixels);
  return surface;
}

/* A tile of (@c, @r), with room for its pixels and border at every level. */
static Tile *
tile_alloc (const Grid *g, int c, int r)
{
  Tile *tile = g_new0 (Tile, 1);

  g_atomic_ref_count_init (&tile->refs);
  tile->x0 = c * TILE;
  tile->y0 = r * TILE;
  tile->x1 = MIN (tile->x0 + TILE, g->width);
  tile->y1 = MIN (tile->y0 + TILE, g->height);
  for (int k = 0; k < g->n_levels; k++)
    {
      int xs, xe, ys, ye;

      core_span (g, c, r, k, &xs, &xe, &ys, &ye);
      xs = MAX (0, xs - APRON);
      ys = MAX (0, ys - APRON);
      xe = MIN (level_size (g->width, k), xe + APRON);
      ye = MIN (level_size (g->height, k), ye + APRON);
      tile->level[k].surface = surface_new (xe - xs, ye - ys);
      tile->level[k].x = xs;
      tile->level[k].y = ys;
    }
  return tile;
}

/* The pixel (@x, @y) of a level of the grid, in a tile's surface of it. */
static guint32 *
pixel_at (const TileLevel *l, int x, int y)
{
  guint8 *data = cairo_image_surface_get_data (l->surface);

  return (guint32 *) (void *) (data + (gsize) (y - l->y) * cairo_image_surface_get_stride (l->surface))
         + (x - l->x);
}

/* Writes @s's pixels of @tile into its level 0; @changed: the box of those that differ
 * from @old's (all of them without @old). */
static void
convert_tile (const Source *s, Tile *tile, const Tile *old, Box *changed)
{
  int n = tile->x1 - tile->x0;

  *changed = (Box) { tile->x1, tile->y1, tile->x0, tile->y0 };
  for (int y = tile->y0; y < tile->y1; y++)
    {
      guint32 *row = pixel_at (&tile->level[0], tile->x0, y);
      const guint32 *was;
      int a = 0, b = n;

      source_row (s, tile->x0, y, n, row);
      if (old != NULL)
        {
          was = pixel_at (&old->level[0], tile->x0, y);
          if (memcmp (row, was, (gsize) n * sizeof (guint32)) == 0)
            continue;
          while (row[a] == was[a])
            a++;
          while (row[b - 1] == was[b - 1])
            b--;
        }
      *changed = (Box) { MIN (changed->x0, tile->x0 + a), MIN (changed->y0, y),
                         MAX (changed->x1, tile->x0 + b), y + 1 };
    }
}

/* Levels 1... of @tile's own pixels from its level 0: the whole picture's pyramid
 * (the grid's levels are as large as the picture's, its tiles aligned to its coarsest). */
static void
shrink_tile (const Grid *g, Tile *tile, int c, int r)
{
  for (int k = 1; k < g->n_levels; k++)
    {
      const TileLevel *from = &tile->level[k - 1], *to = &tile->level[k];
      int xs, xe, ys, ye;

      core_span (g, c, r, k, &xs, &xe, &ys, &ye);
      crease_surface_half_region (from->surface, from->x, from->y, level_size (g->width, k - 1),
                                  level_size (g->height, k - 1), to->surface, to->x, to->y, xs,
                                  ys, xe, ye);
    }
}

/* Copies what @from holds of level @k's [@xs, @xe) × [@ys, @ye) into @to, where it fits;
 * a NULL @from (a transparent tile) clears it. */
static void
copy_rect (Tile *to, const Tile *from, int k, int xs, int xe, int ys, int ye)
{
  const TileLevel *a = &to->level[k], *b = from ? &from->level[k] : a;

  xs = MAX (xs, MAX (a->x, b->x));
  ys = MAX (ys, MAX (a->y, b->y));
  xe = MIN (xe, MIN (a->x + cairo_image_surface_get_width (a->surface),
                     b->x + cairo_image_surface_get_width (b->surface)));
  ye = MIN (ye, MIN (a->y + cairo_image_surface_get_height (a->surface),
                     b->y + cairo_image_surface_get_height (b->surface)));
  for (int y = ys; y < ye && xs < xe; y++)
    if (from != NULL)
      memcpy (pixel_at (a, xs, y), pixel_at (b, xs, y), (gsize) (xe - xs) * sizeof (guint32));
    else
      memset (pixel_at (a, xs, y), 0, (gsize) (xe - xs) * sizeof (guint32));
}

/* @tile's border at every level: its neighbours' own pixels, from @tiles (NULL:
 * transparent). */
static void
fill_border (const Grid *g, Tile *const *tiles, Tile *tile, int c, int r)
{
  for (int j = MAX (0, r - 1); j <= MIN (g->rows - 1, r + 1); j++)
    for (int i = MAX (0, c - 1); i <= MIN (g->cols - 1, c + 1); i++)
      {
        const Tile *nb = tiles[j * g->cols + i];

        if (nb == tile)
          continue;
        for (int k = 0; k < g->n_levels; k++)
          {
            int xs, xe, ys, ye;

            core_span (g, i, j, k, &xs, &xe, &ys, &ye);
            copy_rect (tile, nb, k, xs, xe, ys, ye);
          }
      }
}

/* Starts a grid of @width × @height at (@x, @y) of the frame: every tile to be made. */
static void
tiler_place (CreaseTiler *t, GdkTexture *base, int x, int y, int width, int height,
             int frame_width, int frame_height, int n_levels)
{
  tiler_reset (t);
  g_set_object (&t->base, base);
  t->grid.x = x;
  t->grid.y = y;
  t->grid.width = width;
  t->grid.height = height;
  t->grid.frame_width = frame_width;
  t->grid.frame_height = frame_height;
  t->grid.cols = (width + TILE - 1) / TILE;
  t->grid.rows = (height + TILE - 1) / TILE;
  t->grid.n_levels = n_levels;
  t->grid.tiles = g_new0 (Tile *, t->grid.cols * t->grid.rows);
  t->placed = TRUE;
}

static GdkTexture *
handle_new (CreaseTiler *t)
{
  static const guint32 clear = 0;
  g_autoptr (GBytes) bytes = g_bytes_new_static (&clear, sizeof clear);
  GdkTexture *texture = gdk_memory_texture_new (1, 1, GDK_MEMORY_DEFAULT, bytes, sizeof clear);
  Grid *g = g_memdup2 (&t->grid, sizeof *g);

  g->tiles = g_new (Tile *, g->cols * g->rows);
  for (int i = 0; i < g->cols * g->rows; i++)
    g->tiles[i] = tile_ref (t->grid.tiles[i]);
  g_object_set_data_full (G_OBJECT (texture), "crease-tiles", g, grid_free);
  if (t->base != NULL)
    {
      g_object_set_data_full (G_OBJECT (texture), "crease-base", g_object_ref (t->base),
                              g_object_unref);
      g_object_set_data (G_OBJECT (texture), "crease-x", GINT_TO_POINTER (t->grid.x));
      g_object_set_data (G_OBJECT (texture), "crease-y", GINT_TO_POINTER (t->grid.y));
    }
  return texture;
}

/* TRUE when pixels changed in tile (@c, @r), or in a neighbour near enough to reach its
 * border at some level: a level-k pixel of the border is 2^k grid pixels from the edge. */
static gboolean
near_changed (const CreaseTiler *t, const Box *changed, int c, int r)
{
  int reach = APRON << (t->grid.n_levels - 1);
  int x0 = c * TILE - reach, y0 = r * TILE - reach;
  int x1 = (c + 1) * TILE + reach, y1 = (r + 1) * TILE + reach;

  for (int j = MAX (0, r - 1); j <= MIN (t->grid.rows - 1, r + 1); j++)
    for (int i = MAX (0, c - 1); i <= MIN (t->grid.cols - 1, c + 1); i++)
      {
        const Box *b = &changed[j * t->grid.cols + i];

        if (b->x0 < b->x1 && b->x0 < x1 && b->x1 > x0 && b->y0 < y1 && b->y1 > y0)
          return TRUE;
      }
  return FALSE;
}

/* TRUE when tile (@c, @r) has no pixel of @box (of the grid; NULL: the whole grid). */
static gboolean
outside (const CreaseRect *box, int c, int r)
{
  return box != NULL && (box->width <= 0 || box->height <= 0 || box->x >= (c + 1) * TILE
                         || box->x + box->width <= c * TILE || box->y >= (r + 1) * TILE
                         || box->y + box->height <= r * TILE);
}

/* TRUE when tile (@c, @r) of @s is known to be the last one's: out of @within (NULL:
 * unknown), or of the same pixels as the last source. */
static gboolean
tile_same (const CreaseTiler *t, const Source *s, gboolean known, const CreaseRect *within,
           int c, int r)
{
  if (known)
    return outside (within, c, r);
  return source_same (s, &t->last, c * TILE, r * TILE, (c + 1) * TILE, (r + 1) * TILE);
}

/* Stopped before its end: the last grid and source are kept as they were, and a grid
 * placed afresh (no tiles yet) is placed again next time. */
static GdkTexture *
tiler_abandon (CreaseTiler *t, Source *s, Tile **next, int n, gboolean fresh)
{
  for (int i = 0; i < n; i++)
    tile_unref (next[i]);
  source_clear (s);
  if (fresh)
    t->placed = FALSE;
  t->made = 0;
  return NULL;
}

/* The grid of @s, only the tiles whose pixels changed anew; takes @s's references. With
 * @known, only those of @within (NULL: all) can have changed, and @s's image is not kept. */
static GdkTexture *
tiler_update (CreaseTiler *t, Source *s, gboolean fresh, gboolean known, const CreaseRect *within)
{
  Grid *g = &t->grid;
  int n = g->cols * g->rows;
  g_autofree Box *changed = g_new0 (Box, n);
  g_autofree Tile **next = g_new0 (Tile *, n);
  gboolean same_source = !fresh && !known && (s->kind == SOURCE_LABELS ? s->labels == t->last.labels
                                                                       : s->image == t->last.image);

  t->made = 0;
  for (int i = 0; i < n && !same_source; i++)
    {
      int c = i % g->cols, r = i / g->cols;
      Tile *tile;

      if (out_of_reach (t, s, c, r) || (!fresh && tile_same (t, s, known, within, c, r)))
        continue;
      if (t->stop != NULL && t->stop (t->stop_data))
        return tiler_abandon (t, s, next, n, fresh);
      tile = tile_alloc (g, c, r);
      convert_tile (s, tile, g->tiles[i], &changed[i]);
      if (changed[i].x0 >= changed[i].x1)
        {
          tile_unref (tile);
          continue;
        }
      shrink_tile (g, tile, c, r);
      next[i] = tile;
    }
  /* Unchanged tiles whose border a change reaches: their own pixels, a new border. */
  for (int i = 0; i < n; i++)
    if (next[i] == NULL && g->tiles[i] != NULL && near_changed (t, changed, i % g->cols, i / g->cols))
      {
        next[i] = tile_alloc (g, i % g->cols, i / g->cols);
        for (int k = 0; k < g->n_levels; k++)
          copy_rect (next[i], g->tiles[i], k, 0, G_MAXINT, 0, G_MAXINT);
      }
  if (n > 0)
    {
      g_autofree Tile **around = g_memdup2 (g->tiles, n * sizeof (Tile *));

      for (int i = 0; i < n; i++)
        if (next[i] != NULL)
          around[i] = next[i];
      for (int i = 0; i < n; i++)
        if (next[i] != NULL)
          fill_border (g, around, next[i], i % g->cols, i / g->cols);
    }
  for (int i = 0; i < n; i++)
    if (next[i] != NULL)
      {
        for (int k = 0; k < g->n_levels; k++)
          cairo_surface_mark_dirty (next[i]->level[k].surface);
        tile_unref (g->tiles[i]);
        g->tiles[i] = next[i];
        t->made++;
      }
  source_clear (&t->last);
  t->last = *s;
  if (known)
    g_clear_pointer (&t->last.image, crease_image_unref);
  if (t->made > 0 || t->texture == NULL)
    {
      g_clear_object (&t->texture);
      t->texture = handle_new (t);
    }
  return g_object_ref (t->texture);
}

/* TRUE when the last grid is not the one asked for: every tile is made again. */
static gboolean
moved (CreaseTiler *t, const Source *s, GdkTexture *base, int x, int y, int width, int height,
       int frame_width, int frame_height)
{
  return !t->placed || t->base != base || t->grid.x != x || t->grid.y != y
         || t->grid.width != width || t->grid.height != height
         || t->grid.frame_width != frame_width || t->grid.frame_height != frame_height
         || t->last.kind != s->kind || t->last.scale != s->scale || t->last.sx != s->sx
         || t->last.sy != s->sy || t->last.sw != s->sw || t->last.sh != s->sh
         || t->last.channels != s->channels;
}

static GdkTexture *
tiler_image (CreaseTiler *t, GdkTexture *base, CreaseImage *image, SourceKind kind,
             double scale, int x, int y, gboolean known, const CreaseRect *within)
{
  Source s = { kind, crease_image_ref (image), NULL, scale, 0, 0, image->width, image->height,
               image->channels };
  int fw = gdk_texture_get_width (base), fh = gdk_texture_get_height (base);
  gboolean fresh = moved (t, &s, base, x, y, image->width, image->height, fw, fh);

  g_return_val_if_fail (x >= 0 && y >= 0 && x + image->width <= fw && y + image->height <= fh,
                        NULL);
  if (fresh)
    tiler_place (t, base, x, y, image->width, image->height, fw, fh,
                 crease_pyramid_levels (image->width, image->height));
  return tiler_update (t, &s, fresh, known, within);
}

GdkTexture *
crease_tiler_image (CreaseTiler *t, GdkTexture *base, CreaseImage *image, int x, int y)
{
  return tiler_image (t, base, image, SOURCE_IMAGE, 0, x, y, FALSE, NULL);
}

GdkTexture *
crease_tiler_heat (CreaseTiler *t, GdkTexture *base, CreaseImage *plane, double scale, int x,
                   int y)
{
  return tiler_image (t, base, plane, SOURCE_HEAT, scale, x, y, FALSE, NULL);
}

GdkTexture *
crease_tiler_image_in (CreaseTiler *t, GdkTexture *base, CreaseImage *image, int x, int y,
                       const CreaseRect *changed)
{
  return tiler_image (t, base, image, SOURCE_IMAGE, 0, x, y, TRUE, changed);
}

GdkTexture *
crease_tiler_heat_in (CreaseTiler *t, GdkTexture *base, CreaseImage *plane, double scale,
                      int x, int y, const CreaseRect *changed)
{
  return tiler_image (t, base, plane, SOURCE_HEAT, scale, x, y, TRUE, changed);
}

GdkTexture *
crease_tiler_labels (CreaseTiler *t, CreaseLabels *labels, int x, int y, int frame_width,
                     int frame_height)
{
  Source s = { SOURCE_LABELS, NULL, crease_labels_ref (labels), 0, x, y, labels->width,
               labels->height, 1 };
  gboolean fresh = moved (t, &s, NULL, 0, 0, frame_width, frame_height, frame_width,
                          frame_height);

  /* The whole frame, as crease_texture_from_labels() of the pasted map: the same pyramid. */
  if (fresh)
    tiler_place (t, NULL, 0, 0, frame_width, frame_height, frame_width, frame_height,
                 crease_pyramid_levels (frame_width, frame_height));
  return tiler_update (t, &s, fresh, FALSE, NULL);
}

static Grid *
get_grid (GdkTexture *texture)
{
  return g_object_get_data (G_OBJECT (texture), "crease-tiles");
}

gboolean
crease_texture_is_tiled (GdkTexture *texture)
{
  return texture != NULL && get_grid (texture) != NULL;
}

void
crease_tiles_get_frame (GdkTexture *texture, int *frame_width, int *frame_height)
{
  Grid *g = get_grid (texture);

  *frame_width = g->frame_width;
  *frame_height = g->frame_height;
}

int
crease_tiles_get_n (GdkTexture *texture)
{
  Grid *g = get_grid (texture);

  return g->cols * g->rows;
}

cairo_surface_t *
crease_tiles_get_surface (GdkTexture *texture, int i, int level)
{
  Grid *g = get_grid (texture);

  g_return_val_if_fail (i >= 0 && i < g->cols * g->rows && level < g->n_levels, NULL);
  return g->tiles[i] ? g->tiles[i]->level[level].surface : NULL;
}

cairo_surface_t *
crease_tiles_flatten (GdkTexture *texture, int level, int *x, int *y)
{
  Grid *g = get_grid (texture);
  cairo_surface_t *out = cairo_image_surface_create (CAIRO_FORMAT_ARGB32,
                                                     level_size (g->width, level),
                                                     level_size (g->height, level));
  cairo_t *cr = cairo_create (out);

  g_return_val_if_fail (level < g->n_levels, out);
  cairo_set_operator (cr, CAIRO_OPERATOR_SOURCE);
  for (int i = 0; i < g->cols * g->rows; i++)
    {
      Tile *t = g->tiles[i];
      int xs, xe, ys, ye;

      if (t == NULL)
        continue;
      level_span (t->x0, t->x1, g->width, level, &xs, &xe);
      level_span (t->y0, t->y1, g->height, level, &ys, &ye);
      cairo_set_source_surface (cr, t->level[level].surface, t->level[level].x,
                                t->level[level].y);
      cairo_rectangle (cr, xs, ys, xe - xs, ye - ys);
      cairo_fill (cr);
    }
  cairo_destroy (cr);
  *x = g->x;
  *y = g->y;
  return out;
}

/* The pyramid level to draw at view scale @scale: the finest no larger than twice the
 * view, as crease_texture_get_surface() picks. */
static int
pick_level (const Grid *g, double scale)
{
  int k = 0;

  while (k + 1 < g->n_levels && scale * (1 << (k + 1)) <= 1.0)
    k++;
  return k;
}

/* A tile's own rectangle in view coordinates: image pixel (x, y) is centred at (x, y);
 * the grid's outer edges are not clipped, so that they blend into the frame as one
 * picture's would. */
static void
tile_rect (const Grid *g, const Tile *t, const CreaseViewTransform *vt, int red,
           double r[4])
{
  double far = 1e5;

  r[0] = t->x0 > 0 ? vt->offset_x + vt->scale * ((g->x + t->x0) * red - 0.5) : -far;
  r[1] = t->y0 > 0 ? vt->offset_y + vt->scale * ((g->y + t->y0) * red - 0.5) : -far;
  r[2] = t->x1 < g->width ? vt->offset_x + vt->scale * ((g->x + t->x1) * red - 0.5) : far;
  r[3] = t->y1 < g->height ? vt->offset_y + vt->scale * ((g->y + t->y1) * red - 0.5) : far;
}

/* Clips to the device pixels whose centres are in @r, so that neighbours share each
 * pixel out exactly: neither is drawn twice, none is left out. */
static void
clip_device_pixels (cairo_t *cr, const double r[4])
{
  double x0 = r[0], y0 = r[1], x1 = r[2], y1 = r[3];
  cairo_matrix_t m;

  cairo_user_to_device (cr, &x0, &y0);
  cairo_user_to_device (cr, &x1, &y1);
  x0 = floor (x0 + 0.5);
  y0 = floor (y0 + 0.5);
  x1 = floor (x1 + 0.5);
  y1 = floor (y1 + 0.5);
  cairo_get_matrix (cr, &m);
  cairo_identity_matrix (cr);
  cairo_rectangle (cr, x0, y0, MAX (x1 - x0, 0), MAX (y1 - y0, 0));
  cairo_set_matrix (cr, &m);
  cairo_clip (cr);
}

/* Draws one tile's level @l clipped to @clip (view coordinates), its pixel (0, 0)
 * covering view [@x, @x + @size) × [@y, @y + @size) before the view transform. */
typedef void (*DrawTile) (TileLevel *l, const double clip[4], double x, double y, int size,
                          gpointer data);

/* Each tile of the grid at the pyramid level the view's scale picks, placed as the one
 * picture would be. */
static void
each_tile (GdkTexture *texture, const CreaseViewTransform *vt, DrawTile draw, gpointer data)
{
  Grid *g = get_grid (texture);
  int red = crease_texture_get_reduction (texture), k = pick_level (g, vt->scale * red);
  double r[4];

  for (int i = 0; i < g->cols * g->rows; i++)
    {
      Tile *t = g->tiles[i];

      if (t == NULL)
        continue;
      tile_rect (g, t, vt, red, r);
      draw (&t->level[k], r, (g->x + (t->level[k].x << k)) * red - 0.5,
            (g->y + (t->level[k].y << k)) * red - 0.5, red << k, data);
    }
}

typedef struct {
  cairo_t *cr;
  const CreaseViewTransform *vt;
  double alpha;
} CairoDraw;

static void
draw_cairo (TileLevel *l, const double clip[4], double x, double y, int size, gpointer data)
{
  CairoDraw *d = data;
  cairo_t *cr = d->cr;

  cairo_save (cr);
  clip_device_pixels (cr, clip);
  cairo_translate (cr, d->vt->offset_x, d->vt->offset_y);
  cairo_scale (cr, d->vt->scale, d->vt->scale);
  cairo_translate (cr, x, y);
  cairo_scale (cr, size, size);
  cairo_set_source_surface (cr, l->surface, 0, 0);
  /* Zoomed far in, show the pixels as they are (landmarks are placed on them). */
  cairo_pattern_set_filter (cairo_get_source (cr), d->vt->scale * size >= 4 ? CAIRO_FILTER_NEAREST
                                                                            : CAIRO_FILTER_BILINEAR);
  if (d->alpha < 1)
    cairo_paint_with_alpha (cr, d->alpha);
  else
    cairo_paint (cr);
  cairo_restore (cr);
}

void
crease_tiles_draw (GdkTexture *texture, cairo_t *cr, const CreaseViewTransform *vt, double alpha)
{
  CairoDraw d = { cr, vt, alpha };

  each_tile (texture, vt, draw_cairo, &d);
}

typedef struct {
  GtkSnapshot *snapshot;
  const CreaseViewTransform *vt;
  double alpha;
} SnapshotDraw;

static void
draw_snapshot (TileLevel *l, const double clip[4], double x, double y, int size, gpointer data)
{
  SnapshotDraw *d = data;
  GtkSnapshot *snapshot = d->snapshot;

  if (l->texture == NULL)
    l->texture = crease_texture_wrap_surface (l->surface);
  gtk_snapshot_push_clip (snapshot, &GRAPHENE_RECT_INIT (round (clip[0]), round (clip[1]),
                                                         round (clip[2]) - round (clip[0]),
                                                         round (clip[3]) - round (clip[1])));
  gtk_snapshot_save (snapshot);
  gtk_snapshot_translate (snapshot, &GRAPHENE_POINT_INIT (d->vt->offset_x, d->vt->offset_y));
  gtk_snapshot_scale (snapshot, d->vt->scale, d->vt->scale);
  if (d->alpha < 1)
    gtk_snapshot_push_opacity (snapshot, d->alpha);
  gtk_snapshot_append_texture (snapshot, l->texture,
                               &GRAPHENE_RECT_INIT (x, y, gdk_texture_get_width (l->texture) * size,
                                                    gdk_texture_get_height (l->texture) * size));
  if (d->alpha < 1)
    gtk_snapshot_pop (snapshot);
  gtk_snapshot_restore (snapshot);
  gtk_snapshot_pop (snapshot);
}

void
crease_tiles_append (GdkTexture *texture, GtkSnapshot *snapshot, const CreaseViewTransform *vt,
                     double alpha)
{
  SnapshotDraw d = { snapshot, vt, alpha };

  each_tile (texture, vt, draw_snapshot, &d);
}
