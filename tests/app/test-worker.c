/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Tests of the editor's pipeline worker thread: requests in, replies and their textures
 * back on the main context, latest wins, cancel, freeing on the worker. No display needed. */
#include "config.h"

#include <math.h>

#include "crease-document.h"
#include "crease-palette.h"
#include "crease-reduce.h"
#include "crease-tiles.h"
#include "crease-worker.h"
#include "crease-worker-private.h"
#include "test-util.h"

/* Above 2^18 pixels, so that the worker's runs use the shared pool too. */
#define DEMO_SIZE 560
#define REPLY_TIMEOUT_S 600
#define DAWF_K crease_mapping_index (CREASE_METHOD_DAWF)
#define ERI_K crease_mapping_index (CREASE_METHOD_ERI)
#define VTC_K crease_mapping_index (CREASE_METHOD_VTC)
#define MD_K crease_mapping_index (CREASE_METHOD_MD)

typedef struct {
  guint n;
  guint64 generation[8];
  gboolean ok[8];
  gboolean ahead[8];        /* a reply of textures made ahead */
  CreaseWorkerReply last;   /* of the latest reply: its numbers and stolen objects */
  CreaseResult *result;
  GThread *thread;
} Replies;

static void
replies_clear (Replies *r)
{
  g_clear_pointer (&r->result, crease_result_free);
  for (int k = 0; k < CREASE_N_MAPPINGS; k++)
    {
      g_clear_object (&r->last.mapped[k]);
      g_clear_object (&r->last.d_syn[k]);
    }
  g_clear_object (&r->last.warp);
  g_clear_object (&r->last.d_src);
  g_clear_object (&r->last.labels);
}

static void
on_reply (CreaseWorkerReply *reply, gpointer data)
{
  Replies *r = data;

  g_assert_cmpuint (r->n, <, G_N_ELEMENTS (r->generation));
  r->generation[r->n] = reply->answers;
  r->ahead[r->n] = reply->ahead;
  r->ok[r->n++] = reply->result != NULL;
  r->thread = g_thread_self ();
  replies_clear (r);
  r->last.generation = reply->generation;
  r->last.textures_only = reply->textures_only;
  r->last.ahead = reply->ahead;
  r->last.textures = reply->textures;
  r->last.reduction = reply->reduction;
  r->last.flags = reply->flags;
  r->last.heat_scale = reply->heat_scale;
  r->result = g_steal_pointer (&reply->result);
  for (int k = 0; k < CREASE_N_MAPPINGS; k++)
    {
      r->last.mapped[k] = g_steal_pointer (&reply->mapped[k]);
      r->last.d_syn[k] = g_steal_pointer (&reply->d_syn[k]);
    }
  r->last.warp = g_steal_pointer (&reply->warp);
  r->last.d_src = g_steal_pointer (&reply->d_src);
  r->last.labels = g_steal_pointer (&reply->labels);
}

static gboolean
time_out (gpointer data)
{
  g_error ("no reply from the worker in %d s", REPLY_TIMEOUT_S);
  return G_SOURCE_REMOVE;
}

/* Runs the main context until a reply of @generation has come. */
static void
wait_for (Replies *r, guint64 generation)
{
  guint timeout = g_timeout_add_seconds (REPLY_TIMEOUT_S, time_out, NULL);

  while (r->n == 0 || r->generation[r->n - 1] != generation)
    g_main_context_iteration (NULL, TRUE);
  g_source_remove (timeout);
}

static void
assert_texture_of (GdkTexture *texture, const CreaseResult *result)
{
  g_assert_nonnull (texture);
  g_assert_cmpint (crease_texture_get_frame_width (texture), ==, result->frame_width);
  g_assert_cmpint (crease_texture_get_frame_height (texture), ==, result->frame_height);
}

/* An exact run: one reply, on the main thread, of the request's generation, with the
 * result and the textures asked for, of the whole target frame. */
static void
test_exact (void)
{
  CreaseInputs in;
  Replies r = { 0 };
  CreaseWorker *worker = crease_worker_new (on_reply, &r);
  guint64 g;

  test_demo_inputs (&in, DEMO_SIZE);
  g = crease_worker_submit (worker, &in, CREASE_METHOD_DAWF | CREASE_METHOD_ERI,
                            CREASE_RUN_EXACT, 1,
                            CREASE_TEXTURE_DAWF | CREASE_TEXTURE_WARP | CREASE_TEXTURE_HEAT);
  /* The request is a copy: the caller may change or drop its inputs at once. */
  crease_inputs_clear (&in);
  wait_for (&r, g);
  g_assert_cmpuint (r.n, ==, 1);
  g_assert_true (r.ok[0]);
  g_assert_true (r.thread == g_thread_self ());
  g_assert_cmpint (r.last.reduction, ==, 1);
  g_assert_nonnull (r.result->dawf);
  g_assert_nonnull (r.result->eri);
  assert_texture_of (r.last.mapped[DAWF_K], r.result);
  assert_texture_of (r.last.warp, r.result);
  assert_texture_of (r.last.d_src, r.result);
  g_assert_null (r.last.mapped[ERI_K]);
  g_assert_null (r.last.labels);
  crease_worker_free (worker);
  replies_clear (&r);
}

