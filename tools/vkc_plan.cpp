// vkc_plan: plan one task of a scene file and write what came out (documented on docs/vkc_plan.md, page vkc_plan).
//
//   vkc_plan SCENE.json TASK OUTDIR [--start x,y,yaw | --samples N] [--seed S] [--time-limit SEC]
//
// Loads the scene (vkc::loadScene()), plans the task's action list (vkc::sceneTaskActions(), vkc::planSequence(),
// which validates the joined trajectory) from the task's nominal start, the given start or N seeded starts, and
// writes into OUTDIR: TASK_trajectory_K.csv per start K (vkc::writeTrajectoryCsv()), TASK_summary.csv (one line per
// start) and TASK.svg (the scene from above with every start's base path, vkc::TopDownSvg).
// Exit status: 0 every start succeeded, 1 a plan failed, 2 bad input (arguments, scene file, task name, output).
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "vkc/io/csv.hpp"
#include "vkc/planning/task_plan.hpp"
#include "vkc/scenes/scene_file.hpp"
#include "vkc/viz/svg.hpp"

namespace {

namespace fs = std::filesystem;

const char* const kUsage =
    "usage: vkc_plan SCENE.json TASK OUTDIR [--start x,y,yaw | --samples N] [--seed S] [--time-limit SEC]";

const char* const kHelp =
    "Plan a task of a scene file (format \"vkc-scene 1\"), validate it and write CSV files and a picture.\n"
    "\n"
    "  SCENE.json         the scene file (e.g. models/scenes/door_room.json)\n"
    "  TASK               one of the scene's tasks (e.g. open_door)\n"
    "  OUTDIR             output folder (created if needed)\n"
    "  --start x,y,yaw    plan from this base start (m, m, rad) instead of the task's nominal start\n"
    "  --samples N        plan from N starts drawn from the task's start region instead (seeded, collision-free);\n"
    "                     each sample also draws the objects that have a pose_region (sampleObjectPoses)\n"
    "  --seed S           seed of --samples (default 1)\n"
    "  --time-limit SEC   planner time limit of each stage in seconds (default 10)\n"
    "  --help             this text\n"
    "\n"
    "Writes OUTDIR/TASK_trajectory_K.csv (the joined trajectory of start K = 1, 2, ...; the rows planned so far if\n"
    "the plan failed), OUTDIR/TASK_summary.csv (one line per start: status, reason, planning time, metrics) and\n"
    "OUTDIR/TASK.svg (the scene from above and each start's base path).\n"
    "Exit status: 0 every start succeeded, 1 a plan failed, 2 bad input.\n"
    "The shipped models are found as vkc::modelsDirectory() says (set VKC_MODELS_DIR to override).\n";

/// Bad input: exit status 2 with this message.
struct BadInput {
  std::string message;
  bool usage = false;  // print the usage line after the message
};

/// What the command line asks for.
struct Options {
  std::string scene_file, task, out_dir;
  std::optional<Eigen::Vector3d> start;
  int samples = 0;  // 0: no sampling
  unsigned int seed = 1;
  double time_limit = 10.0;
};

/// One planned start.
struct Run {
  Eigen::Vector3d start;
  std::string kind;  // "nominal", "given" or "sample"
  vkc::SequenceResult result;
  std::string trajectory_file;  // empty if no rows were planned
  vkc::Scene scene;             // the scene it is planned in (a sample also draws the objects with a pose_region)
};

[[noreturn]] void badArgument(const std::string& what) { throw BadInput{"vkc_plan: bad argument " + what, true}; }

/// A whole string as a finite double (no trailing characters).
std::optional<double> parseNumber(const std::string& s) {
  if (s.empty()) return std::nullopt;
  std::istringstream in(s);
  in.imbue(std::locale::classic());
  double v = 0.0;
  in >> v;
  if (in.fail() || !in.eof() || !std::isfinite(v)) return std::nullopt;
  return v;
}

/// A whole string as an integer in [lo, hi].
std::optional<long long> parseInteger(const std::string& s, long long lo, long long hi) {
  if (s.empty() || s.find_first_not_of("0123456789-") != std::string::npos) return std::nullopt;
  errno = 0;
  char* end = nullptr;
  const long long v = std::strtoll(s.c_str(), &end, 10);
  if (errno != 0 || *end != '\0' || v < lo || v > hi) return std::nullopt;
  return v;
}

/// "x,y,yaw" as three finite numbers.
Eigen::Vector3d parseStart(const std::string& s) {
  std::vector<std::string> fields(1);
  for (const char c : s) {
    if (c == ',') fields.emplace_back();
    else fields.back() += c;
  }
  std::vector<double> v;
  for (const std::string& f : fields)
    if (const std::optional<double> x = parseNumber(f)) v.push_back(*x);
  if (fields.size() != 3 || v.size() != 3) badArgument("'--start " + s + "': expected x,y,yaw (three numbers: m, m, rad)");
  return {v[0], v[1], v[2]};
}

/// Apply one option and its value.
void applyOption(Options& o, const std::string& name, const std::string& value) {
  const std::string arg = "'" + name + " " + value + "'";
  if (name == "--start") {
    o.start = parseStart(value);
  } else if (name == "--samples") {
    const auto n = parseInteger(value, 1, 100000);
    if (!n) badArgument(arg + ": expected a whole number of starts >= 1");
    o.samples = static_cast<int>(*n);
  } else if (name == "--seed") {
    const auto s = parseInteger(value, 0, 4294967295LL);
    if (!s) badArgument(arg + ": expected a whole number in [0, 4294967295]");
    o.seed = static_cast<unsigned int>(*s);
  } else if (name == "--time-limit") {
    const auto t = parseNumber(value);
    if (!t || !(*t > 0.0)) badArgument(arg + ": expected a time in seconds > 0");
    o.time_limit = *t;
  } else {
    badArgument("'" + name + "': unknown option");
  }
}

/// The command line (--help prints the help and returns nullopt).
std::optional<Options> parseArguments(int argc, char** argv) {
  Options o;
  std::vector<std::string> positional;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      std::printf("%s\n\n%s", kUsage, kHelp);
      return std::nullopt;
    }
    if (a.size() < 2 || a.compare(0, 2, "--") != 0) {
      positional.push_back(a);
      continue;
    }
    const std::string::size_type eq = a.find('=');
    if (eq != std::string::npos) {
      applyOption(o, a.substr(0, eq), a.substr(eq + 1));
    } else if (a == "--start" || a == "--samples" || a == "--seed" || a == "--time-limit") {
      if (i + 1 >= argc) badArgument("'" + a + "': needs a value");
      applyOption(o, a, argv[++i]);
    } else {
      badArgument("'" + a + "': unknown option");
    }
  }
  if (positional.size() < 3)
    badArgument(std::string("'") + (positional.empty() ? "SCENE.json" : positional.size() == 1 ? "TASK" : "OUTDIR") +
                "': missing (SCENE.json TASK OUTDIR are required)");
  if (positional.size() > 3) badArgument("'" + positional[3] + "': one argument too many");
  if (o.start && o.samples > 0) badArgument("'--start' with '--samples': give one of them");
  o.scene_file = positional[0];
  o.task = positional[1];
  o.out_dir = positional[2];
  return o;
}

