// Trials of an experiment (vkc/io/trials.hpp): Wilson intervals against published values, the command line, shards
// that partition the trials, resuming, merging and the summary.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include "vkc/io/trials.hpp"

namespace {

std::filesystem::path freshFolder(const std::string& name) {
  const auto p = std::filesystem::temp_directory_path() / ("vkc_test_trials_" + name);
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p);
  return p;
}

vkc::TrialOptions parse(std::vector<std::string> args) {
  std::vector<char*> argv;
  static std::vector<std::string> keep;
  keep = std::move(args);
  for (auto& a : keep) argv.push_back(a.data());
  return vkc::parseTrialArguments(static_cast<int>(argv.size()), argv.data(), "default_out", 4, {{"tries", "1"}});
}

std::vector<vkc::TrialKey> allTrials() {
  std::vector<vkc::TrialKey> t;
  for (const char* c : {"door", "drawer"})
    for (int s = 0; s < 5; ++s)
      for (const char* m : {"A", "B"}) t.push_back({c, m, s});
  return t;
}

// A deterministic fake trial: method A succeeds on even starts, B always; the effort is start + 1.
std::vector<std::string> fakeTrial(const vkc::TrialKey& k) {
  const bool ok = k.method == "B" || k.start % 2 == 0;
  return {ok ? "1" : "0", std::to_string(k.start + 1), "reason, with a comma"};
}

const std::vector<std::string> kColumns = {"success", "effort", "reason"};

}  // namespace

TEST_CASE("wilsonInterval matches the published 95 % intervals", "[trials]") {
  // Newcombe (1998), Table I: 0/10 -> [0, 0.2775]; Brown, Cai & DasGupta (2001): 5/10 -> [0.2366, 0.7634]
  auto [lo0, hi0] = vkc::wilsonInterval(0, 10);
  CHECK(lo0 == 0.0);
  CHECK(hi0 == Approx(0.2775).margin(1e-4));
  auto [lo5, hi5] = vkc::wilsonInterval(5, 10);
  CHECK(lo5 == Approx(0.2366).margin(1e-4));
  CHECK(hi5 == Approx(0.7634).margin(1e-4));
  // symmetric: k/n and (n-k)/n mirror each other; n = 0 gives [0, 1]
  auto [a, b] = vkc::wilsonInterval(12, 50);
  auto [c, d] = vkc::wilsonInterval(38, 50);
  CHECK(a == Approx(1.0 - d).margin(1e-12));
  CHECK(b == Approx(1.0 - c).margin(1e-12));
  CHECK(vkc::wilsonInterval(0, 0) == std::make_pair(0.0, 1.0));
  CHECK_THROWS_WITH(vkc::wilsonInterval(11, 10), Catch::Contains("0 <= successes <= trials"));
}

TEST_CASE("meanAndStdDev is the sample mean and standard deviation", "[trials]") {
  auto [m, sd] = vkc::meanAndStdDev({2, 4, 4, 4, 5, 5, 7, 9});
  CHECK(m == Approx(5.0));
  CHECK(sd == Approx(std::sqrt(32.0 / 7.0)));
  CHECK(vkc::meanAndStdDev({3.0}).second == 0.0);
  CHECK(std::isnan(vkc::meanAndStdDev({}).first));
}

TEST_CASE("parseTrialArguments reads the options and names a bad one", "[trials]") {
  const vkc::TrialOptions o = parse({"prog", "out", "--starts", "50", "--shard", "2/3", "--tries", "4", "--fresh"});
  CHECK(o.output == "out");
  CHECK(o.starts == 50);
  CHECK(o.shard_index == 1);
  CHECK(o.shard_count == 3);
  CHECK(o.fresh);
  CHECK_FALSE(o.merge_only);
  CHECK(o.settings.at("tries") == "4");
  const vkc::TrialOptions d = parse({"prog"});
  CHECK(d.output == "default_out");
  CHECK(d.starts == 4);
  CHECK(d.settings.at("tries") == "1");
  CHECK_THROWS_WITH(parse({"prog", "--shard", "4/3"}), Catch::Contains("--shard") && Catch::Contains("[1, 3]"));
  CHECK_THROWS_WITH(parse({"prog", "--shard", "2"}), Catch::Contains("is not i/N"));
  CHECK_THROWS_WITH(parse({"prog", "--starts", "x"}), Catch::Contains("--starts: 'x' is not an integer"));
  CHECK_THROWS_WITH(parse({"prog", "--startz", "3"}), Catch::Contains("--startz: unknown option") &&
                                                          Catch::Contains("--tries"));
  CHECK_THROWS_WITH(parse({"prog", "--tries"}), Catch::Contains("expected a value"));
  CHECK_THROWS_WITH(parse({"prog", "a", "b"}), Catch::Contains("'b'"));
}

