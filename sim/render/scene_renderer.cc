#include "sim/render/scene_renderer.h"

#define GL_GLEXT_PROTOTYPES
#include <GL/gl.h>
#include <GL/glext.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>

#include "core/common/check.h"
#include "sim/assets/textures.h"
#include "sim/render/shaders.h"

namespace semroad::sim {

std::string SceneRenderOptions::Check() const {
  if (threads < 1 || threads > 16) return "threads: expected 1 to 16";
  if (shadow_map_px != 0 && (shadow_map_px < 256 || shadow_map_px > 8192))
    return "shadow_map_px: expected 0 (off) or 256 to 8192";
  if (!(shadow_extent_m > 10.0)) return "shadow_extent_m: expected more than 10 m";
  if (!(near_m > 0.0 && far_m > near_m)) return "near_m and far_m: expected 0 < near < far";
  if (!(draw_distance_m > 10.0)) return "draw_distance_m: expected more than 10 m";
  if (!(chunk_size_m >= 8.0)) return "chunk_size_m: expected at least 8 m";
  return "";
}

struct SceneRenderer::GpuMesh {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  Eigen::AlignedBox3d bounds;
  unsigned vao = 0, vbo = 0, ibo = 0;
  int index_count = 0;
  std::array<size_t, kMaterialGroups + 1> group_first{};
};

namespace {

unsigned Compile(GLenum type, const char* source) {
  const unsigned shader = glCreateShader(type);
  glShaderSource(shader, 1, &source, nullptr);
  glCompileShader(shader);
  int ok = 0;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[4096];
    glGetShaderInfoLog(shader, sizeof(log), nullptr, log);
    SEMROAD_CHECK(false) << "GLSL compile error: " << log;
  }
  return shader;
}

unsigned Link(const char* vertex, const char* fragment) {
  const unsigned program = glCreateProgram();
  const unsigned vs = Compile(GL_VERTEX_SHADER, vertex), fs = Compile(GL_FRAGMENT_SHADER, fragment);
  glAttachShader(program, vs);
  glAttachShader(program, fs);
  glLinkProgram(program);
  int ok = 0;
  glGetProgramiv(program, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[4096];
    glGetProgramInfoLog(program, sizeof(log), nullptr, log);
    SEMROAD_CHECK(false) << "GLSL link error: " << log;
  }
  glDeleteShader(vs);
  glDeleteShader(fs);
  return program;
}

int Location(unsigned program, const char* name) { return glGetUniformLocation(program, name); }
void SetMatrix(unsigned program, const char* name, const Eigen::Matrix4d& m) {
  const Eigen::Matrix4f f = m.cast<float>();
  glUniformMatrix4fv(Location(program, name), 1, GL_FALSE, f.data());  // Eigen: column-major
}
void SetVector(unsigned program, const char* name, const Eigen::Vector3f& v) {
  glUniform3f(Location(program, name), v.x(), v.y(), v.z());
}
void SetVector(unsigned program, const char* name, const Eigen::Vector3d& v) {
  SetVector(program, name, Eigen::Vector3f(v.cast<float>()));
}
void SetFloat(unsigned program, const char* name, double v) {
  glUniform1f(Location(program, name), static_cast<float>(v));
}
void SetInt(unsigned program, const char* name, int v) { glUniform1i(Location(program, name), v); }

Eigen::Matrix4d Translation(const Eigen::Vector3d& t) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.block<3, 1>(0, 3) = t;
  return m;
}

// OpenGL clip coordinates from the camera frame (x right, y down, z forward) for pinhole
// intrinsics whose pixel (0, 0) is the centre of the top-left pixel. The image's top row is
// framebuffer row 0, so glReadPixels returns rows in image order.
Eigen::Matrix4d ClipFromCamera(const PinholeRadtanCamera& c, double near_m, double far_m) {
  const double w = c.width, h = c.height;
  Eigen::Matrix4d p = Eigen::Matrix4d::Zero();
  // x_ndc = 2 (u + 0.5) / W - 1 and y_ndc = 2 (v + 0.5) / H - 1 for u = fx x / z + cx and
  // v = fy y / z + cy.
  p(0, 0) = 2.0 * c.fx / w;
  p(0, 2) = 2.0 * (c.cx + 0.5) / w - 1.0;
  p(1, 1) = 2.0 * c.fy / h;
  p(1, 2) = 2.0 * (c.cy + 0.5) / h - 1.0;
  p(2, 2) = (far_m + near_m) / (far_m - near_m);
  p(2, 3) = -2.0 * far_m * near_m / (far_m - near_m);
  p(3, 2) = 1.0;
  return p;
}

}  // namespace

