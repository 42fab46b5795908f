#pragma once
// Where face-api's 68-point net puts the procedural head's landmarks, relative to where the head's
// construction places them (procedural_landmarks.cc): metres in the head frame (+x the subject's
// left, +y up), the mean over frontal renders of seeds 103–118 (none of the tests' seeds),
// symmetrized over each landmark and its mirror partner. Measured and printed by
// tools/measure_landmark_offsets.py, which adds what it measures to this table; it converges in
// one step (a second run's residual: mean 0.33 mm, at most 1.4 mm; on other seeds,
// tests/photo/landmark_detector_test.cc).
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

}  // namespace gaia::procedural
