// File: eye_aperture.h
//
// MeasureEyeAperture: how far open each eye looks, read from the image's pixels, for tracking the
// blinks face-api's 68 points hardly follow (on a rendered blink to 0.9 closure its eye points
// close by 5 %: the net's prior keeps them open).
//
// For each eye (iBUG 42–47 the subject's left, 36–41 the right, FlameParams::eyelids' order), with
// w the corner distance (42–45, 36–39), x̂ along the corners, ŷ normal to them and down the image,
// and c the mean of the four lid points: along three columns c + u·w·x̂ (u = −0.08, 0, 0.08: across
// the iris and pupil), from c − 0.3 w·ŷ to c + 0.35 w·ŷ one pixel at a time, a pixel is dark where
// its luminance is below kApertureDarkShare of the skin's (the median luminance of the cheek under
// the eye: 0.45 … 0.6 w below c, 0.6 w wide). A column's aperture is the span from its first dark
// pixel to its last (the upper lid's lash line to the lower lid's margin); the eye's is the median
// of the three, in units of w. On the procedural renders an open eye reads 0.3–0.5 and a shut one
// (closure 0.9) its lash line, 0.07–0.28 of its open aperture.
//
//   std::array<double, 2> a = MeasureEyeAperture(photo.image, photo.face.landmarks);  // NaN: unread
//
// PhotoTracker turns apertures into eyelid closures against the largest aperture the track has
// seen (EyelidClosureObserved).
#pragma once

#include <array>

#include "core/face/face_analysis.h"
#include "core/io/image_decode.h"

namespace gaia {

inline constexpr double kApertureDarkShare = 0.5;
// What a closed eye still shows of its open aperture (the lash line where the lids meet): the
// median over the procedural renders of seeds 100, 110, 112 and 113 at closure 0.9 (0.14, 0.07,
// 0.28, 0.11; seed 111's shut face is not found). With generator v5, whose shut lids showed the
// lash lines and margin shadow of the open eye, it was 0.35.
inline constexpr double kClosedApertureShare = 0.12;

// [left, right] apertures in units of the eye's width; NaN for an eye whose columns or cheek leave
// the image, or whose corners are not finite, closer than 1 px or further apart than the image's
// width + height; a column that finds no dark pixel (a shut lid) reads 0.
std::array<double, 2> MeasureEyeAperture(const Rgb8Image& image, const Landmarks68& landmarks);

// Eyelid closure in [0, 1] seen from an aperture and the open aperture of the same eye:
// (1 − a / a_open) / (1 − kClosedApertureShare), clamped; NaN where either is NaN or a_open ≤ 0.
double EyelidClosureObserved(double aperture, double open_aperture);

// Each eye's EyelidClosureObserved against the widest aperture read so far, `open_aperture`,
// which a wider reading first widens (a NaN one, unread, leaves it as it was).
std::array<double, 2> EyelidClosuresObserved(const std::array<double, 2>& aperture, std::array<double, 2>& open_aperture);

}  // namespace gaia
