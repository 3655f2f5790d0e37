#include "core/map/semantic_map.h"

#include <gtest/gtest.h>
#include <zlib.h>

#include <cstring>

#include "core/geometry/random.h"

namespace semroad {
namespace {

SemanticMap RandomMap(uint64_t seed) {
  Random random(seed);
  SemanticMap map;
  map.origin = {49.0123456789, 8.4123456789, 115.25};
  Eigen::Vector3d p(120.0, -340.0, 3.0);
  for (int i = 0; i < 200; ++i) {
    MapObserver o;
    o.t_ns = 1767225600000000000LL + i * 100000000LL;
    p += Eigen::Vector3d(random.Uniform(0.5, 1.5), random.Gaussian(0.2), random.Gaussian(0.02));
    o.p_world_cam = p;
    o.rotvec_world_cam =
        Eigen::Vector3d(random.Gaussian(0.3), random.Gaussian(0.3), random.Uniform(-3.1, 3.1));
    o.p_world_fix =
        p + Eigen::Vector3d(random.Gaussian(0.5), random.Gaussian(0.5), random.Gaussian(1.0));
    map.observers.push_back(o);
  }
  for (int i = 0; i < 500; ++i) {
    MapLandmark l;
    l.semantic_class = static_cast<SemanticClass>(random.UniformInt(1, 11));
    // Some are classical points of their object; a dash corner is of index 0 or 1.
    l.index = random.Bernoulli(0.2) ? kClassicalPointIndex : random.UniformInt(0, 10);
    if (l.semantic_class == SemanticClass::kLaneDashed) l.index = random.UniformInt(0, 1);
    l.p_world = map.observers[random.UniformInt(0, 199)].p_world_cam +
                Eigen::Vector3d(random.Gaussian(10.0), random.Gaussian(10.0), random.Uniform(0, 8));
    const int first = random.UniformInt(0, 180);
    for (int k = first; k < first + random.UniformInt(1, 15); ++k) l.observers.push_back(k);
    if (random.Bernoulli(0.3)) l.observers.push_back(199);  // a second run: seen again later
    l.entity = i / 4 + (random.Bernoulli(0.05) ? 300 : 0);  // objects of four points, a few apart
    map.landmarks.push_back(l);
  }
  for (int i = 0; i < 30; ++i) {
    MapSpline c;
    c.semantic_class =
        random.Bernoulli(0.5) ? SemanticClass::kLaneDashed : SemanticClass::kLaneSolid;
    c.paint_left = random.Bernoulli(0.5);
    Eigen::Vector3d q = map.observers[random.UniformInt(0, 199)].p_world_cam;
    for (int k = random.UniformInt(4, 20); k > 0; --k) {
      q += Eigen::Vector3d(random.Gaussian(10.0), random.Gaussian(10.0), random.Gaussian(0.3));
      c.control_points.push_back(q);
    }
    const int first = random.UniformInt(0, 150);
    for (int k = first; k < first + random.UniformInt(1, 40); ++k) c.observers.push_back(k);
    map.splines.push_back(c);
  }
  return map;
}

TEST(SemanticMapTest, RoundTripKeepsEveryNumberToItsStoredPrecision) {
  const SemanticMap map = RandomMap(1);
  MapSizes sizes;
  const std::string bytes = EncodeSemanticMap(map, &sizes);
  EXPECT_EQ(sizes.total, bytes.size());
  EXPECT_EQ(sizes.header + sizes.observers + sizes.landmarks + sizes.splines + sizes.covisibility +
                sizes.entities,
            sizes.total);
  const Result<SemanticMap> back = DecodeSemanticMap(bytes, "test.smap");
  ASSERT_TRUE(back.ok()) << back.error().message;
  // Positions are stored to 1 cm and angles to 1e-4 rad: rounding leaves half of that.
  constexpr double kPositionTolM = 0.005 + 1e-9, kAngleTolRad = 0.5e-4 + 1e-12;
  EXPECT_EQ(back->origin.latitude_deg, map.origin.latitude_deg);
  EXPECT_EQ(back->origin.longitude_deg, map.origin.longitude_deg);
  EXPECT_EQ(back->origin.altitude_m, map.origin.altitude_m);
  ASSERT_EQ(back->observers.size(), map.observers.size());
  for (size_t i = 0; i < map.observers.size(); ++i) {
    const MapObserver &a = map.observers[i], &b = back->observers[i];
    EXPECT_EQ(a.t_ns, b.t_ns);
    EXPECT_LE((a.p_world_cam - b.p_world_cam).cwiseAbs().maxCoeff(), kPositionTolM);
    EXPECT_LE((a.rotvec_world_cam - b.rotvec_world_cam).cwiseAbs().maxCoeff(), kAngleTolRad);
    EXPECT_LE((a.p_world_fix - b.p_world_fix).cwiseAbs().maxCoeff(), kPositionTolM);
  }
  ASSERT_EQ(back->landmarks.size(), map.landmarks.size());
  for (size_t i = 0; i < map.landmarks.size(); ++i) {
    const MapLandmark &a = map.landmarks[i], &b = back->landmarks[i];
    EXPECT_EQ(a.semantic_class, b.semantic_class);
    EXPECT_EQ(a.index, b.index);
    EXPECT_EQ(a.entity, b.entity);
    EXPECT_LE((a.p_world - b.p_world).cwiseAbs().maxCoeff(), kPositionTolM);
    EXPECT_EQ(a.observers, b.observers);
  }
  ASSERT_EQ(back->splines.size(), map.splines.size());
  for (size_t i = 0; i < map.splines.size(); ++i) {
    const MapSpline &a = map.splines[i], &b = back->splines[i];
    EXPECT_EQ(a.semantic_class, b.semantic_class);
    EXPECT_EQ(a.paint_left, b.paint_left);
    EXPECT_EQ(a.tension, b.tension);  // 0.5 is exact in hundredths
    ASSERT_EQ(a.control_points.size(), b.control_points.size());
    for (size_t k = 0; k < a.control_points.size(); ++k)
      EXPECT_LE((a.control_points[k] - b.control_points[k]).cwiseAbs().maxCoeff(), kPositionTolM);
    EXPECT_EQ(a.observers, b.observers);
  }
  // What was read writes back to the same bytes: the stored values are exact.
  EXPECT_EQ(EncodeSemanticMap(back.value()), bytes);
}

TEST(SemanticMapTest, RefusesForeignCorruptTruncatedAndNewerFiles) {
  const std::string bytes = EncodeSemanticMap(RandomMap(2));
  const auto message = [](const std::string &b) {
    const Result<SemanticMap> r = DecodeSemanticMap(b, "m.smap");
    return r.ok() ? std::string("accepted") : r.error().message;
  };
  EXPECT_NE(message("\x89PNG\r\n\x1a\n and the rest of a picture").find("not a semroad map"),
            std::string::npos);
  std::string corrupt = bytes;
  corrupt[corrupt.size() / 2] ^= 0x40;
  EXPECT_NE(message(corrupt).find("checksum mismatch"), std::string::npos) << message(corrupt);
  for (size_t cut :
       {bytes.size() - 1, bytes.size() - 5, bytes.size() / 2, size_t{40}, size_t{13}}) {
    const std::string m = message(bytes.substr(0, cut));
    EXPECT_NE(m.find("m.smap: "), std::string::npos) << cut;
    EXPECT_NE(m, "accepted") << "truncated at " << cut;
  }
  EXPECT_NE(message(bytes.substr(0, bytes.size() / 2)).find("truncated"), std::string::npos);
  // A broken deflate stream under a checksum that matches (a writer's bug, not a disk's) is
  // named as such.
  std::string broken = bytes;
  const size_t lmrk = broken.find("LMRK");
  ASSERT_NE(lmrk, std::string::npos);
  for (size_t i = lmrk + 14; i < lmrk + 30; ++i) broken[i] = static_cast<char>(0xff);
  const uint32_t crc = static_cast<uint32_t>(
      crc32(0L, reinterpret_cast<const Bytef *>(broken.data()), broken.size() - 4));
  std::memcpy(broken.data() + broken.size() - 4, &crc, 4);
  EXPECT_NE(message(broken).find("LMRK section: malformed deflate stream"), std::string::npos)
      << message(broken);
  const auto with_version = [&](int version) {
    std::string b = bytes;
    b[4] = static_cast<char>(version);
    const uint32_t crc =
        static_cast<uint32_t>(crc32(0L, reinterpret_cast<const Bytef *>(b.data()), b.size() - 4));
    std::memcpy(b.data() + b.size() - 4, &crc, 4);
    return b;
  };
  const std::string newer = message(with_version(kSemanticMapVersion + 1));
  EXPECT_NE(newer.find("version " + std::to_string(kSemanticMapVersion + 1)), std::string::npos)
      << newer;
  EXPECT_NE(message(with_version(kOldestSemanticMapVersion - 1)).find("version 1"),
            std::string::npos);
  // Version 2 maps (before classical points) have the same layout and are read.
  EXPECT_EQ(message(with_version(2)), "accepted");
}

// Before version 4 a dash corner's index said where it lay for the direction of travel (0, 1 the
// near end's left and right, 2, 3 the far end's right and left); read, the far end's corners are
// the left (0) and right (1) of that end as seen from beyond the dash, as version 4 has them.
TEST(SemanticMapTest, ReadsVersion3DashCornersAsIndexedWhicheverWayDriven) {
  SemanticMap map;
  map.origin = {30.0, 120.0, 10.0};
  map.observers.resize(1);
  for (int index = 0; index < 4; ++index) {
    MapLandmark l;
    l.semantic_class = SemanticClass::kLaneDashed;
    l.index = index;
    l.p_world = Eigen::Vector3d(index, 0.0, 0.0);
    l.observers = {0};
    map.landmarks.push_back(l);
  }
  MapLandmark sign;
  sign.semantic_class = SemanticClass::kSignPole;
  sign.index = 3;  // not a dash corner: kept
  sign.observers = {0};
  map.landmarks.push_back(sign);
  // Index 3 is no version-4 dash corner: refused, naming the landmark.
  const Result<SemanticMap> v4 = DecodeSemanticMap(EncodeSemanticMap(map), "v4.smap");
  ASSERT_FALSE(v4.ok());
  EXPECT_NE(v4.error().message.find("landmark 2 is a dash corner of index 2, not 0 or 1"),
            std::string::npos)
      << v4.error().message;
  std::string v3 = EncodeSemanticMap(map);
  v3[4] = 3;
  const uint32_t crc =
      static_cast<uint32_t>(crc32(0L, reinterpret_cast<const Bytef *>(v3.data()), v3.size() - 4));
  std::memcpy(v3.data() + v3.size() - 4, &crc, 4);
  const Result<SemanticMap> back = DecodeSemanticMap(v3, "v3.smap");
  ASSERT_TRUE(back.ok()) << back.error().message;
  const std::vector<int> expected = {0, 1, 0, 1, 3};
  for (size_t i = 0; i < expected.size(); ++i) EXPECT_EQ(back->landmarks[i].index, expected[i]);
}

// Version 4 has no ENTY section: read, each landmark is its own entity (an older map's objects
// cannot be counted, only its points).
TEST(SemanticMapTest, ReadsVersion4WithEveryLandmarkItsOwnEntity) {
  SemanticMap map = RandomMap(3);
  std::string v4 = EncodeSemanticMap(map);
  v4[4] = 4;
  // The ENTY section is the last: cut it out and lower the section count.
  const size_t at = v4.rfind("ENTY");
  ASSERT_NE(at, std::string::npos);
  v4.erase(at, v4.size() - 4 - at);
  v4[6] = 5;
  const uint32_t crc =
      static_cast<uint32_t>(crc32(0L, reinterpret_cast<const Bytef *>(v4.data()), v4.size() - 4));
  std::memcpy(v4.data() + v4.size() - 4, &crc, 4);
  const Result<SemanticMap> back = DecodeSemanticMap(v4, "v4.smap");
  ASSERT_TRUE(back.ok()) << back.error().message;
  ASSERT_EQ(back->landmarks.size(), map.landmarks.size());
  for (size_t i = 0; i < map.landmarks.size(); ++i) {
    EXPECT_EQ(back->landmarks[i].entity, static_cast<int>(i));
    EXPECT_EQ(back->landmarks[i].index, map.landmarks[i].index);
  }
  // A version-5 file without its ENTY section is refused.
  v4[4] = 5;
  const uint32_t crc5 =
      static_cast<uint32_t>(crc32(0L, reinterpret_cast<const Bytef *>(v4.data()), v4.size() - 4));
  std::memcpy(v4.data() + v4.size() - 4, &crc5, 4);
  const Result<SemanticMap> v5 = DecodeSemanticMap(v4, "v5.smap");
  ASSERT_FALSE(v5.ok());
  EXPECT_NE(v5.error().message.find("no ENTY section"), std::string::npos) << v5.error().message;
}

// A map moved to another origin (1.2 km away) keeps every point's geodetic position and every
// observer's orientation with respect to the local vertical and north.
TEST(SemanticMapTest, InAnotherFrameKeepsGeodeticPositionsAndOrientations) {
  const SemanticMap map = RandomMap(4);
  const GeodeticPosition other = {map.origin.latitude_deg + 0.008, map.origin.longitude_deg - 0.01,
                                  map.origin.altitude_m + 20.0};
  const SemanticMap moved = MapInFrameOf(map, other);
  const LocalEnu a(map.origin), b(other);
  const auto same_place = [&](const Eigen::Vector3d &pa, const Eigen::Vector3d &pb) {
    // Within 1 mm: GeographicLib's round trip is exact to nanometres.
    return (b.ToEnu(a.ToGeodetic(pa)) - pb).norm() < 1e-3;
  };
  EXPECT_TRUE(same_place(map.landmarks[7].p_world, moved.landmarks[7].p_world));
  EXPECT_TRUE(same_place(map.splines[3].control_points[2], moved.splines[3].control_points[2]));
  EXPECT_TRUE(same_place(map.observers[50].p_world_fix, moved.observers[50].p_world_fix));
  // The frames are 1.2 km apart: the positions differ by that much, not by nothing.
  EXPECT_GT((map.landmarks[7].p_world - moved.landmarks[7].p_world).norm(), 1000.0);
  // An observer's optical axis, carried as a point 10 m ahead of it, lands where the rotated
  // orientation points (1e-6 rad: the frames' rotation is about 1e-4 rad here).
  const MapObserver &o = map.observers[50], &m = moved.observers[50];
  const auto R = [](const Eigen::Vector3d &v) {
    return Eigen::AngleAxisd(v.norm(), v.normalized()).toRotationMatrix();
  };
  const Eigen::Vector3d ahead = o.p_world_cam + 10.0 * R(o.rotvec_world_cam).col(2);
  const Eigen::Vector3d ahead_moved = b.ToEnu(a.ToGeodetic(ahead));
  const Eigen::Vector3d axis = (ahead_moved - m.p_world_cam).normalized();
  EXPECT_LT(std::acos(std::min(1.0, axis.dot(R(m.rotvec_world_cam).col(2)))), 1e-6);
}

TEST(SemanticMapTest, BoxObjectsOnlyKeepsTheObjectsAndReadsBack) {
  const SemanticMap map = RandomMap(21);
  const SemanticMap objects = BoxObjectsOnly(map);
  EXPECT_TRUE(objects.splines.empty());
  size_t kept = 0;
  for (const MapLandmark &l : map.landmarks) kept += l.semantic_class != SemanticClass::kLaneDashed;
  ASSERT_EQ(objects.landmarks.size(), kept);
  ASSERT_LT(kept, map.landmarks.size());  // the random map has dash corners to drop
  // Entities numbered within the landmark count, as the file needs them.
  for (size_t i = 1; i < objects.landmarks.size(); ++i)
    EXPECT_LT(objects.landmarks[i].entity, static_cast<int>(objects.landmarks.size()));
  const Result<SemanticMap> back = DecodeSemanticMap(EncodeSemanticMap(objects), "objects.smap");
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(back->landmarks.size(), kept);
}

}  // namespace
}  // namespace semroad
