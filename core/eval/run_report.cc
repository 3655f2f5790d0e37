#include "core/eval/run_report.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>

#include "core/common/file_io.h"
#include "core/plot/png.h"

namespace semroad {
namespace {

nlohmann::json Number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

std::string Cell(const char* format, double v) {
  if (!std::isfinite(v)) return "-";
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), format, v);
  return buffer;
}

double Share(const LocalizationRun& run, LocalizerState s) {
  if (run.frames.empty()) return std::nan("");
  int n = 0;
  for (const LocalizedFrame& f : run.frames) n += f.state == s;
  return static_cast<double>(n) / run.frames.size();
}

// The share of the frames after the first fix that the localizer spent tracking the map.
// The share of the drive's frames after its first GPS fix that tracked the map, counting only
// those on the mapped roads where the evaluation knows them; none without such frames.
std::optional<double> TrackingShare(const RunDriveEntry& drive) {
  const LocalizationRun& run = drive.run;
  const std::vector<char>* on_map = drive.errors && drive.errors->on_map.size() == run.frames.size()
                                        ? &drive.errors->on_map
                                        : nullptr;
  int counted = 0, tracking = 0;
  for (size_t i = 0; i < run.frames.size(); ++i) {
    const LocalizedFrame& f = run.frames[i];
    if (run.first_fix_ns < 0 || f.t_ns < run.first_fix_ns || (on_map && !(*on_map)[i])) continue;
    ++counted;
    tracking += IsTracking(f.state);
  }
  if (counted == 0) return std::nullopt;
  return static_cast<double>(tracking) / counted;
}

// Table II's error of a drive: from the first tight lock, on the mapped roads where known.
const ErrorStats& TableError(const RunDriveEntry& drive) {
  const LocalizationErrors& e = *drive.errors;
  return e.on_map.empty() ? e.after_lock : e.after_lock_on_map;
}

// Table IV: what a frame of tight tracking associated, per kind, on average.
std::array<double, kPointKinds> MeanUsedInTight(const LocalizationRun& run) {
  std::array<double, kPointKinds> sum{};
  int n = 0;
  for (const LocalizedFrame& f : run.frames) {
    if (f.state != LocalizerState::kTightTracking) continue;
    ++n;
    const std::array<int, kPointKinds> kinds = PointKindsOf(f);
    for (int k = 0; k < kPointKinds; ++k) sum[k] += kinds[k];
  }
  for (double& v : sum) v = n > 0 ? v / n : std::nan("");
  return sum;
}

// A map of Table II in a few words.
std::string ShortName(const RunMapRow& row) {
  if (row.kind == RunMapRow::Kind::kSemanticObjects) return "box objects only";
  return (row.keep_per_keyframe > 0 ? "points, K = " + std::to_string(row.keep_per_keyframe)
                                    : std::string("points, all")) +
         (row.binary_descriptors ? ", bits" : "");
}

// A drive's marker in the size/accuracy plot.
constexpr int kDriveMarkers[4] = {cv::MARKER_DIAMOND, cv::MARKER_SQUARE, cv::MARKER_TRIANGLE_UP,
                                  cv::MARKER_TRIANGLE_DOWN};

// One map of Table II in the size/accuracy plot.
struct ParetoPoint {
  double kb = 0.0;
  std::vector<const RunDriveEntry*> drives;
  cv::Scalar colour;
  std::string label;
};

