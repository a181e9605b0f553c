#include "app/sweep.hpp"

#include <fcntl.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <sstream>
#include <thread>

#include "config/assets.hpp"
#include "config/overrides.hpp"
#include "config/yaml_map.hpp"
#include "engine/scene.hpp"
#include "engine/plots.hpp"
#include "engine/telemetry.hpp"  // write_file_atomically

namespace dronesim::sweep {
namespace fs = std::filesystem;
namespace {

/// The metrics of each drone that sweep.csv gathers from summary.json, in column order.
const std::vector<std::string> kDroneMetrics = {"final_error_m",   "rms_error_m",          "max_error_m", "overshoot_pct", "rise_time_s",
                                                "settling_time_s", "steady_state_error_m", "crashed",     "collisions"};
/// And of the swarm (scenes with more than one drone).
const std::vector<std::string> kSwarmMetrics = {"min_separation_m", "collisions", "crashed"};

[[noreturn]] void fail_arg(int column, const std::string& field, const std::string& what) {
  throw InputError("command-line", 1, column, field, what);
}

struct ParsedSet {
  std::string key;  ///< as given
  KeyPath path;
  std::vector<YAML::Node> values;
  std::vector<std::string> texts;  ///< each value as compact YAML, for names and columns
  int column = 1;
};

/// A node as one line of flow YAML ("[4, 4, 6]", "1.5").
std::string flow_text(const YAML::Node& n) {
  YAML::Emitter e;
  e.SetSeqFormat(YAML::Flow);
  e.SetMapFormat(YAML::Flow);
  e << n;
  return e.c_str();
}

ParsedSet parse_set(const SetArg& arg) {
  ParsedSet s;
  s.column = arg.column;
  const std::size_t eq = arg.text.find('=');
  if (eq == std::string::npos || eq == 0) {
    fail_arg(arg.column, "--set", "expected KEY=VALUES, e.g. world.wind.velocity=[[0,0,0],[1.5,0,0]]");
  }
  s.key = arg.text.substr(0, eq);
  const std::string values = arg.text.substr(eq + 1);
  std::string error;
  s.path = parse_key_path(s.key, error);
  if (!error.empty()) fail_arg(arg.column, "--set " + s.key, error);
  YAML::Node parsed;
  try {
    parsed = YAML::Load(values);
  } catch (const YAML::Exception& e) {
    fail_arg(arg.column, "--set " + s.key, "the values are not YAML: " + e.msg);
  }
  if (!parsed.IsDefined() || parsed.IsNull()) fail_arg(arg.column, "--set " + s.key, "no values after '='");
  if (parsed.IsSequence()) {
    for (const YAML::Node& v : parsed) s.values.push_back(v);
  } else {
    s.values.push_back(parsed);
  }
  if (s.values.empty()) fail_arg(arg.column, "--set " + s.key, "an empty list of values");
  for (const YAML::Node& v : s.values) s.texts.push_back(flow_text(v));
  return s;
}

/// Model paths (not names) made absolute, since a variant lives in another folder.
void absolute_models(YAML::Node root, const fs::path& scene_dir) {
  for (const char* list : {"drones", "groups"}) {
    YAML::Node l = root[list];
    if (!l.IsSequence()) continue;
    for (std::size_t k = 0; k < l.size(); ++k) {
      if (!l[k].IsMap()) continue;
      YAML::Node m = l[k]["model"];
      if (!m.IsScalar()) continue;
      const std::string model = m.Scalar();
      if ((model.ends_with(".yaml") || model.find('/') != std::string::npos) && fs::path(model).is_relative()) {
        l[k]["model"] = (scene_dir / model).lexically_normal().string();
      }
    }
  }
}

std::string variant_id(std::size_t i) {
  std::string id = std::to_string(i);
  return std::string(id.size() < 4 ? 4 - id.size() : 0, '0') + id;
}

std::string read_file(const fs::path& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

std::string this_program() {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string("dronesim") : self.string();
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) {
    if (c == '"') q += '"';
    q += (c == '\n' || c == '\r') ? ' ' : c;
  }
  return q + "\"";
}

/// A number exactly as it round-trips (shortest form).
std::string exact(double v) {
  std::string s;
  append_number(s, v);
  return s;
}

std::string json_cell(const nlohmann::json& v) {
  if (v.is_null()) return "";
  if (v.is_boolean()) return v.get<bool>() ? "1" : "0";
  if (v.is_number_integer() || v.is_number_unsigned()) return v.dump();
  if (v.is_number_float()) return exact(v.get<double>());
  if (v.is_string()) return v.get<std::string>();
  if (v.is_array()) return std::to_string(v.size());  // e.g. the swarm's crashed drones: how many
  return v.dump();
}

/// The metric names --metric accepts: a drone metric (worst over the drones), DRONE.METRIC, or
/// swarm.METRIC. Returns "" or what is wrong.
std::string check_metric(const std::string& metric, const std::vector<std::string>& drones) {
  const auto known = [](const std::vector<std::string>& list, const std::string& m) {
    return std::find(list.begin(), list.end(), m) != list.end();
  };
  const std::size_t dot = metric.rfind('.');
  const std::string name = dot == std::string::npos ? metric : metric.substr(dot + 1);
  if (dot != std::string::npos && metric.substr(0, dot) == "swarm") {
    if (!known(kSwarmMetrics, name)) return "unknown swarm metric '" + name + "' (min_separation_m, collisions, crashed)";
    return "";
  }
  if (!known(kDroneMetrics, name)) {
    const std::string near = nearest(name, kDroneMetrics);
    return "unknown metric '" + name + "'" + (near.empty() ? std::string(" (see README, Studies)") : "; did you mean '" + near + "'?");
  }
  if (dot != std::string::npos && !drones.empty() && !known(drones, metric.substr(0, dot))) {
    return "no drone named '" + metric.substr(0, dot) + "'";
  }
  return "";
}

volatile std::sig_atomic_t g_stop = 0;
volatile std::sig_atomic_t g_signals = 0;  ///< how many SIGINT / SIGTERM so far

}  // namespace

std::string shell_quote(const std::string& text) {
  std::string q = "'";
  for (char c : text) {
    if (c == '\'') {
      q += "'\\''";
    } else {
      q += c;
    }
  }
  return q + "'";
}

Plan expand(const Options& opt) {
  // The scene itself first: its own errors are its own, at its own lines.
  const YAML::Node base = load_yaml_file(opt.scene);
  const Scene base_scene = load_scene(base, opt.scene);
  std::vector<std::string> drone_names;
  for (const DroneDesc& d : base_scene.drones) drone_names.push_back(d.name);
  if (const std::string err = check_metric(opt.metric, drone_names); !err.empty()) {
    fail_arg(opt.columns.metric, "--metric", err);
  }
  const fs::path scene_dir = fs::absolute(opt.scene).parent_path();

  std::vector<ParsedSet> sets;
  std::set<std::string> seen;
  for (const SetArg& a : opt.sets) {
    sets.push_back(parse_set(a));
    if (!seen.insert(sets.back().key).second) fail_arg(a.column, "--set " + sets.back().key, "the key is swept twice");
  }
  std::size_t count = opt.seeds.empty() ? 1 : opt.seeds.size();
  for (const ParsedSet& s : sets) {
    if (count * s.values.size() > kMaxVariants) {
      fail_arg(s.column, "--set " + s.key, "more than " + std::to_string(kMaxVariants) + " variants in all");
    }
    count *= s.values.size();
  }

  Plan plan;
  plan.scene = fs::absolute(opt.scene).lexically_normal().string();
  for (const ParsedSet& s : sets) plan.keys.push_back(s.key);

  // Each variant is validated by the scene loader itself, as it will be written.
  const auto build = [&](const std::vector<std::size_t>& choice, std::size_t upto, const std::uint64_t* seed) {
    YAML::Node root = YAML::Clone(base);
    for (std::size_t k = 0; k < upto; ++k) {
      if (const std::string err = set_at_path(root, sets[k].path, sets[k].values[choice[k]]); !err.empty()) {
        fail_arg(sets[k].column, "--set " + sets[k].key, err);
      }
    }
    if (seed) root["seed"] = *seed;
    absolute_models(root, scene_dir);
    YAML::Emitter e;
    e << root;
    return std::string(e.c_str()) + "\n";
  };
  const auto valid = [&](const std::string& yaml, std::string* why) {
    try {
      (void)load_scene(YAML::Load(yaml), opt.scene);
      return true;
    } catch (const InputError& e) {
      if (why) *why = e.field() + ": " + e.message();
      return false;
    } catch (const YAML::Exception& e) {
      if (why) *why = "not YAML once written: " + e.msg;
      return false;
    }
  };

  std::vector<std::size_t> choice(sets.size(), 0);
  const std::size_t n_seeds = std::max<std::size_t>(1, opt.seeds.size());
  for (std::size_t v = 0; v < count; ++v) {
    // Mixed radix, the first --set varying slowest and the seed fastest.
    std::size_t rest = v / n_seeds;
    for (std::size_t k = sets.size(); k-- > 0;) {
      choice[k] = rest % sets[k].values.size();
      rest /= sets[k].values.size();
    }
    Variant var;
    var.id = variant_id(v);
    for (std::size_t k = 0; k < sets.size(); ++k) var.values.push_back(sets[k].texts[choice[k]]);
    const std::uint64_t* seed = nullptr;
    if (!opt.seeds.empty()) {
      var.has_seed = true;
      var.seed = opt.seeds[v % n_seeds];
      seed = &var.seed;
    }
    var.yaml = build(choice, sets.size(), seed);
    std::string why;
    if (!valid(var.yaml, &why)) {
      // Blame the first --set after which the scene no longer loads.
      for (std::size_t k = 1; k <= sets.size(); ++k) {
        std::string why_k;
        if (!valid(build(choice, k, nullptr), &why_k)) {
          fail_arg(sets[k - 1].column, "--set " + sets[k - 1].key,
                   "the value " + sets[k - 1].texts[choice[k - 1]] + " makes the scene invalid: " + why_k);
        }
      }
      fail_arg(sets.empty() ? 1 : sets.back().column, sets.empty() ? "--seeds" : "--set " + sets.back().key,
               "variant " + var.id + " is not a valid scene: " + why);
    }
    plan.variants.push_back(std::move(var));
  }
  plan.drone_ticks = static_cast<double>(base_scene.drones.size()) * base_scene.duration * base_scene.world.physics_hz *
                     static_cast<double>(plan.variants.size());
  return plan;
}

namespace {

std::string variant_file_text(const Plan& plan, const Variant& v) {
  std::string header = "# dronesim sweep: variant " + v.id + " of " + plan.scene + "\n";
  for (std::size_t k = 0; k < plan.keys.size(); ++k) header += "#   " + plan.keys[k] + " = " + v.values[k] + "\n";
  if (v.has_seed) header += "#   seed = " + std::to_string(v.seed) + "\n";
  return header + v.yaml;
}

nlohmann::json plan_json(const Plan& plan, const Options& opt) {
  nlohmann::json j;
  j["scene"] = plan.scene;
  j["keys"] = plan.keys;
  j["seeds"] = !opt.seeds.empty();
  j["metric"] = opt.metric;
  j["variants"] = nlohmann::json::array();
  for (const Variant& v : plan.variants) {
    nlohmann::json o = {{"id", v.id}, {"values", v.values}};
    if (v.has_seed) o["seed"] = v.seed;
    j["variants"].push_back(o);
  }
  return j;
}

std::string job_line(const fs::path& dir, const std::string& program, const std::string& assets, const Variant& v) {
  std::string line = "cd " + shell_quote(dir.string()) + " && ";
  if (!assets.empty()) line += "DRONESIM_ASSETS=" + shell_quote(assets) + " ";
  // The runs share the host's cores already (a job per core): each a single thread, unless the
  // caller's environment says otherwise (a World uses two threads from 512 drones by default).
  line += "DRONESIM_THREADS=${DRONESIM_THREADS:-1} ";
  line += shell_quote(program) + " run variants/" + v.id + ".yaml --out runs/" + v.id + " >logs/" + v.id + ".txt 2>&1";
  return line;
}

std::string slurm_script(const fs::path& dir, const Plan& plan, int limit) {
  const std::string d = dir.string();
  std::string s = "#!/bin/bash\n";
  s += "# The dronesim sweep of " + plan.scene + " as a Slurm job array: task i runs line i+1 of jobs.txt\n";
  s += "# (variant i). Submit with `sbatch " + d + "/sweep.sbatch`; when it is done,\n";
  s += "# `dronesim sweep --gather " + d + "` builds sweep.csv and sweep.png.\n";
  s += "#SBATCH --job-name=dronesim-sweep\n";
  s += "#SBATCH --array=0-" + std::to_string(plan.variants.size() - 1) + "%" + std::to_string(limit) + "\n";
  s += "#SBATCH --ntasks=1\n#SBATCH --cpus-per-task=1\n";
  s += "#SBATCH --output=" + d + "/logs/slurm-%A_%a.out\n";
  s += "set -euo pipefail\n";
  s += ": \"${SLURM_ARRAY_TASK_ID:?submit this with sbatch (or set SLURM_ARRAY_TASK_ID)}\"\n";
  s += "job=$(sed -n \"$((SLURM_ARRAY_TASK_ID + 1))p\" " + shell_quote(d + "/jobs.txt") + ")\n";
  s += "if [ -z \"$job\" ]; then echo \"no variant $SLURM_ARRAY_TASK_ID in " + d + "/jobs.txt\" >&2; exit 2; fi\n";
  s += "exec bash -c \"$job\"\n";
  return s;
}

/// The latest exit status of each job in a GNU parallel joblog (Seq is the jobs.txt line).
std::map<int, int> read_joblog(const fs::path& path) {
  std::map<int, int> status;
  std::ifstream f(path);
  std::string line;
  while (std::getline(f, line)) {
    std::vector<std::string> cols;
    std::stringstream ss(line);
    std::string c;
    while (std::getline(ss, c, '\t')) cols.push_back(c);
    if (cols.size() < 8) continue;
    int seq = 0, exitval = 0, signal = 0;
    if (std::from_chars(cols[0].data(), cols[0].data() + cols[0].size(), seq).ec != std::errc()) continue;  // header
    std::from_chars(cols[6].data(), cols[6].data() + cols[6].size(), exitval);
    std::from_chars(cols[7].data(), cols[7].data() + cols[7].size(), signal);
    status[seq] = signal != 0 ? 128 + signal : exitval;
  }
  return status;
}

std::string clock_text(double seconds) {
  const long s = std::lround(std::max(0.0, seconds));
  char buf[32];
  std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", s / 3600, (s / 60) % 60, s % 60);
  return buf;
}

/// The process exists and has not exited (a zombie waiting for a parent that is gone has).
bool running(pid_t pid) {
  if (kill(pid, 0) != 0) return false;
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string text;
  if (!std::getline(stat, text)) return true;  // no /proc: trust kill
  const std::size_t close = text.rfind(')');
  return close == std::string::npos || close + 2 >= text.size() || text[close + 2] != 'Z';
}

/// Runs GNU parallel over jobs.txt and reports progress from its joblog. Returns its exit status.
int run_parallel(const fs::path& dir, const Options& opt, const std::string& parallel, std::size_t total) {
  const fs::path joblog = dir / "joblog.txt";
  const std::map<int, int> before = read_joblog(joblog);
  std::size_t done_before = 0;
  for (const auto& [seq, st] : before) done_before += st == 0 ? 1 : 0;

  std::vector<std::string> args = {parallel,   "--will-cite",  "--jobs", opt.jobs > 0 ? std::to_string(opt.jobs) : std::string("100%"),
                                   "--joblog", joblog.string()};
  if (opt.resume) args.push_back("--resume-failed");
  if (!opt.hosts.empty()) {
    args.push_back("--sshloginfile");
    args.push_back(fs::absolute(opt.hosts).string());
  }
  args.push_back("-a");
  args.push_back((dir / "jobs.txt").string());
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);

