#include "sim/render/gl_context.h"

#define GL_GLEXT_PROTOTYPES
#include <GL/gl.h>
#include <GL/glext.h>
#include <GL/osmesa.h>

#include <cstdlib>

#include "core/common/check.h"

namespace semroad::sim {

GlContext::GlContext(int threads) {
  SEMROAD_CHECK(threads >= 1 && threads <= 16) << "llvmpipe threads must be in [1, 16]";
  const std::string count = std::to_string(threads);
  const char* existing = std::getenv("LP_NUM_THREADS");
  SEMROAD_CHECK(existing == nullptr || count == existing)
      << "LP_NUM_THREADS is " << existing << " in this process, the renderer asks for " << count;
  setenv("LP_NUM_THREADS", count.c_str(), 1);
  setenv("GALLIUM_DRIVER", "llvmpipe", 1);
  const int attributes[] = {OSMESA_FORMAT,
                            OSMESA_RGBA,
                            OSMESA_DEPTH_BITS,
                            0,
                            OSMESA_PROFILE,
                            OSMESA_CORE_PROFILE,
                            OSMESA_CONTEXT_MAJOR_VERSION,
                            4,
                            OSMESA_CONTEXT_MINOR_VERSION,
                            5,
                            0};
  context_ = OSMesaCreateContextAttribs(attributes, nullptr);
  SEMROAD_CHECK(context_ != nullptr) << "OSMesa could not create an OpenGL 4.5 core context";
  MakeCurrent();
}

GlContext::~GlContext() {
  if (context_ != nullptr) OSMesaDestroyContext(static_cast<OSMesaContext>(context_));
}

void GlContext::MakeCurrent() {
  SEMROAD_CHECK(
      OSMesaMakeCurrent(static_cast<OSMesaContext>(context_), pixel_, GL_UNSIGNED_BYTE, 1, 1))
      << "OSMesaMakeCurrent failed";
}

std::string GlContext::Description() const {
  return std::string(reinterpret_cast<const char*>(glGetString(GL_VERSION))) + " | " +
         reinterpret_cast<const char*>(glGetString(GL_RENDERER));
}

void CheckGl(const char* what) {
  const GLenum error = glGetError();
  SEMROAD_CHECK(error == GL_NO_ERROR) << "OpenGL error 0x" << std::hex << error << " in " << what;
}

}  // namespace semroad::sim
