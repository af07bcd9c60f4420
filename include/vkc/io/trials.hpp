/// @file
/// @brief Trials of a planning experiment (the paper's Sec. IV): run them in shards, resume from their CSV, merge
/// the shards, and summarize them with 95 % Wilson intervals, mean ± standard deviation and a Markdown table with
/// the paper's figure beside ours.
///
/// An experiment is a list of trials, each a (condition, method, start) triple: condition is the scenario or task,
/// method the planner or initialization, start the index of a seeded start. A program lists its trials and gives a
/// function that runs one; runTrials() runs the ones of its shard that its CSV does not hold yet, appending one row
/// per trial (flushed, so an interrupted run loses at most the trial it was in) and printing a progress line.
/// readTrials() reads every shard's CSV of a folder back; summarizeTrials() and trialsMarkdown() give the table.
#pragma once

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "vkc/core/exceptions.hpp"
#include "vkc/io/csv.hpp"

namespace vkc {

/// @brief How an experiment program runs its trials (parseTrialArguments() reads them from the command line).
struct TrialOptions {
  std::filesystem::path output;  ///< the folder of the CSV files, the table and the pictures
  int starts = 4;                ///< seeded starts per condition (`--starts N`)
  int shard_index = 0;           ///< this process's shard, 0-based (`--shard i/N` gives i - 1)
  int shard_count = 1;           ///< number of shards (`--shard i/N`)
  bool merge_only = false;       ///< `--merge`: run no trial, only read every shard's CSV and write the table
  bool fresh = false;            ///< `--fresh`: start the CSV over instead of resuming from it
  bool quiet = false;            ///< `--quiet`: no progress line per trial
  std::map<std::string, std::string> settings;  ///< the program's own `--key value` pairs (see parseTrialArguments())
};

/// @brief One trial's identity.
struct TrialKey {
  std::string condition;  ///< scenario or task (no comma, no line break)
  std::string method;     ///< planner or initialization (no comma, no line break)
  int start = 0;          ///< index of the seeded start, 0-based
  /// @brief Order by condition, method, start.
  /// @param o the other key.
  /// @return true if this key comes first.
  bool operator<(const TrialKey& o) const {
    return std::tie(condition, method, start) < std::tie(o.condition, o.method, o.start);
  }
};

/// @brief One trial's outcome: the values of the program's columns (TrialTable::columns), in order.
struct TrialRow {
  TrialKey key;                     ///< which trial
  std::vector<std::string> values;  ///< one field per value column
};

/// @brief The trials of an experiment as read back from its CSV files.
struct TrialTable {
  std::vector<std::string> columns;  ///< the value columns (the key columns condition, method, start come first)
  std::vector<TrialRow> rows;        ///< sorted by key, one per trial
  /// @brief Index of a value column.
  /// @param name the column's name.
  /// @return its index in TrialRow::values.
  /// @throws InvalidArgument naming the column and the columns there are.
  std::size_t column(const std::string& name) const {
    for (std::size_t i = 0; i < columns.size(); ++i)
      if (columns[i] == name) return i;
    std::string have;
    for (const auto& c : columns) have += (have.empty() ? "" : ", ") + c;
    throw InvalidArgument("trial table: no column '" + name + "' (columns: " + have + ")");
  }
};

/// @brief Success rate with its 95 % Wilson score interval, and mean ± standard deviation of numeric columns.
struct TrialSummary {
  TrialKey key;             ///< condition and method (start unused)
  int trials = 0;           ///< trials of this condition and method
  int successes = 0;        ///< of them successful
  double rate = 0.0;        ///< successes / trials
  double rate_low = 0.0;    ///< 95 % Wilson interval, lower end
  double rate_high = 0.0;   ///< 95 % Wilson interval, upper end
  /// Per numeric column summarized: (mean, sample standard deviation, count) over the rows it was taken from.
  std::map<std::string, std::tuple<double, double, int>> stats;
};

/// @brief The Wilson score interval of a binomial proportion (E. B. Wilson, 1927): with p = k / n and z the normal
/// quantile, centre (p + z²/2n) / (1 + z²/n) and half width z / (1 + z²/n) · sqrt(p(1 - p)/n + z²/4n²). Unlike
/// the normal approximation it stays inside [0, 1] and is not empty at k = 0 or k = n.
/// @param successes k, in [0, n].
/// @param trials n >= 0 (n = 0 gives [0, 1]).
/// @param z the quantile (1.959964: 95 %).
/// @return (lower, upper).
/// @throws InvalidArgument if k or n are out of range.
inline std::pair<double, double> wilsonInterval(int successes, int trials, double z = 1.959963984540054) {
  if (trials < 0 || successes < 0 || successes > trials)
    throw InvalidArgument("wilsonInterval: successes " + std::to_string(successes) + " and trials " +
                            std::to_string(trials) + ": expected 0 <= successes <= trials");
  if (trials == 0) return {0.0, 1.0};
  const double n = trials, p = successes / n, z2 = z * z;
  const double centre = (p + z2 / (2 * n)) / (1 + z2 / n);
  const double half = z / (1 + z2 / n) * std::sqrt(p * (1 - p) / n + z2 / (4 * n * n));
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

/// @brief Mean and sample standard deviation (n - 1 in the denominator; 0 for fewer than two values).
/// @param v the values.
/// @return (mean, standard deviation); (NaN, NaN) if v is empty.
inline std::pair<double, double> meanAndStdDev(const std::vector<double>& v) {
  if (v.empty()) return {std::nan(""), std::nan("")};
  double mean = 0.0;
  for (double x : v) mean += x;
  mean /= static_cast<double>(v.size());
  double ss = 0.0;
  for (double x : v) ss += (x - mean) * (x - mean);
  return {mean, v.size() > 1 ? std::sqrt(ss / static_cast<double>(v.size() - 1)) : 0.0};
}

/// @brief A number as a trial's CSV field: printf's %.6g (six significant digits; "nan", "inf" as such).
/// @param v the number.
/// @return the text.
inline std::string trialField(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

/// @brief Read an experiment program's command line: `OUTPUT [--starts N] [--shard i/N] [--merge] [--fresh]
/// [--quiet] [--KEY VALUE ...]`, where KEY is one of `setting_names` (their defaults are `defaults`).
/// @param argc, argv the command line.
/// @param default_output the folder if none is given.
/// @param default_starts starts per condition if `--starts` is not given.
/// @param defaults the program's own settings and their default values.
/// @return the options.
/// @throws InvalidArgument naming the argument and what was expected (an unknown `--key`, a bad number, a
/// shard outside 1..N).
inline TrialOptions parseTrialArguments(int argc, char** argv, const std::string& default_output, int default_starts,
                                        const std::map<std::string, std::string>& defaults = {}) {
  TrialOptions o;
  o.output = default_output;
  o.starts = default_starts;
  o.settings = defaults;
  auto integer = [](const std::string& arg, const std::string& text, long lo, long hi) {
    char* end = nullptr;
    const long v = std::strtol(text.c_str(), &end, 10);
    if (text.empty() || *end != '\0' || v < lo || v > hi)
      throw InvalidArgument("argument " + arg + ": '" + text + "' is not an integer in [" + std::to_string(lo) +
                              ", " + std::to_string(hi) + "]");
    return static_cast<int>(v);
  };
  bool have_output = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw InvalidArgument("argument " + a + ": expected a value after it");
      return argv[++i];
    };
    if (a == "--starts") {
      o.starts = integer(a, value(), 0, 1000000);
    } else if (a == "--shard") {
      const std::string v = value();
      const auto slash = v.find('/');
      if (slash == std::string::npos) throw InvalidArgument("argument --shard: '" + v + "' is not i/N");
      o.shard_count = integer(a, v.substr(slash + 1), 1, 100000);
      o.shard_index = integer(a, v.substr(0, slash), 1, o.shard_count) - 1;
    } else if (a == "--merge") {
      o.merge_only = true;
    } else if (a == "--fresh") {
      o.fresh = true;
    } else if (a == "--quiet") {
      o.quiet = true;
    } else if (a.rfind("--", 0) == 0) {
      const std::string key = a.substr(2);
      if (!defaults.count(key)) {
        std::string known = "--starts, --shard, --merge, --fresh, --quiet";
        for (const auto& [k, v] : defaults) known += ", --" + k;
        throw InvalidArgument("argument " + a + ": unknown option (known: " + known + ")");
      }
      o.settings[key] = value();
    } else if (!have_output) {
      o.output = a;
      have_output = true;
    } else {
      throw InvalidArgument("argument '" + a + "': expected one output folder and --options");
    }
  }
  return o;
}

/// @brief A program's own setting (`--KEY VALUE`, see parseTrialArguments()) as a number in [lo, hi].
/// @param options the parsed options (the key must be one of the program's settings).
/// @param key the setting's name.
/// @param lo, hi the range.
/// @return the value.
/// @throws InvalidArgument naming `--KEY`, its text and the range when it is not such a number.
inline double trialSetting(const TrialOptions& options, const std::string& key, double lo, double hi) {
  const std::string& text = options.settings.at(key);
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || !(v >= lo && v <= hi))
    throw InvalidArgument("argument --" + key + ": '" + text + "' is not a number in [" + trialField(lo) + ", " +
                          trialField(hi) + "]");
  return v;
}