/* The pixel of the tile grid @texture at (@x, @y) of its grid as 0xRRGGBB. */
static guint32
texel (GdkTexture *texture, int x, int y)
{
  int gx, gy;
  cairo_surface_t *flat = crease_tiles_flatten (texture, 0, &gx, &gy);
  const guchar *p = cairo_image_surface_get_data (flat)
                    + (gsize) y * cairo_image_surface_get_stride (flat) + (gsize) x * 4;
  guint32 v = ((guint32) p[2] << 16) | ((guint32) p[1] << 8) | p[0];   /* BGRA, opaque */

  cairo_surface_destroy (flat);
  return v;
}

/* Any two of the four methods: the textures asked for and only those; D_src's heat map
 * shows the regions alone, as the comparison sheet does (white, 0, elsewhere). */
static void
test_rivals (void)
{
  CreaseInputs in;
  Replies r = { 0 };
  CreaseWorker *worker = crease_worker_new (on_reply, &r);
  const CreaseResult *res;
  int outside = -1, inside = -1, bx, by;
  guint64 g;

  test_demo_inputs (&in, DEMO_SIZE);
  g = crease_worker_submit (worker, &in, CREASE_METHOD_VTC | CREASE_METHOD_MD, CREASE_RUN_EXACT, 1,
                            CREASE_TEXTURE_VTC | CREASE_TEXTURE_MD | CREASE_TEXTURE_HEAT
                            | crease_texture_d_syn (CREASE_METHOD_MD));
  crease_inputs_clear (&in);
  wait_for (&r, g);
  g_assert_true (r.ok[0]);
  res = r.result;
  assert_texture_of (r.last.mapped[VTC_K], res);
  assert_texture_of (r.last.mapped[MD_K], res);
  assert_texture_of (r.last.d_syn[MD_K], res);
  g_assert_null (r.last.d_syn[VTC_K]);
  g_assert_null (r.last.mapped[ERI_K]);
  /* A strong D_src pixel outside the regions, and one inside. */
  for (gsize i = 0; i < crease_image_n_pixels (res->d_src); i++)
    {
      double v = fabs (res->d_src->data[i]);

      if (res->labels->data[i] == 0 && v > 0.5 * r.last.heat_scale && outside < 0)
        outside = (int) i;
      if (res->labels->data[i] != 0 && v > 0.5 * r.last.heat_scale && inside < 0)
        inside = (int) i;
    }
  g_assert_cmpint (outside, >=, 0);
  g_assert_cmpint (inside, >=, 0);
  /* The texture's pixel (0, 0) is the frame's (bx, by). */
  crease_texture_get_base (r.last.d_src, &bx, &by);
  g_assert_cmphex (texel (r.last.d_src, res->frame_x - bx + outside % res->width,
                          res->frame_y - by + outside / res->width), ==, 0xffffff);
  g_assert_cmphex (texel (r.last.d_src, res->frame_x - bx + inside % res->width,
                          res->frame_y - by + inside / res->width), !=, 0xffffff);
  crease_worker_free (worker);
  replies_clear (&r);
}

/* Exact requests in a row: each cancels the one in flight and replaces the one waiting,
 * so the replies that come are in order and the last is the newest request's. */
static void
test_latest_wins (void)
{
  CreaseInputs in;
  Replies r = { 0 };
  CreaseWorker *worker = crease_worker_new (on_reply, &r);
  guint64 g[4];

  test_demo_inputs (&in, DEMO_SIZE);
  for (guint k = 0; k < G_N_ELEMENTS (g); k++)
    {
      g[k] = crease_worker_submit (worker, &in, CREASE_METHOD_DAWF, CREASE_RUN_EXACT, 1,
                                   CREASE_TEXTURE_DAWF);
      g_assert_cmpuint (g[k], ==, k == 0 ? g[0] : g[k - 1] + 1);
    }
  wait_for (&r, g[3]);
  for (guint k = 0; k < r.n; k++)
    {
      g_assert_true (r.ok[k]);
      if (k > 0)
        g_assert_cmpuint (r.generation[k], >, r.generation[k - 1]);
    }
  g_assert_cmpuint (r.n, <=, G_N_ELEMENTS (g));
  crease_worker_free (worker);
  crease_inputs_clear (&in);
  replies_clear (&r);
}

/* A preview runs on inputs reduced as far as the face allows, and its landmarks come
 * back in full-size pixels, as the exact run's. */
static void
test_preview (void)
{
  CreaseInputs in;
  Replies r = { 0 };
  CreaseWorker *worker = crease_worker_new (on_reply, &r);
  g_autoptr (CreaseLandmarks) exact_te = NULL;
  int factor;
  guint64 g;

  test_demo_inputs (&in, DEMO_SIZE);
  factor = crease_reduction_for (&in, 2);
  g_test_message ("the preview is reduced %d times", factor);
  g = crease_worker_submit (worker, &in, CREASE_METHOD_DAWF, CREASE_RUN_EXACT, 1, 0);
  wait_for (&r, g);
  exact_te = crease_landmarks_copy (r.result->landmarks_te);
  g = crease_worker_submit (worker, &in, CREASE_METHOD_DAWF, CREASE_RUN_PREVIEW, 2,
                            CREASE_TEXTURE_DAWF);
  wait_for (&r, g);
  g_assert_true (r.ok[1]);
  g_assert_cmpint (r.last.reduction, ==, factor);
  g_assert_true (r.last.flags & CREASE_RUN_PREVIEW);
  g_assert_nonnull (r.last.mapped[DAWF_K]);
  g_assert_cmpint (r.result->landmarks_te->n, ==, exact_te->n);
  for (int i = 0; i < exact_te->n; i++)
    {
      g_assert_cmpfloat_with_epsilon (r.result->landmarks_te->points[i].x,
                                      exact_te->points[i].x, 2.0 * factor);
      g_assert_cmpfloat_with_epsilon (r.result->landmarks_te->points[i].y,
                                      exact_te->points[i].y, 2.0 * factor);
    }
  crease_worker_free (worker);
  crease_inputs_clear (&in);
  replies_clear (&r);
}