SceneRenderer::SceneRenderer(const World& world,
                             const PinholeRadtanCamera& pinhole,
                             const SceneRenderOptions& options)
    : camera_(pinhole), options_(options), context_(options.threads) {
  SEMROAD_CHECK(options.Check().empty()) << options.Check();
  SEMROAD_CHECK(pinhole.Check().empty()) << pinhole.Check();
  for (const Entity& e : world.entities) {
    if (e.semantic_class != SemanticClass::kStreetLamp) continue;
    for (const Keypoint& k : e.keypoints) {
      if (k.index == 2) lamps_world_.push_back(k.p_world);
    }
  }
  for (int g = 0; g < kMaterialGroups; ++g) {
    scene_programs_[g] = Link(shaders::kSceneVertex,
                              (shaders::SceneFragmentHeader(g) + shaders::kSceneFragment).c_str());
  }
  shadow_program_ = Link(shaders::kShadowVertex, shaders::kShadowFragment);
  sky_program_ = Link(shaders::kSkyVertex, (std::string("#version 450 core\n") +
                                            shaders::kNoiseFunctions + shaders::kSkyFragment)
                                               .c_str());

  for (const RenderChunk& chunk : BuildRenderChunks(world, options.chunk_size_m)) {
    chunks_.emplace_back();
    Upload(chunk, &chunks_.back());
  }
  for (const VehiclePrototype& vehicle : VehiclePrototypes()) {
    prototypes_.emplace_back();
    Upload(BuildPrototypeChunk(vehicle.body, vehicle.glass), &prototypes_.back());
  }

  // Textures: one array of equal-sized sRGB layers with mipmaps; layer 0 is white.
  constexpr int kTextureSize = 512;
  const std::vector<std::string> names = TextureNames();
  glGenTextures(1, &textures_);
  glBindTexture(GL_TEXTURE_2D_ARRAY, textures_);
  glTexImage3D(GL_TEXTURE_2D_ARRAY, 0, GL_SRGB8_ALPHA8, kTextureSize, kTextureSize,
               static_cast<int>(names.size()) + 1, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
  for (size_t i = 0; i <= names.size(); ++i) {
    cv::Mat rgba(kTextureSize, kTextureSize, CV_8UC4, cv::Scalar::all(255));
    if (i > 0) {
      cv::Mat resized;
      cv::resize(MakeTexture(names[i - 1]), resized, rgba.size(), 0, 0, cv::INTER_AREA);
      cv::cvtColor(resized, rgba, cv::COLOR_BGR2RGBA);
    }
    glTexSubImage3D(GL_TEXTURE_2D_ARRAY, 0, 0, 0, static_cast<int>(i), kTextureSize, kTextureSize,
                    1, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data);
  }
  glGenerateMipmap(GL_TEXTURE_2D_ARRAY);
  glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
  glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_WRAP_S, GL_REPEAT);
  glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_WRAP_T, GL_REPEAT);

  // The colour target: linear radiance and depth in 32-bit floats.
  glGenFramebuffers(1, &framebuffer_);
  glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
  glGenRenderbuffers(1, &color_buffer_);
  glBindRenderbuffer(GL_RENDERBUFFER, color_buffer_);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA32F, camera_.width, camera_.height);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color_buffer_);
  glGenRenderbuffers(1, &depth_buffer_);
  glBindRenderbuffer(GL_RENDERBUFFER, depth_buffer_);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT32F, camera_.width, camera_.height);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_buffer_);
  SEMROAD_CHECK(glCheckFramebufferStatus(GL_FRAMEBUFFER) == GL_FRAMEBUFFER_COMPLETE)
      << "colour framebuffer incomplete";

  if (options_.shadow_map_px > 0) {
    glGenTextures(1, &shadow_texture_);
    glBindTexture(GL_TEXTURE_2D, shadow_texture_);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_DEPTH_COMPONENT32F, options_.shadow_map_px,
                 options_.shadow_map_px, 0, GL_DEPTH_COMPONENT, GL_FLOAT, nullptr);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_MODE, GL_COMPARE_REF_TO_TEXTURE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_FUNC, GL_LEQUAL);
    glGenFramebuffers(1, &shadow_framebuffer_);
    glBindFramebuffer(GL_FRAMEBUFFER, shadow_framebuffer_);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_TEXTURE_2D, shadow_texture_, 0);
    glDrawBuffer(GL_NONE);
    glReadBuffer(GL_NONE);
    SEMROAD_CHECK(glCheckFramebufferStatus(GL_FRAMEBUFFER) == GL_FRAMEBUFFER_COMPLETE)
        << "shadow framebuffer incomplete";
  }
  glGenVertexArrays(1, &empty_vao_);
  CheckGl("SceneRenderer setup");
}

