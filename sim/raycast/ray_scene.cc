#include "sim/raycast/ray_scene.h"

#include <embree3/rtcore.h>

#include <cmath>
#include <limits>
#include <string>
#include <thread>

#include "core/common/check.h"

namespace semroad::sim {
namespace {

RTCDevice Device(void* d) { return static_cast<RTCDevice>(d); }
RTCScene Scene(void* s) { return static_cast<RTCScene>(s); }

// Adds a mesh as a triangle geometry in float coordinates (world metres: sub-millimetre within
// tens of kilometres of the origin) and returns its geometry id.
unsigned AddMesh(RTCDevice device,
                 RTCScene scene,
                 const Mesh& mesh,
                 const SE3& T = SE3::Identity()) {
  RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
  float* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(
      g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), mesh.positions.size()));
  for (size_t i = 0; i < mesh.positions.size(); ++i) {
    const Eigen::Vector3d p = T * mesh.positions[i];
    for (int k = 0; k < 3; ++k) vertices[3 * i + k] = static_cast<float>(p[k]);
  }
  unsigned* indices = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
      g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), mesh.triangle_count()));
  std::copy(mesh.indices.begin(), mesh.indices.end(), indices);
  rtcCommitGeometry(g);
  const unsigned id = rtcAttachGeometry(scene, g);
  rtcReleaseGeometry(g);
  return id;
}

RTCRayHit MakeRay(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double tfar) {
  RTCRayHit r;
  r.ray.org_x = static_cast<float>(origin.x());
  r.ray.org_y = static_cast<float>(origin.y());
  r.ray.org_z = static_cast<float>(origin.z());
  r.ray.dir_x = static_cast<float>(direction.x());
  r.ray.dir_y = static_cast<float>(direction.y());
  r.ray.dir_z = static_cast<float>(direction.z());
  r.ray.tnear = 0.0f;
  r.ray.tfar = static_cast<float>(tfar);
  r.ray.mask = 0xFFFFFFFFu;
  r.ray.flags = 0;
  r.ray.time = 0.0f;
  r.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  r.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  return r;
}

}  // namespace

RayScene::RayScene(const World& world, int threads) {
  SEMROAD_CHECK(threads >= 1 && threads <= 16) << "Embree threads must be in [1, 16]";
  const std::string config = "threads=" + std::to_string(threads) + ",set_affinity=0";
  device_ = rtcNewDevice(config.c_str());
  SEMROAD_CHECK(device_ != nullptr) << "Embree: no device (" << config << ")";
  // Two levels: the static world is built once as its own scene and placed in the top scene as
  // one instance beside the vehicles, so that moving the traffic rebuilds only the top level.
  RTCScene world_scene = rtcNewScene(Device(device_));
  rtcSetSceneBuildQuality(world_scene, RTC_BUILD_QUALITY_HIGH);
  static_scene_ = world_scene;
  const auto add = [&](const Mesh& mesh, int instance_id) {
    if (mesh.empty()) return;
    const unsigned id = AddMesh(Device(device_), world_scene, mesh);
    if (instance_of_geometry_.size() <= id) instance_of_geometry_.resize(id + 1, 0);
    instance_of_geometry_[id] = instance_id;
  };
  for (const Entity& e : world.entities) {
    add(e.mesh, e.instance_id);
    add(e.textured_mesh, e.instance_id);
  }
  for (const LaneMarking& lane : world.lanes) add(lane.mesh, lane.instance_id);
  for (const VehiclePrototype& v : VehiclePrototypes()) {
    RTCScene s = rtcNewScene(Device(device_));
    AddMesh(Device(device_), s, v.body);
    AddMesh(Device(device_), s, v.glass);
    rtcCommitScene(s);
    prototypes_.push_back(s);
  }
  rtcCommitScene(world_scene);
  RTCScene scene = rtcNewScene(Device(device_));
  scene_ = scene;
  RTCGeometry world_instance = rtcNewGeometry(Device(device_), RTC_GEOMETRY_TYPE_INSTANCE);
  rtcSetGeometryInstancedScene(world_instance, world_scene);
  const Eigen::Matrix<float, 3, 4> identity = Eigen::Matrix<float, 3, 4>::Identity();
  rtcSetGeometryTransform(world_instance, 0, RTC_FORMAT_FLOAT3X4_COLUMN_MAJOR, identity.data());
  rtcCommitGeometry(world_instance);
  static_instance_ = rtcAttachGeometry(scene, world_instance);
  rtcReleaseGeometry(world_instance);
  rtcCommitScene(scene);
  const RTCError error = rtcGetDeviceError(Device(device_));
  SEMROAD_CHECK(error == RTC_ERROR_NONE) << "Embree error " << error << " building the scene";
}

RayScene::~RayScene() {
  for (void* s : prototypes_) rtcReleaseScene(Scene(s));
  if (scene_) rtcReleaseScene(Scene(scene_));
  if (static_scene_) rtcReleaseScene(Scene(static_scene_));
  if (device_) rtcReleaseDevice(Device(device_));
}

void RayScene::SetDynamicObjects(const std::vector<DynamicObject>& objects) {
  RTCScene scene = Scene(scene_);
  for (unsigned id : instance_geometries_) rtcDetachGeometry(scene, id);
  instance_geometries_.clear();
  for (const DynamicObject& o : objects) {
    RTCGeometry g = rtcNewGeometry(Device(device_), RTC_GEOMETRY_TYPE_INSTANCE);
    rtcSetGeometryInstancedScene(g, Scene(prototypes_.at(o.prototype)));
    const Eigen::Matrix<float, 3, 4> xfm = o.T_world_object.matrix().topRows<3>().cast<float>();
    rtcSetGeometryTransform(g, 0, RTC_FORMAT_FLOAT3X4_COLUMN_MAJOR, xfm.data());
    rtcCommitGeometry(g);
    const unsigned id = rtcAttachGeometry(scene, g);
    rtcReleaseGeometry(g);
    instance_geometries_.push_back(id);
    if (instance_of_dynamic_.size() <= id) instance_of_dynamic_.resize(id + 1, 0);
    instance_of_dynamic_[id] = o.instance_id;
  }
  rtcCommitScene(scene);
}

