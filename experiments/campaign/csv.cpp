// The campaign's CSV file (csv.hpp).
#include "csv.hpp"

#include <array>
#include <cstddef>
#include <iomanip>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace tlmp::campaign {

using verify::CaseMode;
using verify::CaseResult;

namespace {

std::string quoted(const std::string& s) {
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

/// Splits one CSV line (RFC 4180 quoting, no embedded newlines).
std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> fields(1);
  bool in_quotes = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (in_quotes) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        fields.back() += '"';
        ++i;
      } else if (c == '"') {
        in_quotes = false;
      } else {
        fields.back() += c;
      }
    } else if (c == '"') {
      in_quotes = true;
    } else if (c == ',') {
      fields.emplace_back();
    } else {
      fields.back() += c;
    }
  }
  if (in_quotes) throw std::invalid_argument("unterminated quoted field");
  return fields;
}

constexpr std::array<const char*, 25> kColumns = {
    "seed",       "mode",         "formula",     "triangles",  "regions",
    "holes",      "teleports",    "formula_draws", "skipped",  "accepted",
    "supervisor_violated", "certified", "controllers", "discrete", "continuous_closed",
    "continuous_entered", "agree", "robustness", "crossings",   "replans",
    "missed_transitions", "unseen_safety_violation", "seconds", "sample_dt", "no_progress"};
// Then the columns untriangulable and failure_note, and the failure message (last).

}  // namespace

const char* mode_name(CaseMode mode) {
  switch (mode) {
    case CaseMode::Sampled: return "sampled";
    case CaseMode::SafeSampled: return "safe";
    case CaseMode::EventDriven: break;
  }
  return "event";
}

CaseMode mode_of(const std::string& name) {
  if (name == "event") return CaseMode::EventDriven;
  if (name == "sampled") return CaseMode::Sampled;
  if (name == "safe") return CaseMode::SafeSampled;
  throw std::invalid_argument("mode '" + name + "' is not event, sampled or safe");
}

std::string number(double x) {
  std::ostringstream out;
  out << std::setprecision(17) << x;
  return out.str();
}

std::string csv_header() {
  std::string h;
  for (const char* c : kColumns) h += std::string(c) + ",";
  return h + "untriangulable,failure_note,failure\n";
}

std::string csv_row(const CaseResult& r) {
  const auto b = [](bool v) { return std::string(v ? "1" : "0"); };
  std::ostringstream out;
  out << r.seed << ',' << mode_name(r.mode) << ','
      << quoted(r.formula) << ',' << r.triangles << ',' << r.regions << ',' << r.holes << ','
      << r.teleports << ',' << r.formula_draws << ',' << b(r.skipped) << ',' << b(r.accepted)
      << ',' << b(r.supervisor_violated) << ',' << b(r.certified) << ',' << r.controllers << ','
      << b(r.discrete) << ',' << b(r.continuous_closed) << ',' << b(r.continuous_entered) << ','
      << b(r.discrete_continuous_agree) << ',' << number(r.robustness) << ',' << r.crossings
      << ',' << r.replans << ',' << r.missed_transitions << ',' << b(r.unseen_safety_violation)
      << ',' << number(r.seconds) << ',' << number(r.sample_dt) << ',' << b(r.no_progress) << ','
      << b(r.untriangulable) << ',' << quoted(r.failure_note)
      << ',' << quoted(r.failure) << '\n';
  return out.str();
}

std::vector<CaseResult> parse_csv(const std::string& text, const std::string& source) {
  std::vector<CaseResult> results;
  std::istringstream in(text);
  std::string line;
  for (std::size_t line_number = 1; std::getline(in, line); ++line_number) {
    if (line.empty() || line.rfind("seed,", 0) == 0) continue;  // blank or a header
    const std::string where = source + ":" + std::to_string(line_number) + ": ";
    try {
      const std::vector<std::string> f = split_csv(line);
      if (f.size() != kColumns.size() + 3) {
        throw std::invalid_argument("expected " + std::to_string(kColumns.size() + 3) +
                                    " fields, got " + std::to_string(f.size()));
      }
      const auto u = [&](std::size_t i) { return static_cast<std::size_t>(std::stoull(f[i])); };
      const auto flag = [&](std::size_t i) {
        if (f[i] != "0" && f[i] != "1") {
          throw std::invalid_argument("field " + std::to_string(i + 1) + " is not 0 or 1");
        }
        return f[i] == "1";
      };
      CaseResult r;
      r.seed = std::stoull(f[0]);
      r.mode = mode_of(f[1]);
      r.formula = f[2];
      r.triangles = u(3), r.regions = u(4), r.holes = u(5), r.teleports = u(6);
      r.formula_draws = u(7);
      r.skipped = flag(8), r.accepted = flag(9), r.supervisor_violated = flag(10);
      r.certified = flag(11);
      r.controllers = u(12);
      r.discrete = flag(13), r.continuous_closed = flag(14), r.continuous_entered = flag(15);
      r.discrete_continuous_agree = flag(16);
      r.robustness = std::stod(f[17]);
      r.crossings = u(18), r.replans = u(19), r.missed_transitions = u(20);
      r.unseen_safety_violation = flag(21);
      r.seconds = std::stod(f[22]);
      r.sample_dt = std::stod(f[23]);
      r.no_progress = flag(24);
      r.untriangulable = flag(25);
      r.failure_note = f[26];
      r.failure = f[27];
      results.push_back(std::move(r));
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(where + e.what());
    } catch (const std::out_of_range&) {
      throw std::invalid_argument(where + "a number out of range");
    }
  }
  return results;
}

}  // namespace tlmp::campaign
