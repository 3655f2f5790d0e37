// Every fuzz target on every input of its corpus (fuzz/corpus/NAME): the real outputs it was
// seeded with and what fuzzing found, replayed in every build, the sanitized one among them. A
// finding aborts (fuzz_targets.h); inputs named ok_* are real files that must be read, bad_*
// ones that must be refused.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "core/common/file_io.h"
#include "fuzz/fuzz_targets.h"

namespace semroad::fuzz {

void PrintTo(const Target& target, std::ostream* os) { *os << target.name; }

namespace {

namespace fs = std::filesystem;

class CorpusTest : public testing::TestWithParam<Target> {};

TEST_P(CorpusTest, EveryInputIsReadOrRefusedInOneLine) {
  const fs::path dir = fs::path(SEMROAD_SOURCE_DIR) / "fuzz" / "corpus" / GetParam().name;
  ASSERT_TRUE(fs::is_directory(dir)) << dir;
  std::vector<fs::path> inputs;
  for (const fs::directory_entry& e : fs::directory_iterator(dir))
    if (e.is_regular_file()) inputs.push_back(e.path());
  std::sort(inputs.begin(), inputs.end());
  int ok = 0, bad = 0;
  for (const fs::path& input : inputs) {
    SCOPED_TRACE(input.string());
    const Result<std::string> bytes = ReadFile(input.string());
    ASSERT_TRUE(bytes.ok()) << bytes.error().message;
    const bool read =
        GetParam().run(reinterpret_cast<const uint8_t*>(bytes->data()), bytes->size());
    const std::string name = input.filename().string();
    if (name.rfind("ok_", 0) == 0) {
      EXPECT_TRUE(read);
      ++ok;
    } else if (name.rfind("bad_", 0) == 0) {
      EXPECT_FALSE(read);
      ++bad;
    }
  }
  // Each corpus holds real files to read and broken ones to refuse.
  EXPECT_GT(ok, 0);
  EXPECT_GT(bad, 0);
}

INSTANTIATE_TEST_SUITE_P(Readers,
                         CorpusTest,
                         testing::ValuesIn(Targets()),
                         [](const testing::TestParamInfo<Target>& info) {
                           return std::string(info.param.name);
                         });

}  // namespace
}  // namespace semroad::fuzz
