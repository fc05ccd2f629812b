// `ipas bench authors-waiting` (see bench_authors_waiting.h).
#include "bench_authors_waiting.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "field/moving_peaks.h"
#include "field/released_study_record.h"
#include "planning/no_wait_graph.h"
#include "planning/time_expanded.h"
#include "study_waiting.h"
#include "util/file_write.h"

namespace ipas::study {

namespace {

struct Field {
  int seed = 0;
  std::string txt, bin;
};

std::vector<Field> Find(const std::string& dir) {
  std::vector<Field> out;
  const std::regex name("field_([0-9]+)\\.txt");
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    std::smatch m;
    const std::string f = e.path().filename().string();
    if (!std::regex_match(f, m, name)) continue;
    Field x;
    x.seed = std::stoi(m[1]);
    x.txt = e.path().string();
    const std::string bin = (e.path().parent_path() / ("field_" + m[1].str() + ".bin")).string();
    if (std::filesystem::exists(bin)) x.bin = bin;
    out.push_back(x);
  }
  std::sort(out.begin(), out.end(), [](const Field& a, const Field& b) { return a.seed < b.seed; });
  return out;
}

// Largest |ours - theirs| over the full table (when exported) and the record's sampled values.
double MaxValueDiff(const Field& f, const field::ReleasedStudyRecord& r, const Eigen::MatrixXd& c,
                    long* compared) {
  double worst = 0.0;
  *compared = 0;
  if (!f.bin.empty()) {
    std::ifstream in(f.bin, std::ios::binary);
    std::vector<double> v(static_cast<std::size_t>(c.size()));
    in.read(reinterpret_cast<char*>(v.data()), static_cast<std::streamsize>(v.size() * 8));
    if (in.gcount() != static_cast<std::streamsize>(v.size() * 8) || in.peek() != EOF)
      throw std::runtime_error(f.bin + ": not " + std::to_string(c.size()) + " doubles");
    for (int j = 0; j < c.rows(); ++j)
      for (int k = 0; k < c.cols(); ++k)
        worst = std::max(worst, std::abs(c(j, k) - v[static_cast<std::size_t>(j) * c.cols() + k]));
    *compared += static_cast<long>(v.size());
  }
  for (const auto& x : r.values) {
    if (x.layer >= c.rows() || x.vertex >= c.cols())
      throw std::runtime_error(r.source + ": value off the table");
    worst = std::max(worst, std::abs(c(x.layer, x.vertex) - x.c));
    ++*compared;
  }
  return worst;
}

}  // namespace

