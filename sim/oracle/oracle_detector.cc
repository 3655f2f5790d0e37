#include "sim/oracle/oracle_detector.h"

#include <algorithm>
#include <cmath>

#include "core/common/check.h"
#include "core/common/file_io.h"
#include "core/eval/perception_eval.h"

namespace semroad::sim {
namespace {

// The paper's median pixel error of a 2D Gaussian: 1.1774 sigma.
constexpr double kMedianPerSigma = 1.1774;

// Another class of the same group, for confusion.
SemanticClass Confuse(SemanticClass c, Random& random) {
  static const SemanticClass kGround[] = {SemanticClass::kArrowStraight, SemanticClass::kArrowLeft,
                                          SemanticClass::kArrowRight,    SemanticClass::kDiamond,
                                          SemanticClass::kStopLine,      SemanticClass::kCrosswalk};
  switch (GroupOfClass(c)) {
    case PerceptionGroup::kPoles:
      return c == SemanticClass::kStreetLamp ? SemanticClass::kTrafficLight
                                             : SemanticClass::kStreetLamp;
    case PerceptionGroup::kSigns:
      return c;
    default: {
      SemanticClass other = c;
      while (other == c) other = kGround[random.UniformInt(0, 5)];
      return other;
    }
  }
  return c;
}

Eigen::Vector2d Noisy(const Eigen::Vector2d& p, double sigma, Random& random) {
  return p + Eigen::Vector2d(random.Gaussian(sigma), random.Gaussian(sigma));
}

// Expected false positives per true report for a precision p: (1 - p) / p, drawn per report.
bool FalsePositive(double precision, Random& random) {
  return random.Bernoulli((1.0 - precision) / precision);
}

}  // namespace

std::string OracleOptions::Check() const {
  for (const OracleGroupOptions* g : {&poles, &signs, &ground, &lane_samples, &lane_corners}) {
    if (!(g->sigma_px >= 0.0 && g->sigma_px < 100.0)) return "sigma_px: expected 0 to 100";
    if (!(g->recall >= 0.0 && g->recall <= 1.0)) return "recall: expected 0 to 1";
    if (!(g->precision > 0.5 && g->precision <= 1.0)) return "precision: expected (0.5, 1]";
  }
  if (!(confusion >= 0.0 && confusion <= 1.0)) return "confusion: expected 0 to 1";
  if (min_visible_px < 0 || min_visible_keypoints < 0 || min_lane_samples < 2)
    return "minimum sizes: expected >= 0 (lane samples >= 2)";
  return "";
}

OracleOptions NearlyExactOracleOptions() {
  OracleOptions exact;
  for (OracleGroupOptions* g :
       {&exact.poles, &exact.signs, &exact.ground, &exact.lane_samples, &exact.lane_corners})
    g->sigma_px = 0.05;
  return exact;
}

OracleDetector::OracleDetector(std::string dataset_dir, const OracleOptions& options)
    : labels_dir_(std::move(dataset_dir) + "/mav0/cam0/labels"), options_(options) {
  SEMROAD_CHECK(options.Check().empty()) << options.Check();
}

Result<FrameDetections> OracleDetector::Detect(int64_t t_ns, const cv::Mat&) {
  const std::string path = labels_dir_ + "/" + std::to_string(t_ns) + ".json";
  Result<std::string> text = ReadFile(path);
  if (!text.ok()) return text.error();
  Result<FrameLabels> labels = ParseLabels(text.value(), path);
  if (!labels.ok()) return labels.error();
  if (labels->t_ns != t_ns) {
    return Error{path + ": t_ns: expected " + std::to_string(t_ns) + ", got " +
                 std::to_string(labels->t_ns)};
  }
  return FromLabels(labels.value());
}

FrameDetections OracleDetector::FromLabels(const FrameLabels& labels) const {
  FrameDetections out;
  out.t_ns = labels.t_ns;
  // One random stream per kind of output, so that what one kind reports does not change the
  // noise of another.
  const uint64_t frame_seed = MixSeed(options_.seed, static_cast<uint64_t>(labels.t_ns));
  Random random(MixSeed(frame_seed, 1));
  const auto group_options = [&](PerceptionGroup g) -> const OracleGroupOptions& {
    return g == PerceptionGroup::kPoles   ? options_.poles
           : g == PerceptionGroup::kSigns ? options_.signs
                                          : options_.ground;
  };

  for (const ObjectLabel& o : labels.objects) {
    const int visible = static_cast<int>(std::count_if(
        o.keypoints.begin(), o.keypoints.end(), [](const KeypointLabel& k) { return k.visible; }));
    if (o.visible_px < options_.min_visible_px || visible < options_.min_visible_keypoints)
      continue;
    const PerceptionGroup group = GroupOfClass(o.semantic_class);
    const OracleGroupOptions& g = group_options(group);
    if (!random.Bernoulli(g.recall)) continue;
    ObjectDetection d;
    d.semantic_class =
        random.Bernoulli(options_.confusion) ? Confuse(o.semantic_class, random) : o.semantic_class;
    for (int i = 0; i < 4; ++i) d.box[i] = o.box[i] + random.Gaussian(g.sigma_px);
    for (const KeypointLabel& k : o.keypoints) {
      if (!k.visible) continue;
      d.keypoints.push_back(
          {k.index, Noisy(k.pixel, g.sigma_px, random), g.sigma_px * kMedianPerSigma});
    }
    out.objects.push_back(d);
    if (FalsePositive(g.precision, random)) {
      // A phantom of the same class somewhere else in the image, with keypoints inside its box.
      ObjectDetection fp = d;
      const double w = std::min(d.box[2] - d.box[0], labels.width - 1.0);
      const double h = std::min(d.box[3] - d.box[1], labels.height - 1.0);
      const Eigen::Vector2d shift(random.Uniform(0.0, labels.width - 1.0 - w) - d.box[0],
                                  random.Uniform(0.0, labels.height - 1.0 - h) - d.box[1]);
      for (int i = 0; i < 4; ++i) fp.box[i] += shift[i % 2];
      for (KeypointDetection& k : fp.keypoints) k.pixel += shift;
      fp.score = 0.5;  // phantoms are less sure of themselves
      out.objects.push_back(fp);
    }
  }

  // Lanes: each contour's visible samples, split where something hides them.
  random = Random(MixSeed(frame_seed, 2));
  std::vector<std::pair<int, int>> lane_of_detection;  // (instance id, detection id)
  const OracleGroupOptions& ls = options_.lane_samples;
  for (const LaneLabel& l : labels.lanes) {
    for (const std::vector<KeypointLabel>& run : VisibleRuns(l, options_.min_lane_samples)) {
      LaneDetection d;
      d.lane_id = static_cast<int>(out.lanes.size());
      d.semantic_class = l.semantic_class;
      d.left_edge = l.left == ContourRecedes(l);
      d.sigma_px = ls.sigma_px * kMedianPerSigma;
      for (const KeypointLabel& sample : run) {
        const Eigen::Vector2d& p = sample.pixel;
        if (random.Bernoulli(ls.recall)) d.samples.push_back(Noisy(p, ls.sigma_px, random));
        if (FalsePositive(ls.precision, random)) {
          // A stray sample off the paint, 5 to 20 px away.
          const double a = random.Uniform(0.0, 2.0 * M_PI), r = random.Uniform(5.0, 20.0);
          d.samples.push_back(p + r * Eigen::Vector2d(std::cos(a), std::sin(a)));
        }
      }
      lane_of_detection.push_back({l.instance_id, d.lane_id});
      out.lanes.push_back(std::move(d));
    }
  }

  // Corner pairs: both corners of one end of a dash in view.
  random = Random(MixSeed(frame_seed, 3));
  const OracleGroupOptions& lc = options_.lane_corners;
  for (size_t i = 0; i < labels.corners.size(); ++i) {
    const CornerLabel& a = labels.corners[i];
    if (!(a.corner == 0 || a.corner == 3) || !a.point.visible) continue;
    const int partner = a.corner == 0 ? 1 : 2;
    for (size_t j = 0; j < labels.corners.size(); ++j) {
      const CornerLabel& b = labels.corners[j];
      if (b.lane_id != a.lane_id || b.dash != a.dash || b.corner != partner || !b.point.visible)
        continue;
      if (!random.Bernoulli(lc.recall)) break;
      LaneCornerPair pair;
      pair.lane_id = -1;
      for (const auto& [instance, detection] : lane_of_detection) {
        if (instance == a.lane_id) {
          pair.lane_id = detection;
          break;
        }
      }
      const double median = lc.sigma_px * kMedianPerSigma;
      const bool a_first = a.point.pixel.x() <= b.point.pixel.x();  // left to right
      const CornerLabel& first = a_first ? a : b;
      const CornerLabel& second = a_first ? b : a;
      pair.corners = {KeypointDetection{DashCornerIndex(first.corner),
                                        Noisy(first.point.pixel, lc.sigma_px, random), median},
                      KeypointDetection{DashCornerIndex(second.corner),
                                        Noisy(second.point.pixel, lc.sigma_px, random), median}};
      out.corner_pairs.push_back(pair);
      if (FalsePositive(lc.precision, random)) {
        LaneCornerPair fp = pair;
        const Eigen::Vector2d shift(random.Uniform(-30.0, 30.0), random.Uniform(-15.0, 15.0));
        for (KeypointDetection& k : fp.corners) k.pixel += shift;
        out.corner_pairs.push_back(fp);
      }
      break;
    }
  }
  return out;
}

}  // namespace semroad::sim