// Map size (log, KB) against RMSE from the first lock (log, m) for every map and drive, failed
// drives drawn as crosses on the top line: the paper's size/accuracy curve.
cv::Mat DrawPareto(const std::vector<ParetoPoint>& maps, const std::vector<std::string>& drives) {
  const int width = 900, height = 580, left = 80, right = 200, top = 70, bottom = 60;
  cv::Mat image(height, width, CV_8UC3, cv::Scalar(255, 255, 255));
  const double kb_lo = 1.0, kb_hi = 1e5, m_lo = 0.01, m_hi = 10.0;
  const auto x_of = [&](double kb) {
    const double u = std::log10(std::clamp(kb, kb_lo, kb_hi) / kb_lo) / std::log10(kb_hi / kb_lo);
    return left + static_cast<int>(u * (width - left - right));
  };
  const int failed_y = top - 25;
  const auto y_of = [&](double m) {
    const double u = std::log10(std::clamp(m, m_lo, m_hi) / m_lo) / std::log10(m_hi / m_lo);
    return height - bottom - static_cast<int>(u * (height - top - bottom));
  };
  const cv::Scalar grid(220, 220, 220), ink(0, 0, 0);
  for (double kb = kb_lo; kb <= kb_hi; kb *= 10) {
    cv::line(image, {x_of(kb), top}, {x_of(kb), height - bottom}, grid, 1);
    cv::putText(
        image,
        Cell(kb < 1000 ? "%.0f KB" : "%.0f", kb < 1000 ? kb : kb / 1000) + (kb < 1000 ? "" : " MB"),
        {x_of(kb) - 20, height - bottom + 20}, cv::FONT_HERSHEY_SIMPLEX, 0.4, ink, 1);
  }
  for (double m = m_lo; m <= m_hi * 1.001; m *= 10) {
    cv::line(image, {left, y_of(m)}, {width - right, y_of(m)}, grid, 1);
    cv::putText(image,
                Cell(m < 0.1 ? "%.2f m"
                     : m < 1 ? "%.1f m"
                             : "%.0f m",
                     m),
                {10, y_of(m) + 4}, cv::FONT_HERSHEY_SIMPLEX, 0.4, ink, 1);
  }
  cv::putText(image, "failed", {10, failed_y + 4}, cv::FONT_HERSHEY_SIMPLEX, 0.4, ink, 1);
  cv::putText(image, "map size", {(width - right) / 2, height - 15}, cv::FONT_HERSHEY_SIMPLEX, 0.5,
              ink, 1);
  cv::putText(image, "RMSE from the first tight lock, per drive (marker per drive)", {left, 20},
              cv::FONT_HERSHEY_SIMPLEX, 0.45, ink, 1);
  for (const ParetoPoint& p : maps) {
    const int x = x_of(p.kb);
    for (size_t d = 0; d < p.drives.size(); ++d) {
      const RunDriveEntry& drive = *p.drives[d];
      if (!drive.errors) continue;
      const int marker = static_cast<int>(d % 4);
      if (LocalizationFailed(drive)) {
        cv::drawMarker(image, {x + 4 * static_cast<int>(d), failed_y}, p.colour,
                       cv::MARKER_TILTED_CROSS, 10, 2);
      } else {
        cv::drawMarker(image, {x, y_of(TableError(drive).rmse_m)}, p.colour, kDriveMarkers[marker],
                       10, 2);
      }
    }
  }
  // The legend: maps by colour, drives by marker.
  int y = top + 10;
  for (const ParetoPoint& p : maps) {
    cv::putText(image, p.label, {width - right + 10, y}, cv::FONT_HERSHEY_SIMPLEX, 0.4, p.colour,
                1);
    y += 16;
  }
  y += 10;
  for (size_t d = 0; d < drives.size() && d < 4; ++d) {
    cv::drawMarker(image, {width - right + 14, y - 4}, ink, kDriveMarkers[d], 8, 1);
    cv::putText(image, drives[d], {width - right + 26, y}, cv::FONT_HERSHEY_SIMPLEX, 0.4, ink, 1);
    y += 16;
  }
  return image;
}

}  // namespace

bool LocalizationFailed(const RunDriveEntry& drive) {
  const std::optional<double> share = TrackingShare(drive);
  if (!drive.errors || !share) return false;  // nothing to judge, or never on the map
  const double rmse = TableError(drive).rmse_m;
  return *share < 0.8 || !std::isfinite(rmse) || rmse > 5.0;
}