TEST_CASE("shards partition the trials; merging them equals one unsharded run", "[trials]") {
  const auto dir = freshFolder("shards");
  vkc::TrialOptions o;
  o.quiet = true;
  o.output = dir / "one";
  CHECK(vkc::runTrials(o, "exp", kColumns, allTrials(), fakeTrial) == 20);
  const vkc::TrialTable one = vkc::readTrials(o.output, "exp", kColumns);
  REQUIRE(one.rows.size() == 20);

  std::set<std::string> seen;
  int ran = 0;
  for (int i = 0; i < 3; ++i) {
    vkc::TrialOptions s = o;
    s.output = dir / "sharded";
    s.shard_index = i;
    s.shard_count = 3;
    ran += vkc::runTrials(s, "exp", kColumns, allTrials(), fakeTrial);
    CHECK(std::filesystem::exists(vkc::trialCsvPath(s, "exp")));
  }
  CHECK(ran == 20);
  const vkc::TrialTable merged = vkc::readTrials(dir / "sharded", "exp", kColumns);
  REQUIRE(merged.rows.size() == 20);
  for (std::size_t r = 0; r < 20; ++r) {
    CHECK(merged.rows[r].key.condition == one.rows[r].key.condition);
    CHECK(merged.rows[r].key.start == one.rows[r].key.start);
    CHECK(merged.rows[r].values == one.rows[r].values);
  }
  CHECK(merged.rows[0].values[2] == "reason, with a comma");  // quoted and read back
}

TEST_CASE("runTrials resumes from its CSV and --fresh starts over", "[trials]") {
  const auto dir = freshFolder("resume");
  vkc::TrialOptions o;
  o.quiet = true;
  o.output = dir;
  const std::vector<vkc::TrialKey> all = allTrials();
  const std::vector<vkc::TrialKey> first(all.begin(), all.begin() + 7);
  CHECK(vkc::runTrials(o, "exp", kColumns, first, fakeTrial) == 7);
  int calls = 0;
  auto counting = [&](const vkc::TrialKey& k) {
    ++calls;
    return fakeTrial(k);
  };
  CHECK(vkc::runTrials(o, "exp", kColumns, allTrials(), counting) == 13);  // only the 13 missing ones
  CHECK(calls == 13);
  CHECK(vkc::readTrials(dir, "exp", kColumns).rows.size() == 20);
  CHECK(vkc::runTrials(o, "exp", kColumns, allTrials(), counting) == 0);
  o.fresh = true;
  CHECK(vkc::runTrials(o, "exp", kColumns, first, fakeTrial) == 7);
  CHECK(vkc::readTrials(dir, "exp", kColumns).rows.size() == 7);
}

TEST_CASE("a trial CSV with another header, a bad row or a duplicate trial is named", "[trials]") {
  const auto dir = freshFolder("bad");
  std::ofstream(dir / "exp.csv") << "condition,method,start,success\ndoor,A,0,1\n";
  vkc::TrialOptions o;
  o.quiet = true;
  o.output = dir;
  CHECK_THROWS_WITH(vkc::runTrials(o, "exp", kColumns, allTrials(), fakeTrial),
                    Catch::Contains("exp.csv', line 1") && Catch::Contains("--fresh"));
  std::ofstream(dir / "exp.csv") << "condition,method,start,success,effort,reason\ndoor,A,0,1,2\n";
  CHECK_THROWS_WITH(vkc::readTrials(dir, "exp", kColumns), Catch::Contains("line 2: 5 fields, expected 6"));
  std::ofstream(dir / "exp.csv") << "condition,method,start,success,effort,reason\ndoor,A,x,1,2,r\n";
  CHECK_THROWS_WITH(vkc::readTrials(dir, "exp", kColumns), Catch::Contains("start 'x'"));
  std::ofstream(dir / "exp.csv") << "condition,method,start,success,effort,reason\ndoor,A,0,1,2,r\n";
  std::ofstream(dir / "exp.shard-1-of-2.csv") << "condition,method,start,success,effort,reason\ndoor,A,0,1,2,r\n";
  CHECK_THROWS_WITH(vkc::readTrials(dir, "exp", kColumns), Catch::Contains("(door, A, 0) is already"));
  auto wrong = [](const vkc::TrialKey&) { return std::vector<std::string>{"1"}; };
  vkc::TrialOptions f = o;
  f.fresh = true;
  CHECK_THROWS_WITH(vkc::runTrials(f, "exp", kColumns, allTrials(), wrong),
                    Catch::Contains("gave 1 values, expected 3"));
}

