#pragma once
// The campaign's summary: the counts over its cases and the Markdown table the experiment
// prints (docs/verify.md, "Campaigns").

#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "tlmp/verify/campaign.hpp"

namespace tlmp::campaign {

/// Counts over the cases of one supervision mode and sampling period that ran.
struct ModeCounts {
  std::size_t ran = 0, accepted = 0, continuous = 0, missed = 0, no_progress = 0;
  std::size_t with_safety = 0, unseen_safety_violations = 0, failed = 0;
  double seconds = 0;
};

/// Counts over the cases of a campaign (skipped and untriangulable cases apart from those that
/// ran).
struct CampaignSummary {
  std::size_t safe_sampled = 0;
  /// Per mode and sampling period (0 for event-driven).
  std::map<std::pair<verify::CaseMode, double>, ModeCounts> by_mode;
  std::size_t cases = 0, skipped = 0, failed = 0, untriangulable = 0;
  std::vector<std::uint64_t> untriangulable_seeds;
  std::size_t event_driven = 0, sampled = 0;
  std::size_t accepted = 0, supervisor_violated = 0;
  std::size_t certified = 0, controllers = 0;
  std::size_t discrete_satisfied = 0, continuous_entered = 0, continuous_closed = 0;
  std::size_t agree = 0;
  std::size_t closed_entered_differ = 0;  ///< the closed-set reading changed the verdict
  std::size_t sampled_missed = 0;         ///< sampled cases with missed transitions
  std::size_t unseen_safety_violations = 0;
  std::size_t sampled_with_safety = 0;    ///< sampled cases whose φ has a safety conjunct
  double min_robustness = 0, mean_seconds = 0;
  std::vector<std::uint64_t> failed_seeds;
};

/// The summary of the cases' results, in any order.
CampaignSummary summarize(const std::vector<verify::CaseResult>& results);
/// The summary as a Markdown table (the closing-note table).
std::string summary_table(const CampaignSummary& s);
/// The per-mode table: for each supervision mode and period the runs, the completion rate,
/// the continuous verdict, missed transitions, progress stops and the real (unseen) safety
/// violations.
std::string mode_table(const CampaignSummary& s);
/// The per-mode counts as CSV (mode,dt,runs,completed_percent,satisfied_percent,
/// missed_percent,no_progress_percent,unseen_safety_percent), for the campaign's chart.
std::string mode_csv(const CampaignSummary& s);

}  // namespace tlmp::campaign
