#include "fuzz/fuzz_targets.h"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "core/common/file_io.h"
#include "core/eval/bounds.h"
#include "core/io/dataset.h"
#include "core/io/frame_labels.h"
#include "core/map/semantic_map.h"
#include "core/pointmap/point_map.h"
#include "sim/scenario/scenario.h"
#ifdef SEMROAD_WITH_TORCH
#include "core/perception/learned/detection_net.h"
#endif

namespace semroad::fuzz {
namespace {

namespace fs = std::filesystem;

[[noreturn]] void Finding(const std::string& what) {
  std::fprintf(stderr, "fuzz finding: %s\n", what.c_str());
  std::abort();
}

// An input refused must be told what is wrong in one line, naming it. Returns false (not read).
bool Refused(const Error& error, const std::string& source) {
  if (error.message.empty()) Finding("an empty error message");
  if (error.message.find('\n') != std::string::npos)
    Finding("an error of more than one line: " + error.message);
  if (error.message.rfind(source, 0) != 0)
    Finding("an error that does not start with " + source + ": " + error.message);
  return false;
}

std::string Bytes(const uint8_t* data, size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

// A folder of this process's own (fuzzers may run side by side), emptied for each input.
std::string ScratchDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() /
                       ("semroad_fuzz_" + name + "_" + std::to_string(static_cast<long>(getpid())));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
}

std::string WriteScratch(const std::string& name,
                         const std::string& file,
                         const std::string& bytes) {
  const std::string path = ScratchDir(name) + "/" + file;
  if (Status s = WriteFileAtomic(path, bytes); !s.ok()) Finding("scratch: " + s.error().message);
  return path;
}

// A map file read, written and read again gives the same bytes: what the decoder accepts, the
// encoder can hold.
template <typename Map, typename Decode, typename Encode>
bool MapRoundTrip(const uint8_t* data, size_t size, Decode decode, Encode encode) {
  const std::string source = "input.map";
  Result<Map> map = decode(Bytes(data, size), source);
  if (!map.ok()) return Refused(map.error(), source);
  const std::string once = encode(map.value());
  Result<Map> again = decode(once, "re-encoded");
  if (!again.ok()) Finding("a map read does not read back once written: " + again.error().message);
  if (encode(again.value()) != once) Finding("a map read does not re-encode to the same bytes");
  return true;
}

}  // namespace

bool SemanticMapTarget(const uint8_t* data, size_t size) {
  return MapRoundTrip<semroad::SemanticMap>(
      data, size,
      [](const std::string& b, const std::string& s) { return DecodeSemanticMap(b, s); },
      [](const semroad::SemanticMap& m) { return EncodeSemanticMap(m); });
}

bool PointMapTarget(const uint8_t* data, size_t size) {
  return MapRoundTrip<semroad::PointMap>(
      data, size, [](const std::string& b, const std::string& s) { return DecodePointMap(b, s); },
      [](const semroad::PointMap& m) { return EncodePointMap(m); });
}

bool FrameLabelsTarget(const uint8_t* data, size_t size) {
  const std::string source = "input.json";
  Result<semroad::FrameLabels> labels = ParseLabels(Bytes(data, size), source);
  return labels.ok() || Refused(labels.error(), source);
}

bool ScenarioTarget(const uint8_t* data, size_t size) {
  // As if it were in scenarios/, where the `from:` of a scenario finds the others.
  const std::string source = std::string(SEMROAD_SOURCE_DIR) + "/scenarios/fuzz_input.yaml";
  Result<semroad::sim::Scenario> scenario = sim::ParseScenario(Bytes(data, size), source);
  return scenario.ok() || Refused(scenario.error(), source);
}

bool BoundsTarget(const uint8_t* data, size_t size) {
  const std::string path = WriteScratch("bounds", "bounds.yaml", Bytes(data, size));
  Result<std::vector<Bound>> bounds = ReadBounds(path);
  return bounds.ok() || Refused(bounds.error(), path);
}

bool DatasetTarget(const uint8_t* data, size_t size) {
  const std::string dir = ScratchDir("dataset");
  const std::string text = Bytes(data, size);
  const std::string marker = "==> ";
  size_t at = text.rfind(marker, 0) == 0 ? 0 : text.find("\n" + marker);
  int files = 0;
  while (at != std::string::npos && files < 32) {
    const size_t name_begin = text.find(marker, at) + marker.size();
    const size_t name_end = text.find(" <==", name_begin);
    const size_t line_end = text.find('\n', name_begin);
    if (name_end == std::string::npos || line_end == std::string::npos || name_end > line_end)
      break;
    const size_t next = text.find("\n" + marker, line_end);
    const std::string name = text.substr(name_begin, name_end - name_begin);
    const std::string body = text.substr(
        line_end + 1, (next == std::string::npos ? text.size() : next + 1) - line_end - 1);
    at = next;
    // Only plain relative paths inside the folder.
    const fs::path p(name);
    if (name.empty() || p.is_absolute() || name.find("..") != std::string::npos ||
        name.find('\0') != std::string::npos)
      continue;
    ++files;
    std::error_code ec;
    fs::create_directories((fs::path(dir) / "mav0" / p).parent_path(), ec);
    // A name the folder cannot hold (a file where a folder is) is left out.
    if (!ec) (void)WriteFileAtomic((fs::path(dir) / "mav0" / p).string(), body);
  }
  Result<semroad::Dataset> dataset = ReadDataset(dir);
  return dataset.ok() || Refused(dataset.error(), dir);
}

#ifdef SEMROAD_WITH_TORCH
bool DetectorModelTarget(const uint8_t* data, size_t size) {
  const std::string path = WriteScratch("model", "model.pt", Bytes(data, size));
  auto model = learned::LoadModel(path);
  return model.ok() || Refused(model.error(), path);
}
#endif

const std::vector<Target>& Targets() {
  static const std::vector<Target> targets = {
      {"semantic_map", SemanticMapTarget},
      {"point_map", PointMapTarget},
      {"frame_labels", FrameLabelsTarget},
      {"scenario", ScenarioTarget},
      {"bounds", BoundsTarget},
      {"dataset", DatasetTarget},
#ifdef SEMROAD_WITH_TORCH
      {"detector_model", DetectorModelTarget},
#endif
  };
  return targets;
}

}  // namespace semroad::fuzz