SceneRenderer::~SceneRenderer() {
  context_.MakeCurrent();
  for (std::vector<GpuMesh>* list : {&chunks_, &prototypes_}) {
    for (GpuMesh& m : *list) {
      glDeleteVertexArrays(1, &m.vao);
      glDeleteBuffers(1, &m.vbo);
      glDeleteBuffers(1, &m.ibo);
    }
  }
  glDeleteVertexArrays(1, &empty_vao_);
  glDeleteTextures(1, &textures_);
  glDeleteTextures(1, &shadow_texture_);
  glDeleteFramebuffers(1, &framebuffer_);
  glDeleteFramebuffers(1, &shadow_framebuffer_);
  glDeleteRenderbuffers(1, &color_buffer_);
  glDeleteRenderbuffers(1, &depth_buffer_);
  for (unsigned p : scene_programs_) glDeleteProgram(p);
  glDeleteProgram(shadow_program_);
  glDeleteProgram(sky_program_);
}

void SceneRenderer::Upload(const RenderChunk& chunk, GpuMesh* out) {
  out->origin = chunk.origin;
  out->bounds = chunk.bounds;
  out->index_count = static_cast<int>(chunk.indices.size());
  out->group_first = chunk.group_first;
  glGenVertexArrays(1, &out->vao);
  glBindVertexArray(out->vao);
  glGenBuffers(1, &out->vbo);
  glBindBuffer(GL_ARRAY_BUFFER, out->vbo);
  glBufferData(GL_ARRAY_BUFFER, chunk.vertices.size() * sizeof(RenderVertex), chunk.vertices.data(),
               GL_STATIC_DRAW);
  glGenBuffers(1, &out->ibo);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, out->ibo);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, chunk.indices.size() * sizeof(uint32_t),
               chunk.indices.data(), GL_STATIC_DRAW);
  const auto attribute = [](int location, int size, size_t offset) {
    glEnableVertexAttribArray(location);
    glVertexAttribPointer(location, size, GL_FLOAT, GL_FALSE, sizeof(RenderVertex),
                          reinterpret_cast<const void*>(offset));
  };
  attribute(0, 3, offsetof(RenderVertex, position));
  attribute(1, 3, offsetof(RenderVertex, normal));
  attribute(2, 2, offsetof(RenderVertex, uv));
  attribute(3, 3, offsetof(RenderVertex, color));
  attribute(4, 2, offsetof(RenderVertex, material));
  glBindVertexArray(0);
}

bool SceneRenderer::Visible(const GpuMesh& mesh, const SE3& T_cam_world) const {
  const Eigen::Vector3d camera_world = Inverse(T_cam_world).translation();
  if (mesh.bounds.exteriorDistance(camera_world) > options_.draw_distance_m) return false;
  // Outside when every corner lies beyond one of the frustum's side planes (through the centre).
  const double right = (camera_.width - 0.5 - camera_.cx) / camera_.fx + 0.05;
  const double left = (camera_.cx + 0.5) / camera_.fx + 0.05;
  const double bottom = (camera_.height - 0.5 - camera_.cy) / camera_.fy + 0.05;
  const double top = (camera_.cy + 0.5) / camera_.fy + 0.05;
  int out[5] = {0, 0, 0, 0, 0};
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d p =
        T_cam_world * mesh.bounds.corner(static_cast<Eigen::AlignedBox3d::CornerType>(i));
    out[0] += p.z() < options_.near_m;
    out[1] += p.x() > right * p.z();
    out[2] += -p.x() > left * p.z();
    out[3] += p.y() > bottom * p.z();
    out[4] += -p.y() > top * p.z();
  }
  return std::none_of(std::begin(out), std::end(out), [](int n) { return n == 8; });
}