  struct sigaction action {};
  action.sa_handler = [](int sig) {
    g_stop = sig;
    g_signals = g_signals + 1;
  };
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);

  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("cannot start GNU parallel");
  if (pid == 0) {
    // Its own process group: a Ctrl-C at the terminal reaches the sweep, not GNU parallel and
    // the runs, which would stop half-way; the sweep tells GNU parallel to start no more and
    // lets the running ones finish. If the sweep itself dies (SIGKILL), GNU parallel is told
    // the same (SIGHUP: GNU parallel's "complete running jobs but do not start new jobs").
    setpgid(0, 0);
    prctl(PR_SET_PDEATHSIG, SIGHUP);
    if (getppid() == 1) _exit(127);  // the sweep died before prctl took effect
    const int null = open("/dev/null", O_RDONLY);
    if (null >= 0) dup2(null, STDIN_FILENO);
    execv(argv[0], argv.data());
    _exit(127);
  }
  // The lock: who runs this sweep's jobs. A --resume while either lives is refused.
  write_file_atomically((dir / "sweep.lock").string(), std::to_string(getpid()) + "\n" + std::to_string(pid) + "\n");
  const auto start = std::chrono::steady_clock::now();
  const bool tty = isatty(STDERR_FILENO) != 0;
  std::size_t shown = static_cast<std::size_t>(-1);
  int wstatus = 0;
  int forwarded = 0;
  for (;;) {
    const pid_t w = waitpid(pid, &wstatus, WNOHANG);
    if (g_signals > forwarded) {
      // GNU parallel: SIGHUP starts no new job and lets the running ones finish (its manual,
      // "Complete running jobs but do not start new jobs"); a second Ctrl-C sends SIGTERM,
      // which stops those too (their summaries then say interrupted, and they count as failed).
      kill(pid, g_signals > 1 ? SIGTERM : SIGHUP);
      forwarded = g_signals;
    }
    const std::map<int, int> now = read_joblog(joblog);
    std::size_t ok = 0, failed = 0;
    for (const auto& [seq, st] : now) (st == 0 ? ok : failed) += 1;
    const std::size_t finished = ok + failed;
    if (opt.progress && (finished != shown || w == pid)) {
      const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      const std::size_t this_run = finished > done_before ? finished - done_before : 0;
      std::string eta = "ETA --:--:--";
      if (this_run > 0 && finished < total)
        eta = "ETA " + clock_text(elapsed / static_cast<double>(this_run) * static_cast<double>(total - finished));
      if (finished >= total) eta = "in " + clock_text(elapsed);
      std::fprintf(stderr, "%ssweep: %zu/%zu done, %zu failed, %s%s", tty ? "\r" : "", ok, total, failed, eta.c_str(),
                   tty && w != pid ? "" : "\n");
      std::fflush(stderr);
      shown = finished;
    }
    if (w == pid) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  std::error_code ec;
  fs::remove(dir / "sweep.lock", ec);
  if (g_stop) return 128 + g_stop;
  return WIFEXITED(wstatus) ? WEXITSTATUS(wstatus) : 1;
}

}  // namespace

