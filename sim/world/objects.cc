#include "sim/world/objects.h"

#include <algorithm>
#include <cmath>

#include "sim/assets/textures.h"
#include "sim/world/keypoints.h"

namespace semroad::sim {
Footprint Prism(const Eigen::Vector2d& center,
                double half_x,
                double half_y,
                double yaw,
                double z_min,
                double z_max) {
  return Footprint{center, Eigen::Vector2d(half_x, half_y), yaw, z_min, z_max};
}

namespace {

double Yaw(const Eigen::Vector2d& v) { return std::atan2(v.y(), v.x()); }

Eigen::Vector3d Lift(const Eigen::Vector2d& xy, double z) {
  return Eigen::Vector3d(xy.x(), xy.y(), z);
}

// Right of a viewer facing along -travel, i.e. of the driver travelling `travel`.
Eigen::Vector3d RightOf(const Eigen::Vector2d& travel) {
  return Eigen::Vector3d(travel.y(), -travel.x(), 0.0);
}

}  // namespace

Entity MakeStreetLamp(const Site& site, double height_m, double arm_m) {
  Entity e;
  e.semantic_class = SemanticClass::kStreetLamp;
  e.subtype = "lamp";
  const Eigen::Vector3d top = site.base + Eigen::Vector3d(0, 0, height_m);
  const Eigen::Vector3d arm_end = top + Lift(site.to_road * arm_m, 0.3);
  const Eigen::Vector3d head = arm_end - Eigen::Vector3d(0, 0, 0.12);
  e.mesh = MakeCylinder(site.base, 0.11, height_m + 0.05, 10);
  e.mesh.Append(MakeTube(top, arm_end, 0.05, 6));
  e.mesh.Append(MakeBox(head, Eigen::Vector3d(0.4, 0.18, 0.08), Yaw(site.to_road)));
  e.keypoints = {{0, site.base}, {1, top}, {2, head - Eigen::Vector3d(0, 0, 0.08)}};
  // The standing pole, and the arm with its head above the road's clearance.
  const Eigen::Vector2d mid = top.head<2>() + 0.5 * arm_m * site.to_road;
  e.footprints = {
      Prism(site.base.head<2>(), 0.2, 0.2, site.heading_rad, site.base.z(), top.z() + 0.1),
      Prism(mid, 0.5 * arm_m + 0.45, 0.25, Yaw(site.to_road), top.z() - 0.3, top.z() + 0.45)};
  return e;
}

Entity MakeSignPole(const Site& site,
                    const Eigen::Vector2d& travel,
                    const std::string& shape,
                    double size_m,
                    double bottom_m) {
  Entity e;
  e.semantic_class = SemanticClass::kSignPole;
  e.subtype = shape;
  const Eigen::Vector3d d = Lift(travel, 0.0);  // the facing traffic's direction of travel
  const Eigen::Vector3d right = RightOf(travel);
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  const std::vector<Eigen::Vector2d> outline = PanelOutline(shape, size_m);
  const std::vector<Eigen::Vector2d> panel = PanelPolygon(shape, size_m);
  Eigen::AlignedBox2d box;
  for (const auto& p : panel) box.extend(p);
  const Eigen::Vector3d center = site.base + up * (bottom_m - box.min().y());
  const auto panel_point = [&](const Eigen::Vector2d& p) {
    return Eigen::Vector3d(center + p.x() * right + p.y() * up);
  };
  // The face, textured over the outline's bounding box; its polygon runs clockwise seen from the
  // front, the mesh wants counter-clockwise.
  std::vector<Eigen::Vector3d> face;
  for (auto it = panel.rbegin(); it != panel.rend(); ++it) face.push_back(panel_point(*it));
  e.textured_mesh.AddConvexPolygon(face);
  for (auto it = panel.rbegin(); it != panel.rend(); ++it) {
    e.textured_mesh.uvs.emplace_back(
        static_cast<float>((it->x() - box.min().x()) / box.sizes().x()),
        static_cast<float>((box.max().y() - it->y()) / box.sizes().y()));
  }
  e.texture = SignTextureName(shape);
  // The panel's back and edges, and the pole behind it.
  constexpr double kThicknessM = 0.03;
  const Mesh slab = MakeSlab(face, kThicknessM);
  Mesh back;
  back.positions.assign(slab.positions.begin() + face.size(), slab.positions.end());
  back.normals.assign(slab.normals.begin() + face.size(), slab.normals.end());
  for (size_t i = (face.size() - 2) * 3; i < slab.indices.size(); ++i)
    back.indices.push_back(slab.indices[i] - face.size());
  e.mesh = back;
  const Eigen::Vector3d pole_base = site.base + d * (kThicknessM + 0.05);
  const double pole_height = center.z() + box.max().y() - site.base.z();
  e.mesh.Append(MakeCylinder(pole_base, 0.04, pole_height, 8));
  e.keypoints = {{0, pole_base}, {1, pole_base + up * pole_height}, {2, center}};
  for (size_t i = 0; i < outline.size(); ++i)
    e.keypoints.push_back({static_cast<int>(3 + i), panel_point(outline[i])});
  e.footprints = {Prism(site.base.head<2>() + 0.05 * travel, 0.2, 0.65 * size_m + 0.1, Yaw(travel),
                        site.base.z(), center.z() + box.max().y() + 0.1)};
  return e;
}

Entity MakeTrafficLight(const Site& site, const Eigen::Vector2d& travel, double arm_m) {
  Entity e;
  e.semantic_class = SemanticClass::kTrafficLight;
  constexpr double kHeightM = 6.4;  // the head hangs below the arm, above the road's clearance
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d d = Lift(travel, 0.0);
  const Eigen::Vector3d right = RightOf(travel);
  const Eigen::Vector3d top = site.base + up * kHeightM;
  const Eigen::Vector3d arm_end = top + Lift(site.to_road * arm_m, 0.0);
  const Eigen::Vector3d head = arm_end - up * 0.65;
  const Eigen::Vector3d half(0.18, 0.15, 0.5);  // across, along travel, up
  e.mesh = MakeCylinder(site.base, 0.13, kHeightM + 0.1, 10);
  e.mesh.Append(MakeTube(top, arm_end, 0.07, 6));
  e.mesh.Append(MakeBox(head, half, Yaw(travel) + M_PI / 2));
  e.mesh.Append(MakeTube(arm_end, head + up * half.z(), 0.03, 6));
  const Eigen::Vector3d face = head - d * half.y();
  e.keypoints = {{0, site.base},
                 {1, top},
                 {2, head},
                 {3, face - right * half.x() + up * half.z()},
                 {4, face + right * half.x() + up * half.z()},
                 {5, face + right * half.x() - up * half.z()},
                 {6, face - right * half.x() - up * half.z()}};
  const Eigen::Vector2d mid = top.head<2>() + 0.5 * arm_m * site.to_road;
  e.footprints = {
      Prism(site.base.head<2>(), 0.25, 0.25, site.heading_rad, site.base.z(), top.z() + 0.2),
      Prism(mid, 0.5 * arm_m + 0.4, 0.4, Yaw(site.to_road), head.z() - half.z() - 0.05,
            top.z() + 0.2)};
  return e;
}

Entity MakeBuilding(const Site& site, double width_m, double depth_m, double height_m) {
  Entity e;
  e.semantic_class = SemanticClass::kBuilding;
  e.subtype = height_m > 15 ? "office" : "residential";
  e.texture = "facade_" + e.subtype;
  const double base = site.base.z() - 1.0;  // a sunken foundation for sloped ground
  const double top = site.base.z() + height_m;
  const Eigen::Vector2d ax = site.along, ay(-site.along.y(), site.along.x());
  const Eigen::Vector2d c = site.base.head<2>();
  const Eigen::Vector2d corners[4] = {
      c - 0.5 * width_m * ax - 0.5 * depth_m * ay, c + 0.5 * width_m * ax - 0.5 * depth_m * ay,
      c + 0.5 * width_m * ax + 0.5 * depth_m * ay, c - 0.5 * width_m * ax + 0.5 * depth_m * ay};
  // Walls, counter-clockwise seen from above, so each faces outwards; the facade repeats every
  // tile and starts at the ground.
  const float v_top = static_cast<float>(height_m / kFacadeTileHeightM);
  const float v_base = static_cast<float>(-1.0 / kFacadeTileHeightM);
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector2d a = corners[i], b = corners[(i + 1) % 4];
    const float u = static_cast<float>((b - a).norm() / kFacadeTileWidthM);
    e.textured_mesh.AddTexturedQuad({Lift(a, base), Lift(b, base), Lift(b, top), Lift(a, top)},
                                    {Eigen::Vector2f(0, v_base), Eigen::Vector2f(u, v_base),
                                     Eigen::Vector2f(u, v_top), Eigen::Vector2f(0, v_top)});
  }
  // glTF's v runs down the image: flip so the ground floor is at the image's bottom.
  for (Eigen::Vector2f& uv : e.textured_mesh.uvs) uv.y() = v_top - uv.y();
  e.mesh.AddConvexPolygon(
      {Lift(corners[0], top), Lift(corners[1], top), Lift(corners[2], top), Lift(corners[3], top)});
  e.footprints = {Prism(c, 0.5 * width_m + 0.01, 0.5 * depth_m + 0.01, site.heading_rad,
                        base - 0.01, top + 0.01)};
  return e;
}

