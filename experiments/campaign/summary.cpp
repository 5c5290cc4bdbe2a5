// The campaign's summary (summary.hpp).
#include "summary.hpp"

#include <algorithm>
#include <limits>
#include <sstream>

#include "csv.hpp"
#include "tlmp/logic/parse.hpp"

namespace tlmp::campaign {

namespace lo = tlmp::logic;
using verify::CaseMode;
using verify::CaseResult;
using verify::safety_conjuncts;

CampaignSummary summarize(const std::vector<CaseResult>& results) {
  CampaignSummary s;
  s.min_robustness = std::numeric_limits<double>::infinity();
  double seconds = 0;
  for (const CaseResult& r : results) {
    ++s.cases;
    seconds += r.seconds;
    if (!r.passed()) {
      ++s.failed;
      s.failed_seeds.push_back(r.seed);
    }
    if (r.untriangulable) {
      ++s.untriangulable;
      s.untriangulable_seeds.push_back(r.seed);
      continue;
    }
    if (r.skipped) {
      ++s.skipped;
      continue;
    }
    const bool sampled = r.mode == CaseMode::Sampled;
    if (r.mode == CaseMode::SafeSampled) ++s.safe_sampled;
    else ++(sampled ? s.sampled : s.event_driven);
    ModeCounts& m = s.by_mode[{r.mode, r.mode == CaseMode::EventDriven ? 0.0 : r.sample_dt}];
    ++m.ran;
    m.accepted += r.accepted;
    m.continuous += r.continuous_entered;
    m.missed += r.missed_transitions > 0;
    m.no_progress += r.no_progress;
    m.failed += !r.passed();
    m.seconds += r.seconds;
    if (r.mode != CaseMode::EventDriven) {
      const bool safety = !safety_conjuncts(lo::parse_formula_or_throw(r.formula)).empty();
      m.with_safety += safety;
      m.unseen_safety_violations += r.unseen_safety_violation;
    }
    s.accepted += r.accepted;
    s.supervisor_violated += r.supervisor_violated;
    s.certified += r.certified;
    s.controllers += r.controllers;
    s.discrete_satisfied += r.discrete;
    s.continuous_entered += r.continuous_entered;
    s.continuous_closed += r.continuous_closed;
    s.agree += r.discrete_continuous_agree;
    s.closed_entered_differ += r.continuous_closed != r.continuous_entered;
    if (sampled) {
      s.sampled_missed += r.missed_transitions > 0;
      s.unseen_safety_violations += r.unseen_safety_violation;
      s.sampled_with_safety += !safety_conjuncts(lo::parse_formula_or_throw(r.formula)).empty();
    }
    if (r.mode == CaseMode::EventDriven && r.accepted) s.min_robustness = std::min(s.min_robustness, r.robustness);
  }
  if (s.min_robustness == std::numeric_limits<double>::infinity()) s.min_robustness = 0;
  s.mean_seconds = s.cases ? seconds / static_cast<double>(s.cases) : 0;
  return s;
}

std::string summary_table(const CampaignSummary& s) {
  const std::size_t ran = s.cases - s.skipped - s.untriangulable;
  std::ostringstream out;
  out << "| quantity | value |\n|---|---|\n";
  out << "| cases (seeds) | " << s.cases << " |\n";
  out << "| skipped (no satisfiable formula drawn) | " << s.skipped << " |\n";
  out << "| worlds tlmp cannot triangulate (TriangulationError) | " << s.untriangulable;
  if (!s.untriangulable_seeds.empty()) {
    out << " (seeds";
    for (std::size_t i = 0; i < s.untriangulable_seeds.size() && i < 10; ++i) out << ' ' << s.untriangulable_seeds[i];
    out << (s.untriangulable_seeds.size() > 10 ? " …)" : ")");
  }
  out << " |\n";
  out << "| ran: event-driven / sampled | " << s.event_driven << " / " << s.sampled << " |\n";
  out << "| ran: safe sampled | " << s.safe_sampled << " |\n";
  out << "| **failed properties** | **" << s.failed << "** |\n";
  out << "| accepted by the supervisor | " << s.accepted << " / " << ran << " |\n";
  out << "| Remark 1 violations declared | " << s.supervisor_violated << " |\n";
  out << "| controllers certified (cases) | " << s.certified << " / " << ran << " ("
      << s.controllers << " controllers) |\n";
  out << "| discrete verdict = continuous (right-continuous) | " << s.agree << " / " << ran << " |\n";
  out << "| satisfied: discrete / continuous right-continuous / continuous closed | "
      << s.discrete_satisfied << " / " << s.continuous_entered << " / " << s.continuous_closed
      << " |\n";
  out << "| closed-set reading changes the verdict | " << s.closed_entered_differ << " |\n";
  out << "| sampled runs with missed transitions | " << s.sampled_missed << " / " << s.sampled
      << " |\n";
  out << "| sampled: unseen safety violations / runs with a safety conjunct | "
      << s.unseen_safety_violations << " / " << s.sampled_with_safety << " |\n";
  out << "| least robustness of an accepted event-driven run | " << number(s.min_robustness)
      << " |\n";
  out << "| mean seconds per case | " << number(s.mean_seconds) << " |\n";
  return out.str();
}

}  // namespace tlmp::campaign

