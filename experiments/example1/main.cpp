// example1: the paper's Example 1 (Fainekos, Kress-Gazit & Pappas 2005, Sec. VII and Fig. 1)
// end to end on experiments/worlds/example1.json with φ = F area1 & F area2 & F area3 & F area4:
// translation, triangulation, product, plan (Algorithms 1–2), then the closed-loop hybrid
// controller (Algorithm 3) with event-driven supervision, with sampled supervision whose
// interval is long enough to miss transitions (as in Fig. 1), and against the adversary of
// Definition 1 (K = 3 random teleports) over many seeds. Prints Markdown tables beside the
// paper's figures and writes the Fig.-1-like picture and the trajectories. Another world or
// formula runs the same study; the paper's column then stays empty.
//
//   example1 [--world PATH] [--formula F] [--out-dir DIR] [--seeds N] [--sample-dt DT]

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "tlmp/abstraction/svg.hpp"
#include "tlmp/abstraction/triangulation.hpp"
#include "tlmp/abstraction/workspace.hpp"
#include "tlmp/hybrid/supervisor.hpp"
#include "tlmp/logic/parse.hpp"
#include "tlmp/logic/print.hpp"
#include "tlmp/logic/semantics.hpp"
#include "tlmp/planning/plan.hpp"
#include "tlmp/planning/task.hpp"
#include "tlmp/verify/continuous.hpp"
#include "tlmp/verify/trajectory.hpp"

#include "support/driver_options.hpp"

namespace {

namespace ab = tlmp::abstraction;
namespace hy = tlmp::hybrid;
namespace lo = tlmp::logic;
namespace pl = tlmp::planning;
namespace ve = tlmp::verify;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

constexpr std::string_view kFormula = "F area1 & F area2 & F area3 & F area4";
constexpr std::string_view kUsage = R"(usage: example1 [options]
  --world PATH      the world (default: experiments/worlds/example1.json of the source tree)
  --formula F       the specification (default: F area1 & F area2 & F area3 & F area4)
  --out-dir DIR     where example1.svg and the trajectories go (default: ./example1-out)
  --seeds N         teleport runs (K = 3 random teleports) summarised over seeds 1..N (default 20)
  --sample-dt DT    the sampled supervisor's interval, long enough to miss transitions (default 1)
  --help            this text
)";

// The paper's figures (Sec. VII, Example 1).
constexpr int kPaperTriangles = 98;
constexpr int kPaperBuchiStates = 16;
constexpr int kPaperProductStates = 1569;
constexpr std::size_t kTeleports = 3;

struct Options {
  std::string world = TLMP_EXAMPLE1_WORLD;
  std::string formula = std::string(kFormula);
  std::string out_dir = "example1-out";
  std::size_t seeds = 20;
  double sample_dt = 1.0;
};

constexpr tlmp::experiments::Usage kDriver{"example1", kUsage};

[[noreturn]] void usage_error(const std::string& message) { tlmp::experiments::usage_error(kDriver, message); }

Options parse_options(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string_view arg = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) usage_error(std::string(arg) + " needs a value");
      return argv[++i];
    };
    if (arg == "--help" || arg == "-h") {
      std::cout << kUsage;
      std::exit(0);
    } else if (arg == "--world") {
      o.world = value();
    } else if (arg == "--formula") {
      o.formula = value();
    } else if (arg == "--out-dir") {
      o.out_dir = value();
    } else if (arg == "--seeds") {
      o.seeds = tlmp::experiments::count_option(kDriver, arg, value(), 0, 100000);
    } else if (arg == "--sample-dt") {
      o.sample_dt = tlmp::experiments::number_option(kDriver, arg, value());
      if (!(o.sample_dt > 0)) usage_error("--sample-dt: the interval must be > 0");
    } else {
      usage_error("unknown argument '" + std::string(arg) + "'");
    }
  }
  return o;
}

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

std::string fixed(double v, int digits = 2) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(digits) << v;
  return out.str();
}

void write_file(const fs::path& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
  if (!out) throw std::runtime_error(path.string() + ": cannot write");
}

/// The triangles a run entered, start first (transitions are in time order).

/// The task of Algorithm 1 on the world and formula, and whether they are the paper's.
struct Setup {
  pl::Task task;
  bool paper_example = false;
  const ab::Workspace& world() const { return task.scene().world; }
  const ab::Triangulation& t() const { return task.triangulation(); }
  lo::Formula phi() const { return task.formula(); }
  ab::Point x0() const { return task.start(); }
};

Setup set_up(const Options& o) {
  const lo::Formula phi = lo::parse_formula_or_throw(o.formula);
  const bool paper_example = fs::weakly_canonical(o.world) == fs::weakly_canonical(TLMP_EXAMPLE1_WORLD) &&
                             phi == lo::parse_formula_or_throw(kFormula);
  return Setup{pl::load_task(o.world, phi), paper_example};
}

