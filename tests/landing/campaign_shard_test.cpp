// A campaign flown as shards (`alight campaign --shard I/N`, here, through GNU
// parallel and through a real one-node Slurm) and merged gives the runs.csv and
// summary.json of the same campaign flown on one machine, byte for byte; the
// merge refuses shards that are not one campaign's, each once.

#include "test_util.hpp"

#include <gtest/gtest.h>

#include <filesystem>

namespace {

namespace fs = std::filesystem;

const std::string kAlight = ALIGHT_BIN;
// A small campaign: three short landings near the pad (and, unless said, the
// extra flight of figure 8, which the first shard flies).
const std::string kCampaign = std::string(" campaign --graph ") + ALIGHT_SOURCE_DIR +
                              "/graphs/sim_landing_truth_vision.xml --max-range 7";
const std::string kRuns = " --runs 3 --seed 11";
// The files of a campaign's output that are functions of its runs alone.
const char* const kIdentical[] = {"runs.csv", "summary.json"};

testutil::CommandResult campaign(const std::string& options) {
  return testutil::run_command(kAlight + kCampaign + " " +
                               options);  // options: --runs and --seed too
}

/// One machine's campaign into DIR/whole (exit status 3: some run did not land).
std::string one_machine(const std::string& dir, const std::string& options = "") {
  auto r = campaign(kRuns + options + " --jobs 2 --no-plots --out " + dir + "/whole");
  EXPECT_TRUE(r.exit_code == 0 || r.exit_code == 3) << r.exit_code << r.err;
  return dir + "/whole";
}

void expect_identical(const std::string& whole, const std::string& merged) {
  for (const char* file : kIdentical)
    EXPECT_EQ(testutil::read_file(whole + "/" + file), testutil::read_file(merged + "/" + file))
        << file;
  EXPECT_FALSE(testutil::read_file(merged + "/runs.csv").empty());
}

TEST(CampaignShards, ThreeShardsMergedWriteWhatOneMachineWrites) {
  const std::string dir = testutil::temp_dir(), whole = one_machine(dir);
  std::string shards;
  for (int i = 1; i <= 3; ++i) {
    const std::string out = dir + "/shard_" + std::to_string(i);
    auto r = campaign(kRuns + " --no-plots --shard " + std::to_string(i) + "/3 --out " + out);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    shards += " " + out;
  }
  // Each shard flew its own run, and only the first the extra flight.
  EXPECT_TRUE(fs::exists(dir + "/shard_2/runs/run_0001.json"));
  EXPECT_FALSE(fs::exists(dir + "/shard_2/runs/run_0000.json"));
  EXPECT_FALSE(fs::exists(dir + "/shard_2/blackout.csv"));
  auto r =
      testutil::run_command(kAlight + " campaign merge" + shards + " --out " + dir + "/merged");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  expect_identical(whole, dir + "/merged");
  EXPECT_TRUE(fs::exists(dir + "/merged/runs/run_0002.json"));
  for (const char* png : {"touchdown_scatter.png", "landing_history.png", "blackout_altitude.png"})
    EXPECT_GT(fs::file_size(dir + "/merged/" + png), 10000u) << png;
  // Wall and CPU time are kept apart, and add up over the shards.
  auto timing = nlohmann::json::parse(testutil::read_file(dir + "/merged/timing.json"));
  EXPECT_EQ(timing["shards"].size(), 3u);
  EXPECT_GT(timing["realtime_factor"].get<double>(), 1.0);
  fs::remove_all(dir);
}

TEST(CampaignShards, MergeRefusesShardsOfAnotherCampaignMissingOrTwice) {
  const std::string dir = testutil::temp_dir();
  const std::string quick = "--no-plots --no-extra ";
  for (const auto& [seed, shard] : {std::pair{"11", "1"}, {"11", "2"}, {"12", "2"}}) {
    auto r = campaign(quick + "--runs 2 --seed " + seed + " --shard " + shard + "/2 --out " + dir +
                      "/s" + seed + "_" + shard);
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  fs::copy(dir + "/s11_1", dir + "/copy_1", fs::copy_options::recursive);
  fs::create_directories(dir + "/unfinished");
  const std::string merge = kAlight + " campaign merge ", out = " --out " + dir + "/m";
  EXPECT_EQ(
      testutil::unexpected_refusals(
          {
              {merge + dir + "/s11_1 " + dir + "/s12_2" + out,
               dir + "/s12_2: a shard of another campaign: seed 12 here, 11 in " + dir + "/s11_1"},
              {merge + dir + "/s11_1" + out, "campaign of " + dir + "/s11_1: shard 2/2 missing"},
              {merge + dir + "/s11_1 " + dir + "/copy_1 " + dir + "/s11_2" + out,
               dir + "/copy_1: shard 1/2 again (also " + dir + "/s11_1)"},
              {merge + dir + "/s11_1 " + dir + "/unfinished" + out,
               dir + "/unfinished: no campaign.json: not a campaign's output, or its campaign did "
                     "not finish"},
          },
          1),
      "");
  // A shard of another size of campaign, and one whose report has gone.
  auto other = campaign(quick + "--runs 4 --seed 11 --shard 2/2 --out " + dir + "/other_2");
  ASSERT_EQ(other.exit_code, 0) << other.err;
  fs::remove(dir + "/s11_2/runs/run_0001.json");
  EXPECT_EQ(testutil::unexpected_refusals(
                {
                    {merge + dir + "/s11_1 " + dir + "/other_2" + out,
                     "a shard of another campaign: runs 4 here, 2 in"},
                    {merge + dir + "/s11_1 " + dir + "/s11_2" + out,
                     dir + "/s11_2/runs/run_0001.json: missing, but the run wrote it"},
                },
                1),
            "");
  EXPECT_EQ(testutil::unexpected_refusals({
                {kAlight + kCampaign + kRuns + " --shard 0/2 --out " + dir + "/x",
                 "--shard: '0/2' is not I/N with 1 <= I <= N"},
                {kAlight + kCampaign + kRuns + " --shard 2 --out " + dir + "/x",
                 "--shard: '2' is not I/N"},
                {kAlight + kCampaign + kRuns + " --shard 1/4 --out " + dir + "/x",
                 "--shard: 4 shards of 3 runs would leave shards without a run"},
            }),
            "");
  EXPECT_FALSE(fs::exists(dir + "/x")) << "nothing may start";
  fs::remove_all(dir);
}

TEST(CampaignShards, GnuParallelFliesTheShardsAsTheDocsSay) {
  if (testutil::run_command("command -v parallel").exit_code != 0)
    GTEST_SKIP() << "GNU parallel (Debian: parallel) not installed";
  // With each run's camera and fault drawn too: their columns come from the shards' records.
  const std::string drawn = " --imaging degraded --faults imu_spike,imu_dropout";
  const std::string dir = testutil::temp_dir(), whole = one_machine(dir, drawn);
  // docs/campaigns.md's command line, with this campaign's options (without
  // --halt: a run that does not land makes its shard exit 3).
  auto r = testutil::run_command("parallel --jobs 2 " + kAlight + kCampaign + kRuns + drawn +
                                 " --jobs 1 --no-plots --shard {}/3 --out " + dir +
                                 "/shard_{} ::: 1 2 3; " + kAlight + " campaign merge " + dir +
                                 "/shard_* --no-plots --out " + dir + "/merged");
  ASSERT_TRUE(r.exit_code == 0 || r.exit_code == 3) << r.err << r.out;
  expect_identical(whole, dir + "/merged");
  EXPECT_NE(testutil::read_file(dir + "/merged/runs.csv").find(",imu_dropout,\"drop:"),
            std::string::npos);
  fs::remove_all(dir);
}

TEST(CampaignShards, ASlurmJobArrayAndItsMergeJobWriteWhatOneMachineWrites) {
  for (const char* tool : {"slurmctld", "slurmd", "sbatch", "unshare"})
    if (testutil::run_command(std::string("command -v ") + tool).exit_code != 0)
      GTEST_SKIP() << tool << " not found (Debian packages slurm-wlm, util-linux)";
  const std::string dir = testutil::temp_dir(), whole = one_machine(dir);
  const std::string scripts = ALIGHT_SOURCE_DIR "/scripts/slurm";
  // The docs' submission, in a one-node Slurm of the test's own; it waits
  // until the queue is empty (the merge job last), at most two minutes.
  const std::string job =
      "cd " + dir + " && ALIGHT=" + kAlight + " bash " + scripts + "/campaign.sbatch --submit 3 " +
      dir + "/slurm" + kCampaign.substr(std::string(" campaign").size()) + kRuns +
      " && for i in $(seq 240); do squeue -h | grep -q . || exit 0; sleep 0.5; done; exit 1";
  auto r =
      testutil::run_command(scripts + "/local-slurm " + dir + "/cluster bash -c '" + job + "'");
  if (r.exit_code == 77) GTEST_SKIP() << r.err;
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out
                            << testutil::read_file(dir + "/cluster/slurmctld.log");
  EXPECT_NE(r.out.find("shards: job"), std::string::npos) << r.out;
  expect_identical(whole, dir + "/slurm");
  EXPECT_TRUE(fs::exists(dir + "/slurm/shard_3/campaign.json"));
  EXPECT_TRUE(fs::exists(dir + "/slurm/touchdown_scatter.png")) << "the merge job draws the plots";
  fs::remove_all(dir);
}

}  // namespace
