#pragma once

// What a learned detector's model file holds beside its weights (detection_net.h writes and
// reads it), without libtorch's headers.

#include <array>
#include <string>

namespace semroad::learned {

struct DetectionNetOptions {
  int stem = 8;
  std::array<int, 4> stages = {16, 32, 64, 96};  // at 1/4, 1/8, 1/16, 1/32
  int decoder = 24;                              // channels of the decoder and heads
  int context_blocks = 2;                        // dilated blocks at 1/32
};

/// The architecture, and the frame size the model was trained on.
struct ModelInfo {
  DetectionNetOptions net;
  int frame_width = 640, frame_height = 400;
};

/// The model semroad ships (models/detector.pt in the source tree).
std::string DefaultModelPath();

}  // namespace semroad::learned