/// A folder holding the shipped models (it contains husky_ur5e.urdf).
bool holdsModels(const fs::path& dir) {
  std::error_code ec;
  return fs::is_regular_file(dir / "husky_ur5e.urdf", ec);
}

/// An installed vkc_plan (bin/) finds the installed models (share/vkc/models) when the built-in lookup of
/// vkc::modelsDirectory() fails (its compile-time folder is the source tree's): VKC_MODELS_DIR is set to them.
void findInstalledModels() {
  if (const char* env = std::getenv("VKC_MODELS_DIR"); env != nullptr && env[0] != '\0') return;
  try {
    (void)vkc::modelsDirectory();
    return;
  } catch (const std::exception&) {
  }
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return;
  const fs::path installed = exe.parent_path().parent_path() / "share" / "vkc" / "models";
  if (holdsModels(installed)) ::setenv("VKC_MODELS_DIR", installed.string().c_str(), 1);
}

/// The scene file; its loader's message as is if it cannot be read.
vkc::Scene loadSceneFile(const std::string& path) {
  try {
    return vkc::loadScene(path);
  } catch (const std::exception& e) {
    throw BadInput{e.what(), false};
  }
}

/// The task, or bad input listing the scene's tasks.
const vkc::SceneTask& findTask(const vkc::Scene& scene, const Options& o) {
  for (const vkc::SceneTask& t : scene.tasks)
    if (t.name == o.task) return t;
  std::string list;
  for (const vkc::SceneTask& t : scene.tasks) list += "\n  " + t.name + (t.description.empty() ? "" : ": " + t.description);
  throw BadInput{"vkc_plan: scene '" + scene.name + "' (" + o.scene_file + ") has no task '" + o.task +
                     "'; its tasks are:" + list,
                 false};
}