/// @brief A program's own setting (`--KEY A,B,...`) as a list of names, each one of `allowed`.
/// @param options the parsed options (the key must be one of the program's settings).
/// @param key the setting's name.
/// @param allowed the names it may hold.
/// @return the names, in the order given.
/// @throws InvalidArgument naming `--KEY`, the unknown name and the allowed ones (or an empty list).
inline std::vector<std::string> trialSettingList(const TrialOptions& options, const std::string& key,
                                                 const std::vector<std::string>& allowed) {
  std::vector<std::string> out;
  std::stringstream ss(options.settings.at(key));
  std::string known;
  for (const auto& a : allowed) known += (known.empty() ? "" : ", ") + a;
  for (std::string m; std::getline(ss, m, ',');) {
    if (std::find(allowed.begin(), allowed.end(), m) == allowed.end())
      throw InvalidArgument("argument --" + key + ": '" + m + "' is not one of " + known);
    out.push_back(m);
  }
  if (out.empty()) throw InvalidArgument("argument --" + key + ": expected a list of " + known);
  return out;
}

/// @brief The CSV file of one shard: `<experiment>.csv` for an unsharded run, `<experiment>.shard-i-of-N.csv`
/// otherwise (i 1-based).
/// @param options the run's options.
/// @param experiment the experiment's name (a file name stem).
/// @return the path in `options.output`.
inline std::filesystem::path trialCsvPath(const TrialOptions& options, const std::string& experiment) {
  if (options.shard_count == 1) return options.output / (experiment + ".csv");
  return options.output / (experiment + ".shard-" + std::to_string(options.shard_index + 1) + "-of-" +
                           std::to_string(options.shard_count) + ".csv");
}

