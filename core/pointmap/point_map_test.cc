#include "core/pointmap/point_map.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <numeric>

#include "core/geometry/random.h"
#include "core/map/map_codec.h"
#include "core/pointmap/point_map_builder.h"

namespace semroad {
namespace {

BriskDescriptor RandomDescriptor(Random* random) {
  BriskDescriptor d;
  for (uint8_t& b : d) b = static_cast<uint8_t>(random->UniformInt(0, 255));
  return d;
}

// A descriptor with each bit of `base` flipped with probability `p`.
BriskDescriptor Noisy(const BriskDescriptor& base, double p, Random* random) {
  BriskDescriptor d = base;
  for (int i = 0; i < kDescriptorBits; ++i)
    if (random->Bernoulli(p)) d[i / 8] ^= static_cast<uint8_t>(1 << (i % 8));
  return d;
}

PointMap RandomMap(uint64_t seed) {
  Random random(seed);
  PointMap map;
  map.origin = {49.0123456789, 8.4123456789, 115.25};
  Eigen::Vector3d p(120.0, -340.0, 3.0);
  for (int i = 0; i < 100; ++i) {
    MapObserver o;
    o.t_ns = 1767225600000000000LL + i * 500000000LL;
    p += Eigen::Vector3d(random.Uniform(4.0, 6.0), random.Gaussian(0.2), random.Gaussian(0.02));
    o.p_world_cam = o.p_world_fix = p;
    map.observers.push_back(o);
  }
  std::vector<std::vector<BriskDescriptor>> observations;
  for (int i = 0; i < 300; ++i) {
    const BriskDescriptor base = RandomDescriptor(&random);
    observations.emplace_back();
    for (int k = 0; k < 4; ++k) observations.back().push_back(Noisy(base, 0.1, &random));
  }
  map.projection = DescriptorProjection::Fit(observations);
  for (int i = 0; i < 300; ++i) {
    MapPoint m;
    m.p_world =
        map.observers[random.UniformInt(0, 99)].p_world_cam +
        Eigen::Vector3d(random.Gaussian(20.0), random.Gaussian(20.0), random.Uniform(0, 10));
    const int first = random.UniformInt(0, 95);
    for (int k = first; k < first + random.UniformInt(1, 4); ++k) {
      m.observers.push_back(k);
      m.descriptors.push_back(map.projection.Project(observations[i][k - first]));
    }
    map.points.push_back(m);
  }
  return map;
}

TEST(PointMapTest, RoundTripKeepsPositionsToACentimetreAndDescriptorsExactly) {
  const PointMap map = RandomMap(7);
  PointMapSizes sizes;
  const std::string bytes = EncodePointMap(map, &sizes);
  EXPECT_EQ(sizes.total, bytes.size());
  EXPECT_EQ(sizes.header + sizes.observers + sizes.projection + sizes.points + sizes.descriptors +
                sizes.covisibility,
            sizes.total);
  const Result<PointMap> back = DecodePointMap(bytes, "test.pmap");
  ASSERT_TRUE(back.ok()) << back.error().message;
  ASSERT_EQ(back->points.size(), map.points.size());
  for (size_t i = 0; i < map.points.size(); ++i) {
    // Stored to 1 cm: within half of it per axis.
    EXPECT_LE((back->points[i].p_world - map.points[i].p_world).cwiseAbs().maxCoeff(),
              0.005 + 1e-9);
    EXPECT_EQ(back->points[i].observers, map.points[i].observers);
    ASSERT_EQ(back->points[i].descriptors.size(), map.points[i].descriptors.size());
    for (size_t k = 0; k < map.points[i].descriptors.size(); ++k)
      EXPECT_EQ(back->points[i].descriptors[k], map.points[i].descriptors[k]);
  }
  // The projection is stored as fitted (Fit rounds to the file's steps): the reader projects a
  // query descriptor exactly as the writer did.
  Random random(3);
  for (int i = 0; i < 20; ++i) {
    const BriskDescriptor d = RandomDescriptor(&random);
    const PointDescriptor a = map.projection.Project(d), b = back->projection.Project(d);
    for (int k = 0; k < kPointDescriptorDims; ++k)
      EXPECT_NEAR(a[k], b[k], 1e-4 * std::abs(a[k]) + 1e-5);
  }
  // Same map, same bytes.
  EXPECT_EQ(EncodePointMap(back.value()), bytes);
  // 40 bytes a descriptor, as the paper's.
  size_t descriptors = 0;
  for (const MapPoint& p : map.points) descriptors += p.descriptors.size();
  EXPECT_EQ(sizes.descriptors, descriptors * 40 + 8);
}

TEST(PointMapTest, BinaryDescriptorsRoundTripBitForBit) {
  PointMap map = RandomMap(9);
  map.descriptor_kind = PointDescriptorKind::kBinary;
  Random random(4);
  size_t descriptors = 0;
  for (MapPoint& p : map.points) {
    p.descriptors.clear();
    for (size_t k = 0; k < p.observers.size(); ++k) p.binary.push_back(RandomDescriptor(&random));
    descriptors += p.binary.size();
  }
  PointMapSizes sizes;
  const std::string bytes = EncodePointMap(map, &sizes);
  const Result<PointMap> back = DecodePointMap(bytes, "bits.pmap");
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(back->descriptor_kind, PointDescriptorKind::kBinary);
  ASSERT_EQ(back->points.size(), map.points.size());
  for (size_t i = 0; i < map.points.size(); ++i) {
    EXPECT_EQ(back->points[i].binary, map.points[i].binary);
    EXPECT_TRUE(back->points[i].descriptors.empty());
  }
  EXPECT_EQ(EncodePointMap(back.value()), bytes);
  // 64 bytes a descriptor (and the section's framing); no projection to store.
  EXPECT_EQ(sizes.descriptors, descriptors * 64 + 8);
  EXPECT_LT(sizes.projection, 32u);
  // A point's distance to a corner is the Hamming distance to the nearest of its descriptors.
  CornerDescriptor corner;
  corner.bits = map.points[0].binary[0];
  corner.bits[0] ^= 0x0f;
  EXPECT_EQ(back->points[0].DistanceTo(corner), 4.0f);
}

TEST(PointMapTest, MajorityBitsKeepWhatMostObservationsSay) {
  // Five observations of one corner, each with 10 % of its bits flipped: the majority is the
  // corner's own descriptor but for the bits three of five flipped (about 0.9 % of them).
  Random random(12);
  const BriskDescriptor base = RandomDescriptor(&random);
  std::vector<BriskDescriptor> seen;
  for (int k = 0; k < 5; ++k) seen.push_back(Noisy(base, 0.1, &random));
  EXPECT_LE(HammingDistance(MajorityBits(seen), base), 15);
  EXPECT_EQ(MajorityBits({base}), base);
}

TEST(PointMapTest, ReadsVersionOneFilesAsProjectedDescriptors) {
  // A version 1 file: the same sections, HEAD without the descriptor kind.
  const PointMap map = RandomMap(10);
  const std::string v2 = EncodePointMap(map);
  const Result<MapFile> file = DecodeMapFile(v2, "v2.pmap", "SRPT", "semroad point map", 2, 2,
                                             {"OBSV", "PROJ", "PNTS", "COVS"});
  ASSERT_TRUE(file.ok()) << file.error().message;
  std::string head = file->sections.at("HEAD");
  head.pop_back();
  std::vector<MapSection> sections;
  for (const char* tag : {"HEAD", "OBSV", "PROJ", "PNTS", "DESC", "COVS"}) {
    const std::string t = tag;
    sections.push_back(
        {tag, t == "HEAD" ? head : file->sections.at(t), t != "HEAD" && t != "DESC"});
  }
  const Result<PointMap> v1 = DecodePointMap(EncodeMapFile("SRPT", 1, sections), "v1.pmap");
  ASSERT_TRUE(v1.ok()) << v1.error().message;
  EXPECT_EQ(v1->descriptor_kind, PointDescriptorKind::kProjected);
  EXPECT_EQ(EncodePointMap(v1.value()), v2);
}

TEST(PointMapTest, RefusesForeignCorruptAndTruncatedFiles) {
  const std::string bytes = EncodePointMap(RandomMap(8));
  const auto error = [](const std::string& b) {
    return DecodePointMap(b, "m.pmap").error().message;
  };
  EXPECT_NE(error("SRMP" + bytes.substr(4)).find("not a semroad point map"), std::string::npos);
  std::string corrupt = bytes;
  corrupt[bytes.size() / 2] ^= 0x20;
  EXPECT_NE(error(corrupt).find("checksum"), std::string::npos);
  EXPECT_NE(error(bytes.substr(0, bytes.size() - 100)).find("truncated"), std::string::npos);
  std::string newer = bytes;
  newer[4] = 9;
  EXPECT_NE(error(newer).find("version 9"), std::string::npos);
  EXPECT_TRUE(IsPointMapFile(bytes));
  EXPECT_FALSE(IsSemanticMapFile(bytes));
}

TEST(PointMapTest, DiscriminantAxesTellPointsApartBetterThanTheirOwnSpread) {
  // 200 points, each seen 6 times with 15 % of its bits flipped: in the projection, an
  // observation lies nearer its own point's mean than any other point's for most points.
  Random random(11);
  std::vector<std::vector<BriskDescriptor>> observations;
  for (int i = 0; i < 200; ++i) {
    const BriskDescriptor base = RandomDescriptor(&random);
    observations.emplace_back();
    for (int k = 0; k < 6; ++k) observations.back().push_back(Noisy(base, 0.15, &random));
  }
  const DescriptorProjection projection = DescriptorProjection::Fit(observations);
  std::vector<PointDescriptor> means;
  for (const auto& obs : observations) {
    PointDescriptor m{};
    for (const BriskDescriptor& d : obs) {
      const PointDescriptor y = projection.Project(d);
      for (int k = 0; k < kPointDescriptorDims; ++k) m[k] += y[k] / obs.size();
    }
    means.push_back(m);
  }
  int nearest_own = 0;
  for (int i = 0; i < 200; ++i) {
    const PointDescriptor y = projection.Project(Noisy(observations[i][0], 0.05, &random));
    int best = 0;
    for (int j = 1; j < 200; ++j)
      if (DescriptorDistance(y, means[j]) < DescriptorDistance(y, means[best])) best = j;
    nearest_own += best == i;
  }
  // Measured 199 of 200 (chance: 1); the floor leaves room for another seed's draw.
  EXPECT_GE(nearest_own, 150) << nearest_own;
}

TEST(PointMapTest, SetCoverKeepsKPointsForEveryKeyframeThatSawThem) {
  Random random(5);
  const int n_keyframes = 50;
  std::vector<std::vector<int>> keyframes_of_point;
  for (int i = 0; i < 400; ++i) {
    std::vector<int> ks(random.UniformInt(1, 5));
    std::iota(ks.begin(), ks.end(), random.UniformInt(0, 45));
    keyframes_of_point.push_back(ks);
  }
  size_t previous = 0;
  for (int K : {1, 5, 10, 40}) {
    const std::vector<int> kept = SetCover(keyframes_of_point, n_keyframes, K);
    std::vector<int> covered(n_keyframes, 0), seen(n_keyframes, 0);
    for (const auto& ks : keyframes_of_point)
      for (int k : ks) ++seen[k];
    for (int p : kept)
      for (int k : keyframes_of_point[p]) ++covered[k];
    for (int k = 0; k < n_keyframes; ++k)
      EXPECT_GE(covered[k], std::min(K, seen[k])) << "keyframe " << k << ", K " << K;
    // A larger K keeps more, and fewer than all while keyframes see more than K.
    EXPECT_GE(kept.size(), previous);
    previous = kept.size();
    if (K <= 5) {
      EXPECT_LT(kept.size(), keyframes_of_point.size());
    }
  }
  EXPECT_EQ(SetCover(keyframes_of_point, n_keyframes, 0).size(), keyframes_of_point.size());
}

}  // namespace
}  // namespace semroad
