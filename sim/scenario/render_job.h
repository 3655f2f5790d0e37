#pragma once

#include <ostream>
#include <string>

#include "core/common/result.h"
#include "sim/scenario/scenario.h"
#include "sim/world/world.h"

namespace semroad::sim {

struct RenderStillOptions {
  std::string drive;
  double time_s = 0.0;         // into the drive
  bool contact_sheet = false;  // every preset of the same place side by side
};

/// `semroad render`: one frame of a drive to `out_png`, with its labels drawn on it beside it
/// (`<out>_labels.png`) and as JSON (`<out>.json`). With a contact sheet, the place under every
/// appearance preset (summer noon, autumn dusk, winter, rain, night) and the instance image, in
/// one picture for a person to look at.
Status RunRenderJob(const Scenario& scenario,
                    const World& world,
                    const RenderStillOptions& options,
                    const std::string& out_png,
                    std::ostream& progress);

}  // namespace semroad::sim