/// The starts to plan from, each with its kind.
std::vector<Run> chooseStarts(const vkc::Scene& scene, const vkc::SceneTask& task, const Options& o) {
  std::vector<Run> runs;
  if (o.start) {
    runs.push_back({*o.start, "given", {}, {}, scene});
  } else if (o.samples > 0) {
    for (const Eigen::Vector3d& s : vkc::sampleStarts(scene, task.name, o.samples, o.seed)) {
      const unsigned int k = static_cast<unsigned int>(runs.size());
      runs.push_back({s, "sample", {}, {}, vkc::sampleObjectPoses(scene, o.seed + 1000u * (k + 1))});
    }
  } else {
    runs.push_back({task.start.nominal, "nominal", {}, {}, scene});
  }
  return runs;
}

/// A reason on one line (line breaks become " | ").
std::string oneLine(const std::string& s) {
  std::string out;
  for (const char c : s) {
    if (c == '\r') continue;
    out += c == '\n' ? std::string(" | ") : std::string(1, c);
  }
  return out;
}

/// A failure's reason, one indented line per line of it (empty lines left out).
void printReason(const std::string& reason) {
  std::istringstream in(reason);
  std::string line;
  const char* head = "    reason: ";
  while (std::getline(in, line)) {
    if (line.find_first_not_of(" \r") == std::string::npos) continue;
    std::printf("%s%s\n", head, line.c_str());
    head = "            ";
  }
}

/// OUTDIR, created; bad input if it cannot be.
fs::path makeOutputFolder(const std::string& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir))
    throw BadInput{"vkc_plan: cannot create the output folder '" + dir + "'" + (ec ? ": " + ec.message() : ""), false};
  return dir;
}

/// Remove the task's trajectory files of an earlier run (TASK_trajectory_*.csv), so that OUTDIR holds this run's.
void removeOldTrajectories(const fs::path& out, const std::string& task) {
  const std::string prefix = task + "_trajectory_";
  std::vector<fs::path> old;
  for (const fs::directory_entry& e : fs::directory_iterator(out)) {
    const std::string name = e.path().filename().string();
    if (e.is_regular_file() && name.size() > prefix.size() + 4 && name.compare(0, prefix.size(), prefix) == 0 &&
        name.compare(name.size() - 4, 4, ".csv") == 0)
      old.push_back(e.path());
  }
  for (const fs::path& p : old) fs::remove(p);
}

