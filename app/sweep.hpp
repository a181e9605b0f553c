// `dronesim sweep`: a study over many runs of one scene. The scene is expanded into the
// Cartesian product of `--set KEY=VALUES` (and `--seeds A..B`); every variant is validated like
// any scene before anything is written; the variants go to DIR/variants/NNNN.yaml and one
// `dronesim run` command per variant to DIR/jobs.txt. Running them is left to engines made for
// it: GNU parallel on this machine or over ssh hosts, or a Slurm job array. Gathering reads each
// run's summary.json into DIR/sweep.csv and plots one metric (DIR/sweep.png, through gnuplot).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

namespace dronesim::sweep {

/// One `--set KEY=VALUES`: KEY a path into the scene (`world.wind.velocity`,
/// `drones[cf].controller.gains.kp`, `drones[0]...`, `drones[*]...`), VALUES a YAML list of the
/// values to take (a single value may be given bare).
struct SetArg {
  std::string text;  ///< the argument as given, for messages
  int column = 1;    ///< its position on the command line
};

/// Where the sweep's flags stand on the command line (their argument index), for error lines.
struct FlagColumns {
  int sweep = 1, out = 1, resume = 1, metric = 1, gather = 1;
};

struct Options {
  std::string scene;
  std::vector<SetArg> sets;
  std::vector<std::uint64_t> seeds;  ///< empty: the scene's own seed
  std::string out_dir;
  int jobs = 0;       ///< concurrent runs (GNU parallel --jobs, Slurm's %M); 0 = this machine's cores
  std::string hosts;  ///< GNU parallel --sshloginfile
  std::string emit;   ///< "": run with GNU parallel; "slurm": write sweep.sbatch; "jobs": write only
  bool resume = false;
  std::string metric = "final_error_m";
  std::string program;  ///< the dronesim executable the jobs run ("" = this one)
  bool progress = true;
  FlagColumns columns;
};

/// The variants a sweep expands into, validated (throws InputError naming the --set argument).
struct Variant {
  std::string id;                   ///< "0000", "0001", ...
  std::vector<std::string> values;  ///< the swept values in the order of the --set arguments
  bool has_seed = false;
  std::uint64_t seed = 0;
  std::string yaml;  ///< the variant scene
};

struct Plan {
  std::string scene;              ///< the scene file, absolute
  double drone_ticks = 0.0;       ///< the base scene's drones x physics ticks, times the variants (an estimate)
  std::vector<std::string> keys;  ///< the swept keys, as given
  std::vector<Variant> variants;
};

/// At most this many variants in one sweep.
inline constexpr std::size_t kMaxVariants = 100000;

/// Expands and validates; writes nothing. Throws InputError.
Plan expand(const Options& opt);

/// The whole command: expand, write DIR (all at once, or nothing), then run with GNU parallel,
/// or write the Slurm script. Returns the exit status (0 all ran, 1 some variant failed).
int run(const Options& opt);

/// `dronesim sweep --gather DIR`: DIR/sweep.csv and DIR/sweep.png from the runs present.
/// Returns 0 when every variant has a summary, 1 otherwise.
int gather(const std::string& dir, const std::string& metric, bool quiet = false, const FlagColumns& columns = {});

/// `text` quoted for a POSIX shell.
std::string shell_quote(const std::string& text);

}  // namespace dronesim::sweep
