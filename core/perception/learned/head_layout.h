#pragma once

// The output of the learned detector's network (Sec. II-C, the paper's Table I heads), in the
// manner of CenterNet: maps at a quarter of the input's resolution, heatmaps (after a sigmoid)
// whose peaks are entities, and regressions read at those peaks. Shared by the targets training
// writes (head_targets.h) and the decoder that turns the network's output into detections
// (head_decoder.h), so that neither holds the layout alone.
//
// A cell (x, y) of the maps covers the pixels u in [4x - 0.5, 4x + 3.5) (and v likewise); its
// centre is the pixel 4x + 1.5. Offsets are in cells from that centre.

#include <array>

#include "core/common/semantic_class.h"

namespace semroad::learned {

inline constexpr int kOutputStride = 4;
// The input is padded to a multiple of this (the network's coarsest stage).
inline constexpr int kInputMultiple = 32;

// The classes with a centre heatmap: pole objects and ground signs, in channel order.
inline constexpr std::array<SemanticClass, 9> kObjectClasses = {
    SemanticClass::kStreetLamp,    SemanticClass::kSignPole,  SemanticClass::kTrafficLight,
    SemanticClass::kArrowStraight, SemanticClass::kArrowLeft, SemanticClass::kArrowRight,
    SemanticClass::kDiamond,       SemanticClass::kStopLine,  SemanticClass::kCrosswalk};
inline constexpr int kObjectChannels = static_cast<int>(kObjectClasses.size());
// Keypoint slots: a keypoint's index within its class (sim/world/keypoints.h); the most any class
// has is a sign pole's 3 + 8 (an octagon's outline).
inline constexpr int kKeypointSlots = 11;

// Heatmap channels.
inline constexpr int kObjectHeat = 0;                                // one per kObjectClasses
inline constexpr int kKeypointHeat = kObjectHeat + kObjectChannels;  // one per slot
inline constexpr int kLaneHeat = kKeypointHeat + kKeypointSlots;     // see LaneChannel
inline constexpr int kCornerHeat = kLaneHeat + 4;                    // see CornerChannel
inline constexpr int kHeatChannels = kCornerHeat + 4;

// Regression channels (after the heatmaps in the network's output).
inline constexpr int kBoxSize = 0;             // log(width / stride), log(height / stride)
inline constexpr int kCentreOffset = 2;        // x, y
inline constexpr int kKeypointFromCentre = 4;  // per slot x, y: (keypoint - centre) / box extent
inline constexpr int kKeypointOffset = kKeypointFromCentre + 2 * kKeypointSlots;  // x, y
inline constexpr int kLaneOffset = kKeypointOffset + 2;  // per lane channel: u where it crosses
inline constexpr int kCornerOffset = kLaneOffset + 4;    // per corner channel: x, y
inline constexpr int kRegressionChannels = kCornerOffset + 8;

inline constexpr int kOutputChannels = kHeatChannels + kRegressionChannels;

// Lane contours are found row by row: a channel per class and edge (the left edge has the paint
// on its right in the image).
inline int LaneChannel(bool dashed, bool left_edge) {
  return (dashed ? 2 : 0) + (left_edge ? 0 : 1);
}

// Dash corners: a channel per end (the near end's left corner has DashCornerIndex 0, the far
// end's 1) and side, so that the corners of a far dash's two ends, a cell apart, do not share
// one.
inline int CornerChannel(bool near_end, bool left) { return (near_end ? 0 : 2) + (left ? 0 : 1); }

// The centre heatmap channel of an object class, -1 for classes without one.
inline int ObjectChannel(SemanticClass c) {
  for (int i = 0; i < kObjectChannels; ++i)
    if (kObjectClasses[i] == c) return i;
  return -1;
}

// How many keypoint slots a class uses (sim/world/keypoints.h).
inline int KeypointSlotsOf(SemanticClass c) {
  switch (c) {
    case SemanticClass::kStreetLamp:
      return 3;
    case SemanticClass::kSignPole:
      return 11;
    case SemanticClass::kTrafficLight:
      return 7;
    case SemanticClass::kArrowStraight:
      return 7;
    case SemanticClass::kArrowLeft:
    case SemanticClass::kArrowRight:
      return 9;
    default:
      return 4;
  }
}

// Cell coordinates of a pixel, and back.
inline double CellOf(double pixel) { return (pixel - 1.5) / kOutputStride; }
inline double PixelOf(double cell) { return cell * kOutputStride + 1.5; }

}  // namespace semroad::learned
