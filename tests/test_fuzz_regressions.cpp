// Replays every fuzz input kept in the repository through the fuzz targets'
// contracts (fuzz/fuzz_*contract*.hpp): the seed corpora fuzz/corpus/<target>/
// and the inputs that once broke a target, tests/data/fuzz_regressions/<target>/.
// Each must be rejected with the documented exception type (ModelError /
// InputError) or be accepted and usable; anything else fails here.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "../fuzz/fuzz_contracts.hpp"
#include "../fuzz/fuzz_eval_contract.hpp"
#include "../fuzz/fuzz_rt_line_contract.hpp"
#include "../fuzz/fuzz_serve_message_contract.hpp"
#include "../fuzz/fuzz_teleop_contract.hpp"
#include "test_support.hpp"
#if __has_include("spacedyn/io/urdf.hpp")
#include "../fuzz/fuzz_urdf_contract.hpp"
#define SPACEDYN_HAS_URDF 1
#endif

namespace spacedyn {
namespace {

namespace fs = std::filesystem;

// Files of fuzz/corpus/<target> and tests/data/fuzz_regressions/<target>, sorted.
std::vector<fs::path> inputs(const std::string& target) {
  std::vector<fs::path> out;
  for (const fs::path& dir : {fs::path(SPACEDYN_SOURCE_DIR) / "fuzz" / "corpus" / target,
                              fs::path(SPACEDYN_TEST_DATA_DIR) / "fuzz_regressions" / target}) {
    if (!fs::is_directory(dir)) continue;
    for (const auto& entry : fs::directory_iterator(dir))
      if (entry.is_regular_file()) out.push_back(entry.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::string bytes_of(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

template <class Check>
void replay(const std::string& target, Check check) {
  const std::vector<fs::path> files = inputs(target);
  ASSERT_GE(files.size(), 5u) << "the seed corpus of " << target << " is missing";
  for (const fs::path& file : files) {
    try {
      check(bytes_of(file));
    } catch (const std::exception& e) {
      ADD_FAILURE() << file << ": " << e.what();
    }
  }
}

TEST(FuzzRegressions, ModelJson) { replay("model_json", fuzz::check_model_json); }

TEST(FuzzRegressions, EvalInput) { replay("eval_input", fuzz::check_eval_input); }

TEST(FuzzRegressions, TeleopScenario) { replay("teleop_scenario", fuzz::check_teleop_scenario); }

TEST(FuzzRegressions, RtLine) { replay("rt_line", fuzz::check_rt_line); }
TEST(FuzzRegressions, ServeMessage) { replay("serve_message", fuzz::check_serve_message); }

TEST(FuzzRegressions, Urdf) {
#if defined(SPACEDYN_HAS_URDF)
  replay("urdf", fuzz::check_urdf);
#else
  GTEST_SKIP() << "spacedyn/io/urdf.hpp is not in this tree yet";
#endif
}

}  // namespace
}  // namespace spacedyn
