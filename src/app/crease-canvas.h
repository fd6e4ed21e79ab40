/* SPDX-License-Identifier: GPL-3.0-or-later */
/* One editor view: a photo (or result) texture under a view transform, zoom and pan,
 * an image-space overlay texture, and tool hooks for pointer, keys and drawing. */
#pragma once

#include <gtk/gtk.h>

#include "crease-view-transform.h"

G_BEGIN_DECLS

#define CREASE_TYPE_CANVAS (crease_canvas_get_type ())
G_DECLARE_FINAL_TYPE (CreaseCanvas, crease_canvas, CREASE, CANVAS, GtkWidget)

/* A tool handles the primary button and keys of a canvas; coordinates are in the
 * canvas's view (widget) coordinates: use crease_canvas_get_transform() for the image. */
typedef struct {
  void (*press) (gpointer tool, CreaseCanvas *canvas, double x, double y,
                 GdkModifierType state);
  void (*drag) (gpointer tool, CreaseCanvas *canvas, double x, double y,
                GdkModifierType state);
  void (*release) (gpointer tool, CreaseCanvas *canvas, double x, double y,
                   GdkModifierType state);
  void (*motion) (gpointer tool, CreaseCanvas *canvas, double x, double y);
  void (*leave) (gpointer tool, CreaseCanvas *canvas);
  gboolean (*key) (gpointer tool, CreaseCanvas *canvas, guint keyval, GdkModifierType state);
} CreaseCanvasTool;

/* Draws over the image in view coordinates. */
typedef void (*CreaseCanvasDrawFunc) (CreaseCanvas *canvas, cairo_t *cr, gpointer data);

GtkWidget *crease_canvas_new (void);

/* The image shown, and its size (which sets the transform's image size). @texture may be
 * NULL (nothing to show yet) while the size is known. */
void crease_canvas_set_texture (CreaseCanvas *canvas, GdkTexture *texture);
void crease_canvas_set_image_size (CreaseCanvas *canvas, int width, int height);
/* Another picture of the image's size shown in place of the texture (a frame of a
 * sequence), with no overlay, no drawings and no tool; NULL shows the texture again. */
void crease_canvas_set_frame (CreaseCanvas *canvas, GdkTexture *frame);
/* A second texture shown right of a draggable vertical divider (initially at half the
 * image width); NULL turns the split off. */
void crease_canvas_set_split (CreaseCanvas *canvas, GdkTexture *right);
double crease_canvas_get_split_fraction (CreaseCanvas *canvas);
/* An image-space overlay (e.g. the region map), drawn at @opacity; NULL hides it. */
void crease_canvas_set_overlay (CreaseCanvas *canvas, GdkTexture *overlay, double opacity);
/* The same from a surface of the image's size that the caller updates in place (calling
 * gtk_widget_queue_draw after): the brush's region map. A reference is taken. */
void crease_canvas_set_overlay_surface (CreaseCanvas *canvas, cairo_surface_t *surface,
                                        double opacity);
/* A message drawn centred when there is no texture (e.g. "Open a photo"). */
void crease_canvas_set_placeholder (CreaseCanvas *canvas, const char *text);

void crease_canvas_set_tool (CreaseCanvas *canvas, const CreaseCanvasTool *tool, gpointer data);
void crease_canvas_add_draw_func (CreaseCanvas *canvas, CreaseCanvasDrawFunc func, gpointer data);

const CreaseViewTransform *crease_canvas_get_transform (CreaseCanvas *canvas);
void crease_canvas_to_image (CreaseCanvas *canvas, double x, double y, double *ix, double *iy);
void crease_canvas_to_view (CreaseCanvas *canvas, double ix, double iy, double *x, double *y);
/* The last pointer position over the canvas, or FALSE when the pointer is outside. */
gboolean crease_canvas_get_pointer (CreaseCanvas *canvas, double *x, double *y);

void crease_canvas_zoom (CreaseCanvas *canvas, double factor);
void crease_canvas_fit (CreaseCanvas *canvas);
void crease_canvas_one_to_one (CreaseCanvas *canvas);

/* A strip at the right edge where the picture never shows (a colour bar goes there); the
 * view's fit and centre leave it out. */
void crease_canvas_set_reserve_right (CreaseCanvas *canvas, double width);
double crease_canvas_get_reserve_right (CreaseCanvas *canvas);
/* What was drawn where in the last frame, by name, in view coordinates ("picture", "zoom"
 * and the tools' own): what must not overlap is checked from these. */
void crease_canvas_mark (CreaseCanvas *canvas, const char *name, double x, double y,
                         double width, double height);
gboolean crease_canvas_get_mark (CreaseCanvas *canvas, const char *name, graphene_rect_t *rect);

G_END_DECLS