void SceneRenderer::DrawShadows(const SE3& T_world_cam,
                                const Appearance& appearance,
                                const std::vector<DynamicObject>& objects,
                                Eigen::Matrix4d* shadow_from_rel) {
  const Eigen::Vector3d camera_world = T_world_cam.translation();
  Eigen::Vector3d forward = T_world_cam.linear().col(2);
  forward.z() = 0.0;
  forward = forward.norm() > 1e-6 ? forward.normalized() : Eigen::Vector3d::UnitX();
  const double half = 0.5 * options_.shadow_extent_m;
  const Eigen::Vector3d center_rel = forward * (0.8 * half);
  // The sun's frame: z towards the sun, x and y across its rays.
  const Eigen::Vector3d z = appearance.sun_direction_world.normalized();
  const Eigen::Vector3d x =
      (std::abs(z.z()) < 0.99 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitX())
          .cross(z)
          .normalized();
  const Eigen::Vector3d y = z.cross(x);
  constexpr double kDepthRangeM = 300.0;
  Eigen::Matrix4d light = Eigen::Matrix4d::Identity();
  light.block<1, 3>(0, 0) = x.transpose() / half;
  light.block<1, 3>(1, 0) = y.transpose() / half;
  light.block<1, 3>(2, 0) = -z.transpose() / (0.5 * kDepthRangeM);
  light.block<3, 1>(0, 3) = -light.block<3, 3>(0, 0) * center_rel;
  *shadow_from_rel = light;

  glBindFramebuffer(GL_FRAMEBUFFER, shadow_framebuffer_);
  glViewport(0, 0, options_.shadow_map_px, options_.shadow_map_px);
  glClear(GL_DEPTH_BUFFER_BIT);
  glEnable(GL_POLYGON_OFFSET_FILL);
  glPolygonOffset(1.5f, 2.0f);
  glDisable(GL_CULL_FACE);
  glUseProgram(shadow_program_);
  const Eigen::Vector3d center_world = camera_world + center_rel;
  for (const GpuMesh& m : chunks_) {
    if (m.bounds.exteriorDistance(center_world) > 1.5 * half) continue;
    // Casters only: the flat ground fills the map but shadows nothing.
    const size_t first = m.group_first[kFirstCasterGroup];
    const size_t count = m.group_first[kMaterialGroups] - first;
    if (count == 0) continue;
    SetMatrix(shadow_program_, "u_clip_from_local", light * Translation(m.origin - camera_world));
    glBindVertexArray(m.vao);
    glDrawElements(GL_TRIANGLES, static_cast<int>(count), GL_UNSIGNED_INT,
                   reinterpret_cast<const void*>(first * sizeof(uint32_t)));
  }
  for (const DynamicObject& o : objects) {
    const GpuMesh& m = prototypes_.at(o.prototype);
    SE3 T_rel_object = o.T_world_object;
    T_rel_object.translation() -= camera_world;
    SetMatrix(shadow_program_, "u_clip_from_local", light * T_rel_object.matrix());
    glBindVertexArray(m.vao);
    glDrawElements(GL_TRIANGLES, m.index_count, GL_UNSIGNED_INT, nullptr);
  }
  glDisable(GL_POLYGON_OFFSET_FILL);
}