/// The continuous verdict of a run's trajectory (verify module, paper Sec. IV-B): regions as
/// closed sets, with the robustness degree.
ve::Verdict continuous_verdict(const Setup& s, const hy::ExecutionResult& r) {
  return ve::verify_trajectory(s.world(), s.phi(), ve::timed_path(r.trajectory));
}

void print_run_line(const Setup& s, const std::string& name, const hy::ExecutionResult& r) {
  const ve::Verdict v = continuous_verdict(s, r);
  std::cout << "| " << name << " | " << (r.accepted ? "yes" : "no") << " | " << r.crossings << " | "
            << r.trajectory.teleports.size() << " | " << r.missed_transitions << " | " << r.divergences
            << " | " << r.trajectory.replans.size() << " | "
            << (lo::evaluate(s.phi(), r.observed_word) ? "yes" : "no") << " | "
            << (v.satisfied ? "yes" : "no") << " (ρ = " << fixed(v.robustness.value_or(0), 3) << ") | "
            << fixed(r.trajectory.samples.empty() ? 0 : r.trajectory.samples.back().t, 1) << " | "
            << fixed(1000 * r.seconds, 1) << " |\n";
}

/// K = 3 random teleports over seeds 1..N under one supervision mode: one table row, and
/// whether every run was accepted with its word and its trajectory satisfying φ.
bool print_seed_summary(const Setup& s, const std::string& name, const hy::ExecutionOptions& options,
                        std::size_t seeds) {
  std::size_t accepted = 0, satisfied = 0, continuous = 0, teleports = 0, missed = 0;
  double replans = 0, divergences = 0, min_rho = std::numeric_limits<double>::infinity();
  std::size_t max_replans = 0;
  const auto start = Clock::now();
  for (std::size_t seed = 1; seed <= seeds; ++seed) {
    hy::AdversaryOptions a;
    a.teleports = kTeleports;
    a.seed = seed;
    const hy::ExecutionResult r = hy::run_closed_loop(s.t(), s.task.automaton(), s.task.planner(), s.x0(), options, a);
    const ve::Verdict v = continuous_verdict(s, r);
    accepted += r.accepted ? 1 : 0;
    satisfied += lo::evaluate(s.phi(), r.observed_word) ? 1 : 0;
    continuous += v.satisfied ? 1 : 0;
    min_rho = std::min(min_rho, v.robustness.value_or(0));
    teleports += r.trajectory.teleports.size();
    missed += r.missed_transitions;
    replans += static_cast<double>(r.trajectory.replans.size());
    max_replans = std::max(max_replans, r.trajectory.replans.size());
    divergences += static_cast<double>(r.divergences);
  }
  const double n = static_cast<double>(seeds);
  std::cout << "| " << name << " | " << seeds << " | " << accepted << " | " << satisfied << " | "
            << continuous << " | " << fixed(min_rho, 3) << " | " << teleports << " | " << missed << " | "
            << fixed(divergences / n) << " | " << fixed(replans / n) << " | " << max_replans << " | "
            << fixed(seconds_since(start), 2) << " |\n";
  return accepted == seeds && satisfied == seeds && continuous == seeds;
}

}  // namespace

