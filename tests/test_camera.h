#pragma once

// The camera the core's tests share: the default rig's AR0144-like camera at 640x400 (the
// sensors library builds the real one; core tests must not depend on it).

#include "core/geometry/pinhole_camera.h"

namespace semroad::testing {

inline PinholeRadtanCamera TestCamera640x400() {
  PinholeRadtanCamera c;
  c.width = 640;
  c.height = 400;
  c.fx = 380;
  c.fy = 380;
  c.cx = 319.5;
  c.cy = 199.5;
  c.k1 = -0.28;
  c.k2 = 0.07;
  c.p1 = 2e-4;
  c.p2 = -1.5e-4;
  return c;
}

}  // namespace semroad::testing