/// The summary: one line per start.
void writeSummary(const fs::path& path, const std::vector<Run>& runs) {
  std::ofstream f(path);
  if (!f) throw vkc::RuntimeError("cannot write '" + path.string() + "'");
  f.imbue(std::locale::classic());
  f.precision(10);
  f << "start,kind,start_x,start_y,start_yaw,status,success,reason,planning_time,base_effort,arm_effort,waypoints,"
       "trajectory_file\n";
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const Run& r = runs[k];
    const vkc::SequenceResult& s = r.result;
    f << k + 1 << ',' << r.kind << ',' << r.start.x() << ',' << r.start.y() << ',' << r.start.z() << ','
      << vkc::toString(s.status) << ',' << (s.status == vkc::PlanStatus::Success) << ','
      << vkc::detail::csvField(oneLine(s.reason)) << ','
      << s.planning_time << ',' << s.metrics.base_effort << ',' << s.metrics.arm_effort << ',' << s.trajectory.rows()
      << ',' << r.trajectory_file << '\n';
  }
  if (!f) throw vkc::RuntimeError("cannot write '" + path.string() + "'");
}

/// The picture: the scene's obstacles, the objects and the robot's base at the first start (the objects also, as
/// outlines, where the first plan left them), every start's base path (green: success, red: failure) and its number.
void writePicture(const fs::path& path, const vkc::Scene& scene, const std::vector<Run>& runs,
                  const std::string& task) {
  vkc::TopDownSvg svg(60.0);
  svg.setTitle(task + ": base paths of " + std::to_string(runs.size()) + " start" + (runs.size() == 1 ? "" : "s"));
  const vkc::SequenceSetup setup = vkc::setupSequence(scene, runs.front().start);
  svg.addObstacles(setup.scene.obstacles, {"#555555", "#bbbbbb", 1.0, 1.0});
  const vkc::VkcState& st = setup.scene.state;
  std::vector<std::string> links;
  for (const vkc::VkcObject& o : st.objects) links.insert(links.end(), o.links.begin(), o.links.end());
  svg.addLinkFootprints(st.model, st.q.transpose(), links, 1, {"#8c564b", "#e0c9b0", 0.8, 1.0}, "objects at the start");
  svg.addLinkFootprints(st.model, st.q.transpose(), {st.base_link}, 1, {"#1f77b4", "#c6dbef", 0.8, 1.0},
                        "robot base, first start");
  const vkc::VkcState& end = runs.front().result.final_state;
  if (end.q.size() > 0 && end.q.size() == end.model.nq())
    svg.addLinkFootprints(end.model, end.q.transpose(), links, 1, {"#8c564b", "none", 0.5, 1.0},
                          "objects after the first plan");
  bool legend_ok = false, legend_failed = false;
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const Eigen::MatrixXd& T = runs[k].result.trajectory;
    std::vector<Eigen::Vector2d> p;
    for (Eigen::Index t = 0; t < T.rows(); ++t) p.emplace_back(T(t, 0), T(t, 1));
    const bool ok = runs[k].result.status == vkc::PlanStatus::Success;
    bool& first = ok ? legend_ok : legend_failed;
    if (!p.empty())
      svg.addPath(p, {ok ? "#2ca02c" : "#d62728", "none", 1.0, 2.0, ok ? "" : "6,4"},
                  first ? "" : (ok ? "base path (validated)" : "base path (failed)"));
    if (!p.empty()) first = true;
    svg.addLabel(runs[k].start.head<2>(), std::to_string(k + 1));
  }
  svg.write(path.string());
}