Status WriteRunReport(const std::string& scenario,
                      const RunMapEntry& map,
                      const std::vector<RunDriveEntry>& drives,
                      const std::vector<RunMapRow>& other_maps,
                      const RunStages& stages,
                      const std::string& dir) {
  nlohmann::json results, timing;
  results["scenario"] = scenario;
  timing["scenario"] = scenario;
  nlohmann::json m = {{"drive", map.drive},
                      {"bytes", map.bytes},
                      {"kb_per_km", map.bytes / 1024.0 / std::max(map.distance_m / 1000.0, 1e-3)},
                      {"landmarks", map.landmarks},
                      {"splines", map.splines},
                      {"distance_m", map.distance_m}};
  if (map.errors) {
    m["landmark_median_m"] = map.errors->landmarks.median_m;
    m["lane_rms_m"] = map.errors->lanes.rms_m;
    m["lanes_within_20cm"] = map.errors->lanes_within_20cm;
  }
  results["map"] = m;
  std::string md = "# semroad run: " + scenario + "\n\n## Map of " + map.drive + "\n\n" +
                   std::to_string(map.landmarks) + " landmarks, " + std::to_string(map.splines) +
                   " lane splines, " + std::to_string(map.bytes) + " bytes (" +
                   Cell("%.1f", m["kb_per_km"].get<double>()) + " KB per km of " +
                   Cell("%.0f", map.distance_m) + " m)";
  if (map.errors) {
    md += "; landmarks " + Cell("%.3f m", map.errors->landmarks.median_m) +
          " median error, lanes " + Cell("%.3f m", map.errors->lanes.rms_m) + " RMS, " +
          Cell("%.1f %%", 100.0 * map.errors->lanes_within_20cm) + " within 0.2 m";
  }
  md +=
      ".\n\n## Localization on it\n\n"
      "| drive | frames | tight | loose | search | uninit. | first tight lock | RMSE from it | "
      "max | RMSE tight | false locks | associations right (tight) | mean latency | real time "
      "|\n|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const RunDriveEntry& d : drives) {
    const LocalizationRun& r = d.run;
    const double latency = r.ProcessingSeconds() / std::max<size_t>(r.frames.size(), 1);
    const double real_time = r.drive_seconds / std::max(r.ProcessingSeconds(), 1e-9);
    nlohmann::json j = {{"drive", d.drive}, {"frames", r.frames.size()}};
    // Machine-dependent figures go to timing.json: results.json is the same from run to run.
    timing["drives"][d.drive] = {{"latency_mean_ms", 1e3 * latency},
                                 {"real_time_factor", real_time}};
    for (int s = 0; s < kNumLocalizerStates; ++s)
      j["share"][LocalizerStateName(static_cast<LocalizerState>(s))] =
          Number(Share(r, static_cast<LocalizerState>(s)));
    const LocalizationErrors* e = d.errors ? &*d.errors : nullptr;
    if (e) {
      j["first_tight_lock_s"] = Number(e->first_tight_s);
      j["rmse_after_lock_m"] = Number(e->after_lock.rmse_m);
      j["max_after_lock_m"] = Number(e->after_lock.max_m);
      j["rmse_tight_m"] = Number(e->by_state[3].rmse_m);
      j["rmse_all_m"] = Number(e->all.rmse_m);
      j["false_locks"] = e->false_locks;
    }
    std::optional<double> right;  // of the judged associations in tight tracking
    if (e && e->associations) {
      const LocalizationErrors::Associations& a = (*e->associations)[3];
      if (a.judged > 0) right = 1.0 * a.right / a.judged;
      j["tight_associations"] = {{"judged", a.judged}, {"right", a.right}};
    }
    results["drives"].push_back(j);
    results["localization"][d.drive] = j;  // by name, for bounds on a drive's figures
    const auto pct = [&](LocalizerState s) { return Cell("%.1f %%", 100.0 * Share(r, s)); };
    md += "| " + d.drive + " | " + std::to_string(r.frames.size()) + " | " +
          pct(LocalizerState::kTightTracking) + " | " + pct(LocalizerState::kLooseTracking) +
          " | " + pct(LocalizerState::kLocalSearch) + " | " + pct(LocalizerState::kUninitialized) +
          " | " + (e ? Cell("%.1f s", e->first_tight_s) : "-") + " | " +
          (e ? Cell("%.3f m", e->after_lock.rmse_m) : "-") + " | " +
          (e ? Cell("%.3f m", e->after_lock.max_m) : "-") + " | " +
          (e ? Cell("%.3f m", e->by_state[3].rmse_m) : "-") + " | " +
          (e ? std::to_string(e->false_locks) : "-") + " | " +
          (right ? Cell("%.2f %%", 100.0 * *right) : "-") + " | " + Cell("%.1f ms", 1e3 * latency) +
          " | " + Cell("%.1fx", real_time) + " |\n";
  }
  // Table II: every map's size and its RMSE per drive, "failed" by LocalizationFailed.
  const auto table_cell = [](const RunDriveEntry& d) {
    if (!d.errors) return std::string("-");
    const std::optional<double> share = TrackingShare(d);
    if (!share) return std::string("off the map");
    return LocalizationFailed(d) ? "failed (" + Cell("%.0f %%", 100.0 * *share) + " tracked)"
                                 : Cell("%.3f m", TableError(d).rmse_m);
  };
  const auto table_json = [](const RunDriveEntry& d) {
    const std::optional<double> share = TrackingShare(d);
    nlohmann::json j = {{"drive", d.drive},
                        {"tracking_share", share ? nlohmann::json(*share) : nlohmann::json()},
                        {"failed", LocalizationFailed(d)}};
    if (d.errors) {
      j["rmse_m"] = Number(TableError(d).rmse_m);
      j["first_tight_lock_s"] = Number(d.errors->first_tight_s);
      j["false_locks"] = d.errors->false_locks;
    }
    return j;
  };
  std::string table =
      "\n## Table II: map size and localization error\n\n| map | size | size ratio |";
  std::string rule = "|---|---|---|";
  for (const RunDriveEntry& d : drives) {
    table += " " + d.drive + " |";
    rule += "---|";
  }
  table +=
      "\n" + rule + "\n| semantic (full) | " + Cell("%.1f KB", map.bytes / 1024.0) + " | 1.0 |";
  nlohmann::json semantic_row = {{"map", "semantic"}, {"bytes", map.bytes}, {"size_ratio", 1.0}};
  for (const RunDriveEntry& d : drives) {
    table += " " + table_cell(d) + " |";
    semantic_row["drives"].push_back(table_json(d));
  }
  results["table_ii"].push_back(semantic_row);
  for (const RunMapRow& p : other_maps) {
    const bool objects = p.kind == RunMapRow::Kind::kSemanticObjects;
    const std::string bits = p.binary_descriptors ? ", 512-bit descriptors" : "";
    const std::string name =
        objects ? "semantic, box objects only (" + std::to_string(p.points) + " landmarks)"
        : p.keep_per_keyframe > 0
            ? "conventional, K = " + std::to_string(p.keep_per_keyframe) + bits + " (" +
                  std::to_string(p.points) + " points)"
            : "conventional, all points" + bits + " (" + std::to_string(p.points) + ")";
    const double ratio = static_cast<double>(p.bytes) / std::max<size_t>(map.bytes, 1);
    table += "\n| " + name + " | " + Cell("%.1f KB", p.bytes / 1024.0) + " | " +
             Cell("%.2f", ratio) + " |";
    nlohmann::json row = {{"map", objects ? "semantic_objects" : "conventional"},
                          {"points", p.points},
                          {"bytes", p.bytes},
                          {"size_ratio", ratio}};
    if (!objects) {
      row["keep_per_keyframe"] = p.keep_per_keyframe;
      row["descriptors"] = p.binary_descriptors ? "binary" : "projected";
    }
    for (const RunDriveEntry& d : p.drives) {
      table += " " + table_cell(d) + " |";
      row["drives"].push_back(table_json(d));
    }
    results["table_ii"].push_back(row);
  }
  table +=
      "\n\nOn the map: where the mapping drive drove (the true camera within 10 m of a map "
      "observer, heading within 45 deg of its). RMSE from the first tight lock, of the frames on "
      "the map. Failed: tracking the map for less than 80 % of the frames on it after the "
      "drive's first GPS fix, no tight lock, or more than 5 m RMSE; off the map: no frame on it. "
      "Box objects only: the semantic map without its lane splines and dash corners (the "
      "paper's ablation; "
      "map_objects.smap, localization_objects/<drive>/). The conventional maps: about 500 GFTT "
      "corners a keyframe with BRISK descriptors (the paper's FREAK is not in "
      "Debian's OpenCV) projected to 10 floats (the 512-bit ones: BRISK's bits as they are, "
      "matched by Hamming distance), sparsified by set cover to K points a keyframe; "
      "localized by the same localizer (pointmaps/summary.md; baseline/<map>/<drive>/).\n";
  md +=
      "\nFirst tight lock: after the drive's first GPS fix. RMSE and max from it: every frame "
      "from the first tight lock to the end, whatever the state (no alignment: the map is "
      "georeferenced). A false lock: tight tracking more than 1 m off. Associations right: "
      "the map point associations of tight tracking whose landmark's true point projects from "
      "the true pose nearest the detection (summary.md per drive says how many were judged). "
      "Mean latency: a frame's perception, map query, search and optimization, one after the "
      "other; real time: the drive's duration over their sum (one core). Per drive: "
      "localization/<drive>/ (summary.md, states.csv, timeline.png, errors.png).\n";
  // The pictures: where the map's errors lie, and per drive its states and errors.
  if (map.errors) md += "\n![the map's errors on the top view](mapping/errors.png)\n";
  for (const RunDriveEntry& d : drives) {
    if (!d.errors) continue;
    const std::string at = "localization/" + d.drive + "/";
    md += "\n" + d.drive + ": ![" + d.drive + ": states and error along the drive](" + at +
          "timeline.png) ![" + d.drive + ": error on the top view](" + at + "errors.png)\n";
  }
  if (!other_maps.empty()) {
    // Tables III and IV of every map: the states' shares, and what tight tracking used.
    std::string states =
        "\n## Table III: tracking states per map\n\n| map | drive | tight | loose | "
        "search | uninit. |\n|---|---|---|---|---|---|\n";
    std::string used =
        "\n## Table IV: map points a frame of tight tracking used, on average\n\n| map | drive |";
    std::string rule = "|---|---|";
    for (const char* k : kPointKindNames) {
      used += std::string(" ") + k + " |";
      rule += "---|";
    }
    used += "\n" + rule + "\n";
    const auto rows = [&](const std::string& name, const std::vector<RunDriveEntry>& ds) {
      for (const RunDriveEntry& d : ds) {
        const auto pct = [&](LocalizerState s) { return Cell("%.1f %%", 100.0 * Share(d.run, s)); };
        states += "| " + name + " | " + d.drive + " | " + pct(LocalizerState::kTightTracking) +
                  " | " + pct(LocalizerState::kLooseTracking) + " | " +
                  pct(LocalizerState::kLocalSearch) + " | " + pct(LocalizerState::kUninitialized) +
                  " |\n";
        used += "| " + name + " | " + d.drive + " |";
        for (double v : MeanUsedInTight(d.run)) used += " " + Cell("%.1f", v) + " |";
        used += "\n";
      }
    };
    rows("semantic", drives);
    for (const RunMapRow& p : other_maps) rows(ShortName(p), p.drives);
    table += states + used;
    std::vector<ParetoPoint> pareto;
    std::vector<std::string> names;
    ParetoPoint semantic{map.bytes / 1024.0, {}, cv::Scalar(40, 160, 40), "semantic"};
    for (const RunDriveEntry& d : drives) {
      semantic.drives.push_back(&d);
      names.push_back(d.drive);
    }
    pareto.push_back(semantic);
    for (const RunMapRow& p : other_maps) {
      const bool objects = p.kind == RunMapRow::Kind::kSemanticObjects;
      ParetoPoint point{p.bytes / 1024.0,
                        {},
                        objects ? cv::Scalar(200, 120, 20) : cv::Scalar(40, 40, 200),
                        ShortName(p)};
      for (const RunDriveEntry& d : p.drives) point.drives.push_back(&d);
      pareto.push_back(point);
    }
    if (Status s = WritePng(DrawPareto(pareto, names), dir + "/pareto.png"); !s.ok()) return s;
    md += table + "\n![map size against RMSE, every map and drive](pareto.png)\n";
  }
  // Table V: the mappings' keyframe trajectories against ground truth.
  if (!map.trajectories.empty()) {
    md +=
        "\n## Table V: mapping trajectory against ground truth\n\n| mapping | RMSE | max | "
        "keyframes |\n|---|---|---|---|\n";
    for (const MappingTrajectoryError& t : map.trajectories) {
      md += "| " + t.mapping + " | " + Cell("%.4f m", t.rmse_m) + " | " + Cell("%.4f m", t.max_m) +
            " | " + std::to_string(t.keyframes) + " |\n";
      results["table_v"].push_back({{"mapping", t.mapping},
                                    {"rmse_m", t.rmse_m},
                                    {"max_m", t.max_m},
                                    {"keyframes", t.keyframes}});
    }
    md +=
        "\nThe IMU's position at each keyframe of the mapping drive, no alignment. GNSS-inertial: "
        "the fixes and the IMU alone; conventional: those poses adjusted with the point map's "
        "corners (the semantic mapping's back end, classical points alone), the poses the point "
        "maps are built on; semantic: the semantic map's.\n";
  }
  if (!stages.stages.empty()) {
    md += "\n## Stages\n\n| stage | wall time | peak memory so far |\n|---|---|---|\n";
    double total = 0.0;
    for (const RunStages::Stage& s : stages.stages) {
      md += "| " + s.name + " | " + Cell("%.1f s", s.seconds) + " | " +
            Cell("%.0f MiB", s.peak_mib) + " |\n";
      timing["stages"].push_back(
          {{"stage", s.name}, {"seconds", s.seconds}, {"peak_mib", s.peak_mib}});
      total += s.seconds;
    }
    md += "| all | " + Cell("%.1f s", total) + " | |\n";
  }
  md += "\nDatasets: " + Cell("%.0f MB", stages.dataset_bytes / 1e6) +
        ", of which the rendered frames " + Cell("%.0f MB", stages.frame_bytes / 1e6) +
        (stages.frames_kept ? " (kept in datasets/; `--keep-frames no` deletes them after the run)"
                            : " (deleted after the run: --keep-frames no)") +
        (stages.reused_datasets ? "; the world and datasets of an earlier run of this scenario "
                                  "were reused.\n"
                                : ".\n");
  results["datasets"] = {{"bytes", stages.dataset_bytes}, {"frame_bytes", stages.frame_bytes}};
  // How this run went about it, not what it found: a rerun on reused datasets finds the same.
  timing["datasets"] = {{"frames_kept", stages.frames_kept}, {"reused", stages.reused_datasets}};
  if (Status s = WriteFileAtomic(dir + "/results.json", results.dump(2) + "\n"); !s.ok()) return s;
  if (Status s = WriteFileAtomic(dir + "/timing.json", timing.dump(2) + "\n"); !s.ok()) return s;
  return WriteFileAtomic(dir + "/report.md", md);
}

}  // namespace semroad