/* One run of the document as the window sends it. */
static guint64
submit_doc (CreaseWorker *worker, CreaseDocument *doc, CreaseRunFlags flags, int reduction)
{
  return crease_worker_submit (worker, crease_document_get_inputs (doc), CREASE_METHOD_DAWF,
                               flags, reduction, 0);
}

/* A brush stroke through the document, a request per dab, most replacing the one still
 * pending (so one patch must carry the dabs of the one it replaced), full-size and
 * reduced previews, an undo: the worker sends only the changed rectangles, yet its
 * exact result is a cold pipeline's on the document's map. */
static void
test_stroke_patches (void)
{
  Replies r = { 0 };
  CreaseWorker *worker = crease_worker_new (on_reply, &r);
  g_autoptr (CreaseDocument) doc = crease_document_new ();
  g_autoptr (CreasePipeline) cold = crease_pipeline_new ();
  g_autoptr (CreaseResult) want = NULL;
  g_autoptr (GRand) rand = g_rand_new_with_seed (20);
  g_autoptr (GError) error = NULL;
  CreaseInputs in, copy;
  CreaseRect painted;
  guint64 g;

  test_demo_inputs (&in, DEMO_SIZE);
  crease_document_load (doc, &in);
  crease_inputs_clear (&in);
  g_assert_true (crease_labels_bounds (crease_document_get_labels (doc), &painted));
  wait_for (&r, submit_doc (worker, doc, CREASE_RUN_EXACT, 1));
  for (int stroke = 0; stroke < 3; stroke++)
    {
      crease_document_begin_group (doc);
      for (int k = 0; k < 12; k++)
        {
          CreasePoint at = { painted.x + g_rand_double_range (rand, 0, painted.width),
                             painted.y + g_rand_double_range (rand, 0, painted.height) };
          double radius = g_rand_double_range (rand, 2, 8);

          crease_document_paint (doc, at, at, radius, (guint8) g_rand_int_range (rand, 0, 4));
          g = submit_doc (worker, doc, CREASE_RUN_PREVIEW, k % 3 == 0 ? 2 : 1);
          if (k % 4 == 3)
            {
              wait_for (&r, g);
              r.n = 0;
            }
        }
      crease_document_end_group (doc);
      if (stroke == 1)
        g_assert_true (crease_document_undo (doc));
    }
  g = submit_doc (worker, doc, CREASE_RUN_EXACT, 1);
  wait_for (&r, g);
  g_assert_true (r.ok[r.n - 1]);
  crease_inputs_copy (crease_document_get_inputs (doc), &copy);
  want = crease_pipeline_run (cold, &copy, CREASE_METHOD_DAWF, CREASE_RUN_EXACT, NULL, &error);
  g_assert_no_error (error);
  g_assert_true (crease_labels_equal (r.result->labels, want->labels));
  for (gsize i = 0; i < crease_image_n_pixels (want->dawf) * 3; i++)
    g_assert_cmpfloat (fabs (r.result->dawf->data[i] - want->dawf->data[i]), <=, 0.5);
  crease_inputs_clear (&copy);
  crease_worker_free (worker);
  replies_clear (&r);
}

static void
note_thread (gpointer data)
{
  g_atomic_pointer_set ((gpointer *) data, g_thread_self ());
}

/* What the main thread discards is freed on the worker thread. */
static void
test_discard (void)
{
  Replies r = { 0 };
  CreaseWorker *worker = crease_worker_new (on_reply, &r);
  gpointer freed_on = NULL;
  gint64 end = g_get_monotonic_time () + REPLY_TIMEOUT_S * G_USEC_PER_SEC;

  crease_worker_discard (worker, &freed_on, note_thread);
  while (g_atomic_pointer_get (&freed_on) == NULL && g_get_monotonic_time () < end)
    g_usleep (1000);
  g_assert_nonnull (g_atomic_pointer_get (&freed_on));
  g_assert_true (g_atomic_pointer_get (&freed_on) != g_thread_self ());
  crease_worker_free (worker);
  g_assert_cmpuint (r.n, ==, 0);
}

/* Freed with a run in flight, the worker cancels it, joins its thread and delivers
 * nothing afterwards. */
static void
test_free_running (void)
{
  CreaseInputs in;
  Replies r = { 0 };
  CreaseWorker *worker = crease_worker_new (on_reply, &r);

  test_demo_inputs (&in, DEMO_SIZE);
  crease_worker_submit (worker, &in, CREASE_METHOD_DAWF | CREASE_METHOD_ERI,
                        CREASE_RUN_EXACT, 1, CREASE_TEXTURE_DAWF);
  g_usleep (50000);
  crease_worker_free (worker);
  while (g_main_context_iteration (NULL, FALSE))
    ;
  g_assert_cmpuint (r.n, ==, 0);
  crease_inputs_clear (&in);
}