/// What a drone-tick costs on one core, for estimates (the run budget's figure).
constexpr double kSecondsPerDroneTick = 0.5e-6;

/// The --hosts file, before anything is written: a regular file whose every line (past blank ones
/// and # comments) is an ssh login as GNU parallel reads them: [N/][ssh command ][user@]host, or
/// ':' for this machine. Throws InputError at the first line that is not.
void check_hosts_file(const std::string& path) {
  check_input_file(path, 1u << 20);
  std::ifstream f(path);
  if (!f) throw InputError(path, 1, 1, "hosts", "cannot read");
  static const std::regex kLogin(R"(^(\d+/)?(([A-Za-z0-9_./=-]+ +)*)([A-Za-z0-9_.+-]+(:[^@ ]*)?@)?[A-Za-z0-9_.:\[\]-]+$)");
  std::string line;
  int n = 0, logins = 0;
  while (std::getline(f, line)) {
    ++n;
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    const auto last = line.find_last_not_of(" \t\r");
    const std::string login = line.substr(first, last - first + 1);
    if (login != ":" && !std::regex_match(login, kLogin)) {
      throw InputError(path, n, static_cast<int>(first) + 1, "hosts",
                       "not an ssh login ([N/][user@]host, or ':' for this machine): '" + login + "'");
    }
    ++logins;
  }
  if (logins == 0) throw InputError(path, 1, 1, "hosts", "no ssh login in the file");
}