Entity MakeTree(const Site& site, double crown_radius_m, double trunk_m, bool conifer) {
  Entity e;
  e.semantic_class = SemanticClass::kTree;
  e.subtype = conifer ? "conifer" : "deciduous";
  e.mesh = MakeCylinder(site.base, 0.18, trunk_m + 0.5, 8);
  const double crown_height = conifer ? 2.2 * crown_radius_m : 1.2 * crown_radius_m;
  e.mesh.Append(MakeEllipsoid(site.base + Eigen::Vector3d(0, 0, trunk_m + crown_height),
                              Eigen::Vector3d(crown_radius_m, crown_radius_m, crown_height)));
  e.footprints = {Prism(site.base.head<2>(), crown_radius_m + 0.01, crown_radius_m + 0.01, 0.0,
                        site.base.z() - 0.01, site.base.z() + trunk_m + 2 * crown_height + 0.01)};
  return e;
}

Entity MakeFence(const Site& site, double length_m) {
  Entity e;
  e.semantic_class = SemanticClass::kFence;
  e.mesh = MakeBox(site.base + Eigen::Vector3d(0, 0, 0.6),
                   Eigen::Vector3d(0.5 * length_m, 0.03, 0.6), site.heading_rad);
  e.footprints = {Prism(site.base.head<2>(), 0.5 * length_m + 0.01, 0.04, site.heading_rad,
                        site.base.z() - 0.01, site.base.z() + 1.21)};
  return e;
}