namespace detail {

inline std::string trialHeader(const std::vector<std::string>& columns) {
  std::string h = "condition,method,start";
  for (const auto& c : columns) h += "," + detail::csvField(c);
  return h;
}

// Read one trial CSV (its header must be `header`), adding its rows to `rows`; a trial already there is an error.
inline void readTrialCsv(const std::filesystem::path& path, const std::string& header, std::size_t value_columns,
                         std::map<TrialKey, std::vector<std::string>>& rows) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw RuntimeError("trial CSV '" + path.string() + "': cannot be opened");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::vector<std::string> lines = detail::csvLines(ss.str());
  if (lines.empty()) return;
  if (lines[0] != header)
    throw RuntimeError("trial CSV '" + path.string() + "', line 1: the header is '" + lines[0] +
                            "', expected '" + header + "' (written by another version of the program? use --fresh)");
  for (std::size_t ln = 1; ln < lines.size(); ++ln) {
    if (lines[ln].empty()) continue;
    std::vector<std::string> f;
    const std::string err = detail::csvSplit(lines[ln], f);
    const std::string where = "trial CSV '" + path.string() + "', line " + std::to_string(ln + 1);
    if (!err.empty()) throw RuntimeError(where + ": " + err);
    if (f.size() != value_columns + 3)
      throw RuntimeError(where + ": " + std::to_string(f.size()) + " fields, expected " +
                              std::to_string(value_columns + 3));
    char* end = nullptr;
    const long start = std::strtol(f[2].c_str(), &end, 10);
    if (f[2].empty() || *end != '\0' || start < 0)
      throw RuntimeError(where + ": start '" + f[2] + "' is not an index >= 0");
    TrialKey key{f[0], f[1], static_cast<int>(start)};
    if (rows.count(key))
      throw RuntimeError(where + ": trial (" + f[0] + ", " + f[1] + ", " + f[2] +
                              ") is already in another row or shard file");
    rows[key] = std::vector<std::string>(f.begin() + 3, f.end());
  }
}

}  // namespace detail

