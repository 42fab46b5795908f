// File: head_preview.h
//
// Shaded previews of a posed head mesh (the Gaussian renderer comes later): per-vertex albedo
// from the model's region masks (skin, hair on the scalp, brows, lips, irises and pupils,
// teeth, mouth interior) and the contact sheet shown in the README.
//
//   RgbImage sheet = RenderHeadContactSheet(head, 384);
//   RETURN_IF_ERROR(WritePng("docs/images/procedural-head.png", sheet));
#pragma once

#include <string>
#include <vector>

#include "core/head/flame_params.h"
#include "core/head/head_model.h"
#include "tools/image_io.h"
#include "tools/mesh_preview.h"

namespace gaia {

// Linear-RGB albedo per template vertex; regions missing from the model fall back to skin.
Points3f HeadAlbedo(const HeadModel& head);

// Front three-quarter camera framing the head.
PreviewCamera HeadPreviewCamera(int size);

struct ContactSheetTile {
  std::string label;
  FlameParams params;
};

// The nine README poses: neutral, jaw open, smile, brow raise, blink, gaze left, head turned,
// and two other identities.
std::vector<ContactSheetTile> ContactSheetTiles(const HeadModel& head);

// Renders the tiles 3 per row, each `tile_size` pixels square.
RgbImage RenderHeadContactSheet(const HeadModel& head, int tile_size);

}  // namespace gaia