/// Plan every start, print one line each and write its trajectory; the written files are appended to `files`.
bool planStarts(const vkc::Scene& scene, const vkc::SceneTask& task, const Options& o, const fs::path& out,
                std::vector<Run>& runs, std::vector<std::string>& files) {
  vkc::PlannerOptions options;
  options.time_limit = o.time_limit;
  bool all_ok = true;
  for (std::size_t k = 0; k < runs.size(); ++k) {
    Run& r = runs[k];
    r.result = vkc::planSequence(vkc::setupSequence(r.scene, r.start), vkc::sceneTaskActions(r.scene, task.name),
                                 options);
    const vkc::SequenceResult& s = r.result;
    const bool ok = s.status == vkc::PlanStatus::Success;
    all_ok = all_ok && ok;
    std::printf("  start %zu (%s: x %.3f, y %.3f, yaw %.3f): %s in %.2f s, %ld waypoints, base %.2f m, arm %.2f rad\n",
                k + 1, r.kind.c_str(), r.start.x(), r.start.y(), r.start.z(), vkc::toString(s.status),
                s.planning_time, static_cast<long>(s.trajectory.rows()), s.metrics.base_effort, s.metrics.arm_effort);
    for (std::size_t i = 0; i < scene.objects.size(); ++i) {
      const vkc::SceneObject& moved = r.scene.objects[i];
      if (!moved.pose_region || r.kind != "sample") continue;
      const Eigen::Isometry3d& T = moved.pose;
      std::printf("    '%s' drawn at x %.3f, y %.3f, yaw %.3f\n", moved.name.c_str(), T.translation().x(),
                  T.translation().y(), std::atan2(T.linear()(1, 0), T.linear()(0, 0)));
    }
    if (!ok) printReason(s.reason);
    if (s.trajectory.rows() == 0) continue;
    r.trajectory_file = task.name + "_trajectory_" + std::to_string(k + 1) + ".csv";
    vkc::writeTrajectoryCsv((out / r.trajectory_file).string(), s.joint_names, s.trajectory);
    files.push_back((out / r.trajectory_file).string());
  }
  return all_ok;
}

/// The whole program but for the top-level error handling; returns the exit status.
int run(int argc, char** argv) {
  const std::optional<Options> o = parseArguments(argc, argv);
  if (!o) return 0;
  findInstalledModels();
  const vkc::Scene scene = loadSceneFile(o->scene_file);
  const vkc::SceneTask& task = findTask(scene, *o);
  const std::vector<vkc::Action> actions = vkc::sceneTaskActions(scene, task.name);
  const fs::path out = makeOutputFolder(o->out_dir);
  std::printf("vkc_plan: scene '%s' (%s), task '%s':", scene.name.c_str(), o->scene_file.c_str(), task.name.c_str());
  for (std::size_t k = 0; k < actions.size(); ++k)
    std::printf("%s %s", k == 0 ? "" : ",", vkc::describe(actions[k]).c_str());
  std::printf("\n");
  std::vector<Run> runs = chooseStarts(scene, task, *o);
  if (runs.empty()) {
    std::printf("  no collision-free start found in task '%s''s start region in 1000 draws (seed %u)\n",
                task.name.c_str(), o->seed);
    return 1;
  }
  if (o->samples > 0 && static_cast<int>(runs.size()) < o->samples)
    std::printf("  only %zu collision-free starts of %d found in 1000 draws (seed %u)\n", runs.size(), o->samples,
                o->seed);
  removeOldTrajectories(out, task.name);
  std::vector<std::string> files;
  const bool all_ok = planStarts(scene, task, *o, out, runs, files);
  writeSummary(out / (task.name + "_summary.csv"), runs);
  files.push_back((out / (task.name + "_summary.csv")).string());
  writePicture(out / (task.name + ".svg"), runs.front().scene, runs, task.name);
  files.push_back((out / (task.name + ".svg")).string());
  int ok = 0;
  for (const Run& r : runs) ok += r.result.status == vkc::PlanStatus::Success;
  std::printf("%d of %zu start(s) succeeded; wrote:\n", ok, runs.size());
  for (const std::string& f : files) std::printf("  %s\n", f.c_str());
  return all_ok ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const BadInput& e) {
    std::fflush(stdout);
    std::fprintf(stderr, "%s\n", e.message.c_str());
    if (e.usage) std::fprintf(stderr, "%s\n(vkc_plan --help says more)\n", kUsage);
    return 2;
  } catch (const std::exception& e) {
    std::fflush(stdout);
    std::fprintf(stderr, "vkc_plan: error: %s\n", e.what());
    return 2;
  } catch (...) {
    std::fflush(stdout);
    std::fprintf(stderr, "vkc_plan: error: an unknown exception\n");
    return 2;
  }
}
