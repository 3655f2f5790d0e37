#include "core/eval/run_report.h"

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <optional>

#include "core/common/file_io.h"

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

}  // namespace

Status WriteRunReport(const std::string& scenario,
                      const RunMapEntry& map,
                      const std::vector<RunDriveEntry>& drives,
                      const std::string& dir) {
  nlohmann::json results;
  results["scenario"] = scenario;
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
    double latency = 0.0;
    for (size_t i = 0; i < r.frames.size(); ++i)
      latency += r.perception_s[i] + r.frames[i].map_query_s + r.frames[i].local_search_s +
                 r.frames[i].optimization_s;
    latency /= std::max<size_t>(r.frames.size(), 1);
    const double real_time = r.drive_seconds / std::max(r.seconds, 1e-9);
    nlohmann::json j = {{"drive", d.drive},
                        {"frames", r.frames.size()},
                        {"latency_mean_ms", 1e3 * latency},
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
  md +=
      "\nFirst tight lock: after the drive's first GPS fix. RMSE and max from it: every frame "
      "from the first tight lock to the end, whatever the state (no alignment: the map is "
      "georeferenced). A false lock: tight tracking more than 1 m off. Associations right: "
      "the map point associations of tight tracking whose landmark's true point projects from "
      "the true pose nearest the detection (summary.md per drive says how many were judged). "
      "Per drive: "
      "localization/<drive>/ (summary.md, states.csv, timeline.png, errors.png).\n";
  if (Status s = WriteFileAtomic(dir + "/results.json", results.dump(2) + "\n"); !s.ok()) return s;
  return WriteFileAtomic(dir + "/report.md", md);
}

}  // namespace semroad