static void
assert_surfaces_equal (cairo_surface_t *a, cairo_surface_t *b)
{
  int h = cairo_image_surface_get_height (a), stride = cairo_image_surface_get_stride (a);

  g_assert_cmpint (cairo_image_surface_get_width (a), ==, cairo_image_surface_get_width (b));
  g_assert_cmpint (h, ==, cairo_image_surface_get_height (b));
  g_assert_cmpint (stride, ==, cairo_image_surface_get_stride (b));
  cairo_surface_flush (a);
  cairo_surface_flush (b);
  g_assert_cmpmem (cairo_image_surface_get_data (a), (gsize) stride * h,
                   cairo_image_surface_get_data (b), (gsize) stride * h);
}

/* The frame drawn as the canvas draws a layered texture: its base, then it at its place. */
static cairo_surface_t *
composite (GdkTexture *texture)
{
  int x, y, level;
  GdkTexture *base = crease_texture_get_base (texture, &x, &y);
  cairo_surface_t *out = cairo_image_surface_create (CAIRO_FORMAT_ARGB32,
                                                     gdk_texture_get_width (base),
                                                     gdk_texture_get_height (base));
  cairo_t *cr = cairo_create (out);

  cairo_set_source_surface (cr, crease_texture_get_surface (base, 1.0, &level), 0, 0);
  cairo_paint (cr);
  cairo_set_source_surface (cr, crease_texture_get_surface (texture, 1.0, &level), x, y);
  cairo_paint (cr);
  cairo_destroy (cr);
  return out;
}

/* The result view's textures are of the te grid alone, over a texture of the frame made
 * once; drawn so, they are the texture of the pasted frame (image and heat map). */
static void
test_layered_textures (void)
{
  g_autoptr (GRand) rand = g_rand_new_with_seed (5);
  g_autoptr (CreaseImage) frame = crease_image_new (517, 389, 3);
  g_autoptr (CreaseImage) patch = crease_image_new (123, 97, 3);
  g_autoptr (CreaseImage) heat = crease_image_new (123, 97, 1);
  g_autoptr (CreaseImage) zero = crease_image_new (517, 389, 1);
  g_autoptr (CreaseImage) pasted = NULL, pasted_heat = NULL;
  g_autoptr (GdkTexture) base = NULL, white = NULL, a = NULL, b = NULL, ha = NULL, hb = NULL;
  g_autoptr (GdkTexture) compact_white = NULL;
  cairo_surface_t *ca, *cha;
  int x, y, level;

  for (gsize i = 0; i < crease_image_n_pixels (frame) * 3; i++)
    frame->data[i] = (float) g_rand_double_range (rand, -10, 265);
  for (gsize i = 0; i < crease_image_n_pixels (patch) * 3; i++)
    patch->data[i] = (float) g_rand_double_range (rand, 0, 255);
  for (gsize i = 0; i < crease_image_n_pixels (heat); i++)
    heat->data[i] = (float) g_rand_double_range (rand, -20, 20);
  pasted = crease_image_paste (frame, patch, 201, 77);
  pasted_heat = crease_image_paste (zero, heat, 201, 77);
  base = crease_texture_from_image (frame);
  white = crease_texture_heat (zero, 1.0);
  a = crease_texture_from_image_at (base, patch, 201, 77);
  b = crease_texture_from_image (pasted);
  ha = crease_texture_heat_at (white, heat, 12.0, 201, 77);
  hb = crease_texture_heat (pasted_heat, 12.0);
  g_assert_true (crease_texture_get_base (a, &x, &y) == base);
  g_assert_cmpint (x, ==, 201);
  g_assert_cmpint (y, ==, 77);
  g_assert_cmpint (gdk_texture_get_width (a), ==, 123);
  g_assert_cmpint (crease_texture_get_frame_width (a), ==, 517);
  g_assert_cmpint (crease_texture_get_frame_height (a), ==, 389);
  g_assert_null (crease_texture_get_base (b, &x, &y));
  ca = composite (a);
  cha = composite (ha);
  assert_surfaces_equal (ca, crease_texture_get_surface (b, 1.0, &level));
  assert_surfaces_equal (cha, crease_texture_get_surface (hb, 1.0, &level));
  cairo_surface_destroy (ca);
  cairo_surface_destroy (cha);
  /* The result view's white base, compact: the heat map of zero at every level. */
  compact_white = crease_texture_white (517, 389);
  for (int k = crease_pyramid_levels (517, 389) - 1; k >= 0; k--)
    assert_surfaces_equal (crease_texture_get_surface (compact_white, 1.0 / (1 << k), &level),
                           crease_texture_get_surface (white, 1.0 / (1 << k), &level));
}

/* A photo has one texture whoever asks, while someone holds it; the result view's
 * pictures lie over the very texture the target's view shows (at 12 MP, 64 MB). */
