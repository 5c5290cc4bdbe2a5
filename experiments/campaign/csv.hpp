#pragma once
// The campaign's CSV file (docs/results/campaign.csv): one header line and one row per case,
// formulas and messages quoted (RFC 4180), read back for --merge.

#include <string>
#include <vector>

#include "tlmp/verify/campaign.hpp"

namespace tlmp::campaign {

/// The header line: the CaseResult fields in column order, the failure message last.
std::string csv_header();
/// One case as a CSV line (numbers with 17 significant digits, so they read back the same).
std::string csv_row(const verify::CaseResult& r);
/// Reads rows written by csv_row back (headers and blank lines skipped); throws
/// std::invalid_argument naming SOURCE:LINE of a malformed row.
std::vector<verify::CaseResult> parse_csv(const std::string& text, const std::string& source);

/// A double with 17 significant digits (the CSV's and the summary's number format).
std::string number(double x);

}  // namespace tlmp::campaign
