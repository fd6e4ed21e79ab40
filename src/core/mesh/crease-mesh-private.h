/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Private to the mesh and warp units and their tests: the steps behind the public calls. */
#pragma once

#include "crease-mesh.h"

G_BEGIN_DECLS

/* Puts the lip-curve vertices of @vertices at their blends of its landmark vertices
 * (doc/algorithm.md §3, "The lips' edges"). */
void crease_topology_place_curves (const CreaseTopology *topology, CreasePoint *vertices);

/* The elastic solve alone: @vertices (n_vertices of @topology) holds the landmark and
 * frame positions; the interior ones are overwritten with rest + the displacement that
 * minimises the bi-Laplacian energy (see crease-mesh-place.c) given the known ones. */
gboolean crease_mesh_solve_interior (CreaseTopology *topology, CreasePoint *vertices,
                                     GError **error);
/* The same around another base mesh @base (n_vertices): the interior vertices become
 * base + the displacement that minimises the energy given the known vertices'
 * displacements from @base. */
gboolean crease_mesh_solve_around (CreaseTopology *topology, const CreasePoint *base,
                                   CreasePoint *vertices, GError **error);
/* For each of the @n landmarks: the scalar field @g (n_vertices entries each, one
 * landmark after the other) by which every vertex follows a unit displacement of that
 * landmark alone (1 there, 0 at the other landmarks and the frame). The energy acts on
 * x and y alike, so a displacement (dx, dy) moves vertex v by g[v] (dx, dy). */
gboolean crease_mesh_responses (CreaseTopology *topology, const int *landmarks, int n,
                                double *g, GError **error);
/* The base mesh of crease_mesh_place() on the image of @landmarks, into @base
 * (n_vertices), and the similarity's scale (nullable). */
void crease_mesh_carry_rest (const CreaseTopology *topology,
                             const CreaseLandmarks *landmarks, CreaseMeshRest rest,
                             CreasePoint *base, double *scale);

/* Whether the edge between vertices @a and @b lies inside a closed feature (between two
 * of its landmarks, or with its midpoint inside its ring), exempt from IOD / 10. */
gboolean crease_topology_exempt_edge (const CreaseTopology *topology, int a, int b);

/* The landmark nearest the centre of triangle @v (its three vertices) on the rest mesh,
 * leaving out the @n_skip of @skip and, when @held is not NULL, those it marks (placed by
 * hand); -1 when none is left. */
int crease_topology_nearest_landmark (const CreaseTopology *topology, const int *v,
                                      const int *skip, int n_skip, const gboolean *held);

/* The longest edge of @topology's rest mesh, the exempt ones excepted, and the bound
 * the build refined it to. */
double crease_topology_max_edge (const CreaseTopology *topology, double *bound);

/* How many triangles of @dst cover each pixel centre of a @width x @height grid, by the
 * same rasterisation as crease_warp_map_new(). Returns (transfer full, g_free). */
guint8 *crease_warp_coverage (const CreaseTopology *topology, const CreaseMesh *dst,
                              int width, int height);

G_END_DECLS
