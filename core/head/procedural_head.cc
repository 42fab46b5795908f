// BuildProceduralHead: assembles the procedural parts into a HeadModel: LBS weights, a joint
// regressor averaging vertex sets that expressions leave still, bases and region masks.
#include "core/head/procedural_head.h"

#include <algorithm>
#include <array>
#include <set>

#include "core/head/procedural/procedural_blendshapes.h"
#include "core/head/procedural/procedural_mesh.h"

namespace gaia {
namespace {

using procedural::Island;
using procedural::Mesh;
using procedural::Part;
using procedural::VertexInfo;

constexpr std::array<std::string_view, kProceduralNumSemanticExpr> kExprNames = {
    "mouth_open", "smile", "frown", "brow_raise", "brow_furrow", "pucker", "cheek_puff",
    "mouth_left", "mouth_right", "nose_wrinkle", "lip_press", "squint", "mouth_stretch",
    "lip_funnel"};
constexpr std::array<std::string_view, kProceduralNumSemanticShape> kShapeNames = {
    "head_width", "head_length", "head_height", "jaw_width", "nose_length", "nose_width",
    "eye_spacing", "chin", "cheekbones", "lip_fullness", "forehead", "ear_size", "brow_ridge",
    "face_length"};

// Skin: root at the base of the neck blending to the neck joint above it, jaw below the lips;
// parts follow their joint.
std::array<double, kNumJoints> VertexWeights(const VertexInfo& v) {
  std::array<double, kNumJoints> w{};
  switch (v.part) {
    case Part::kLeftEyeball: w[kLeftEyeJoint] = 1; break;
    case Part::kRightEyeball: w[kRightEyeJoint] = 1; break;
    case Part::kLeftEar:
    case Part::kRightEar:
    case Part::kUpperTeeth: w[kNeckJoint] = 1; break;
    case Part::kLowerTeeth: w[kJawJoint] = 1; break;
    case Part::kMouthCavity:
    case Part::kSkin:
      w[kRootJoint] = v.part == Part::kSkin ? SmoothStep(-0.14, -0.19, v.p.y()) : 0.0;
      w[kJawJoint] = std::min(v.jaw, 1.0 - w[kRootJoint]);
      w[kNeckJoint] = 1.0 - w[kRootJoint] - w[kJawJoint];
      break;
  }
  return w;
}

void AddRegressorRow(MatXfR& regressor, int joint, const std::vector<int>& vertices) {
  for (int v : vertices) regressor(joint, v) += 1.0f / static_cast<float>(vertices.size());
}

std::vector<int> Select(const Mesh& mesh, const std::function<bool(const VertexInfo&)>& keep) {
  std::vector<int> out;
  for (int i = 0; i < static_cast<int>(mesh.vertices.size()); ++i) {
    if (keep(mesh.vertices[i])) out.push_back(i);
  }
  return out;
}

std::vector<int> IslandVertices(const Mesh& mesh, Island island) {
  std::set<int> out;
  for (size_t f = 0; f < mesh.faces.size(); ++f) {
    if (mesh.face_island[f] != island) continue;
    for (int k = 0; k < 3; ++k) out.insert(mesh.faces[f][k]);
  }
  return {out.begin(), out.end()};
}

std::map<std::string, std::vector<int>> RegionMasks(const Mesh& mesh) {
  using procedural::kMouthY;
  auto part_is = [](Part part) { return [part](const VertexInfo& v) { return v.part == part; }; };
  auto skin = [](auto pred) {
    return [pred](const VertexInfo& v) { return v.part == Part::kSkin && pred(v); };
  };
  auto eye_region = [](double ex) {
    return [ex](const VertexInfo& v) {
      return v.front > 0.3 && std::hypot((v.p.x() - ex) / 0.022, (v.p.y() - 0.031) / 0.016) < 1.0;
    };
  };
  std::map<std::string, std::vector<int>> masks;
  masks["face"] = IslandVertices(mesh, Island::kFace);
  masks["left_eyeball"] = Select(mesh, part_is(Part::kLeftEyeball));
  masks["right_eyeball"] = Select(mesh, part_is(Part::kRightEyeball));
  masks["left_ear"] = Select(mesh, part_is(Part::kLeftEar));
  masks["right_ear"] = Select(mesh, part_is(Part::kRightEar));
  masks["mouth_interior"] = Select(mesh, [](const VertexInfo& v) {
    return v.part == Part::kMouthCavity || v.part == Part::kUpperTeeth || v.part == Part::kLowerTeeth;
  });
  masks["teeth"] = Select(mesh, [](const VertexInfo& v) {
    return v.part == Part::kUpperTeeth || v.part == Part::kLowerTeeth;
  });
  masks["lips"] = Select(mesh, skin([](const VertexInfo& v) {  // the vermilion outline
    const double x = v.p.x(), y = v.p.y() - kMouthY;
    const double upper =
        procedural::kUpperLipHeight * std::sqrt(std::max(0.0, 1.0 - Square(x / procedural::kUpperLipHalfWidth)));
    const double lower =
        procedural::kLowerLipHeight * std::sqrt(std::max(0.0, 1.0 - Square(x / procedural::kLowerLipHalfWidth)));
    return v.front > 0.5 && y <= upper && y >= -lower && (upper > 0.0 || lower > 0.0);
  }));
  masks["nose"] = Select(mesh, skin([](const VertexInfo& v) {
    return v.front > 0.5 && std::abs(v.p.x()) < 0.02 && v.p.y() > -0.027 && v.p.y() < 0.042 &&
           v.p.z() > 0.088;
  }));
  masks["forehead"] = Select(mesh, skin([](const VertexInfo& v) {
    return v.front > 0.5 && v.p.y() > 0.05 && v.p.y() <= 0.0721;
  }));
  masks["left_eye_region"] = Select(mesh, skin(eye_region(procedural::kEyeX)));
  masks["right_eye_region"] = Select(mesh, skin(eye_region(-procedural::kEyeX)));
  masks["scalp"] = Select(mesh, skin([](const VertexInfo& v) {  // hair: crown, sides, back
    const double front_line = 0.066 + 0.006 * Square(v.p.x() / 0.05);
    const double hairline = 0.035 + (front_line - 0.035) * SmoothStep(0.1, 0.6, v.front);
    return v.p.y() > hairline || (v.p.y() > -0.06 && v.p.z() < -0.04);
  }));
  masks["neck"] = Select(mesh, skin([](const VertexInfo& v) {
    return v.p.y() < procedural::kNeckY + 0.004;
  }));
  masks["boundary"] = Select(mesh, skin([](const VertexInfo& v) {
    return v.p.y() < procedural::kNeckBottomY + 1e-6;
  }));
  return masks;
}

}  // namespace

std::string_view ProceduralExprName(int k) {
  return k >= 0 && k < kProceduralNumSemanticExpr ? kExprNames[k] : "smooth";
}

std::string_view ProceduralShapeName(int k) {
  return k >= 0 && k < kProceduralNumSemanticShape ? kShapeNames[k] : "smooth";
}

HeadModel BuildProceduralHead() {
  Mesh mesh;
  procedural::BuildSkin(mesh);
  procedural::BuildEyeballs(mesh);
  procedural::BuildEars(mesh);
  procedural::BuildMouth(mesh);

  const int nv = static_cast<int>(mesh.vertices.size());
  HeadModel m;
  m.name = "procedural";
  m.n_shape = kFlameShapeDim;
  m.n_expr = kFlameExprDim;
  m.v_template.resize(nv, 3);
  m.weights.resize(nv, kNumJoints);
  for (int i = 0; i < nv; ++i) {
    m.v_template.row(i) = mesh.vertices[i].p.cast<float>().transpose();
    const auto w = VertexWeights(mesh.vertices[i]);
    for (int j = 0; j < kNumJoints; ++j) m.weights(i, j) = static_cast<float>(w[j]);
  }
  m.faces.resize(static_cast<int>(mesh.faces.size()), 3);
  m.uv_faces.resize(m.faces.rows(), 3);
  for (int f = 0; f < m.faces.rows(); ++f) {
    m.faces.row(f) = mesh.faces[f].transpose();
    m.uv_faces.row(f) = mesh.uv_faces[f].transpose();
  }
  m.uv.resize(static_cast<int>(mesh.uv.size()), 2);
  for (int t = 0; t < m.uv.rows(); ++t) m.uv.row(t) = mesh.uv[t].cast<float>().transpose();

  m.j_regressor.setZero(kNumJoints, nv);
  AddRegressorRow(m.j_regressor, kRootJoint, mesh.root_ring);
  AddRegressorRow(m.j_regressor, kNeckJoint, mesh.neck_ring);
  AddRegressorRow(m.j_regressor, kJawJoint, mesh.jaw_anchors);
  AddRegressorRow(m.j_regressor, kLeftEyeJoint, mesh.eye_equator[0]);
  AddRegressorRow(m.j_regressor, kRightEyeJoint, mesh.eye_equator[1]);

  procedural::FillBlendshapes(mesh, m.n_shape, m.n_expr, m.shapedirs);
  m.posedirs.setZero(kNumPoseFeatures, 3 * nv);
  m.l_eyelid = procedural::EyelidBlendshape(mesh, 0);
  m.r_eyelid = procedural::EyelidBlendshape(mesh, 1);
  m.masks = RegionMasks(mesh);
  m.landmarks = procedural::BuildLandmarks(mesh);
  return m;
}

const HeadModel& ProceduralHead() {
  static const HeadModel* const head = new HeadModel(BuildProceduralHead());
  return *head;
}

}  // namespace gaia
