// Golden-image comparison shared by the rendering and GUI tests.
// Refresh goldens on purpose: DRONESIM_UPDATE_GOLDENS=1 ctest --test-dir build -R Golden
// (or `cmake --build build --target update-goldens`), then look at tests/golden/*.png.
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "render/image.hpp"
#include "support.hpp"

namespace dronesim::test {

inline const std::string kOutDir = DRONESIM_TEST_OUTPUT;

/// Compares against tests/golden/NAME.png; on failure writes actual, expected and diff beside
/// the test output and says where. A missing golden fails and leaves the candidate there.
inline void expect_matches_golden(const std::string& name, const Image& actual) {
  const std::string golden = source_path("tests/golden/" + name + ".png");
  std::filesystem::create_directories(kOutDir);
  const char* update = std::getenv("DRONESIM_UPDATE_GOLDENS");
  if (update && std::string(update) == "1") {
    write_png(golden, actual);
    std::printf("updated golden %s\n", golden.c_str());
    return;
  }
  const std::string base = kOutDir + "/" + name;
  if (!std::filesystem::exists(golden)) {
    write_png(base + "_actual.png", actual);
    ADD_FAILURE() << "no golden " << golden << "; candidate written to " << base
                  << "_actual.png (look at it, then set DRONESIM_UPDATE_GOLDENS=1 to accept)";
    return;
  }
  const Image expected = read_png(golden);
  const CompareResult r = compare_images(actual, expected);
  if (!r.pass) {
    write_png(base + "_actual.png", actual);
    write_png(base + "_expected.png", expected);
    if (r.same_size) write_png(base + "_diff.png", r.diff);
    ADD_FAILURE() << name << ": " << r.failing << " pixels (" << 100.0 * r.fail_fraction << " %) differ; see " << base
                  << "_{actual,expected,diff}.png";
  }
}

}  // namespace dronesim::test