namespace tlmp::campaign {

namespace {

std::string percent(std::size_t part, std::size_t whole) {
  if (whole == 0) return "–";
  std::ostringstream out;
  out.setf(std::ios::fixed);
  out.precision(1);
  out << 100.0 * static_cast<double>(part) / static_cast<double>(whole) << " %";
  return out.str();
}

double share(std::size_t part, std::size_t whole) {
  return whole == 0 ? 0.0 : 100.0 * static_cast<double>(part) / static_cast<double>(whole);
}

const char* mode_label(CaseMode mode) {
  switch (mode) {
    case CaseMode::Sampled: return "plain sampled";
    case CaseMode::SafeSampled: return "safe sampled";
    case CaseMode::EventDriven: break;
  }
  return "event-driven (0–3 teleports)";
}

}  // namespace

std::string mode_table(const CampaignSummary& s) {
  std::ostringstream out;
  out << "| mode | dt (s) | runs | completed | satisfied (continuous) | with missed transitions | "
         "stopped for no progress | real safety violations / runs with a safety conjunct | "
         "failed properties | mean ms |\n|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& [key, m] : s.by_mode) {
    out << "| " << mode_label(key.first) << " | " << (key.first == CaseMode::EventDriven ? "–" : number(key.second))
        << " | " << m.ran << " | " << m.accepted << " (" << percent(m.accepted, m.ran) << ") | " << m.continuous
        << " (" << percent(m.continuous, m.ran) << ") | " << m.missed << " | " << m.no_progress << " | ";
    if (key.first == CaseMode::EventDriven) {
      out << "– | ";
    } else {
      out << m.unseen_safety_violations << " / " << m.with_safety << " ("
          << percent(m.unseen_safety_violations, m.with_safety) << ") | ";
    }
    std::ostringstream ms;
    ms.setf(std::ios::fixed);
    ms.precision(1);
    ms << (m.ran ? 1000 * m.seconds / static_cast<double>(m.ran) : 0.0);
    out << m.failed << " | " << ms.str() << " |\n";
  }
  return out.str();
}

std::string mode_csv(const CampaignSummary& s) {
  std::ostringstream out;
  out << "mode,dt,runs,completed_percent,satisfied_percent,missed_percent,no_progress_percent,"
         "unseen_safety_percent\n";
  for (const auto& [key, m] : s.by_mode) {
    const char* name = key.first == CaseMode::Sampled ? "plain" : key.first == CaseMode::SafeSampled ? "safe" : "event";
    out << name << ',' << number(key.second) << ',' << m.ran << ',' << number(share(m.accepted, m.ran)) << ','
        << number(share(m.continuous, m.ran)) << ',' << number(share(m.missed, m.ran)) << ','
        << number(share(m.no_progress, m.ran)) << ',' << number(share(m.unseen_safety_violations, m.with_safety))
        << '\n';
  }
  return out.str();
}

}  // namespace tlmp::campaign
