#pragma once
// Where face-api's 68-point net puts the procedural head's landmarks, relative to where the head's
// construction places them (procedural_landmarks.cc): metres in the head frame (+x the subject's
// left, +y up), the mean over frontal renders of seeds 103–118 (none of the tests' seeds),
// symmetrized over each landmark and its mirror partner. Measured and printed by
// tools/measure_landmark_offsets.py, which adds what it measures to this table; it converges in
// one step (a second run's residual: mean 0.33 mm, at most 1.4 mm; on other seeds,
// tests/photo/landmark_detector_test.cc). On the head of 2026-12-25 (smile, mouth corners and
// shut lids changed since) a run reads a residual of mean 0.69 mm, at most 1.44 mm; left
// unapplied: with it the photo fit's pitch on 200 renders of other seeds erred by 3.35° instead of
// 3.13° (jaw line weight 0.15).
//
// The embedding moves a landmark by its offset where the construction is a convention the
// detector reads differently (the brows' painted centre line, the dorsum and tip, the canthi, the
// outer lips): face-api is trained on people, so its convention is the one a photo's landmarks
// follow. Kept where the construction is a fact of the mesh ({0, 0}): the jaw line (0–16: on the
// renders face-api puts the chin ~1 cm inside the head's long lower face, a prior a real chin
// does not need, and the fit re-binds the cheeks to the silhouette anyway), the lid margins
// (37, 38, 40, 41, 43, 44, 46, 47: they must meet when the eyelids close), and the mouth corners
// and inner lips (48, 54, 60–67: on the slit).
#include <array>

namespace gaia::procedural {

inline constexpr std::array<std::array<double, 2>, 68> kDetectorOffset = {{
    {0, 0}, {0, 0}, {0, 0}, {0, 0},
    {0, 0}, {0, 0}, {0, 0}, {0, 0},
    {0, 0}, {0, 0}, {0, 0}, {0, 0},
    {0, 0}, {0, 0}, {0, 0}, {0, 0},
    {0, 0}, {-0.0012, -0.0058}, {-0.0045, -0.0006}, {-0.0052, +0.0006},
    {-0.0072, +0.0004}, {-0.0108, -0.0000}, {+0.0108, -0.0000}, {+0.0072, +0.0004},
    {+0.0052, +0.0006}, {+0.0045, -0.0006}, {+0.0012, -0.0058}, {+0.0000, -0.0029},
    {+0.0000, -0.0053}, {+0.0000, -0.0063}, {+0.0000, -0.0065}, {+0.0010, -0.0027},
    {-0.0001, -0.0021}, {+0.0000, -0.0032}, {+0.0001, -0.0021}, {-0.0010, -0.0027},
    {+0.0031, +0.0045}, {0, 0}, {0, 0}, {-0.0025, +0.0021},
    {0, 0}, {0, 0}, {+0.0025, +0.0021}, {0, 0},
    {0, 0}, {-0.0031, +0.0045}, {0, 0}, {0, 0},
    {0, 0}, {+0.0010, -0.0024}, {+0.0012, -0.0012}, {+0.0000, -0.0028},
    {-0.0012, -0.0012}, {-0.0010, -0.0024}, {0, 0}, {-0.0027, +0.0005},
    {-0.0013, +0.0005}, {+0.0000, +0.0002}, {+0.0013, +0.0005}, {+0.0027, +0.0005},
    {0, 0}, {0, 0}, {0, 0}, {0, 0},
    {0, 0}, {0, 0}, {0, 0}, {0, 0}}};

// The depth (metres along the head's +z, forward) at which face-api reads each landmark off the
// skin point above: over turned renders of seeds 103–118 (yaw ±12° with pitch ∓10°, ±25°, pitch
// 12°; the true pose known), the change of depth whose projection best follows the detected point,
// symmetrized; frontal views do not see it. Measured by the same tool (a second run's residual:
// mean 0.09 mm, at most 0.2 mm). Stored as the embedding's offsets (landmark_embedding.h), which
// turn with the skin. The detector reads the outer brows ~14 mm in front of the skin they are
// painted on (likely because the head's brow line curves back over its temples more than the faces
// it learned from), the inner canthi ~5 mm in front, the outer lips up to 4 mm behind. Kept on the
// skin (0), as for the offsets above: the jaw line (a silhouette, jaw_contour.h), the lid margins
// (they must meet when the eyelids close) and the mouth corners and inner lips (on the slit, which
// the jaw parts: their triangles turn with it). With the depths the photo fit's yaw on 200 renders
// of other seeds errs by 1.7–2.2° instead of 2.3–2.9° (it fell short of turned views by a fifth),
// its pitch by 2.7–3.9° instead of 4.1–5.8° (with the jaw line's weight 0.2 instead of 0.3:
// landmark_fit.h).
inline constexpr std::array<double, 68> kDetectorDepth = {{
    0, 0, 0, 0, 0, 0, 0, 0,
    0, 0, 0, 0, 0, 0, 0, 0,
    0, +0.0137, +0.0097, +0.0057, +0.0039, +0.0019, +0.0019, +0.0039,
    +0.0057, +0.0097, +0.0137, -0.0012, -0.0006, -0.0017, +0.0023, -0.0023,
    +0.0019, +0.0050, +0.0019, -0.0023, -0.0001, 0, 0, +0.0048,
    0, 0, +0.0048, 0, 0, -0.0001, 0, 0,
    0, -0.0041, -0.0004, -0.0011, -0.0004, -0.0041, 0, -0.0043,
    -0.0011, +0.0005, -0.0011, -0.0043, 0, 0, 0, 0,
    0, 0, 0, 0}};

}  // namespace gaia::procedural
