// File: mesh_preview.h
//
// A small CPU preview renderer for triangle meshes with per-vertex colour: Z-buffered,
// perspective-correct, anti-aliased by supersampling, with a fixed three-point studio light rig
// (soft key from the upper left front, cool fill from the right, rim from behind, hemisphere
// ambient and a faint Blinn-Phong highlight). It exists to draw README pictures and debug views
// of the head mesh until the Gaussian splatting renderer lands; it is not physically based.
//
//   PreviewCamera camera;                      // 512², looking down -z from 0.6 m
//   camera.eye = Vec3f(0.15f, 0.05f, 0.55f);
//   std::vector<RgbImage> tiles;
//   tiles.push_back(RenderMeshPreview(vertices, faces, albedo, camera, Vec3f(1, 1, 1)));
//   RETURN_IF_ERROR(WritePng("grid.png", ComposeGrid(tiles, 3, Vec3f(1, 1, 1), 8)));
//
// Conventions: the camera is a right-handed look-at pinhole (looks from `eye` to `target`, `up`
// points up on screen, vertical field of view `fov_y_degrees`, square pixels, pixel (i, j) has its
// centre at (i + 0.5, j + 0.5), row 0 at the top). Lights are fixed relative to the camera, so
// every view of a grid is lit the same way.
#pragma once

#include <vector>

#include "core/util/math.h"
#include "tools/image_io.h"

namespace gaia {

struct PreviewCamera {
  Vec3f eye = {0, 0, 0.6f};  // camera position (model units: metres; a head is ~0.25 m tall)
  Vec3f target = {0, 0, 0};
  Vec3f up = {0, 1, 0};
  float fov_y_degrees = 25.0f;
  int width = 512, height = 512;
  int supersample = 3;  // render at supersample× resolution, box-filter down (anti-aliasing)
};

// Z-buffered rasterization of triangles with per-vertex albedo (linear RGB), smooth
// (area-weighted vertex) normals, two-sided lighting (normals flipped toward the viewer, so the
// inside of a mouth cavity is lit), a soft key light from upper-left-front plus fill and ambient,
// and a little Blinn-Phong specular; top-left fill rule, perspective-correct interpolation,
// triangles behind the near plane (z_cam < 1e-3) clipped. Faces with out-of-range indices are
// skipped. If `vertex_albedo` does not have one row per vertex, a neutral grey (0.7) is used.
// Returns an empty image if width or height is not positive or the camera is degenerate
// (eye == target, or up parallel to the view direction, or fov outside (0, 180)); supersample
// values below 1 are treated as 1. Uses all hardware threads (rows are split into bands).
RgbImage RenderMeshPreview(const Points3f& vertices, const Faces3i& faces,
                           const Points3f& vertex_albedo, const PreviewCamera& camera,
                           const Vec3f& background);

// Tiles laid out row-major into `columns` columns with `gap_px` pixels of gap_color between and
// around them; all tiles must be the same size. The output is
// (columns*w + (columns+1)*gap) × (rows*h + (rows+1)*gap) with rows = ceil(n / columns); unused
// cells of the last row are gap_color. Returns an empty image if `tiles` is empty, columns < 1,
// gap_px < 0, or the tiles differ in size or are malformed.
RgbImage ComposeGrid(const std::vector<RgbImage>& tiles, int columns, const Vec3f& gap_color,
                     int gap_px);

// Area-weighted vertex normals (the sum of unnormalised face normals around each vertex,
// normalised). Faces with out-of-range indices are ignored; vertices without valid faces, or
// whose normals cancel, get (0, 0, 0).
Points3f ComputeSmoothVertexNormals(const Points3f& vertices, const Faces3i& faces);

}  // namespace gaia
