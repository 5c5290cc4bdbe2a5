// The campaign's CSV file (experiments/campaign/csv.hpp): rows read back to the same results,
// and malformed rows are rejected with their line.
#include <catch2/catch.hpp>

#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

#include "csv.hpp"
#include "support/property.hpp"

namespace ca = tlmp::campaign;
namespace ve = tlmp::verify;

TEST_CASE("CSV rows read back to the same results") {
  tlmp::test::check_property("parse_csv(csv_row(r)) == r", 100, [] {
    ve::CaseResult r;
    r.seed = *rc::gen::arbitrary<std::uint64_t>();
    r.mode = *rc::gen::element(ve::CaseMode::EventDriven, ve::CaseMode::Sampled, ve::CaseMode::SafeSampled);
    r.sample_dt = *rc::gen::element(0.0, 0.25, 1.0 / 3.0, 2.0);
    r.no_progress = *rc::gen::arbitrary<bool>();
    r.formula = *rc::gen::element<std::string>("F r1 & G !r2", "\"quoted\" U r3", "a, b", "");
    r.triangles = *rc::gen::inRange<std::size_t>(0, 100000);
    r.teleports = *rc::gen::inRange<std::size_t>(0, 10);
    r.accepted = *rc::gen::arbitrary<bool>();
    r.continuous_closed = *rc::gen::arbitrary<bool>();
    r.unseen_safety_violation = *rc::gen::arbitrary<bool>();
    r.robustness = *rc::gen::element(-0.125, 0.0, 1.0 / 3.0, 1e-300);
    r.seconds = *rc::gen::element(0.0, 0.1, 12.5);
    r.failure = *rc::gen::element<std::string>("", "a, \"b\"; c");
    r.untriangulable = *rc::gen::arbitrary<bool>();
    r.failure_note = *rc::gen::element<std::string>("", "mesh refinement failed (CGAL: n == zone.fh)");
    const std::vector<ve::CaseResult> back = ca::parse_csv(ca::csv_header() + ca::csv_row(r), "x.csv");
    RC_ASSERT(back.size() == 1u);
    const ve::CaseResult& b = back[0];
    RC_ASSERT(b.seed == r.seed);
    RC_ASSERT(b.mode == r.mode);
    RC_ASSERT(b.formula == r.formula);
    RC_ASSERT(b.triangles == r.triangles);
    RC_ASSERT(b.teleports == r.teleports);
    RC_ASSERT(b.accepted == r.accepted);
    RC_ASSERT(b.continuous_closed == r.continuous_closed);
    RC_ASSERT(b.unseen_safety_violation == r.unseen_safety_violation);
    RC_ASSERT(b.robustness == r.robustness);
    RC_ASSERT(b.seconds == r.seconds);
    RC_ASSERT(b.sample_dt == r.sample_dt);
    RC_ASSERT(b.no_progress == r.no_progress);
    RC_ASSERT(b.failure == r.failure);
    RC_ASSERT(b.untriangulable == r.untriangulable);
    RC_ASSERT(b.failure_note == r.failure_note);
  });
}

TEST_CASE("malformed CSV rows are rejected with their line") {
  const std::string good = ca::csv_row(ve::CaseResult{});
  CHECK_THROWS_WITH(ca::parse_csv(ca::csv_header() + "1,event,x\n", "a.csv"),
                    Catch::Contains("a.csv:2:") && Catch::Contains("fields"));
  // The `skipped` flag (9th field) set to 7. The default row's formula is "" (no comma).
  std::vector<std::string> fields;
  std::stringstream row(good.substr(0, good.size() - 1));
  for (std::string field; std::getline(row, field, ',');) fields.push_back(field);
  REQUIRE(fields.size() == 28);
  fields[8] = "7";
  std::string bad_flag;
  for (const std::string& field : fields) bad_flag += (bad_flag.empty() ? "" : ",") + field;
  CHECK_THROWS_WITH(ca::parse_csv(bad_flag, "b.csv"), Catch::Contains("b.csv:1:"));
  CHECK_THROWS_WITH(ca::parse_csv("\"open,quote\n", "c.csv"), Catch::Contains("c.csv:1:"));
}

TEST_CASE("the CSV's header and a row, byte for byte (the format of docs/results/campaign.csv)") {
  CHECK(ca::csv_header() ==
        "seed,mode,formula,triangles,regions,holes,teleports,formula_draws,skipped,accepted,"
        "supervisor_violated,certified,controllers,discrete,continuous_closed,continuous_entered,agree,"
        "robustness,crossings,replans,missed_transitions,unseen_safety_violation,seconds,sample_dt,"
        "no_progress,untriangulable,"
        "failure_note,failure\n");
  ve::CaseResult r;
  r.seed = 2, r.formula = "Fr1 & \"r2\"", r.triangles = 166, r.regions = 3, r.holes = 3, r.teleports = 3;
  r.formula_draws = 1, r.accepted = true, r.certified = true, r.controllers = 20, r.discrete = true;
  r.continuous_closed = r.continuous_entered = r.discrete_continuous_agree = true;
  r.robustness = 0.15946900527698293, r.crossings = 9, r.replans = 3, r.seconds = 0.1;
  r.failure = "a, b";
  CHECK(ca::csv_row(r) ==
        "2,event,\"Fr1 & \"\"r2\"\"\",166,3,3,3,1,0,1,0,1,20,1,1,1,1,0.15946900527698293,9,3,0,0,"
        "0.10000000000000001,0,0,0,\"\",\"a, b\"\n");
}