static void
test_photo_texture (void)
{
  Replies r = { 0 };
  CreaseWorker *worker = crease_worker_new (on_reply, &r);
  g_autoptr (GdkTexture) view = NULL, again = NULL;
  GdkTexture *gone;
  CreaseInputs in;
  int x, y;

  test_demo_inputs (&in, DEMO_SIZE);
  view = crease_texture_from_photo (in.image[CREASE_ROLE_TN]);
  again = crease_texture_from_photo (in.image[CREASE_ROLE_TN]);
  g_assert_true (view == again);
  wait_for (&r, crease_worker_submit (worker, &in, CREASE_METHOD_DAWF, CREASE_RUN_EXACT, 1,
                                      CREASE_TEXTURE_DAWF | CREASE_TEXTURE_WARP));
  g_assert_true (crease_texture_get_base (r.last.mapped[DAWF_K], &x, &y) == view);
  g_assert_true (crease_texture_get_base (r.last.warp, &x, &y) == view);
  /* Not kept by the sharing itself: the last holder gone, it is gone. */
  gone = crease_texture_from_photo (in.image[CREASE_ROLE_SN]);
  g_object_add_weak_pointer (G_OBJECT (gone), (gpointer *) &gone);
  g_object_unref (gone);
  g_assert_null (gone);
  crease_inputs_clear (&in);
  crease_worker_free (worker);
  replies_clear (&r);
}

/* @texture shows @image: every level of its tiles is a texture's made from it afresh. */
static void
assert_shows (GdkTexture *texture, const CreaseImage *image)
{
  int x, y, gx, gy, level;
  GdkTexture *base = crease_texture_get_base (texture, &x, &y);
  g_autoptr (GdkTexture) fresh = crease_texture_from_image_at (base, image, x, y);

  g_assert_true (crease_texture_is_tiled (texture));
  for (int k = 0; k < 3; k++)
    {
      cairo_surface_t *flat = crease_tiles_flatten (texture, k, &gx, &gy);

      g_assert_cmpint (gx, ==, x);
      g_assert_cmpint (gy, ==, y);
      assert_surfaces_equal (flat, crease_texture_get_surface (fresh, 1.0 / (1 << k), &level));
      cairo_surface_destroy (flat);
    }
}

/* A d0 change leaves ERI and the warp as they were: their textures are the last ones, not
 * made again; DaWF's is new and shows the new result. A dab changes both methods: both
 * textures are new. */
static void
test_kept_textures (void)
{
  CreaseTextures textures = CREASE_TEXTURE_DAWF | CREASE_TEXTURE_ERI | CREASE_TEXTURE_WARP;
  CreaseMethods methods = CREASE_METHOD_DAWF | CREASE_METHOD_ERI;
  Replies r = { 0 };
  CreaseWorker *worker = crease_worker_new (on_reply, &r);
  g_autoptr (GdkTexture) dawf = NULL, eri = NULL, warp = NULL;
  CreaseRect painted;
  CreaseInputs in;

  test_demo_inputs (&in, DEMO_SIZE);
  wait_for (&r, crease_worker_submit (worker, &in, methods, CREASE_RUN_EXACT, 1, textures));
  dawf = g_object_ref (r.last.mapped[DAWF_K]);
  eri = g_object_ref (r.last.mapped[ERI_K]);
  warp = g_object_ref (r.last.warp);
  in.params.d0 += 2.0;
  wait_for (&r, crease_worker_submit (worker, &in, methods, CREASE_RUN_EXACT, 1, textures));
  g_assert_true (r.last.mapped[ERI_K] == eri);
  g_assert_true (r.last.warp == warp);
  g_assert_true (r.last.mapped[DAWF_K] != dawf);
  assert_shows (r.last.mapped[DAWF_K], r.result->dawf);
  assert_shows (r.last.mapped[ERI_K], r.result->eri);
  g_assert_true (crease_labels_bounds (in.labels, &painted));
  for (int y = painted.y; y < painted.y + painted.height / 2; y++)
    for (int x = painted.x; x < painted.x + painted.width / 2; x++)
      in.labels->data[y * in.labels->width + x] = 0;
  wait_for (&r, crease_worker_submit (worker, &in, methods, CREASE_RUN_EXACT, 1, textures));
  g_assert_true (r.last.mapped[ERI_K] != eri);
  assert_shows (r.last.mapped[DAWF_K], r.result->dawf);
  assert_shows (r.last.mapped[ERI_K], r.result->eri);
  crease_inputs_clear (&in);
  crease_worker_free (worker);
  replies_clear (&r);
}

/* A view not on screen when its result came has its textures made when it is shown, of
 * that result, from the tiles it had for an older one: none is left of the older result.
 * A newer result made since brings none (it has the view's own). What is on screen comes
 * with every run, whatever the request asked. */