int RunAuthorsWaiting(const AuthorsWaitingOptions& o) {
  std::vector<Field> fields;
  try {
    fields = Find(o.dir);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ipas: %s\n", e.what());
    return 2;
  }
  if (fields.empty()) {
    std::fprintf(stderr, "ipas: no field_<seed>.txt in %s\n", o.dir.c_str());
    return 2;
  }
  const WaitingSettings s;
  const field::Grid grid(s.n_r, s.lo, s.hi);
  const double t_step = s.TStep(grid);
  std::printf(
      "Fields of the authors' released study script (Octave, rand('twister', seed)), rebuilt by "
      "ipas. Costs in their units: t_step (%.6g) x the (3.2) cost. no-wait: their astar_tvc vs "
      "our Dijkstra on G; exact: their exhaustive A* vs our dynamic programme; loose: their "
      "'loose' check vs our loose pruning. Equal: field within %g, costs within %g relative.\n\n",
      t_step, o.value_tol, o.cost_tol);
  std::printf(
      "| seed | N_P | max abs field diff (values) | no-wait theirs | ours | exact theirs | ours | "
      "waits theirs / ours | loose theirs | ours | equal |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|\n");
  std::ostringstream csv;
  csv.precision(17);
  csv << "seed,n_p,values_compared,max_value_diff,nowait_theirs,nowait_ours,wait_theirs,"
         "wait_ours,waits_theirs,waits_ours,loose_theirs,loose_ours,equal\n";
  int bad = 0, helps = 0;
  // Records without their costs (tools/authors_waiting/draw_fields.m: their draws, no planner
  // run): our planners' counts only.
  int draws = 0, draws_helps = 0, draws_over5 = 0, draws_loose_found = 0;
  auto same = [&](double a, double b) { return std::abs(a - b) <= o.cost_tol * std::abs(b); };
  for (const Field& f : fields) {
    try {
      const field::ReleasedStudyRecord r = field::ReadReleasedStudyRecord(f.txt);
      Eigen::MatrixXd c = field::MovingPeaksField::ReleasedStudy(r.initial, r.final, s.t_final_s)
                              .Sample(grid, 0.0, t_step, s.Layers(grid));
      field::RescaleTo(c, r.Number("min_assigned"), r.Number("max_assigned"));
      long compared = 0;
      const double diff = MaxValueDiff(f, r, c, &compared);
      planning::TimeExpandedProblem p;
      p.grid = &grid;
      p.threat = &c;
      p.start = grid.Vertex(0, 0);
      p.goal = grid.Vertex(s.n_r - 1, s.n_r - 1);
      p.alpha_m = r.Number("move_weight");
      p.wait.alpha_w = r.Number("wait_weight");
      const planning::TimedPath exact =
          planning::PlanTimeExpanded(p, planning::TimedPlanner::kDynamicProgramme);
      const planning::TimedPath loose =
          planning::PlanTimeExpanded(p, planning::TimedPlanner::kPrunedLoose);
      const planning::TimedPath nowait = planning::PlanNoWaitOnGraph(p);
      const double nw = nowait.cost * t_step, w = exact.cost * t_step, l = loose.cost * t_step;
      if (!r.numbers.count("cost_wait")) {
        ++draws;
        if (nw > w * (1.0 + o.cost_tol)) {
          ++draws_helps;
          draws_over5 += nw > w * 1.05;
          draws_loose_found += l <= w * (1.0 + o.cost_tol);
        }
        csv << f.seed << ',' << r.initial.cols() << ',' << compared << ',' << diff << ",," << nw
            << ",," << w << ",," << exact.waits << ",," << l << ",\n";
        continue;
      }
      const double nw_t = r.Number("cost_nowait"), w_t = r.Number("cost_wait"),
                   l_t = r.Number("cost_wait_loose");
      const int waits_t = static_cast<int>(r.Number("waits"));
      const bool ok = diff <= o.value_tol && same(nw, nw_t) && same(w, w_t) && same(l, l_t) &&
                      waits_t == exact.waits;
      bad += !ok;
      helps += nw_t > w_t * (1.0 + o.cost_tol);
      std::printf("| %d | %d | %.2g (%ld) | %.10g | %.10g | %.10g | %.10g | %d / %d | %.10g | "
                  "%.10g | %s |\n",
                  f.seed, static_cast<int>(r.initial.cols()), diff, compared, nw_t, nw, w_t, w,
                  waits_t, exact.waits, l_t, l, ok ? "yes" : "**no**");
      csv << f.seed << ',' << r.initial.cols() << ',' << compared << ',' << diff << ',' << nw_t
          << ',' << nw << ',' << w_t << ',' << w << ',' << waits_t << ',' << exact.waits << ','
          << l_t << ',' << l << ',' << (ok ? 1 : 0) << '\n';
    } catch (const std::exception& e) {
      std::fprintf(stderr, "ipas: %s\n", e.what());
      return 2;
    }
  }
  const int n = static_cast<int>(fields.size()) - draws;
  std::printf("\n%d of %d fields equal; waiting helps (their costs) in %d of %d.\n", n - bad, n,
              helps, n);
  if (draws > 0) {
    std::printf(
        "%d records of their draws without their costs, planned by ipas: waiting helps in %d "
        "(%.1f%%), by more than 5%% in %d; the loose pruning solves %d of the %d.\n",
        draws, draws_helps, 100.0 * draws_helps / draws, draws_over5, draws_loose_found,
        draws_helps);
  }
  if (!o.csv.empty()) util::WriteFileAtomically(o.csv, csv.str());
  return bad ? 1 : 0;
}

}  // namespace ipas::study
