#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <vector>

namespace semroad {

/// A triangle mesh in world coordinates (double, so kilometres from the origin keep millimetres);
/// counter-clockwise triangles seen from outside, one normal per vertex.
struct Mesh {
  std::vector<Eigen::Vector3d> positions;
  std::vector<Eigen::Vector3f> normals;
  std::vector<Eigen::Vector2f> uvs;  // texture coordinates, empty or one per vertex
  std::vector<uint32_t> indices;

  bool empty() const { return indices.empty(); }
  size_t triangle_count() const { return indices.size() / 3; }
  void Append(const Mesh& other);
  /// Adds a flat triangle fan over a convex polygon, normal from its winding.
  void AddConvexPolygon(const std::vector<Eigen::Vector3d>& polygon);
  /// Adds one quad (a, b, c, d counter-clockwise) with a flat normal.
  void AddQuad(const Eigen::Vector3d& a,
               const Eigen::Vector3d& b,
               const Eigen::Vector3d& c,
               const Eigen::Vector3d& d);
  /// The same with texture coordinates per corner (the whole mesh then carries them).
  void AddTexturedQuad(const std::array<Eigen::Vector3d, 4>& corners,
                       const std::array<Eigen::Vector2f, 4>& uvs);
  /// Axis-aligned bounds; empty meshes give an inverted box.
  Eigen::AlignedBox3d Bounds() const;
};

/// A box of the given half extents centred at `center`, rotated by `yaw_rad` about +z.
Mesh MakeBox(const Eigen::Vector3d& center, const Eigen::Vector3d& half_extent, double yaw_rad);
/// A vertical prism with n sides (a cylinder for n >= 8) from base_center up by height.
Mesh MakeCylinder(const Eigen::Vector3d& base_center, double radius_m, double height_m, int sides);
/// A cylinder between two arbitrary points.
Mesh MakeTube(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radius_m, int sides);
/// A low-poly sphere (icosahedron subdivided once), scaled per axis.
Mesh MakeEllipsoid(const Eigen::Vector3d& center, const Eigen::Vector3d& radii);
/// A convex polygon (in its own plane) extruded by `thickness_m` along its normal, both faces.
Mesh MakeSlab(const std::vector<Eigen::Vector3d>& polygon, double thickness_m);

/// The distance from `p` to the segment from `a` to `b`.
double DistanceToSegment(const Eigen::Vector3d& p,
                         const Eigen::Vector3d& a,
                         const Eigen::Vector3d& b);
/// The distance from `p` to the triangle (a, b, c) (to its edges when it is degenerate).
double DistanceToTriangle(const Eigen::Vector3d& p,
                          const Eigen::Vector3d& a,
                          const Eigen::Vector3d& b,
                          const Eigen::Vector3d& c);

}  // namespace semroad