void SceneRenderer::SetFrameUniforms(unsigned p,
                                     const SE3& T_world_cam,
                                     const Appearance& appearance,
                                     bool shadows,
                                     const Eigen::Matrix4d& shadow_from_rel) {
  const Eigen::Vector3d camera_world = T_world_cam.translation();
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D_ARRAY, textures_);
  SetInt(p, "u_textures", 0);
  glActiveTexture(GL_TEXTURE1);
  glBindTexture(GL_TEXTURE_2D, shadow_texture_);
  SetInt(p, "u_shadow_map", 1);
  SetInt(p, "u_shadows", shadows ? 1 : 0);
  SetMatrix(p, "u_shadow_from_rel", shadow_from_rel);
  SetVector(p, "u_camera_world", camera_world);
  SetVector(p, "u_sun_direction", appearance.sun_direction_world);
  SetVector(p, "u_sun_radiance", appearance.sun_radiance);
  SetVector(p, "u_sky_zenith", appearance.sky_zenith);
  SetVector(p, "u_sky_horizon", appearance.sky_horizon);
  SetVector(p, "u_ambient_ground", appearance.ambient_ground);
  SetVector(p, "u_fog_color", appearance.fog_color);
  SetFloat(p, "u_fog_density", appearance.fog_density_per_m);
  SetFloat(p, "u_snow", appearance.snow);
  SetFloat(p, "u_wetness", appearance.wetness);
  SetFloat(p, "u_bare_trees", appearance.bare_trees);
  SetFloat(p, "u_autumn", appearance.autumn);
  SetFloat(p, "u_paint_wear", appearance.paint_wear);
  SetInt(p, "u_lamps_on", appearance.lamps_on ? 1 : 0);
  if (appearance.lamps_on) {
    // The nearest lamps light the scene; the headlights sit ahead of and below the camera.
    std::vector<Eigen::Vector3d> lamps = lamps_world_;
    std::sort(lamps.begin(), lamps.end(), [&](const auto& a, const auto& b) {
      const double da = (a - camera_world).squaredNorm(), db = (b - camera_world).squaredNorm();
      return da != db
                 ? da < db
                 : std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
    });
    lamps.resize(std::min<size_t>(lamps.size(), shaders::kMaxLamps));
    std::vector<float> rel;
    for (const Eigen::Vector3d& l : lamps) {
      for (int i = 0; i < 3; ++i) rel.push_back(static_cast<float>(l[i] - camera_world[i]));
    }
    SetInt(p, "u_lamp_count", static_cast<int>(lamps.size()));
    if (!lamps.empty())
      glUniform3fv(Location(p, "u_lamp_rel"), static_cast<int>(lamps.size()), rel.data());
    const Eigen::Matrix3d R = T_world_cam.linear();
    float head[6];
    for (int side = 0; side < 2; ++side) {
      const Eigen::Vector3d h = R * Eigen::Vector3d(side == 0 ? -0.75 : 0.75, 0.75, 0.3);
      for (int i = 0; i < 3; ++i) head[3 * side + i] = static_cast<float>(h[i]);
    }
    glUniform3fv(Location(p, "u_headlight_rel"), 2, head);
    SetVector(p, "u_headlight_direction",
              Eigen::Vector3d(R * Eigen::Vector3d(0, 0.06, 1).normalized()));
  }
}