static void
test_shown_later (void)
{
  CreaseMethods methods = CREASE_METHOD_DAWF | CREASE_METHOD_ERI;
  Replies r = { 0 };
  CreaseWorker *worker = crease_worker_new (on_reply, &r);
  g_autoptr (CreaseResult) shown = NULL;
  CreaseRect painted;
  CreaseInputs in;
  guint64 generation;

  /* Large enough for changes that meet different tiles. */
  test_demo_inputs (&in, 2 * DEMO_SIZE);
  crease_worker_set_on_screen (worker, CREASE_TEXTURE_DAWF);
  generation = crease_worker_submit (worker, &in, methods, CREASE_RUN_EXACT, 1, CREASE_TEXTURE_ERI);
  wait_for (&r, generation);
  g_assert_nonnull (r.last.mapped[DAWF_K]);
  g_assert_cmpint (r.last.textures, ==, CREASE_TEXTURE_ERI | CREASE_TEXTURE_DAWF);
  crease_worker_set_on_screen (worker, CREASE_TEXTURE_ERI);

  /* Two dabs' worth of change to DaWF while it is not on screen. */
  g_assert_true (crease_labels_bounds (in.labels, &painted));
  for (int pass = 0; pass < 2; pass++)
    {
      /* The top half of the regions, then the right of what is left: other tiles. */
      int top = pass == 0 ? painted.y : painted.y + painted.height / 2;
      int left = pass == 0 ? painted.x : painted.x + painted.width / 2;

      for (int y = top; y < top + painted.height / 2; y++)
        for (int x = left; x < painted.x + painted.width; x++)
          in.labels->data[y * in.labels->width + x] = 0;
      generation = crease_worker_submit (worker, &in, methods, CREASE_RUN_EXACT, 1,
                                         CREASE_TEXTURE_ERI);
      wait_for (&r, generation);
      g_assert_null (r.last.mapped[DAWF_K]);
      g_assert_nonnull (r.last.mapped[ERI_K]);
    }
  shown = g_steal_pointer (&r.result);
  wait_for (&r, crease_worker_show (worker, shown, generation, 1, CREASE_TEXTURE_DAWF));
  g_assert_true (r.last.textures_only);
  g_assert_cmpuint (r.last.generation, ==, generation);
  g_assert_null (r.result);
  g_assert_cmpint (r.last.textures, ==, CREASE_TEXTURE_ERI | CREASE_TEXTURE_DAWF);
  assert_shows (r.last.mapped[DAWF_K], shown->dawf);

  /* Asked for an older result than the last one made: nothing. */
  in.params.d0 += 2.0;
  wait_for (&r, crease_worker_submit (worker, &in, methods, CREASE_RUN_EXACT, 1, CREASE_TEXTURE_ERI));
  wait_for (&r, crease_worker_show (worker, shown, generation, 1, CREASE_TEXTURE_DAWF));
  g_assert_true (r.last.textures_only);
  g_assert_cmpint (r.last.textures, ==, 0);
  g_assert_null (r.last.mapped[DAWF_K]);
  crease_inputs_clear (&in);
  crease_worker_free (worker);
  replies_clear (&r);
}

/* Two tile grids of the same tiles, pixel for pixel at each of their first levels, the
 * border of their neighbours' pixels included. */
static void
assert_same_tiles (GdkTexture *a, GdkTexture *b)
{
  g_assert_cmpint (crease_tiles_get_n (a), ==, crease_tiles_get_n (b));
  for (int i = 0; i < crease_tiles_get_n (a); i++)
    for (int k = 0; k < 3; k++)
      {
        cairo_surface_t *sa = crease_tiles_get_surface (a, i, k);
        cairo_surface_t *sb = crease_tiles_get_surface (b, i, k);

        g_assert_true ((sa == NULL) == (sb == NULL));
        if (sa != NULL)
          assert_surfaces_equal (sa, sb);
      }
}

/* Runs the main context until a reply of textures made ahead has come (after @n replies),
 * and returns its texture of @k. */
static GdkTexture *
wait_ahead (Replies *r, guint n, int k)
{
  guint timeout = g_timeout_add_seconds (REPLY_TIMEOUT_S, time_out, NULL);

  while (r->n <= n || !r->ahead[r->n - 1])
    g_main_context_iteration (NULL, TRUE);
  g_source_remove (timeout);
  g_assert_nonnull (r->last.mapped[k]);
  return g_object_ref (r->last.mapped[k]);
}

/* After a run of every method, the idle worker makes the view a Flip shows next (ERI,
 * DaWF on screen) unasked: its tiles are ready, those a show made on demand by a worker
 * that makes nothing ahead would make, bit for bit, and showing it makes none. */
static void
test_ahead (void)
{
  CreaseMethods methods = CREASE_METHOD_DAWF | CREASE_METHOD_ERI;
  Replies ra = { 0 }, rb = { 0 };
  CreaseWorker *a = crease_worker_new (on_reply, &ra), *b = crease_worker_new (on_reply, &rb);
  g_autoptr (GdkTexture) ahead = NULL, asked = NULL;
  g_autoptr (CreaseResult) shown = NULL;
  CreaseInputs in;
  guint64 ga, gb;

  test_demo_inputs (&in, 2 * DEMO_SIZE);
  crease_worker_set_on_screen (a, CREASE_TEXTURE_DAWF);
  crease_worker_set_on_screen (b, CREASE_TEXTURE_DAWF);
  crease_worker_set_ahead (a, CREASE_TEXTURE_ERI | CREASE_TEXTURE_LABELS);
  ga = crease_worker_submit (a, &in, methods, CREASE_RUN_EXACT, 1, CREASE_TEXTURE_DAWF);
  gb = crease_worker_submit (b, &in, methods, CREASE_RUN_EXACT, 1, CREASE_TEXTURE_DAWF);
  wait_for (&ra, ga);
  g_assert_true (ra.ok[0]);
  g_assert_false (ra.ahead[0]);
  /* Merged into the result when made before it was delivered. */
  if (ra.last.mapped[ERI_K] != NULL)
    ahead = g_object_ref (ra.last.mapped[ERI_K]);
  shown = g_steal_pointer (&ra.result);
  if (ahead == NULL)
    {
      ahead = wait_ahead (&ra, 1, ERI_K);
      g_assert_true (ra.last.textures_only);
      g_assert_cmpuint (ra.last.generation, ==, ga);
      g_assert_cmpint (ra.last.textures, ==, CREASE_TEXTURE_ERI);
    }
  assert_shows (ahead, shown->eri);

  wait_for (&rb, gb);
  g_assert_null (rb.last.mapped[ERI_K]);
  wait_for (&rb, crease_worker_show (b, rb.result, gb, 1, CREASE_TEXTURE_ERI));
  asked = g_object_ref (rb.last.mapped[ERI_K]);
  g_assert_true (asked != ahead);
  assert_same_tiles (ahead, asked);

  /* Shown now, it is the texture made ahead: nothing was left to make. */
  wait_for (&ra, crease_worker_show (a, shown, ga, 1, CREASE_TEXTURE_ERI));
  g_assert_true (ra.last.mapped[ERI_K] == ahead);
  crease_inputs_clear (&in);
  crease_worker_free (a);
  crease_worker_free (b);
  replies_clear (&ra);
  replies_clear (&rb);
}

