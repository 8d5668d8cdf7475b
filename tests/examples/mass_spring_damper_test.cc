// Runs examples/mass_spring_damper and checks what it writes and prints.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/test_directory.h"

namespace {

using ::testing::HasSubstr;

struct Csv {
  std::string header;
  std::vector<std::vector<double>> rows;
};

Csv ReadCsv(const std::filesystem::path& path) {
  Csv csv;
  std::ifstream in(path);
  std::getline(in, csv.header);
  for (std::string line; std::getline(in, line);) {
    std::vector<double> row;
    std::stringstream fields(line);
    for (std::string field; std::getline(fields, field, ',');) row.push_back(std::stod(field));
    csv.rows.push_back(std::move(row));
  }
  return csv;
}

TEST(MassSpringDamperExampleTest, WritesOneCsvPerIntegratorThatAgree) {
  // The example makes its output directory itself: give it one that does not exist yet.
  const forcesync::test::TestDirectory scratch("msd_example_test");
  const std::filesystem::path dir = scratch.path() / "out";
  const std::string command =
      std::string(MASS_SPRING_DAMPER_EXE) + " " + dir.string() + " > " + (dir.string() + ".txt");
  ASSERT_EQ(std::system(command.c_str()), 0) << command;

  std::ifstream printed(dir.string() + ".txt");
  const std::string output((std::istreambuf_iterator<char>(printed)), {});
  for (const char* word :
       {"steps", "rhs_evals", "events", "restarts", "wall_time", "max |x_a - x_b|"})
    EXPECT_THAT(output, HasSubstr(word));

  std::vector<Csv> runs;
  for (const char* name : {"cvode-adams", "cvode-bdf", "dopri5", "rk4"}) {
    const auto path = dir / ("msd_" + std::string(name) + ".csv");
    ASSERT_TRUE(std::filesystem::exists(path)) << path;
    runs.push_back(ReadCsv(path));
    EXPECT_EQ(runs.back().header, "t,r,rdot,x,v,u") << name;
    ASSERT_EQ(runs.back().rows.size(), 5001u) << name;  // 5 s at 1 ms
    EXPECT_THAT(output, HasSubstr(name));
  }
  for (size_t i = 0; i < runs[0].rows.size(); ++i) {
    const auto& ref = runs[0].rows[i];
    for (const Csv& run : runs) EXPECT_NEAR(run.rows[i][3], ref[3], 1e-5) << "t = " << ref[0];
    if (ref[0] > 1.0) {
      EXPECT_LT(std::abs(ref[1] - ref[3]), 0.01) << "tracks the sine; t = " << ref[0];
    }
    EXPECT_LE(std::abs(ref[5]), 10.0) << "force limit";
  }
}

}  // namespace