void SceneRenderer::Render(const SE3& T_world_cam,
                           const Appearance& appearance,
                           const std::vector<DynamicObject>& objects,
                           cv::Mat* radiance,
                           cv::Mat* depth_m) {
  SEMROAD_CHECK(radiance != nullptr) << "no output image";
  context_.MakeCurrent();
  const SE3 T_cam_world = Inverse(T_world_cam);
  const Eigen::Vector3d camera_world = T_world_cam.translation();
  const bool shadows = options_.shadow_map_px > 0 && appearance.sun_radiance.maxCoeff() > 0.0f &&
                       appearance.sun_direction_world.z() > 0.02;
  Eigen::Matrix4d shadow_from_rel = Eigen::Matrix4d::Identity();
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  if (shadows) DrawShadows(T_world_cam, appearance, objects, &shadow_from_rel);

  glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
  glViewport(0, 0, camera_.width, camera_.height);
  glClearColor(0, 0, 0, 1);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);

  const Eigen::Matrix4d clip_from_cam = ClipFromCamera(camera_, options_.near_m, options_.far_m);
  const Eigen::Matrix4d clip_from_world = clip_from_cam * T_cam_world.matrix();
  // Front to back, so that early depth tests skip hidden fragments.
  std::vector<std::pair<double, const GpuMesh*>> visible;
  for (const GpuMesh& m : chunks_) {
    if (Visible(m, T_cam_world)) visible.push_back({m.bounds.exteriorDistance(camera_world), &m});
  }
  std::stable_sort(visible.begin(), visible.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  // Group by group (foliage last: it may discard); traffic with the plain objects.
  for (int g = 0; g < kMaterialGroups; ++g) {
    const unsigned p = scene_programs_[g];
    glUseProgram(p);
    SetFrameUniforms(p, T_world_cam, appearance, shadows, shadow_from_rel);
    SetInt(p, "u_tinted", 0);
    for (const auto& [distance, mesh] : visible) {
      const GpuMesh& m = *mesh;
      const size_t first = m.group_first[g], count = m.group_first[g + 1] - first;
      if (count == 0) continue;
      SetMatrix(p, "u_clip_from_local", clip_from_world * Translation(m.origin));
      SetMatrix(p, "u_rel_from_local", Translation(m.origin - camera_world));
      glBindVertexArray(m.vao);
      glDrawElements(GL_TRIANGLES, static_cast<int>(count), GL_UNSIGNED_INT,
                     reinterpret_cast<const void*>(first * sizeof(uint32_t)));
    }
    if (g != kPlainGroup) continue;
    SetInt(p, "u_tinted", 1);
    for (const DynamicObject& o : objects) {
      const GpuMesh& m = prototypes_.at(o.prototype);
      SE3 T_rel_object = o.T_world_object;
      T_rel_object.translation() -= camera_world;
      SetMatrix(p, "u_clip_from_local", clip_from_world * o.T_world_object.matrix());
      SetMatrix(p, "u_rel_from_local", T_rel_object.matrix());
      SetVector(p, "u_tint", o.color);
      glBindVertexArray(m.vao);
      glDrawElements(GL_TRIANGLES, m.index_count, GL_UNSIGNED_INT, nullptr);
    }
  }
  // The sky last, at the far plane, where nothing was drawn (saves shading hidden pixels).
  glDepthFunc(GL_LEQUAL);
  glDepthMask(GL_FALSE);
  glUseProgram(sky_program_);
  const Eigen::Matrix3f world_from_cam = T_world_cam.linear().cast<float>();
  glUniformMatrix3fv(Location(sky_program_, "u_world_from_cam"), 1, GL_FALSE,
                     world_from_cam.data());
  glUniform4f(Location(sky_program_, "u_inverse_intrinsics"),
              static_cast<float>(1.0 / clip_from_cam(0, 0)),
              static_cast<float>(-1.0 / clip_from_cam(1, 1)),
              static_cast<float>(clip_from_cam(0, 2)), static_cast<float>(clip_from_cam(1, 2)));
  SetVector(sky_program_, "u_sun_direction", appearance.sun_direction_world);
  SetVector(sky_program_, "u_sun_radiance", appearance.sun_radiance);
  SetVector(sky_program_, "u_sky_zenith", appearance.sky_zenith);
  SetVector(sky_program_, "u_sky_horizon", appearance.sky_horizon);
  SetVector(sky_program_, "u_ambient_ground", appearance.ambient_ground);
  SetFloat(sky_program_, "u_cloud_cover", appearance.cloud_cover);
  glBindVertexArray(empty_vao_);
  glDrawArrays(GL_TRIANGLES, 0, 3);
  glDepthMask(GL_TRUE);
  glDepthFunc(GL_LESS);

  CheckGl("SceneRenderer::Render");

  // RGBA floats as stored: glReadPixels copies them without conversion.
  radiance->create(camera_.height, camera_.width, CV_32FC4);
  glPixelStorei(GL_PACK_ALIGNMENT, 4);
  glReadPixels(0, 0, camera_.width, camera_.height, GL_RGBA, GL_FLOAT, radiance->data);
  if (depth_m != nullptr) {
    cv::Mat d(camera_.height, camera_.width, CV_32F);
    glReadPixels(0, 0, camera_.width, camera_.height, GL_DEPTH_COMPONENT, GL_FLOAT, d.data);
    const double n = options_.near_m, f = options_.far_m;
    depth_m->create(d.size(), CV_32F);
    for (int r = 0; r < d.rows; ++r) {
      for (int c = 0; c < d.cols; ++c) {
        const double z_ndc = 2.0 * d.at<float>(r, c) - 1.0;
        depth_m->at<float>(r, c) =
            d.at<float>(r, c) >= 1.0f
                ? std::numeric_limits<float>::infinity()
                : static_cast<float>(2.0 * f * n / ((f + n) - z_ndc * (f - n)));
      }
    }
  }
  CheckGl("SceneRenderer readback");
}

}  // namespace semroad::sim