/* In Diff, a Flip shows the other method's D_syn, on the scale of D_src's heat map: made
 * ahead too. */
static void
test_ahead_diff (void)
{
  CreaseTextures dawf = CREASE_TEXTURE_HEAT | crease_texture_d_syn (CREASE_METHOD_DAWF);
  CreaseTextures eri = CREASE_TEXTURE_HEAT | crease_texture_d_syn (CREASE_METHOD_ERI);
  Replies r = { 0 };
  CreaseWorker *worker = crease_worker_new (on_reply, &r);
  guint64 g;
  CreaseInputs in;

  test_demo_inputs (&in, DEMO_SIZE);
  crease_worker_set_on_screen (worker, dawf);
  crease_worker_set_ahead (worker, eri);
  g = crease_worker_submit (worker, &in, CREASE_METHOD_DAWF | CREASE_METHOD_ERI, CREASE_RUN_EXACT,
                            1, dawf);
  wait_for (&r, g);
  if (r.last.d_syn[ERI_K] == NULL)
    {
      guint timeout = g_timeout_add_seconds (REPLY_TIMEOUT_S, time_out, NULL);

      while (!r.ahead[r.n - 1])
        g_main_context_iteration (NULL, TRUE);
      g_source_remove (timeout);
    }
  g_assert_nonnull (r.last.d_syn[ERI_K]);
  g_assert_true (r.last.textures & crease_texture_d_syn (CREASE_METHOD_ERI));
  crease_inputs_clear (&in);
  crease_worker_free (worker);
  replies_clear (&r);
}

typedef struct {
  CreaseWorker *worker;
  CreaseInputs *edit;
  guint64 first;            /* the result whose idle work the edit stops */
  gint edited;              /* generation of the edit, 0: not yet; atomic */
  gint late;                /* tiles asked for after the edit for the first result; atomic */
} Stopper;

/* On the worker thread, at the first tile made ahead of the first result: the edit
 * arrives, as a drag's first move would. */
static void
edit_during_idle (guint64 generation, gpointer data)
{
  Stopper *s = data;

  if (generation != s->first)
    return;
  if (g_atomic_int_get (&s->edited) != 0)
    {
      g_atomic_int_inc (&s->late);
      return;
    }
  g_atomic_int_set (&s->edited, (gint) crease_worker_submit (s->worker, s->edit,
                                                             CREASE_METHOD_DAWF | CREASE_METHOD_ERI,
                                                             CREASE_RUN_EXACT, 1,
                                                             CREASE_TEXTURE_DAWF));
}

/* An edit during the idle work stops it before its next tile: the edit's result is the
 * next reply, no texture of the older result comes after it, and the idle work is then
 * of the edit's result. */
static void
test_ahead_stopped (void)
{
  Replies r = { 0 };
  CreaseWorker *worker = crease_worker_new (on_reply, &r);
  g_autoptr (GdkTexture) ahead = NULL;
  g_autoptr (CreaseResult) result = NULL;
  CreaseInputs in, moved;
  Stopper s = { worker, &moved };
  guint64 edited;

  test_demo_inputs (&in, 2 * DEMO_SIZE);
  test_demo_inputs (&moved, 2 * DEMO_SIZE);
  moved.params.d0 += 2.0;
  crease_worker_set_on_screen (worker, CREASE_TEXTURE_DAWF);
  /* Several views, so that the idle work is long. */
  crease_worker_set_ahead (worker, CREASE_TEXTURE_ERI | CREASE_TEXTURE_VTC | CREASE_TEXTURE_MD);
  crease_worker_set_idle_probe (worker, edit_during_idle, &s);
  s.first = 1;
  g_assert_cmpuint (crease_worker_submit (worker, &in, CREASE_METHOD_DAWF | CREASE_METHOD_ERI
                                          | CREASE_METHOD_VTC | CREASE_METHOD_MD,
                                          CREASE_RUN_EXACT, 1, CREASE_TEXTURE_DAWF), ==, s.first);
  wait_for (&r, s.first);
  while (g_atomic_int_get (&s.edited) == 0)
    g_main_context_iteration (NULL, TRUE);
  edited = (guint64) g_atomic_int_get (&s.edited);
  wait_for (&r, edited);
  g_assert_cmpuint (r.n, ==, 2);
  g_assert_true (r.ok[1]);
  g_assert_false (r.ahead[1]);
  g_assert_cmpint (g_atomic_int_get (&s.late), ==, 0);
  result = g_steal_pointer (&r.result);
  ahead = r.last.mapped[ERI_K] ? g_object_ref (r.last.mapped[ERI_K]) : wait_ahead (&r, r.n, ERI_K);
  assert_shows (ahead, result->eri);
  g_assert_cmpint (g_atomic_int_get (&s.late), ==, 0);
  crease_inputs_clear (&in);
  crease_inputs_clear (&moved);
  crease_worker_free (worker);
  replies_clear (&r);
}