int run(const Options& opt) {
  if (!opt.hosts.empty()) check_hosts_file(opt.hosts);
  std::string parallel;
  if (opt.emit.empty()) {
    parallel = find_on_path("parallel");
    if (parallel.empty()) {
      fail_arg(opt.columns.sweep, "sweep",
               "GNU parallel is not installed (Debian: apt install parallel); "
               "or write the runs with --emit jobs or --emit slurm");
    }
  }
  const fs::path dir = fs::absolute(opt.out_dir).lexically_normal();
  const bool exists = fs::exists(dir);
  if (opt.resume && !fs::exists(dir / "sweep.json")) fail_arg(opt.columns.resume, "--resume", "no sweep in " + dir.string() + " to resume");
  if (exists && !fs::is_directory(dir)) fail_arg(opt.columns.out, "--out", dir.string() + " is a file, not a folder");
  if (!opt.resume && exists && !(fs::is_directory(dir) && fs::is_empty(dir))) {
    fail_arg(opt.columns.out, "--out", dir.string() + " already holds files; give --resume to finish a sweep there, or another --out");
  }
  // Variants and jobs resolve models the same way on every host.
  const std::string found = find_asset("drones", opt.scene);
  const std::string assets = found.empty() ? std::string() : fs::absolute(found).parent_path().lexically_normal().string();
  if (!assets.empty()) setenv("DRONESIM_ASSETS", assets.c_str(), 1);

  const Plan plan = expand(opt);
  const std::string program = opt.program.empty() ? this_program() : fs::absolute(opt.program).string();

  if (opt.resume) {
    // Not beside a sweep still running there (after a SIGKILL its GNU parallel finishes the
    // runs in flight): two copies of one run would write one folder.
    if (std::ifstream lock(dir / "sweep.lock"); lock) {
      long who = 0;
      while (lock >> who) {
        if (who > 0 && running(static_cast<pid_t>(who))) {
          fail_arg(opt.columns.resume, "--resume",
                   "a sweep is still running in " + dir.string() + " (pid " + std::to_string(who) + "); wait for it to end, or remove " +
                       (dir / "sweep.lock").string() + " if that process is not the sweep's");
        }
      }
    }
    // The same sweep, or nothing: a resumed sweep must expand into the variants already there.
    for (const Variant& v : plan.variants) {
      if (read_file(dir / "variants" / (v.id + ".yaml")) != variant_file_text(plan, v)) {
        fail_arg(opt.columns.resume, "--resume",
                 "variant " + v.id + " in " + dir.string() + " differs from this expansion; resume with the same scene and --set/--seeds");
      }
    }
    if (fs::exists(dir / "variants" / (variant_id(plan.variants.size()) + ".yaml"))) {
      fail_arg(opt.columns.resume, "--resume", dir.string() + " holds more variants than this expansion");
    }
  } else {
    // Everything is written into a sibling folder first, then renamed into place at once.
    const fs::path tmp = dir.string() + ".partial-" + std::to_string(getpid());
    fs::remove_all(tmp);
    fs::create_directories(tmp / "variants");
    fs::create_directories(tmp / "runs");
    fs::create_directories(tmp / "logs");
    std::string jobs;
    for (const Variant& v : plan.variants) {
      write_file_atomically((tmp / "variants" / (v.id + ".yaml")).string(), variant_file_text(plan, v));
      jobs += job_line(dir, program, assets, v) + "\n";
    }
    write_file_atomically((tmp / "jobs.txt").string(), jobs);
    write_file_atomically((tmp / "sweep.json").string(), plan_json(plan, opt).dump(2) + "\n");
    if (opt.emit == "slurm") {
      write_file_atomically((tmp / "sweep.sbatch").string(), slurm_script(dir, plan, opt.jobs > 0 ? opt.jobs : 64));
      fs::permissions(tmp / "sweep.sbatch", fs::perms::owner_exec | fs::perms::group_exec, fs::perm_options::add);
    }
    if (exists) fs::remove(dir);
    fs::create_directories(dir.parent_path());
    fs::rename(tmp, dir);
  }
  std::printf("sweep: %zu variants of %s in %s/\n", plan.variants.size(), plan.scene.c_str(), dir.c_str());
  std::fflush(stdout);

  if (opt.emit == "slurm") {
    std::printf("sweep: submit with `sbatch %s/sweep.sbatch`, then `dronesim sweep --gather %s`\n", dir.c_str(), dir.c_str());
    return 0;
  }
  if (opt.emit == "jobs") {
    std::printf("sweep: %s/jobs.txt holds one command per variant; then `dronesim sweep --gather %s`\n", dir.c_str(), dir.c_str());
    return 0;
  }
  // What it is about to do, before it does it: a count, the parallelism, a time by the figure
  // the run budget uses (0.5 us a drone-tick on one core).
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  const double at_once = opt.jobs > 0 ? static_cast<double>(opt.jobs) : static_cast<double>(cores);
  const double cpu_seconds = plan.drone_ticks * kSecondsPerDroneTick;
  std::printf("sweep: running %zu variants, %s at a time%s: about %s of one core's time, about %s at that rate\n", plan.variants.size(),
              opt.jobs > 0 ? std::to_string(opt.jobs).c_str() : (std::to_string(cores) + " (one per core)").c_str(),
              opt.hosts.empty() ? "" : " on each host", clock_text(cpu_seconds).c_str(), clock_text(cpu_seconds / at_once).c_str());
  std::fflush(stdout);
  const int status = run_parallel(dir, opt, parallel, plan.variants.size());
  // Nothing ran at all (GNU parallel could not start a job: a host it cannot reach, say): leave
  // nothing behind but the one line, as a refused sweep does.
  if (status != 0 && status < 128 && !opt.resume && std::none_of(plan.variants.begin(), plan.variants.end(), [&](const Variant& v) {
        return fs::exists(dir / "runs" / v.id / "summary.json");
      })) {
    // (A run's summary.json is the mark of a finished run, written last.)
    fs::remove_all(dir);
    std::fprintf(stderr, "dronesim: error: sweep: no run finished (GNU parallel exit %d); %s removed\n", status, dir.c_str());
    return 1;
  }
  const int gathered = gather(dir.string(), opt.metric, false, opt.columns);
  if (status >= 128) {
    std::fprintf(stderr, "sweep: interrupted; `dronesim sweep ... --resume` runs only what is missing\n");
    return status;
  }
  return gathered;
}

