#pragma once
/// \file
/// The one entry point for the paper's Algorithm 1 (the open-loop hybrid controller's discrete
/// part): a world and an LTL₋X formula in, the triangulation Δ, the FTS D', the Büchi automaton
/// B, the product A = D' × B with its SCCs and the optimal plan (or a diagnosis) out.
///
/// Every front end (the command line, the experiment drivers, the campaigns, the Python
/// package) builds its task here, so that a plan made with some mesh, cost model or limit is
/// the same plan wherever it is used: simulated, certified or verified.
///
/// Two stages, because some users need only the first:
/// - load_scene: Algorithm 1, lines 2–3 — the world and its triangulation under the task's
///   mesh (`tlmp check-controllers` without a formula, `tlmp triangulate`);
/// - Task: lines 4–7 — the automaton, the product, its SCCs and the plan from x0.

#include <cstddef>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "tlmp/abstraction/triangulation.hpp"
#include "tlmp/abstraction/workspace.hpp"
#include "tlmp/automata/buchi.hpp"
#include "tlmp/automata/translate.hpp"
#include "tlmp/logic/formula.hpp"
#include "tlmp/planning/plan.hpp"

namespace tlmp::planning {

/// Bad input to a task, with what is wrong. The message names the input: the world file
/// (file:line:column for its syntax), the mesh, the start point or the formula. Past a limit
/// (translation, product, cycle search) the library's own exceptions are thrown instead:
/// automata::TranslationLimit, automata::ProductLimit, automata::SearchLimit.
class TaskError : public std::invalid_argument {
 public:
  /// Which input is wrong.
  enum class Kind {
    World,          ///< the world file cannot be read or is not a valid world
    Triangulation,  ///< the world cannot be triangulated under the mesh options
    Start,          ///< no start point, or one outside the free space
    Formula,        ///< the formula is outside LTL₋X (it uses next)
    Automaton,      ///< a given automaton (TaskOptions::automaton, ::translator) does not fit
  };
  TaskError(Kind kind, const std::string& message);
  /// Which input is wrong.
  Kind kind() const { return kind_; }