TEST_CASE("summarizeTrials counts successes, intervals and statistics per condition and method", "[trials]") {
  const auto dir = freshFolder("summary");
  vkc::TrialOptions o;
  o.quiet = true;
  o.output = dir;
  vkc::runTrials(o, "exp", kColumns, allTrials(), fakeTrial);
  const auto sum = vkc::summarizeTrials(vkc::readTrials(dir, "exp", kColumns), "success", {"effort"}, {});
  REQUIRE(sum.size() == 4);  // (door, A), (door, B), (drawer, A), (drawer, B)
  CHECK(sum[0].key.condition == "door");
  CHECK(sum[0].key.method == "A");
  CHECK(sum[0].trials == 5);
  CHECK(sum[0].successes == 3);  // starts 0, 2, 4
  CHECK(sum[0].rate_low == Approx(vkc::wilsonInterval(3, 5).first));
  CHECK(std::get<0>(sum[0].stats.at("effort")) == Approx(3.0));  // efforts 1, 3, 5 of the successes
  CHECK(std::get<1>(sum[0].stats.at("effort")) == Approx(2.0));
  CHECK(sum[1].successes == 5);
  CHECK(std::get<0>(sum[1].stats.at("effort")) == Approx(3.0));  // 1..5
  const std::string md = vkc::trialsMarkdown(sum, {{"effort", "effort", false}}, {{{"door", "A"}, "48 %"}});
  CHECK_THAT(md, Catch::Contains("| door | A | 3/5 | 60 % [23, 88] % | 3.00 ± 2.00 | 48 % |"));
  CHECK_THAT(md, Catch::Contains("| drawer | B | 5/5 | 100 % [57, 100] % | 3.00 ± 1.58 | - |"));
  CHECK_THROWS_WITH(vkc::summarizeTrials(vkc::readTrials(dir, "exp", kColumns), "success", {"efort"}, {}),
                    Catch::Contains("no column 'efort'"));
  CHECK_THROWS_WITH(vkc::summarizeTrials(vkc::readTrials(dir, "exp", kColumns), "effort", {}, {}),
                    Catch::Contains("expected 0 or 1"));
}

TEST_CASE("writeTrialSummaryCsv writes rates and statistics; shardRunDone stops a shard before the summary",
          "[trials]") {
  const auto dir = freshFolder("summary_csv");
  vkc::TrialOptions o;
  o.quiet = true;
  o.output = dir;
  vkc::runTrials(o, "exp", kColumns, allTrials(), fakeTrial);
  const auto sum = vkc::summarizeTrials(vkc::readTrials(dir, "exp", kColumns), "success", {"effort"}, {});
  vkc::writeTrialSummaryCsv(dir / "summary.csv", sum, {"effort"});
  std::ifstream in(dir / "summary.csv");
  std::string header, first;
  std::getline(in, header);
  std::getline(in, first);
  CHECK(header == "condition,method,trials,successes,rate,rate_low,rate_high,effort_mean,effort_sd");
  CHECK(first == "door,A,5,3,0.6," + vkc::trialField(vkc::wilsonInterval(3, 5).first) + "," +
                     vkc::trialField(vkc::wilsonInterval(3, 5).second) + ",3,2");
  CHECK_THROWS_WITH(vkc::writeTrialSummaryCsv(dir / "x.csv", sum, {"time"}), Catch::Contains("no statistic 'time'"));
  CHECK(vkc::trialField(0.1234567) == "0.123457");
  vkc::TrialOptions shard = o;
  shard.shard_count = 2;
  CHECK(vkc::shardRunDone(shard));
  shard.merge_only = true;
  CHECK_FALSE(vkc::shardRunDone(shard));
  CHECK_FALSE(vkc::shardRunDone(o));
}

TEST_CASE("trialSetting and trialSettingList read a program's own settings and name a bad one", "[trials]") {
  vkc::TrialOptions o;
  o.settings = {{"tries", "4"}, {"bad", "4x"}, {"methods", "VKC,B1"}, {"wrong", "VKC,B3"}, {"empty", ""}};
  CHECK(vkc::trialSetting(o, "tries", 1, 100) == 4.0);
  CHECK_THROWS_WITH(vkc::trialSetting(o, "bad", 1, 100), Catch::Contains("--bad: '4x' is not a number in [1, 100]"));
  CHECK_THROWS_WITH(vkc::trialSetting(o, "tries", 5, 100), Catch::Contains("[5, 100]"));
  CHECK(vkc::trialSettingList(o, "methods", {"VKC", "B1", "B2"}) == std::vector<std::string>{"VKC", "B1"});
  CHECK_THROWS_WITH(vkc::trialSettingList(o, "wrong", {"VKC", "B1", "B2"}),
                    Catch::Contains("--wrong: 'B3' is not one of VKC, B1, B2"));
  CHECK_THROWS_WITH(vkc::trialSettingList(o, "empty", {"VKC"}), Catch::Contains("expected a list of VKC"));
}
