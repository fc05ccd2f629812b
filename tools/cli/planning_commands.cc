// `ipas study waiting` and `ipas bench planners`: options, checks and dispatch.
#include "planning_commands.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "bench_authors_waiting.h"
#include "bench_planners.h"
#include "out_dir.h"
#include "runtime/cli_numbers.h"
#include "study_waiting.h"

namespace ipas::cli {

namespace {

constexpr int kExitBadInput = 2;
constexpr int kQuickFields = 100;
constexpr util::IntRange kDepths{1, 9};  // Table 6.1's D

struct State {
  CLI::App* waiting = nullptr;
  CLI::App* planners = nullptr;
  CLI::App* authors = nullptr;
  study::AuthorsWaitingOptions authors_options;
  study::WaitingStudyOptions study;
  CLI::Option* study_fields = nullptr;
  bool quick = false, no_progress = false, no_plot = false, force = false;
  study::BenchPlannersOptions bench;
  bool table61 = false;
  std::string depths = "4-7";
  std::string table61_csv;
};

State& Cli() {
  static State s;
  return s;
}

std::string UtcStamp() {
  const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y%m%dT%H%M%SZ", &tm);
  return buf;
}

std::string UniqueDir(const std::string& base) {
  std::string d = base;
  for (int k = 2; std::filesystem::exists(d); ++k) d = base + "-" + std::to_string(k);
  return d;
}

}  // namespace

void RegisterPlanningCommands(CLI::App& study, CLI::App& bench) {
  using runtime::CliRanges;
  using runtime::IntegerIn;
  State& s = Cli();
  s.waiting = study.add_subcommand(
      "waiting",
      "Sec. 6.2.1: exact waiting vs no-wait plans and the local no-wait pruning (3.9) on "
      "random moving-peaks fields drawn as the released study script draws them");
  s.study_fields =
      s.waiting->add_option("--fields", s.study.fields, "Number of random fields (default 2000)")
          ->check(IntegerIn({1, CliRanges::fields.hi}));
  s.waiting->add_flag("--quick", s.quick, "100 fields (unless --fields is given)");
  s.waiting->add_option("--seed", s.study.seed, "Study seed (every field derives its own)")
      ->check(runtime::SeedValue());
  s.waiting->add_option("--threads", s.study.threads, "Worker threads (default 2; 0: every core)")
      ->check(IntegerIn(CliRanges::threads));
  s.waiting->add_option("--out", s.study.out_dir,
                        "Output directory (default runs/study-waiting-<UTC time>); an existing "
                        "one that is not empty needs --force");
  s.waiting->add_flag("--force", s.force, "Write into an existing --out directory");
  s.waiting->add_flag("--no-progress", s.no_progress, "No progress bar");
  s.waiting->add_flag("--no-plot", s.no_plot, "Do not draw figures");

  s.planners = bench.add_subcommand(
      "planners",
      "Sec. 6.2: wall time per time-expanded planner on the Sec. 6.2.1 fields, field "
      "evaluation included; --table61 adds Table 6.1 (uniform vs multiresolution)");
  s.planners
      ->add_option("--fields", s.bench.fields, "Number of random fields (default 200; 0: none)")
      ->check(IntegerIn(CliRanges::fields));
  s.planners->add_option("--seed", s.bench.seed, "Field seed")->check(runtime::SeedValue());
  s.planners->add_option("--out", s.bench.csv, "Write per-field, per-planner timings to this CSV");
  s.planners->add_flag("--table61", s.table61,
                       "Also run Table 6.1: three peaks, the centre one fading, D = --depths");
  s.planners->add_option("--depths", s.depths, "Table 6.1 depths D, e.g. 4-7 or 4,5 (default 4-7)")
      ->check(runtime::IntegerListIn(kDepths, 9));
  s.planners->add_option("--table61-out", s.table61_csv, "Write the Table 6.1 rows to this CSV");

  s.authors = bench.add_subcommand(
      "authors-waiting",
      "Sec. 6.2.1 against the authors' released code: rebuild the fields that "
      "tools/compare_authors_waiting exported from it and compare field values and the no-wait, "
      "exhaustive and loose-pruned costs");
  s.authors->add_option("dir", s.authors_options.dir, "Directory of field_<seed>.txt records")
      ->required()
      ->check(CLI::ExistingDirectory);
  s.authors->add_option("--out", s.authors_options.csv, "Write the per-field rows to this CSV");
}

int RunPlanningCommands() {
  State& s = Cli();
  if (s.waiting != nullptr && s.waiting->parsed()) {
    study::WaitingStudyOptions o = s.study;
    if (s.quick && s.study_fields->count() == 0) o.fields = kQuickFields;
    o.progress = !s.no_progress;
    o.plot = !s.no_plot;
    RequireFreshOut(o.out_dir, s.force);
    if (o.out_dir.empty()) o.out_dir = UniqueDir("runs/study-waiting-" + UtcStamp());
    return study::RunWaitingStudy(o);
  }
  if (s.authors != nullptr && s.authors->parsed()) {
    return study::RunAuthorsWaiting(s.authors_options);
  }
  if (s.planners != nullptr && s.planners->parsed()) {
    study::Table61Options t;
    if (s.table61) {
      std::string why;
      if (!runtime::ParseIntegerList(s.depths, kDepths, 9, &t.depths, &why)) {
        std::fprintf(stderr, "ipas: error: --depths: %s\n", why.c_str());
        return kExitBadInput;
      }
      t.csv = s.table61_csv;
    }
    int rc = 0;
    if (s.bench.fields > 0) rc = study::RunBenchPlanners(s.bench);
    if (s.table61) {
      if (s.bench.fields > 0) std::printf("\n");
      rc = std::max(rc, study::RunTable61(t));
    }
    return rc;
  }
  return -1;
}

}  // namespace ipas::cli
