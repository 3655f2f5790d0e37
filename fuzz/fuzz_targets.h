#pragma once

// Fuzz targets: each reader of a file that people or other tools write, fed arbitrary bytes. A
// target returns normally whatever the bytes are, and aborts (a finding) when the reader crashes,
// accepts what it cannot give back (a map that does not re-encode to itself), or refuses with an
// error that is not one line naming the input. libFuzzer drives them (fuzz/libfuzzer_main.cc,
// tools/fuzz.sh); corpus_test.cc replays their corpora in every build.

#include <cstddef>
#include <cstdint>
#include <vector>

namespace semroad::fuzz {

/// Whether the input was read (true) or refused (false).
using TargetFunction = bool (*)(const uint8_t* data, size_t size);

struct Target {
  const char* name;  // also the corpus folder, fuzz/corpus/NAME
  TargetFunction run;
};

bool SemanticMapTarget(const uint8_t* data, size_t size);  // a .smap file
bool PointMapTarget(const uint8_t* data, size_t size);     // a conventional map file
bool FrameLabelsTarget(const uint8_t* data, size_t size);  // a frame's labels JSON
bool ScenarioTarget(const uint8_t* data, size_t size);     // a scenario YAML
bool BoundsTarget(const uint8_t* data, size_t size);       // a bounds YAML (semroad run --expect)
// A dataset folder as one input: files, each after a line "==> PATH <==" (PATH under mav0/).
bool DatasetTarget(const uint8_t* data, size_t size);
#ifdef SEMROAD_WITH_TORCH
bool DetectorModelTarget(const uint8_t* data, size_t size);  // a learned detector's model file
#endif

/// Every target of this build.
const std::vector<Target>& Targets();

}  // namespace semroad::fuzz
