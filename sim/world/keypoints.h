#pragma once

// The indexed keypoints of each entity class (Sec. II-B: "indexed deep keypoints"). A detector
// outputs keypoints with these indices; the map stores them per landmark. Left and right are as
// seen by a driver approaching the element; "near" is the end the driver reaches first.
//
// Ground signs, on the road surface (+5 mm):
//   arrow_straight (7): 0 tail-right, 1 stem-end-right, 2 head-right, 3 tip, 4 head-left,
//                       5 stem-end-left, 6 tail-left
//   arrow_left (9):     0 tail-right, 1 stem-top-right, 2 bar-top-far, 3 head-base-far, 4 tip,
//                       5 head-base-near, 6 bar-bottom-near, 7 stem-inner, 8 tail-left
//   arrow_right (9):    arrow_left mirrored left to right, same indices
//   diamond (4):        0 near, 1 right, 2 far, 3 left
//   stop_line (4):      0 near-right, 1 far-right, 2 far-left, 3 near-left
//   crosswalk (4):      the striped area's corners, 0 near-right, 1 far-right, 2 far-left, 3
//   near-left
// Pole objects:
//   street_lamp (3):    0 pole base, 1 pole top (arm root), 2 lamp head (centre of its underside)
//   sign_pole (3 + n):  0 pole base, 1 pole top, 2 panel centre, then the panel outline seen from
//                       the front: circle 4 (top, right, bottom, left), triangle 3 (top,
//                       bottom-right, bottom-left), rectangle 4 (top-left, top-right,
//                       bottom-right, bottom-left), octagon 8 (clockwise from the top edge's left
//                       vertex)
//   traffic_light (7):  0 pole base, 1 pole top (arm root), 2 signal head centre, 3-6 the head's
//                       front face top-left, top-right, bottom-right, bottom-left
// Lanes carry contours and dash corners instead (LaneMarking in sim/world/world.h); a dash
// corner's keypoint index is DashCornerIndex (core/common/semantic_class.h), whichever way the
// dash is driven.

#include "core/geometry/marking_shapes.h"

namespace semroad::sim {

using semroad::DiamondShape;
using semroad::GroundSignShape;
using semroad::PanelOutline;
using semroad::PanelPolygon;
using semroad::StraightArrowShape;
using semroad::TurnArrowShape;

}  // namespace semroad::sim