static gboolean
outline_in (const CreaseLabels *mask, int x, int y)
{
  return x >= 0 && y >= 0 && x < mask->width && y < mask->height
         && mask->data[y * mask->width + x] != 0;
}

/* The filled mouth's outline, made on the worker: the mask's box as the tint, at its place
 * in the frame shown (a reduced preview's pixels k wide), and an edge for every side of a
 * mask pixel that borders no mask pixel. */
static void
test_mouth_outline (void)
{
  g_autoptr (CreaseLabels) mask = crease_labels_new (7, 5);
  g_autoptr (CreaseLabels) empty = crease_labels_new (7, 5);
  CreaseMouthOutline *m;
  const float *e;
  guchar *tint;
  int stride, ink = 0;

  /* A 2×2 block at (2, 1) and a pixel alone at (5, 3). */
  mask->data[1 * 7 + 2] = mask->data[1 * 7 + 3] = 1;
  mask->data[2 * 7 + 2] = mask->data[2 * 7 + 3] = 1;
  mask->data[3 * 7 + 5] = 1;
  g_assert_null (crease_worker_mouth_outline (NULL, 0, 0, 1));
  g_assert_null (crease_worker_mouth_outline (empty, 0, 0, 1));

  m = crease_worker_mouth_outline (mask, 10, 20, 2);
  g_assert_nonnull (m);
  g_assert_cmpint (m->scale, ==, 2);
  g_assert_cmpint (m->x, ==, (10 + 2) * 2);
  g_assert_cmpint (m->y, ==, (20 + 1) * 2);
  g_assert_cmpint (cairo_image_surface_get_width (m->tint), ==, 4);
  g_assert_cmpint (cairo_image_surface_get_height (m->tint), ==, 3);
  tint = cairo_image_surface_get_data (m->tint);
  stride = cairo_image_surface_get_stride (m->tint);
  for (int y = 0; y < 3; y++)
    for (int x = 0; x < 4; x++)
      {
        gboolean in = mask->data[(y + 1) * 7 + x + 2] != 0;

        g_assert_cmpint (tint[y * stride + x], ==, in ? 0xff : 0);
        ink += in;
      }
  g_assert_cmpint (ink, ==, 5);
  /* 8 sides round the block, 4 round the pixel alone. */
  g_assert_cmpuint (m->edges->len, ==, 4 * 12);
  /* The first: the block's left side, pixel (2, 1) of the grid at (10, 20), 2 px wide. */
  e = (const float *) (void *) m->edges->data;
  g_assert_cmpfloat (e[0], ==, 12 * 2 - 0.5);
  g_assert_cmpfloat (e[1], ==, 21 * 2 - 0.5);
  g_assert_cmpfloat (e[2], ==, 12 * 2 - 0.5);
  g_assert_cmpfloat (e[3], ==, 21 * 2 + 1.5);
  /* Each one 2 px long, between a mask pixel and one outside it. */
  for (guint i = 0; i < m->edges->len; i += 4)
    {
      gboolean vertical = e[i] == e[i + 2];
      int cx = (int) lround ((e[i] + 0.5) / 2) - 10, cy = (int) lround ((e[i + 1] + 0.5) / 2) - 20;
      int ax = vertical ? cx - 1 : cx, ay = vertical ? cy : cy - 1;

      g_assert_cmpfloat (fabs (e[i + 2] - e[i]) + fabs (e[i + 3] - e[i + 1]), ==, 2);
      g_assert_cmpint (outline_in (mask, ax, ay), !=, outline_in (mask, cx, cy));
    }
  crease_mouth_outline_free (m);
}

int
main (int argc, char **argv)
{
  g_test_init (&argc, &argv, NULL);
  g_test_add_func ("/worker/exact", test_exact);
  g_test_add_func ("/worker/rivals", test_rivals);
  g_test_add_func ("/worker/latest-wins", test_latest_wins);
  g_test_add_func ("/worker/preview", test_preview);
  g_test_add_func ("/worker/discard", test_discard);
  g_test_add_func ("/worker/free-running", test_free_running);
  g_test_add_func ("/worker/layered-textures", test_layered_textures);
  g_test_add_func ("/worker/stroke-patches", test_stroke_patches);
  g_test_add_func ("/worker/kept-textures", test_kept_textures);
  g_test_add_func ("/worker/photo-texture", test_photo_texture);
  g_test_add_func ("/worker/shown-later", test_shown_later);
  g_test_add_func ("/worker/ahead", test_ahead);
  g_test_add_func ("/worker/ahead-stopped", test_ahead_stopped);
  g_test_add_func ("/worker/ahead-diff", test_ahead_diff);
  g_test_add_func ("/worker/mouth-outline", test_mouth_outline);
  return g_test_run ();
}