namespace {

struct Row {
  std::string status;  ///< ok, failed, missing
  std::string error;
  nlohmann::json summary;
};

/// The last line with text in a run's log: the error a failed run printed.
std::string last_line(const fs::path& log) {
  std::ifstream f(log);
  std::string line, last;
  while (std::getline(f, line)) {
    if (line.find_first_not_of(" \t\r") != std::string::npos) last = line;
  }
  return last;
}

double metric_value(const nlohmann::json& summary, const std::string& metric) {
  const auto number = [](const nlohmann::json& v) {
    if (v.is_boolean()) return v.get<bool>() ? 1.0 : 0.0;
    if (v.is_array()) return static_cast<double>(v.size());
    if (v.is_number()) return v.get<double>();
    return std::nan("");
  };
  const std::size_t dot = metric.rfind('.');
  if (dot != std::string::npos && metric.substr(0, dot) == "swarm") {
    return summary.contains("swarm") ? number(summary["swarm"].value(metric.substr(dot + 1), nlohmann::json())) : std::nan("");
  }
  const std::string name = dot == std::string::npos ? metric : metric.substr(dot + 1);
  double worst = std::nan("");
  for (const nlohmann::json& d : summary["drones"]) {
    if (dot != std::string::npos && d.value("name", "") != metric.substr(0, dot)) continue;
    const double v = number(d.value(name, nlohmann::json()));
    if (std::isfinite(v) && !(worst >= v)) worst = v;  // the worst drone
  }
  return worst;
}

/// DIR/sweep.gp and its data, then sweep.png through gnuplot; returns "" or why it was not drawn.
std::string plot(const fs::path& dir, const nlohmann::json& meta, const std::vector<Row>& rows, const std::string& metric) {
  const std::vector<std::string> keys = meta["keys"].get<std::vector<std::string>>();
  const nlohmann::json& vars = meta["variants"];
  // x: the first swept value (or the seed); lines: the other swept values; band: the seeds.
  std::vector<std::string> xs;
  std::vector<std::string> lines;
  std::map<std::pair<std::size_t, std::size_t>, std::vector<double>> cells;
  for (std::size_t i = 0; i < vars.size(); ++i) {
    const std::vector<std::string> values = vars[i]["values"].get<std::vector<std::string>>();
    std::string x = keys.empty() ? std::to_string(vars[i].value("seed", 0ULL)) : values[0];
    std::string line;
    for (std::size_t k = 1; k < keys.size(); ++k) line += (k > 1 ? ", " : "") + keys[k] + " = " + values[k];
    if (std::find(xs.begin(), xs.end(), x) == xs.end()) xs.push_back(x);
    if (std::find(lines.begin(), lines.end(), line) == lines.end()) lines.push_back(line);
    const std::size_t xi = std::find(xs.begin(), xs.end(), x) - xs.begin();
    const std::size_t li = std::find(lines.begin(), lines.end(), line) - lines.begin();
    if (rows[i].status != "ok") continue;
    const double v = metric_value(rows[i].summary, metric);
    if (std::isfinite(v)) cells[{li, xi}].push_back(v);
  }
  bool numeric = true;
  std::vector<double> xnum;
  for (const std::string& x : xs) {
    double v = 0;
    const auto [end, ec] = std::from_chars(x.data(), x.data() + x.size(), v);
    numeric = numeric && ec == std::errc() && end == x.data() + x.size() && std::isfinite(v);
    xnum.push_back(v);
  }
  std::string data;
  for (std::size_t li = 0; li < lines.size(); ++li) {
    data += "# " + (lines[li].empty() ? std::string("all") : lines[li]) + "\n";
    for (std::size_t xi = 0; xi < xs.size(); ++xi) {
      const auto it = cells.find({li, xi});
      if (it == cells.end()) continue;
      const std::vector<double>& c = it->second;
      double mean = 0;
      for (double v : c) mean += v / static_cast<double>(c.size());
      data += exact(numeric ? xnum[xi] : static_cast<double>(xi)) + " " + exact(mean) + " " + exact(*std::min_element(c.begin(), c.end())) +
              " " + exact(*std::max_element(c.begin(), c.end())) + "\n";
    }
    data += "\n\n";  // a gnuplot data block per line
  }
  write_file_atomically((dir / "sweep_plot.dat").string(), data);

  const bool seeds = meta.value("seeds", false);
  std::string gp = "# Draws sweep.png from sweep_plot.dat (x, mean, min, max per block): `gnuplot sweep.gp` here.\n";
  gp += "set terminal pngcairo size 960,600 font \",11\"\nset output 'sweep.png'\n";
  gp += "set title " +
        gnuplot_string(fs::path(meta.value("scene", "")).filename().string() + ": " + metric +
                  (metric.find('.') == std::string::npos ? " (worst drone)" : "") + (seeds ? ", mean over seeds, band min to max" : "")) +
        " noenhanced\n";
  gp += "set xlabel " + gnuplot_string(keys.empty() ? std::string("seed") : keys[0]) + " noenhanced\n";
  gp += "set ylabel " + gnuplot_string(metric) + " noenhanced\nset grid\nset key below noenhanced\n";
  gp += "set offsets graph 0.05, graph 0.05, graph 0.05, graph 0.05\n";
  if (!numeric) {
    gp += "set xtics (";
    for (std::size_t xi = 0; xi < xs.size(); ++xi) gp += (xi ? ", " : "") + gnuplot_string(xs[xi]) + " " + std::to_string(xi);
    gp += ") rotate by -20\n";
  }
  std::string bands, curves;
  for (std::size_t li = 0; li < lines.size(); ++li) {
    const std::string idx = std::to_string(li), lc = std::to_string(li + 1);
    if (seeds) {
      bands += "'sweep_plot.dat' index " + idx + " using 1:3:4 with filledcurves fillstyle transparent solid 0.2 noborder lc " + lc +
               " notitle, ";
    }
    curves += (li ? ", " : "") + std::string("'sweep_plot.dat' index ") + idx + " using 1:2 with linespoints lw 2 pt 7 lc " + lc +
              " title " + gnuplot_string(lines[li].empty() ? metric : lines[li]);
  }
  gp += "plot " + bands + curves + "\n";
  write_file_atomically((dir / "sweep.gp").string(), gp);

  return run_gnuplot(dir.string(), "sweep.gp", "logs/gnuplot.txt");
}

}  // namespace