int main(int argc, char** argv) {
  const Options o = parse_options(argc, argv);
  try {
    const Setup s = set_up(o);
    const pl::Plan& plan = s.task.plan();
    if (!plan.satisfiable) {
      std::cerr << "example1: no plan: " << (plan.diagnosis ? plan.diagnosis->message : "") << '\n';
      return 1;
    }
    const pl::PlanStats& stats = plan.stats;
    fs::create_directories(o.out_dir);

    // Event-driven supervision: the nominal closed loop (no divergence, no replan).
    const hy::ExecutionResult event = hy::run_closed_loop(s.t(), s.task.automaton(), s.task.planner(), s.x0());
    // Sampled supervision with a long interval, as in Fig. 1.
    hy::ExecutionOptions sampled_options;
    sampled_options.mode = hy::SupervisionMode::Sampled;
    sampled_options.sample_dt = o.sample_dt;
    sampled_options.sampling = hy::Sampling::Plain;  // the paper's Fig. 1: transitions missed
    // Much longer intervals can make the sampled loop circle without progress (docs/hybrid.md):
    // stop such a run early rather than after the default 10000 replans.
    sampled_options.max_replans = 2000;
    const hy::ExecutionResult sampled = hy::run_closed_loop(s.t(), s.task.automaton(), s.task.planner(), s.x0(), sampled_options);
    // One adversarial run for the picture.
    hy::AdversaryOptions adversary;
    adversary.teleports = kTeleports;
    adversary.seed = 1;
    const hy::ExecutionResult teleported = hy::run_closed_loop(s.t(), s.task.automaton(), s.task.planner(), s.x0(), {}, adversary);

    const std::string formula = lo::to_string(s.phi());
    const auto write_run = [&](const std::string& stem, const hy::ExecutionResult& r) {
      write_file(fs::path(o.out_dir) / (stem + ".json"), hy::trajectory_json(r, plan, o.world, formula));
      write_file(fs::path(o.out_dir) / (stem + ".svg"),
                 ab::draw_svg(s.world(), &s.t(), ab::SvgOptions{}, hy::trajectory_overlays(r)));
    };
    write_run("example1", sampled);
    write_run("example1-event", event);
    write_run("example1-teleports", teleported);

    // The paper's figures belong to its world and formula only.
    const auto paper = [&](auto figure) {
      return s.paper_example ? std::to_string(figure) : std::string("—");
    };
    std::cout << (s.paper_example ? "# Example 1 (Fainekos, Kress-Gazit & Pappas 2005, Sec. VII)\n\n"
                                  : "# The Example 1 study on another task\n\n")
              << "world `" << o.world << "`, φ = `" << formula << "`, start (" << s.x0().x() << ", "
              << s.x0().y() << ")\n\n"
              << "| quantity | paper | tlmp |\n|---|---|---|\n"
              << "| triangles (FTS states) | " << paper(kPaperTriangles) << " | " << stats.triangles << " |\n"
              << "| Büchi states | " << paper(kPaperBuchiStates) << " | " << stats.buchi_states << " |\n"
              << "| product states | " << paper(kPaperProductStates) << " | " << stats.product_states
              << " reachable |\n"
              << "| product states, the paper's count \\|Q\\|·\\|S\\| + \\|S0\\| | "
              << paper(kPaperProductStates) << " | " << stats.full_product_states << " |\n"
              << "| plan (hops) | — | " << plan.prefix.size() << " steps, "
              << (plan.halts ? "halts" : "cycles") << " |\n"
              << "| divergences, sampled run (dt = " << o.sample_dt << " s) | circled in Fig. 1 | "
              << sampled.divergences << " |\n"
              << "| replans, sampled run | one per divergence | " << sampled.trajectory.replans.size()
              << " |\n"
              << "| missed transitions, sampled run | \"many\" | " << sampled.missed_transitions << " |\n"
              << "| completes φ | yes | " << (sampled.accepted ? "yes" : "no") << " |\n\n"
              << "Times: triangulation " << fixed(1000 * s.task.seconds().triangulate, 1) << " ms, translation "
              << fixed(1000 * s.task.seconds().translate, 1) << " ms, product "
              << fixed(1000 * stats.seconds_product, 1) << " ms, search "
              << fixed(1000 * stats.seconds_search, 1) << " ms.\n\n";

    std::cout << "## Closed-loop runs\n\n"
              << "| run | accepted | crossings | teleports | missed | divergences | replans | "
                 "word ⊨ φ | trajectory ⊨_C φ | simulated s | wall ms |\n"
                 "|---|---|---|---|---|---|---|---|---|---|---|\n";
    print_run_line(s, "event-driven", event);
    print_run_line(s, "sampled, dt = " + fixed(o.sample_dt, 2) + " s", sampled);
    print_run_line(s, "event-driven, K = 3 teleports (seed 1)", teleported);
    std::cout << "\n`trajectory ⊨_C φ`: the continuous semantics of the trajectory (tlmp verify, regions "
                 "as closed sets), with its robustness degree ρ.\n\n";

    if (o.seeds > 0) {
      std::cout << "## Against the adversary (Definition 1): K = " << kTeleports
                << " random teleports, seeds 1.." << o.seeds << "\n\n"
                << "| supervision | runs | accepted | words ⊨ φ | trajectories ⊨_C φ | least ρ | "
                   "teleports made | missed transitions | mean divergences | mean replans | max replans | "
                   "wall s |\n|---|---|---|---|---|---|---|---|---|---|---|---|\n";
      const bool event_ok = print_seed_summary(s, "event-driven", {}, o.seeds);
      // Sampled supervision with jumps is measured, not required: between samples the robot
      // may cross a region φ forbids unseen, or circle without progress (docs/hybrid.md).
      print_seed_summary(s, "sampled, dt = " + fixed(o.sample_dt, 2) + " s", sampled_options, o.seeds);
      std::cout << '\n';
      if (!event_ok) {
        std::cerr << "example1: some adversarial runs did not satisfy φ\n";
        return 1;
      }
    }
    std::cout << "Picture (Fig. 1: the sampled run, divergences circled): "
              << (fs::path(o.out_dir) / "example1.svg").string() << "\nTrajectories: "
              << (fs::path(o.out_dir) / "example1.json").string() << ", example1-event.json, "
              << "example1-teleports.json (and their .svg)\n";
    const bool ok = event.accepted && sampled.accepted && teleported.accepted;
    return ok ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "example1: error: " << e.what() << '\n';
    return 2;
  }
}
