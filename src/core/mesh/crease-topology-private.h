/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Private to crease-mesh.c and crease-mesh-place.c: the topology's solver cache and checks. */
#pragma once

#include <cholmod.h>

#include "crease-mesh.h"

G_BEGIN_DECLS

struct _CreaseTopologyPrivate {
  double max_edge_bound;
  int *neighbours;        /* 3 per triangle: the one across the edge opposite each corner */
  int *lip_next;          /* per vertex: the next one on its lip ring (outer or inner), or -1 */
  int n_edges;
  int *edges;             /* 2 per edge, each interior and boundary edge once */
  double *weights;        /* cotangent weight of each edge on the rest mesh */
  double *diag;           /* per vertex: the sum of its edge weights */
  double *inv_mass;       /* per vertex: 1 / (a third of the area of its triangles) */
  int n_curve;            /* the lip-curve vertices (CREASE_VERTEX_CURVE) */
  int *curve_vertex;      /* n_curve vertex indices */
  int *curve_which;       /* 4 landmarks per curve vertex */
  double *curve_weight;   /* and their weights in its blend */
  int n_interior;
  int *interior_index;    /* per vertex: its row in the interior block, or -1 */
  gboolean started;
  cholmod_common common;
  cholmod_factor *factor;
};

/* The part name of landmark @index, for messages. */
const char *crease_mesh_part_name (int index);
/* Fails with CREASE_ERROR_LANDMARKS unless @landmarks has @n_expected finite points
 * (inside a @width x @height image, when @width > 0), naming @what. */
gboolean crease_mesh_check_landmarks (const CreaseLandmarks *landmarks, int n_expected,
                                      int width, int height, const char *what,
                                      GError **error);
/* Fails unless @width x @height is a usable image size. */
gboolean crease_mesh_check_size (int width, int height, GError **error);
double crease_mesh_distance (const CreasePoint *a, const CreasePoint *b);
/* Fails with CREASE_ERROR_LANDMARKS, naming the landmarks to blame, when a triangle
 * of the rest mesh is folded or degenerate in floating point. */
gboolean crease_topology_check_rest (CreaseTopology *topology, GError **error);

G_END_DECLS