int gather(const std::string& dir_text, const std::string& metric_arg, bool quiet, const FlagColumns& columns) {
  const fs::path dir = fs::absolute(dir_text);
  const fs::path meta_path = dir / "sweep.json";
  if (!fs::is_regular_file(meta_path)) fail_arg(columns.gather, "--gather", "no sweep.json in " + dir.string());
  nlohmann::json meta;
  try {
    meta = nlohmann::json::parse(read_file(meta_path));
    (void)meta.at("keys").get<std::vector<std::string>>();
    for (const nlohmann::json& v : meta.at("variants")) {
      (void)v.at("id").get<std::string>();
      (void)v.at("values").get<std::vector<std::string>>();
    }
  } catch (const nlohmann::json::exception& e) {
    throw InputError(meta_path.string(), 1, 1, "sweep.json", std::string("not a sweep description: ") + e.what());
  }
  const std::string metric = metric_arg.empty() ? meta.value("metric", std::string("final_error_m")) : metric_arg;
  if (const std::string err = check_metric(metric, {}); !err.empty()) fail_arg(columns.metric, "--metric", err);

  std::vector<Row> rows;
  std::vector<std::string> drones;  // in order of first appearance
  std::size_t missing = 0, failed = 0;
  for (const nlohmann::json& v : meta["variants"]) {
    const std::string id = v["id"].get<std::string>();
    Row row;
    const fs::path summary = dir / "runs" / id / "summary.json";
    const fs::path log = dir / "logs" / (id + ".txt");
    if (fs::is_regular_file(summary)) {
      try {
        row.summary = nlohmann::json::parse(read_file(summary));
        row.status = "ok";
        // A run stopped by a signal wrote complete files up to then: not the run the sweep asked
        // for. Failed, so that --resume runs it again.
        if (row.summary.value("interrupted", false)) {
          row = Row{"failed", "interrupted at t = " + ctrl::format_number(row.summary.value("sim_time_s", 0.0)) + " s (its summary says so)", {}};
        } else {
          for (const nlohmann::json& d : row.summary.at("drones")) {
          const std::string name = d.at("name").get<std::string>();
          if (std::find(drones.begin(), drones.end(), name) == drones.end()) drones.push_back(name);
          }
        }
      } catch (const nlohmann::json::exception& e) {
        row = Row{"failed", std::string("unreadable summary.json: ") + e.what(), {}};
      }
    } else if (fs::exists(log) && fs::file_size(log) > 0) {
      row.status = "failed";
      row.error = last_line(log);
    } else {
      row.status = "missing";
    }
    failed += row.status == "failed" ? 1 : 0;
    missing += row.status == "missing" ? 1 : 0;
    rows.push_back(std::move(row));
  }

  const std::vector<std::string> keys = meta["keys"].get<std::vector<std::string>>();
  const bool seeds = meta.value("seeds", false);
  std::string csv = "variant";
  if (seeds) csv += ",seed";
  for (const std::string& k : keys) csv += "," + csv_field(k);
  csv += ",status,error";
  for (const std::string& d : drones) {
    for (const std::string& m : kDroneMetrics) csv += "," + csv_field(d + "." + m);
  }
  if (drones.size() > 1) {
    for (const std::string& m : kSwarmMetrics) csv += ",swarm." + m;
  }
  csv += "\n";
  const nlohmann::json& vars = meta["variants"];
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const Row& row = rows[i];
    csv += vars[i]["id"].get<std::string>();
    if (seeds) csv += "," + json_cell(vars[i].value("seed", nlohmann::json()));
    for (const std::string& val : vars[i]["values"].get<std::vector<std::string>>()) csv += "," + csv_field(val);
    csv += "," + row.status + "," + csv_field(row.error);
    for (const std::string& name : drones) {
      const nlohmann::json* drone = nullptr;
      if (row.status == "ok") {
        for (const nlohmann::json& d : row.summary["drones"]) {
          if (d.value("name", "") == name) drone = &d;
        }
      }
      for (const std::string& m : kDroneMetrics) csv += "," + (drone ? csv_field(json_cell(drone->value(m, nlohmann::json()))) : "");
    }
    if (drones.size() > 1) {
      for (const std::string& m : kSwarmMetrics) {
        const bool has = row.status == "ok" && row.summary.contains("swarm");
        csv += "," + (has ? csv_field(json_cell(row.summary["swarm"].value(m, nlohmann::json()))) : "");
      }
    }
    csv += "\n";
  }
  write_file_atomically((dir / "sweep.csv").string(), csv);
  const std::string not_drawn = plot(dir, meta, rows, metric);
  if (!quiet) {
    std::printf("sweep: %zu variants, %zu ok, %zu failed, %zu missing -> %s/sweep.csv%s\n", rows.size(), rows.size() - failed - missing,
                failed, missing, dir.c_str(), not_drawn.empty() ? ", sweep.png" : "");
    if (!not_drawn.empty()) std::printf("sweep: sweep.png not drawn: %s; %s/sweep.gp draws it\n", not_drawn.c_str(), dir.c_str());
  }
  return failed + missing == 0 ? 0 : 1;
}

}  // namespace dronesim::sweep
