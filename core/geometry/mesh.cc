#include "core/geometry/mesh.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "core/common/check.h"

namespace semroad {

void Mesh::Append(const Mesh& other) {
  const uint32_t offset = static_cast<uint32_t>(positions.size());
  positions.insert(positions.end(), other.positions.begin(), other.positions.end());
  normals.insert(normals.end(), other.normals.begin(), other.normals.end());
  if (!uvs.empty() || !other.uvs.empty()) {
    // Keep one texture coordinate per vertex when either side has them.
    uvs.resize(offset, Eigen::Vector2f::Zero());
    if (other.uvs.empty())
      uvs.resize(positions.size(), Eigen::Vector2f::Zero());
    else
      uvs.insert(uvs.end(), other.uvs.begin(), other.uvs.end());
  }
  for (uint32_t i : other.indices) indices.push_back(i + offset);
}

void Mesh::AddConvexPolygon(const std::vector<Eigen::Vector3d>& polygon) {
  SEMROAD_CHECK(polygon.size() >= 3) << "polygon with " << polygon.size() << " vertices";
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < polygon.size(); ++i) {
    normal += polygon[i].cross(polygon[(i + 1) % polygon.size()]);  // Newell's method
  }
  const Eigen::Vector3f n = normal.normalized().cast<float>();
  const uint32_t first = static_cast<uint32_t>(positions.size());
  for (const Eigen::Vector3d& p : polygon) {
    positions.push_back(p);
    normals.push_back(n);
  }
  if (!uvs.empty()) uvs.resize(positions.size(), Eigen::Vector2f::Zero());
  for (uint32_t i = 1; i + 1 < polygon.size(); ++i) {
    indices.insert(indices.end(), {first, first + i, first + i + 1});
  }
}

void Mesh::AddQuad(const Eigen::Vector3d& a,
                   const Eigen::Vector3d& b,
                   const Eigen::Vector3d& c,
                   const Eigen::Vector3d& d) {
  AddConvexPolygon({a, b, c, d});
}

void Mesh::AddTexturedQuad(const std::array<Eigen::Vector3d, 4>& corners,
                           const std::array<Eigen::Vector2f, 4>& quad_uvs) {
  AddQuad(corners[0], corners[1], corners[2], corners[3]);
  uvs.resize(positions.size(), Eigen::Vector2f::Zero());
  std::copy(quad_uvs.begin(), quad_uvs.end(), uvs.end() - 4);
}

Eigen::AlignedBox3d Mesh::Bounds() const {
  Eigen::AlignedBox3d box;
  for (const Eigen::Vector3d& p : positions) box.extend(p);
  return box;
}

Mesh MakeBox(const Eigen::Vector3d& center, const Eigen::Vector3d& half_extent, double yaw_rad) {
  const Eigen::Matrix3d R = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  auto corner = [&](double sx, double sy, double sz) {
    return Eigen::Vector3d(center + R * half_extent.cwiseProduct(Eigen::Vector3d(sx, sy, sz)));
  };
  Mesh m;
  m.AddQuad(corner(-1, -1, 1), corner(1, -1, 1), corner(1, 1, 1), corner(-1, 1, 1));      // top
  m.AddQuad(corner(-1, 1, -1), corner(1, 1, -1), corner(1, -1, -1), corner(-1, -1, -1));  // bottom
  m.AddQuad(corner(1, -1, -1), corner(1, 1, -1), corner(1, 1, 1), corner(1, -1, 1));      // +x
  m.AddQuad(corner(-1, 1, -1), corner(-1, -1, -1), corner(-1, -1, 1), corner(-1, 1, 1));  // -x
  m.AddQuad(corner(1, 1, -1), corner(-1, 1, -1), corner(-1, 1, 1), corner(1, 1, 1));      // +y
  m.AddQuad(corner(-1, -1, -1), corner(1, -1, -1), corner(1, -1, 1), corner(-1, -1, 1));  // -y
  return m;
}

