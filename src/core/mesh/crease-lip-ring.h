/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Private to the mesh unit: the inner lip's ring kept as mesh edges (doc/algorithm.md §3). */
#pragma once

#include "crease-landmarks.h"

G_BEGIN_DECLS

/* Triangles as 3 vertex indices each, counter-clockwise, with @nb their neighbours (entry
 * i of a triangle: the one across the edge opposite its corner i, or -1), as
 * crease_delaunay_triangles() gives them. The triangle across the edge opposite corner @i
 * of @t1, and in @j the corner of it opposite that edge; -1 on the hull. */
int crease_triangles_opposite (const int *nb, int t1, int i, int *j);
/* Flips that edge, whatever the geometry: (p, u, v) and (q, v, u), p at corner @i of
 * @t1, become (p, u, q) in @t1 and (q, v, p) in the other, @tri and @nb updated. */
void crease_triangles_flip (int *tri, int *nb, int t1, int i);

/* Makes the inner lip's ring @ring (@n_ring Delaunay ids in order, closed: landmarks
 * 60..67 at ids 4 + i, and the inner lips' curve vertices between them) edges of the
 * triangulation @tri (3 Delaunay ids per triangle, counter-clockwise; @nb its neighbours
 * as crease_delaunay_triangles() gives them, both updated in place; @pos the vertices'
 * places), so that no triangle spans the mouth from one lip to the other: a triangle
 * from the upper lip's edge to the lower inner lip across a closed mouth's gap becomes a
 * needle as the mouth opens. Then every edge between two of the lips' vertices
 * (landmarks 48-67 and those marked in @on_curve, @n_vertices long) that is not locally
 * Delaunay is flipped, but for the ring: there the constrained Delaunay triangulation.
 * A ring edge that cannot be made (a vertex on it) is left out. */
void crease_lip_ring_separate (int *tri, int *nb, int n_tri, const CreasePoint *pos,
                               int n_vertices, const gboolean *on_curve, const int *ring,
                               int n_ring);

G_END_DECLS
