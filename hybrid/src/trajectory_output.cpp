// The trajectory as TRAJ.json and as SVG overlays (supervisor.hpp; docs/hybrid.md). The JSON is
// written by hand (the hybrid module has no JSON dependency): numbers in the shortest form that
// reads back to the same double, strings escaped per RFC 8259.

#include <charconv>
#include <cmath>
#include <cstdio>
#include <string>

#include "tlmp/hybrid/supervisor.hpp"

namespace tlmp::hybrid {

namespace {

namespace pl = tlmp::planning;

class JsonWriter {
 public:
  JsonWriter& raw(std::string_view text) {
    out_ += text;
    return *this;
  }
  JsonWriter& number(double v) {
    if (!std::isfinite(v)) return raw("null");
    char buffer[64];
    const auto end = std::to_chars(buffer, buffer + sizeof buffer, v).ptr;
    out_.append(buffer, end);
    return *this;
  }
  JsonWriter& integer(std::size_t v) { return raw(std::to_string(v)); }
  JsonWriter& boolean(bool v) { return raw(v ? "true" : "false"); }
  JsonWriter& string(std::string_view s) {
    out_ += '"';
    for (const char c : s) {
      switch (c) {
        case '"': out_ += "\\\""; break;
        case '\\': out_ += "\\\\"; break;
        case '\n': out_ += "\\n"; break;
        case '\t': out_ += "\\t"; break;
        case '\r': out_ += "\\r"; break;
        default:
          if (static_cast<unsigned char>(c) < 0x20) {
            char escape[8];
            std::snprintf(escape, sizeof escape, "\\u%04x", static_cast<unsigned>(c));
            out_ += escape;
          } else {
            out_ += c;
          }
      }
    }
    out_ += '"';
    return *this;
  }
  JsonWriter& point(const Point& x) {
    raw("[").number(x.x()).raw(", ").number(x.y()).raw("]");
    return *this;
  }
  JsonWriter& key(std::string_view name) {
    string(name).raw(": ");
    return *this;
  }
  std::string take() { return std::move(out_); }

 private:
  std::string out_;
};

void write_steps(JsonWriter& j, const std::vector<pl::PlanStep>& steps) {
  j.raw("[");
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const pl::PlanStep& s = steps[i];
    j.raw(i ? ", " : "").raw("{").key("triangle").integer(s.triangle.value());
    j.raw(", ").key("buchi").integer(s.buchi.value()).raw(", ").key("point").point(s.point).raw("}");
  }
  j.raw("]");
}

}  // namespace