Mesh MakeTube(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radius_m, int sides) {
  SEMROAD_CHECK(sides >= 3) << sides;
  const Eigen::Vector3d axis = (b - a).normalized();
  const Eigen::Vector3d helper =
      std::abs(axis.z()) < 0.9 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitX();
  const Eigen::Vector3d u = axis.cross(helper).normalized();
  const Eigen::Vector3d v = axis.cross(u);
  Mesh m;
  std::vector<Eigen::Vector3d> bottom, top;
  for (int i = 0; i < sides; ++i) {
    const double angle = 2.0 * M_PI * i / sides;
    const Eigen::Vector3d radial = std::cos(angle) * u + std::sin(angle) * v;
    m.positions.push_back(a + radius_m * radial);
    m.normals.push_back(radial.cast<float>());
    m.positions.push_back(b + radius_m * radial);
    m.normals.push_back(radial.cast<float>());
    bottom.push_back(a + radius_m * radial);
    top.push_back(b + radius_m * radial);
  }
  for (int i = 0; i < sides; ++i) {
    const uint32_t i0 = 2 * i, i1 = 2 * ((i + 1) % sides);
    m.indices.insert(m.indices.end(), {i0, i1, i1 + 1, i0, i1 + 1, i0 + 1});
  }
  m.AddConvexPolygon(top);
  m.AddConvexPolygon(std::vector<Eigen::Vector3d>(bottom.rbegin(), bottom.rend()));
  // u x v = axis, so the side triangles above wind counter-clockwise seen from outside.
  return m;
}

Mesh MakeCylinder(const Eigen::Vector3d& base_center, double radius_m, double height_m, int sides) {
  return MakeTube(base_center, base_center + Eigen::Vector3d(0, 0, height_m), radius_m, sides);
}

Mesh MakeEllipsoid(const Eigen::Vector3d& center, const Eigen::Vector3d& radii) {
  // Icosahedron, each face split in four, projected to the unit sphere.
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Eigen::Vector3d> v = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0},
                                    {0, -1, t}, {0, 1, t}, {0, -1, -t}, {0, 1, -t},
                                    {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  const std::vector<std::array<int, 3>> faces = {
      {0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
      {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
      {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  Mesh m;
  auto add_vertex = [&](const Eigen::Vector3d& p) {
    const Eigen::Vector3d unit = p.normalized();
    m.positions.push_back(center + unit.cwiseProduct(radii));
    m.normals.push_back(unit.cwiseQuotient(radii).normalized().cast<float>());
    return static_cast<uint32_t>(m.positions.size() - 1);
  };
  for (const auto& f : faces) {
    const Eigen::Vector3d a = v[f[0]], b = v[f[1]], c = v[f[2]];
    const uint32_t ia = add_vertex(a), ib = add_vertex(b), ic = add_vertex(c);
    const uint32_t iab = add_vertex(a + b), ibc = add_vertex(b + c), ica = add_vertex(c + a);
    m.indices.insert(m.indices.end(), {ia, iab, ica, ib, ibc, iab, ic, ica, ibc, iab, ibc, ica});
  }
  return m;
}

Mesh MakeSlab(const std::vector<Eigen::Vector3d>& polygon, double thickness_m) {
  Mesh front;
  front.AddConvexPolygon(polygon);
  const Eigen::Vector3d n = front.normals[0].cast<double>();
  const Eigen::Vector3d offset = -thickness_m * n;
  std::vector<Eigen::Vector3d> back;
  for (auto it = polygon.rbegin(); it != polygon.rend(); ++it) back.push_back(*it + offset);
  Mesh m = front;
  m.AddConvexPolygon(back);
  for (size_t i = 0; i < polygon.size(); ++i) {
    const Eigen::Vector3d& a = polygon[i];
    const Eigen::Vector3d& b = polygon[(i + 1) % polygon.size()];
    m.AddQuad(b, a, a + offset, b + offset);
  }
  return m;
}

double DistanceToSegment(const Eigen::Vector3d& p,
                         const Eigen::Vector3d& a,
                         const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double length2 = ab.squaredNorm();
  const double t = length2 > 0.0 ? std::clamp((p - a).dot(ab) / length2, 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).norm();
}

double DistanceToTriangle(const Eigen::Vector3d& p,
                          const Eigen::Vector3d& a,
                          const Eigen::Vector3d& b,
                          const Eigen::Vector3d& c) {
  // The nearest point by the triangle's Voronoi regions (Ericson, Real-Time Collision
  // Detection, 5.1.5).
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return ap.norm();
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return bp.norm();
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return (p - (a + d1 / (d1 - d3) * ab)).norm();
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return cp.norm();
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return (p - (a + d2 / (d2 - d6) * ac)).norm();
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0)
    return (p - (b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b))).norm();
  if (!(va + vb + vc > 0.0))  // degenerate: its edges are all there is
    return std::min(
        {DistanceToSegment(p, a, b), DistanceToSegment(p, b, c), DistanceToSegment(p, c, a)});
  const double denominator = 1.0 / (va + vb + vc);
  return (p - (a + ab * (vb * denominator) + ac * (vc * denominator))).norm();
}

}  // namespace semroad
