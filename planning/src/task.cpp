// Algorithm 1 in one place: the scene (Δ, lines 2–3) and the task (B, A, SCC_A and the plan,
// lines 4–7), with the inputs checked and the diagnosis refined.
#include "tlmp/planning/task.hpp"

#include <algorithm>
#include <chrono>
#include <sstream>
#include <utility>

#include "tlmp/abstraction/world_names.hpp"
#include "tlmp/automata/emptiness.hpp"

namespace tlmp::planning {

namespace ab = tlmp::abstraction;
namespace au = tlmp::automata;

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

std::string point_text(const ab::Point& x) {
  std::ostringstream out;
  out << '(' << x.x() << ", " << x.y() << ')';
  return out.str();
}

/// x0: the given start point or the world's initial point, in the free space.
ab::Point start_point(const Scene& scene, const std::optional<ab::Point>& given) {
  const std::optional<ab::Point> start = given ? given : scene.world.initial;
  if (!start) {
    throw TaskError(TaskError::Kind::Start,
                    scene.label + ": the world has no initial point: give a start point");
  }
  if (!scene.triangulation.locate(*start).triangle) {
    throw TaskError(TaskError::Kind::Start, "the start point " + point_text(*start) +
                                                " is not in the free space of " + scene.label);
  }
  return *start;
}

au::TranslateOptions translation_options(const Scene& scene, logic::Formula phi,
                                         const TaskOptions& options) {
  au::TranslateOptions translate = options.exclusive == ExclusiveRegions::Auto
                                       ? translate_options_for(scene.triangulation, phi)
                                       : au::TranslateOptions{};
  translate.max_states = options.max_buchi_states;
  return translate;
}

/// The exclusive groups (Sec. II's disjoint regions) make B empty when φ needs two regions at
/// once; the world cannot offer such a letter either, so the plan is right, but the reason is
/// the world, not φ: the diagnosis is then made with the automaton without groups.
void refine_diagnosis(Plan& plan, const ab::Triangulation& t, logic::Formula phi,
                      const au::TranslateOptions& options, const ab::Point& start) {
  if (!plan.diagnosis || plan.diagnosis->kind != Diagnosis::Kind::FormulaUnsatisfiable ||
      options.exclusive.empty()) {
    return;
  }
  au::TranslateOptions plain = options;
  plain.exclusive.clear();
  try {
    const au::Buchi b = au::translate(phi, plain);
    if (au::find_accepting_lasso(b)) plan.diagnosis = diagnose(t, b, start);
  } catch (const au::TranslationLimit&) {
    // Past a limit the plain automaton explains nothing more: keep the first diagnosis.
  }
}

/// An automaton from elsewhere must speak of the world's regions only: the product of Sec. V
/// reads its propositions as region names, and a name of no region would be false everywhere
/// without the translator's warning about φ having said so.
void check_automaton_propositions(const Scene& scene, const au::Buchi& b) {
  const auto& regions = scene.triangulation.region_names();
  for (const std::string& p : b.propositions()) {
    if (std::find(regions.begin(), regions.end(), p) == regions.end()) {
      throw TaskError(TaskError::Kind::Automaton, "the automaton's proposition \"" + p +
                                                      "\" names no region of " + scene.label);
    }
  }
}

}  // namespace

TaskError::TaskError(Kind kind, const std::string& message)
    : std::invalid_argument(message), kind_(kind) {}

ab::MeshOptions mesh_options(const ab::MeshOptions& world, const MeshOverrides& overrides) {
  ab::MeshOptions mesh = world;
  if (overrides.max_area) mesh.max_area = overrides.max_area;
  if (overrides.max_edge) mesh.max_edge = overrides.max_edge;
  if (overrides.min_angle) mesh.min_angle = *overrides.min_angle;
  return mesh;
}

Scene make_scene(ab::Workspace world, const MeshOverrides& overrides, std::string label) {
  const ab::MeshOptions mesh = mesh_options(world.mesh, overrides);
  try {
    ab::TriangulationStats stats;
    ab::Triangulation t = ab::triangulate(world, mesh, &stats);
    return Scene{std::move(label), std::move(world), mesh, std::move(t), stats};
  } catch (const ab::TriangulationError& e) {
    throw TaskError(TaskError::Kind::Triangulation, label + ": " + e.what());
  }
}

Scene load_scene(const std::filesystem::path& world_file, const MeshOverrides& overrides) {
  ab::Workspace world;
  try {
    world = ab::load_world(world_file);
  } catch (const ab::WorldError& e) {
    throw TaskError(TaskError::Kind::World, e.what());
  }
  return make_scene(std::move(world), overrides, world_file.string());
}

struct Task::Impl {
  std::shared_ptr<const Scene> scene;
  logic::Formula phi;
  ab::Point start;
  au::TranslateOptions translate;
  std::optional<au::Buchi> b;
  std::optional<Planner> planner;
  Plan plan;
  std::vector<std::string> warnings;
  TaskTimes seconds;
};

Task::Task(Scene scene, logic::Formula phi, const TaskOptions& options)
    : Task(std::make_shared<const Scene>(std::move(scene)), phi, options) {}

Task::Task(std::shared_ptr<const Scene> scene, logic::Formula phi, const TaskOptions& options)
    : impl_(std::make_unique<Impl>(Impl{std::move(scene), phi, ab::Point::Zero(), {}, {}, {}, {}, {}, {}})) {
  Impl& m = *impl_;
  if (phi.uses_next()) {
    throw TaskError(TaskError::Kind::Formula,
                    "the continuous semantics (Sec. IV-B) has no next: X is not allowed");
  }
  m.seconds.triangulate = m.scene->stats.seconds_total;
  m.start = start_point(*m.scene, options.start);
  m.translate = translation_options(*m.scene, phi, options);
  auto clock = Clock::now();
  const bool external = options.automaton || options.translator;
  if (options.automaton) {
    m.b.emplace(*options.automaton);
  } else if (options.translator) {
    m.b.emplace(options.translator(phi));
  } else {
    m.b.emplace(au::translate(phi, m.translate));
  }
  m.seconds.translate = seconds_since(clock);
  if (external) check_automaton_propositions(*m.scene, *m.b);
  m.warnings = ab::unknown_proposition_messages(m.scene->triangulation.region_names(), phi, m.scene->label);
  m.planner.emplace(m.scene->triangulation, *m.b, m.start, options.plan);
  m.plan = m.planner->plan();
  if (!external) refine_diagnosis(m.plan, m.scene->triangulation, phi, m.translate, m.start);
}

Task::~Task() = default;
Task::Task(Task&&) noexcept = default;
Task& Task::operator=(Task&&) noexcept = default;

const Scene& Task::scene() const { return *impl_->scene; }
const std::shared_ptr<const Scene>& Task::shared_scene() const { return impl_->scene; }
logic::Formula Task::formula() const { return impl_->phi; }
ab::Point Task::start() const { return impl_->start; }
const au::TranslateOptions& Task::translate_options() const { return impl_->translate; }
const au::Buchi& Task::automaton() const { return *impl_->b; }
const Planner& Task::planner() const { return *impl_->planner; }
const Plan& Task::plan() const { return impl_->plan; }
const std::vector<std::string>& Task::warnings() const { return impl_->warnings; }
const TaskTimes& Task::seconds() const { return impl_->seconds; }

Task load_task(const std::filesystem::path& world_file, logic::Formula phi,
               const TaskOptions& options) {
  return Task(load_scene(world_file, options.mesh), phi, options);
}

}  // namespace tlmp::planning
