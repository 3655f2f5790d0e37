#pragma once

#include <string>

namespace semroad::sim {

/// An offscreen OpenGL 4.5 core-profile context on OSMesa (Mesa's llvmpipe rasterizer), current
/// on the thread that created it. Rendering goes to framebuffer objects; the context's own
/// buffer is a single pixel.
///
/// llvmpipe reads its thread count from the environment when the first context of the process is
/// created: the constructor sets LP_NUM_THREADS to `threads` (a process-wide setting, so every
/// context of a process must ask for the same count). Rasterization is then byte-identical from
/// run to run.
class GlContext {
 public:
  explicit GlContext(int threads);
  ~GlContext();
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;

  /// Makes the context current on the calling thread.
  void MakeCurrent();
  /// "4.5 (Core Profile) Mesa 22.3.6 | llvmpipe (...)".
  std::string Description() const;

 private:
  void* context_ = nullptr;  // OSMesaContext
  unsigned char pixel_[4] = {0, 0, 0, 0};
};

/// Throws a CheckError naming `what` when OpenGL has recorded an error.
void CheckGl(const char* what);

}  // namespace semroad::sim
