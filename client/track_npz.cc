#include "client/track_npz.h"

#include <cmath>
#include <cstring>
#include <span>

#include "absl/strings/str_format.h"
#include "client/pose_fields.h"
#include "core/io/file_bytes.h"
#include "core/util/status_macros.h"

namespace gaia::client {
namespace {

// A float array of the npz, converted to float32, with its shape.
struct FloatArray {
  std::vector<int64_t> shape;
  std::vector<float> values;
};

absl::StatusOr<FloatArray> ReadFloatArray(const Npz& npz, const std::string& key) {
  ASSIGN_OR_RETURN(const NpyArray* array, npz.Get(key));
  if (array->dtype != NpyDType::kFloat32 && array->dtype != NpyDType::kFloat64) {
    return absl::InvalidArgumentError(absl::StrFormat("%s: expected float32/float64, got %s", key,
                                                      NpyTypeName(array->dtype, array->item_size)));
  }
  FloatArray out{array->shape, std::vector<float>(static_cast<size_t>(array->num_elements()))};
  for (size_t i = 0; i < out.values.size(); ++i) {
    if (array->dtype == NpyDType::kFloat32) {
      std::memcpy(&out.values[i], array->data.data() + i * 4, 4);
    } else {
      double v = 0;
      std::memcpy(&v, array->data.data() + i * 8, 8);
      out.values[i] = static_cast<float>(v);
    }
  }
  return out;
}

// A (T, width) array (width −1: any) as T rows; every value finite.
absl::StatusOr<FloatArray> ReadFrameRows(const Npz& npz, const std::string& key, int64_t width) {
  ASSIGN_OR_RETURN(FloatArray array, ReadFloatArray(npz, key));
  if (array.shape.size() != 2 || (width >= 0 && array.shape[1] != width)) {
    return absl::InvalidArgumentError(
        absl::StrFormat("%s: expected shape (T, %s) float32/float64, got %s", key,
                        width >= 0 ? std::to_string(width) : "E", ShapeToString(array.shape)));
  }
  const int64_t columns = array.shape[1];
  for (size_t i = 0; i < array.values.size(); ++i) {
    if (!std::isfinite(array.values[i])) {
      return absl::InvalidArgumentError(
          absl::StrFormat("frame %d: %s[%d] is not finite", i / columns, key, i % columns));
    }
  }
  return array;
}

absl::Status CheckFrameCount(const std::string& key, const FloatArray& array, int64_t frames) {
  if (array.shape[0] == frames) return absl::OkStatus();
  return absl::InvalidArgumentError(
      absl::StrFormat("%s: %d frames, expr has %d", key, array.shape[0], frames));
}

absl::StatusOr<std::vector<float>> ReadShape(const Npz& npz) {
  if (!npz.Has("shape")) return std::vector<float>{};
  ASSIGN_OR_RETURN(FloatArray array, ReadFloatArray(npz, "shape"));
  const bool row = array.shape.size() == 1 || (array.shape.size() == 2 && array.shape[0] == 1);
  if (!row) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "shape: expected shape (S,) or (1, S), got %s", ShapeToString(array.shape)));
  }
  for (size_t i = 0; i < array.values.size(); ++i) {
    if (!std::isfinite(array.values[i])) {
      return absl::InvalidArgumentError(absl::StrFormat("shape[%d] is not finite", i));
    }
  }
  return array.values;
}

absl::Status ReadPoseField(const Npz& npz, PoseField field, FlameTrack& track) {
  const std::string key = PoseFieldName(field);
  if (!npz.Has(key)) return absl::OkStatus();
  const int width = PoseFieldSize(field);
  ASSIGN_OR_RETURN(FloatArray rows, ReadFrameRows(npz, key, width));
  RETURN_IF_ERROR(CheckFrameCount(key, rows, track.num_frames()));
  for (int t = 0; t < track.num_frames(); ++t) {
    std::span<float> dst = PoseFieldValues(track.frames[t], field);
    std::copy_n(rows.values.begin() + static_cast<ptrdiff_t>(t) * width, width, dst.begin());
  }
  if (field == PoseField::kEyelids) track.has_eyelids = true;
  return absl::OkStatus();
}

void SetRows(Npz& npz, const std::string& key, int64_t frames, int64_t width,
             const std::vector<float>& values) {
  npz.Set(key, MakeNpy({frames, width}, values.data()));
}

}  // namespace

absl::StatusOr<FlameTrack> TrackFromNpz(const Npz& npz) {
  ASSIGN_OR_RETURN(FloatArray expr, ReadFrameRows(npz, "expr", -1));
  FlameTrack track;
  track.frames.resize(static_cast<size_t>(expr.shape[0]));
  const int64_t expr_dim = expr.shape[1];
  for (size_t t = 0; t < track.frames.size(); ++t) {
    const auto row = expr.values.begin() + static_cast<ptrdiff_t>(t * expr_dim);
    track.frames[t].expr.assign(row, row + expr_dim);
  }
  for (PoseField field : kPoseFields) RETURN_IF_ERROR(ReadPoseField(npz, field, track));
  ASSIGN_OR_RETURN(track.shape, ReadShape(npz));
  return track;
}

absl::StatusOr<FlameTrack> ReadNpzTrack(const std::string& path) {
  ASSIGN_OR_RETURN(Npz npz, ReadNpz(path));
  absl::StatusOr<FlameTrack> track = TrackFromNpz(npz);
  if (!track.ok()) return WithPath(track.status(), path);
  return track;
}

Npz TrackToNpz(const FlameTrack& track) {
  Npz npz;
  std::vector<float> expr;
  for (const FlameParams& frame : track.frames) {
    expr.insert(expr.end(), frame.expr.begin(), frame.expr.end());
  }
  SetRows(npz, "expr", track.num_frames(), track.expr_dim(), expr);
  for (PoseField field : kPoseFields) {
    if (field == PoseField::kEyelids && !track.has_eyelids) continue;
    std::vector<float> values;
    for (const FlameParams& frame : track.frames) {
      const std::span<const float> v = PoseFieldValues(frame, field);
      values.insert(values.end(), v.begin(), v.end());
    }
    SetRows(npz, PoseFieldName(field), track.num_frames(), PoseFieldSize(field), values);
  }
  if (!track.shape.empty()) {
    npz.Set("shape", MakeNpy({static_cast<int64_t>(track.shape.size())}, track.shape.data()));
  }
  return npz;
}

absl::Status WriteNpzTrack(const std::string& path, const FlameTrack& track) {
  return WriteNpz(path, TrackToNpz(track));
}

}  // namespace gaia::client
