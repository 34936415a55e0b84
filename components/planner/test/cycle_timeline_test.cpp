// SPDX-License-Identifier: Apache-2.0
// The planner's cycle timeline (DUET_PLANNER_TIMELINE): what it writes is what it was told, on the monotonic clock;
// a subsystem without a new sample keeps the one last taken; the newest `capacity` cycles are kept, oldest first;
// an unwritable path is an error naming it.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "../cycle_timeline.hpp"
#include "duet/rt/clock.hpp"

namespace {

using duet::components::CycleTimeline;

std::vector<std::vector<long long>> read_rows(const std::string& path, std::string& header) {
  std::ifstream in(path);
  std::getline(in, header);
  std::vector<std::vector<long long>> rows;
  for (std::string line; std::getline(in, line);) {
    std::vector<long long> r;
    std::stringstream l(line);
    for (std::string c; std::getline(l, c, ',');) r.push_back(std::stoll(c));
    rows.push_back(r);
  }
  return rows;
}

TEST(CycleTimeline, WritesEachCycleOnTheMonotonicClockAndKeepsAStateUntilANewOneIsTaken) {
  const std::string path = (std::filesystem::temp_directory_path() / "duet_cycle_timeline_test.csv").string();
  CycleTimeline t(2, 8, path);
  const std::int64_t offset = duet::rt::wall_ns() - duet::rt::mono_ns();
  t.arrived(0);
  t.taken(0, 5'000'000 + offset);
  t.arrived(1);
  t.taken(1, 6'000'000 + offset);
  t.woke(7'000'000);
  t.stepped(7'010'000);
  t.wrote(0, 7'020'000);
  t.wrote(1, 7'030'000);
  t.commit();
  t.taken(1, 8'000'000 + offset);  // only subsystem 1 has a new sample for the second cycle
  t.woke(9'000'000);
  t.stepped(9'010'000);
  t.wrote(1, 9'030'000);
  t.commit();
  t.write({"left", "right"});
  std::string header;
  const auto rows = read_rows(path, header);
  EXPECT_EQ(header, "wake_ns,step_end_ns,left_stamp_ns,left_arrival_ns,left_written_ns,right_stamp_ns,right_arrival_ns,right_written_ns");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0][0], 7'000'000);
  EXPECT_EQ(rows[0][1], 7'010'000);
  EXPECT_NEAR(static_cast<double>(rows[0][2]), 5e6, 2e5);  // wall → monotonic with the offset read at construction
  EXPECT_GT(rows[0][3], 0);                                // arrival: the listener's monotonic time
  EXPECT_EQ(rows[0][4], 7'020'000);
  EXPECT_NEAR(static_cast<double>(rows[1][2]), 5e6, 2e5) << "left kept its last sample";
  EXPECT_EQ(rows[1][3], rows[0][3]);
  EXPECT_EQ(rows[1][4], 0) << "no command for left in the second cycle";
  EXPECT_NEAR(static_cast<double>(rows[1][5]), 8e6, 2e5);
  EXPECT_EQ(rows[1][7], 9'030'000);
  std::filesystem::remove(path);
}

TEST(CycleTimeline, KeepsTheNewestCyclesOldestFirstAndNamesAnUnwritablePath) {
  const std::string path = (std::filesystem::temp_directory_path() / "duet_cycle_timeline_wrap.csv").string();
  CycleTimeline t(1, 3, path);
  for (int k = 1; k <= 5; ++k) {
    t.woke(k);
    t.commit();
  }
  t.write({"only"});
  std::string header;
  const auto rows = read_rows(path, header);
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[0][0], 3);
  EXPECT_EQ(rows[2][0], 5);
  std::filesystem::remove(path);
  CycleTimeline bad(1, 2, "/nonexistent-dir/x.csv");
  try {
    bad.write({"only"});
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-dir/x.csv"), std::string::npos) << e.what();
  }
}

}  // namespace