Entity MakeParkedCar(const Site& site) {
  Entity e;
  e.semantic_class = SemanticClass::kParkedCar;
  e.mesh = MakeBox(site.base + Eigen::Vector3d(0, 0, 0.65), Eigen::Vector3d(2.2, 0.9, 0.4),
                   site.heading_rad);
  e.mesh.Append(MakeBox(site.base + Eigen::Vector3d(0, 0, 1.3), Eigen::Vector3d(1.2, 0.8, 0.25),
                        site.heading_rad));
  const Eigen::Vector2d side(-site.along.y(), site.along.x());
  for (double fx : {-1.4, 1.4}) {
    for (double fy : {-0.8, 0.8}) {
      const Eigen::Vector2d xy = site.base.head<2>() + fx * site.along + fy * side;
      e.mesh.Append(MakeBox(Lift(xy, site.base.z() + 0.33), Eigen::Vector3d(0.33, 0.1, 0.33),
                            site.heading_rad));
    }
  }
  e.footprints = {Prism(site.base.head<2>(), 2.21, 0.91, site.heading_rad, site.base.z() - 0.01,
                        site.base.z() + 1.56)};
  return e;
}

std::vector<Entity> ObjectCatalog() {
  std::vector<Entity> out;
  double x = 0.0;
  const auto site = [&](double advance) {
    x += advance;
    return Site{Eigen::Vector3d(x, 0, 0), Eigen::Vector2d::UnitX(), Eigen::Vector2d::UnitY(), 0.0};
  };
  out.push_back(MakeStreetLamp(site(0), 10.0, 2.0));
  out.push_back(MakeTrafficLight(site(5), -Eigen::Vector2d::UnitY(), 4.0));
  for (const char* shape : {"circle", "triangle", "rectangle", "octagon"}) {
    out.push_back(MakeSignPole(site(3), -Eigen::Vector2d::UnitY(), shape,
                               std::string(shape) == "triangle" ? 0.9 : 0.8, 2.3));
  }
  out.push_back(MakeTree(site(5), 2.2, 2.8, false));
  out.push_back(MakeTree(site(6), 1.8, 2.2, true));
  out.push_back(MakeParkedCar(site(6)));
  out.push_back(MakeFence(site(8), 8.0));
  out.push_back(MakeBuilding(site(16), 14.0, 10.0, 9.0));
  out.push_back(MakeBuilding(site(20), 16.0, 12.0, 24.0));
  for (size_t i = 0; i < out.size(); ++i) out[i].instance_id = static_cast<int>(i + 1);
  return out;
}

}  // namespace semroad::sim