/// @brief Run the trials of this process's shard that its CSV does not hold yet (trial k of `trials` belongs to
/// shard k mod N), appending a row per trial to trialCsvPath() and flushing it; prints a progress line per trial
/// (trial i/n, elapsed, estimated time left) unless `options.quiet`. With `options.merge_only` it runs nothing.
/// @tparam RunTrial callable `std::vector<std::string>(const TrialKey&)`: the trial's values, one per column.
/// @param options the run's options.
/// @param experiment the experiment's name (the CSV's file name stem).
/// @param columns the value columns' names.
/// @param trials every trial of the experiment, in a fixed order (the same in every shard).
/// @param run runs one trial.
/// @return the number of trials run by this call.
/// @throws RuntimeError if the CSV has another header or a malformed row; InvalidArgument if `run` gives the wrong
/// number of values.
template <class RunTrial>
int runTrials(const TrialOptions& options, const std::string& experiment, const std::vector<std::string>& columns,
              const std::vector<TrialKey>& trials, RunTrial&& run) {
  if (options.merge_only) return 0;
  std::filesystem::create_directories(options.output);
  const std::filesystem::path path = trialCsvPath(options, experiment);
  const std::string header = detail::trialHeader(columns);
  std::map<TrialKey, std::vector<std::string>> done;
  if (!options.fresh && std::filesystem::exists(path)) detail::readTrialCsv(path, header, columns.size(), done);
  const bool new_file = options.fresh || !std::filesystem::exists(path) || std::filesystem::file_size(path) == 0;
  std::ofstream csv(path, new_file ? std::ios::trunc : std::ios::app);
  if (!csv) throw RuntimeError("trial CSV '" + path.string() + "': cannot be written");
  if (new_file) csv << header << "\n" << std::flush;
  std::vector<const TrialKey*> todo;
  for (std::size_t k = 0; k < trials.size(); ++k)
    if (static_cast<int>(k % static_cast<std::size_t>(options.shard_count)) == options.shard_index &&
        !done.count(trials[k]))
      todo.push_back(&trials[k]);
  if (!options.quiet && !done.empty())
    std::printf("[%s] resuming: %zu trials already in %s, %zu to run\n", experiment.c_str(), done.size(),
                path.string().c_str(), todo.size());
  const auto t0 = std::chrono::steady_clock::now();
  int ran = 0;
  for (const TrialKey* key : todo) {
    const std::vector<std::string> values = run(*key);
    if (values.size() != columns.size())
      throw InvalidArgument("runTrials: trial (" + key->condition + ", " + key->method + ", " +
                              std::to_string(key->start) + ") gave " + std::to_string(values.size()) +
                              " values, expected " + std::to_string(columns.size()));
    csv << detail::csvField(key->condition) << "," << detail::csvField(key->method) << "," << key->start;
    for (const auto& v : values) csv << "," << detail::csvField(v);
    csv << "\n" << std::flush;
    ++ran;
    if (!options.quiet) {
      const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const double left = elapsed / ran * static_cast<double>(todo.size() - static_cast<std::size_t>(ran));
      std::printf("[%s] trial %d/%zu (%s, %s, start %d): elapsed %.0f s, about %.0f s left\n", experiment.c_str(),
                  ran, todo.size(), key->condition.c_str(), key->method.c_str(), key->start, elapsed, left);
      std::fflush(stdout);
    }
  }
  return ran;
}

