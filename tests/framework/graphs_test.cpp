// Every graph in graphs/ loads and validates.

#include "test_util.hpp"

#include <gtest/gtest.h>

#include <filesystem>

namespace fs = std::filesystem;

TEST(Graphs, EveryGraphFileValidates) {
  int count = 0;
  for (auto& e : fs::directory_iterator(fs::path(ALIGHT_SOURCE_DIR) / "graphs")) {
    if (e.path().extension() != ".xml") continue;
    ++count;
    std::vector<alight::Problem> problems;
    auto g = alight::Graph::load(e.path().string(), testutil::load_options(), problems);
    std::string all;
    for (auto& p : problems) all += p.str() + "\n";
    EXPECT_TRUE(g) << e.path() << "\n" << all;
  }
  EXPECT_GT(count, 0);
}