int RayScene::InstanceOf(unsigned top_geometry, unsigned geometry) const {
  return top_geometry == static_instance_ ? instance_of_geometry_.at(geometry)
                                          : instance_of_dynamic_.at(top_geometry);
}

std::optional<RayScene::Hit> RayScene::Intersect(const Eigen::Vector3d& origin,
                                                 const Eigen::Vector3d& direction,
                                                 double max_distance_m) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit r = MakeRay(origin, direction, max_distance_m);
  rtcIntersect1(Scene(scene_), &context, &r);
  if (r.hit.geomID == RTC_INVALID_GEOMETRY_ID) return std::nullopt;
  return Hit{r.ray.tfar, InstanceOf(r.hit.instID[0], r.hit.geomID)};
}

bool RayScene::Occluded(const Eigen::Vector3d& origin,
                        const Eigen::Vector3d& target,
                        double epsilon_m) const {
  const Eigen::Vector3d d = target - origin;
  const double length = d.norm();
  if (length <= epsilon_m) return false;
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRay ray = MakeRay(origin, d / length, length - epsilon_m).ray;
  rtcOccluded1(Scene(scene_), &context, &ray);
  return ray.tfar == -std::numeric_limits<float>::infinity();
}

cv::Mat RayScene::InstanceImage(const PinholeRadtanCamera& camera,
                                const SE3& T_world_cam,
                                double max_distance_m,
                                int threads,
                                cv::Mat* distance_m) const {
  const bool same_camera = rays_camera_.width == camera.width &&
                           rays_camera_.height == camera.height && rays_camera_.fx == camera.fx &&
                           rays_camera_.fy == camera.fy && rays_camera_.cx == camera.cx &&
                           rays_camera_.cy == camera.cy && rays_camera_.k1 == camera.k1 &&
                           rays_camera_.k2 == camera.k2 && rays_camera_.p1 == camera.p1 &&
                           rays_camera_.p2 == camera.p2;
  if (!same_camera || rays_cam_.empty()) {
    rays_cam_.resize(static_cast<size_t>(camera.width) * camera.height);
    for (int v = 0; v < camera.height; ++v) {
      for (int u = 0; u < camera.width; ++u) {
        rays_cam_[v * camera.width + u] =
            camera.Unproject(Eigen::Vector2d(u, v)).normalized().cast<float>();
      }
    }
    rays_camera_ = camera;
  }
  cv::Mat ids(camera.height, camera.width, CV_16U, cv::Scalar(0));
  if (distance_m) distance_m->create(camera.height, camera.width, CV_32F);
  const Eigen::Matrix3d R = T_world_cam.linear();
  const Eigen::Vector3d origin = T_world_cam.translation();
  // Coherent 4x4 packets of primary rays; tiles of rows are dealt out to the threads.
  constexpr int kTile = 4;
  const auto rows = [&](int first, int step) {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    alignas(64) RTCRayHit16 packet;
    alignas(64) int valid[16];
    for (int v0 = first * kTile; v0 < camera.height; v0 += step * kTile) {
      for (int u0 = 0; u0 < camera.width; u0 += kTile) {
        for (int i = 0; i < 16; ++i) {
          const int u = u0 + i % kTile, v = v0 + i / kTile;
          valid[i] = u < camera.width && v < camera.height ? -1 : 0;
          const Eigen::Vector3d d =
              valid[i] ? Eigen::Vector3d(R * rays_cam_[v * camera.width + u].cast<double>())
                       : Eigen::Vector3d::UnitZ();
          packet.ray.org_x[i] = static_cast<float>(origin.x());
          packet.ray.org_y[i] = static_cast<float>(origin.y());
          packet.ray.org_z[i] = static_cast<float>(origin.z());
          packet.ray.dir_x[i] = static_cast<float>(d.x());
          packet.ray.dir_y[i] = static_cast<float>(d.y());
          packet.ray.dir_z[i] = static_cast<float>(d.z());
          packet.ray.tnear[i] = 0.0f;
          packet.ray.tfar[i] = static_cast<float>(max_distance_m);
          packet.ray.mask[i] = 0xFFFFFFFFu;
          packet.ray.flags[i] = 0;
          packet.ray.time[i] = 0.0f;
          packet.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
          packet.hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
        }
        rtcIntersect16(valid, Scene(scene_), &context, &packet);
        for (int i = 0; i < 16; ++i) {
          if (!valid[i]) continue;
          const int u = u0 + i % kTile, v = v0 + i / kTile;
          const int id = packet.hit.geomID[i] != RTC_INVALID_GEOMETRY_ID
                             ? InstanceOf(packet.hit.instID[0][i], packet.hit.geomID[i])
                             : 0;
          ids.at<uint16_t>(v, u) = static_cast<uint16_t>(id);
          if (distance_m) {
            distance_m->at<float>(v, u) =
                id ? packet.ray.tfar[i] : std::numeric_limits<float>::infinity();
          }
        }
      }
    }
  };
  std::vector<std::thread> workers;
  for (int t = 1; t < threads; ++t) workers.emplace_back(rows, t, threads);
  rows(0, threads);
  for (std::thread& w : workers) w.join();
  return ids;
}

}  // namespace semroad::sim