/// @brief Read back every CSV of an experiment in a folder: `<experiment>.csv` and all its shard files (the merge
/// step of a sharded run).
/// @param folder the folder.
/// @param experiment the experiment's name.
/// @param columns the value columns' names (every file's header must match).
/// @return the trials, sorted by key.
/// @throws RuntimeError if a file has another header or a malformed row, or a trial is in two rows.
inline TrialTable readTrials(const std::filesystem::path& folder, const std::string& experiment,
                             const std::vector<std::string>& columns) {
  std::vector<std::filesystem::path> files;
  if (std::filesystem::is_directory(folder))
    for (const auto& e : std::filesystem::directory_iterator(folder)) {
      const std::string name = e.path().filename().string();
      if (name == experiment + ".csv" ||
          (name.rfind(experiment + ".shard-", 0) == 0 && name.size() > 4 && name.substr(name.size() - 4) == ".csv"))
        files.push_back(e.path());
    }
  std::sort(files.begin(), files.end());
  std::map<TrialKey, std::vector<std::string>> rows;
  const std::string header = detail::trialHeader(columns);
  for (const auto& f : files) detail::readTrialCsv(f, header, columns.size(), rows);
  TrialTable t;
  t.columns = columns;
  for (auto& [k, v] : rows) t.rows.push_back({k, std::move(v)});
  return t;
}

/// @brief Summarize trials per (condition, method): the success rate of column `success` ("1" success, "0" not)
/// with its 95 % Wilson interval, and mean ± standard deviation of numeric columns: `over_successes` over the
/// successful trials (efforts), `over_all` over all trials (planning time).
/// @param table the trials.
/// @param success the 0/1 success column.
/// @param over_successes numeric columns summarized over the successful trials.
/// @param over_all numeric columns summarized over all trials.
/// @return one summary per (condition, method), sorted by condition, then method.
/// @throws InvalidArgument naming a missing column or a field that is not a number (or not 0/1).
inline std::vector<TrialSummary> summarizeTrials(const TrialTable& table, const std::string& success,
                                                 const std::vector<std::string>& over_successes,
                                                 const std::vector<std::string>& over_all) {
  const std::size_t s = table.column(success);
  std::map<std::pair<std::string, std::string>, std::vector<const TrialRow*>> groups;
  std::vector<std::pair<std::string, std::string>> order;
  for (const auto& r : table.rows) {
    auto g = std::make_pair(r.key.condition, r.key.method);
    if (!groups.count(g)) order.push_back(g);
    groups[g].push_back(&r);
  }
  auto number = [&](const TrialRow& r, std::size_t c) {
    double v = 0.0;
    if (!detail::csvParseNumber(r.values[c], v))
      throw InvalidArgument("trial (" + r.key.condition + ", " + r.key.method + ", " +
                              std::to_string(r.key.start) + "), column '" + table.columns[c] + "': '" + r.values[c] +
                              "' is not a number");
    return v;
  };
  std::vector<TrialSummary> out;
  for (const auto& g : order) {
    TrialSummary sum;
    sum.key = {g.first, g.second, 0};
    std::vector<const TrialRow*> ok;
    for (const TrialRow* r : groups[g]) {
      const std::string& f = r->values[s];
      if (f != "0" && f != "1")
        throw InvalidArgument("trial (" + g.first + ", " + g.second + ", " + std::to_string(r->key.start) +
                                "), column '" + success + "': '" + f + "', expected 0 or 1");
      ++sum.trials;
      if (f == "1") ++sum.successes, ok.push_back(r);
    }
    sum.rate = sum.trials > 0 ? static_cast<double>(sum.successes) / sum.trials : 0.0;
    std::tie(sum.rate_low, sum.rate_high) = wilsonInterval(sum.successes, sum.trials);
    auto stat = [&](const std::string& name, const std::vector<const TrialRow*>& rows) {
      const std::size_t c = table.column(name);
      std::vector<double> v;
      for (const TrialRow* r : rows) v.push_back(number(*r, c));
      const auto [m, sd] = meanAndStdDev(v);
      sum.stats[name] = {m, sd, static_cast<int>(v.size())};
    };
    for (const auto& c : over_successes) stat(c, ok);
    for (const auto& c : over_all) stat(c, groups[g]);
    out.push_back(std::move(sum));
  }
  return out;
}