 private:
  Kind kind_;
};

/// The command line's mesh options: each one given replaces the world's own `mesh` field.
struct MeshOverrides {
  std::optional<double> max_area;   ///< refine until no triangle is larger
  std::optional<double> max_edge;   ///< refine until no edge is longer
  std::optional<double> min_angle;  ///< minimum angle in degrees (at most 30)
};

/// The world's mesh options with the overrides in place of its own values.
abstraction::MeshOptions mesh_options(const abstraction::MeshOptions& world,
                                      const MeshOverrides& overrides);

/// A world and its triangulation Δ (Algorithm 1, lines 2–3): the FTS D of Definition 2 is
/// `triangulation` itself (its triangles and their shared edges).
struct Scene {
  std::string label;                   ///< how messages name the world (its file)
  abstraction::Workspace world;
  abstraction::MeshOptions mesh;       ///< the options Δ was made with
  abstraction::Triangulation triangulation;
  abstraction::TriangulationStats stats;  ///< the triangulation's time and constraint count
};

/// Triangulates `world` under its mesh field and `overrides`; `label` names it in messages.
/// Throws TaskError (Triangulation) when CGAL's mesher cannot triangulate it.
Scene make_scene(abstraction::Workspace world, const MeshOverrides& overrides = {},
                 std::string label = "world");

/// Loads and triangulates the world file. Throws TaskError (World, with file:line:column for
/// syntax errors) or TaskError (Triangulation).
Scene load_scene(const std::filesystem::path& world_file, const MeshOverrides& overrides = {});

/// How the translator is told that the regions are disjoint (Sec. II: "here we consider only
/// sets of disjoint atomic propositions").
enum class ExclusiveRegions {
  Auto,  ///< when the world's regions are pairwise disjoint, φ's regions form one group
  None,  ///< no exclusive group: B accepts every word of φ, also letters the world lacks
};

/// Everything of a task but the world and the formula.
struct TaskOptions {
  MeshOverrides mesh;                       ///< used by load_task's triangulation
  std::optional<abstraction::Point> start;  ///< x0 (default: the world's initial point)
  PlanOptions plan;                         ///< cost model, β, product and search limits
  ExclusiveRegions exclusive = ExclusiveRegions::Auto;
  std::size_t max_buchi_states = automata::TranslateOptions{}.max_states;
  /// B itself, used instead of translating φ (another tool's automaton, read from a file): φ
  /// is then only the task's label and what simulations check their words against. Neither
  /// the exclusive groups nor max_buchi_states apply to it.
  std::optional<automata::Buchi> automaton;
  /// An external translator: B = translator(φ) instead of automata::translate (ignored when
  /// `automaton` is given). May throw; its exceptions pass through the Task constructor.
  std::function<automata::Buchi(logic::Formula)> translator;
};

/// Wall-clock seconds of the stages.
struct TaskTimes {
  double triangulate = 0;
  double translate = 0;
};

/// Algorithm 1 on one world, formula and start point: Δ, D', B = LTLtoBuechi(φ), A = D' × B,
/// SCC_A and the plan of Algorithm 2 — or, when there is none, the diagnosis. Owns all of
/// them, so the views below live as long as the task; movable, not copyable.
///
/// Built by one of the constructors, which check the inputs in the order a user would fix
/// them (the formula's fragment, the start point, then the limits), and warn — not fail —
/// about propositions of φ that name no region (they are false everywhere).
class Task {
 public:
  /// Throws TaskError (Formula) when φ uses next (the continuous semantics of Sec. IV-B has
  /// none), TaskError (Automaton) when a given automaton (options.automaton or
  /// options.translator's) has a proposition that names no region of the world, TaskError (Start) when no start point is given and the world has none or it lies
  /// outside the free space, and automata::TranslationLimit, ProductLimit or SearchLimit
  /// past the limits of `options`.
  Task(Scene scene, logic::Formula phi, const TaskOptions& options = {});
  /// The same on a scene shared by several tasks (one triangulation, many formulas: the
  /// campaigns, a sweep of specifications over one world). `options.mesh` is not used.
  Task(std::shared_ptr<const Scene> scene, logic::Formula phi, const TaskOptions& options = {});
  ~Task();
  Task(Task&&) noexcept;
  Task& operator=(Task&&) noexcept;

  /// The world, its mesh options and Δ (the FTS D of Definition 2).
  const Scene& scene() const;
  /// The scene, for further tasks on the same triangulation.
  const std::shared_ptr<const Scene>& shared_scene() const;
  const abstraction::Triangulation& triangulation() const { return scene().triangulation; }
  /// φ as given (not simplified).
  logic::Formula formula() const;
  /// x0.
  abstraction::Point start() const;
  /// The options the automaton was translated with (the exclusive groups included; not used
  /// when the automaton was given or made by options.translator).
  const automata::TranslateOptions& translate_options() const;
  /// B (Definition 3).
  const automata::Buchi& automaton() const;
  /// The product, its SCCs and the feedback policy; replans for Algorithm 3 come from here.
  const Planner& planner() const;
  /// The optimal plan from x0, or its diagnosis. When the exclusive groups make B empty
  /// although φ is satisfiable, the world, not φ, is to blame: the diagnosis is then made with
  /// the automaton without groups.
  const Plan& plan() const;
  /// One sentence per proposition of φ that names no region of the world, with the hint to
  /// quote a region name the parser misread (abstraction::unknown_proposition_messages).
  const std::vector<std::string>& warnings() const;
  /// How long the stages took (the product's and the search's times are in plan().stats).
  const TaskTimes& seconds() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// load_scene(world_file, options.mesh), then Task(scene, phi, options).
Task load_task(const std::filesystem::path& world_file, logic::Formula phi,
               const TaskOptions& options = {});

}  // namespace tlmp::planning