std::string trajectory_json(const ExecutionResult& result, const planning::Plan& plan,
                            std::string_view world, std::string_view formula) {
  const Trajectory& trajectory = result.trajectory;
  JsonWriter j;
  j.raw("{\n  ").key("world").string(world).raw(",\n  ").key("formula").string(formula);
  j.raw(",\n  ").key("accepted").boolean(result.accepted);
  j.raw(",\n  ").key("violated").boolean(result.violated);
  j.raw(",\n  ").key("stop_reason").string(result.stop_reason);
  j.raw(",\n  ").key("crossings").integer(result.crossings);
  j.raw(",\n  ").key("divergences").integer(result.divergences);
  j.raw(",\n  ").key("missed_transitions").integer(result.missed_transitions);
  j.raw(",\n  ").key("laps").integer(result.laps_completed);
  j.raw(",\n  ").key("plan").raw("{").key("halts").boolean(plan.halts).raw(", ").key("prefix");
  write_steps(j, plan.prefix);
  j.raw(", ").key("cycle");
  write_steps(j, plan.cycle);
  j.raw("}");

  j.raw(",\n  ").key("samples").raw("[");
  for (std::size_t i = 0; i < trajectory.samples.size(); ++i) {
    const Sample& s = trajectory.samples[i];
    j.raw(i ? ",\n    " : "\n    ").raw("[").number(s.t).raw(", ").number(s.x.x()).raw(", ");
    j.number(s.x.y()).raw("]");
  }
  j.raw("\n  ]");

  j.raw(",\n  ").key("transitions").raw("[");
  for (std::size_t i = 0; i < trajectory.transitions.size(); ++i) {
    const Transition& c = trajectory.transitions[i];
    j.raw(i ? ",\n    " : "\n    ").raw("{").key("t").number(c.t);
    j.raw(", ").key("from").integer(c.from.value()).raw(", ").key("to").integer(c.to.value());
    j.raw(", ").key("teleport").boolean(c.teleport).raw("}");
  }
  j.raw(trajectory.transitions.empty() ? "]" : "\n  ]");

  j.raw(",\n  ").key("teleports").raw("[");
  for (std::size_t i = 0; i < trajectory.teleports.size(); ++i) {
    const Teleport& jump = trajectory.teleports[i];
    j.raw(i ? ",\n    " : "\n    ").raw("{").key("t").number(jump.t);
    j.raw(", ").key("from").point(jump.from).raw(", ").key("to").point(jump.to).raw("}");
  }
  j.raw(trajectory.teleports.empty() ? "]" : "\n  ]");

  j.raw(",\n  ").key("replans").raw("[");
  for (std::size_t i = 0; i < trajectory.replans.size(); ++i) {
    const Replan& r = trajectory.replans[i];
    j.raw(i ? ",\n    " : "\n    ").raw("{").key("t").number(r.t);
    j.raw(", ").key("triangle").integer(r.triangle.value()).raw(", ").key("buchi").integer(r.buchi.value());
    j.raw(", ").key("reason").string(r.reason).raw("}");
  }
  j.raw(trajectory.replans.empty() ? "]" : "\n  ]");
  if (trajectory.cycle_from) j.raw(",\n  ").key("cycle_from").number(*trajectory.cycle_from);
  j.raw("\n}\n");
  return j.take();
}

std::vector<abstraction::SvgPolyline> trajectory_overlays(const ExecutionResult& result) {
  const Trajectory& trajectory = result.trajectory;
  std::vector<abstraction::SvgPolyline> overlays;
  if (trajectory.samples.empty()) return overlays;
  abstraction::SvgPolyline path;
  path.colour = "#d62728";
  std::size_t next_teleport = 0;
  for (std::size_t i = 0; i < trajectory.samples.size(); ++i) {
    const Sample& s = trajectory.samples[i];
    // A teleport is two samples at its instant (from, to): the path breaks between them.
    if (next_teleport < trajectory.teleports.size() && i > 0 &&
        s.t == trajectory.teleports[next_teleport].t && s.x == trajectory.teleports[next_teleport].to) {
      overlays.push_back(path);
      path.points.clear();
      ++next_teleport;
    }
    path.points.push_back(s.x);
  }
  overlays.push_back(path);

  abstraction::SvgPolyline jumps;
  jumps.colour = "#7f7f7f";
  jumps.width_px = 1;
  jumps.dashed = true;
  for (const Teleport& jump : trajectory.teleports) {
    abstraction::SvgPolyline line = jumps;
    line.points = {jump.from, jump.to};
    line.markers = {jump.to};
    overlays.push_back(line);
  }

  // Circles at the divergences, like Fig. 1: where the supervisor replanned (the position at
  // that instant — after a teleport, its target) and where it found the violation.
  abstraction::SvgPolyline divergences;
  divergences.colour = "#1f77b4";
  divergences.width_px = 2;
  // Replans are in time order: one pass over the samples.
  std::size_t sample = 0;
  for (const Replan& r : trajectory.replans) {
    while (sample + 1 < trajectory.samples.size() && trajectory.samples[sample + 1].t <= r.t) ++sample;
    divergences.markers.push_back(trajectory.samples[sample].x);
  }
  if (result.violated && !trajectory.samples.empty()) divergences.markers.push_back(trajectory.samples.back().x);
  if (!divergences.markers.empty()) overlays.push_back(divergences);
  return overlays;
}

}  // namespace tlmp::hybrid