/// @brief Write summaries as CSV (for plotting): `condition, method, trials, successes, rate, rate_low, rate_high`,
/// then `<statistic>_mean, <statistic>_sd` for each statistic (empty fields where it was taken over no trial).
/// @param path the file (overwritten).
/// @param summaries from summarizeTrials().
/// @param statistics the summarized columns to write, in order (each must be in every summary).
/// @throws RuntimeError if the file cannot be written; InvalidArgument naming a statistic a summary lacks.
inline void writeTrialSummaryCsv(const std::filesystem::path& path, const std::vector<TrialSummary>& summaries,
                                 const std::vector<std::string>& statistics) {
  std::ofstream f(path);
  if (!f) throw RuntimeError("trial summary '" + path.string() + "': cannot be written");
  f << "condition,method,trials,successes,rate,rate_low,rate_high";
  for (const auto& c : statistics) f << "," << c << "_mean," << c << "_sd";
  f << "\n";
  const auto num = trialField;
  for (const auto& s : summaries) {
    f << detail::csvField(s.key.condition) << "," << detail::csvField(s.key.method) << "," << s.trials << ","
      << s.successes << "," << num(s.rate) << "," << num(s.rate_low) << "," << num(s.rate_high);
    for (const auto& c : statistics) {
      const auto it = s.stats.find(c);
      if (it == s.stats.end())
        throw InvalidArgument("writeTrialSummaryCsv: (" + s.key.condition + ", " + s.key.method +
                              ") has no statistic '" + c + "'");
      if (std::get<2>(it->second) == 0)
        f << ",,";
      else
        f << "," << num(std::get<0>(it->second)) << "," << num(std::get<1>(it->second));
    }
    f << "\n";
  }
  if (!f) throw RuntimeError("trial summary '" + path.string() + "': write failed");
}

/// @brief Whether a program should stop after runTrials() instead of summarizing: a shard run without `--merge`
/// (the other shards may still be running). Prints what to run next.
/// @param options the run's options.
/// @return true for a shard run that is done.
inline bool shardRunDone(const TrialOptions& options) {
  if (options.shard_count == 1 || options.merge_only) return false;
  std::printf("shard %d/%d done; run once more with --merge (and the same --starts) for the table\n",
              options.shard_index + 1, options.shard_count);
  return true;
}

/// @brief A column of trialsMarkdown(): a statistic of summarizeTrials() as mean ± sd, or (`percent`) the mean of a
/// 0/1 column as a percentage (a second success criterion).
struct TrialColumn {
  std::string header;     ///< the column's header
  std::string statistic;  ///< the summarized column's name
  bool percent = false;   ///< print the mean as "48 %" instead of "mean ± sd"
};

/// @brief A summary as Markdown table rows: `| condition | method | k/n | rate [low, high] | mean ± sd ... | paper |`.
/// @param summaries from summarizeTrials().
/// @param columns the further columns, in order; a statistic not in a summary (or taken over no trial) prints "-".
/// @param paper the paper's figure per (condition, method) (empty: "-").
/// @param precision digits after the point of the mean ± sd columns.
/// @return the table (header, separator, rows), each line ending in a line break.
inline std::string trialsMarkdown(const std::vector<TrialSummary>& summaries,
                                  const std::vector<TrialColumn>& columns,
                                  const std::map<std::pair<std::string, std::string>, std::string>& paper,
                                  int precision = 2) {
  std::ostringstream md;
  md << "| condition | method | success | rate [95 % Wilson] |";
  for (const auto& c : columns) md << " " << c.header << " |";
  md << " paper |\n|---|---|---|---|";
  for (std::size_t i = 0; i < columns.size(); ++i) md << "---|";
  md << "---|\n";
  char buf[128];
  for (const auto& s : summaries) {
    std::snprintf(buf, sizeof buf, "%d/%d | %.0f %% [%.0f, %.0f] %%", s.successes, s.trials, 100 * s.rate,
                  100 * s.rate_low, 100 * s.rate_high);
    md << "| " << s.key.condition << " | " << s.key.method << " | " << buf << " |";
    for (const auto& c : columns) {
      const auto it = s.stats.find(c.statistic);
      if (it == s.stats.end() || std::get<2>(it->second) == 0) {
        md << " - |";
        continue;
      }
      if (c.percent)
        std::snprintf(buf, sizeof buf, "%.0f %%", 100 * std::get<0>(it->second));
      else
        std::snprintf(buf, sizeof buf, "%.*f ± %.*f", precision, std::get<0>(it->second), precision,
                      std::get<1>(it->second));
      md << " " << buf << " |";
    }
    const auto p = paper.find({s.key.condition, s.key.method});
    md << " " << (p == paper.end() || p->second.empty() ? "-" : p->second) << " |\n";
  }
  return md.str();
}

}  // namespace vkc
