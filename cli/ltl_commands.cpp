// `tlmp ltl …`: the formula tools of the logic module on the command line.
#include "ltl_commands.hpp"

#include <iostream>
#include <memory>
#include <variant>

#include "common.hpp"
#include "tlmp/logic/classify.hpp"
#include "tlmp/logic/parse.hpp"
#include "tlmp/logic/print.hpp"
#include "tlmp/logic/rewrite.hpp"
#include "tlmp/logic/semantics.hpp"

namespace tlmp::cli {

namespace {

using logic::Formula;
using nlohmann::json;

const std::vector<std::string> kSyntaxNames = {"spot", "spin", "lbt", "latex", "unicode"};

struct FormulaOptions {
  std::string formula;
  std::string file;
  std::string syntax = "spot";
  bool json = false;
};

void add_formula_options(CLI::App& command, FormulaOptions& options, bool with_syntax) {
  command.add_option("FORMULA", options.formula, "LTL formula (Spot, LTL2BA or SPIN spelling)");
  command.add_option("--file,-F", options.file,
                     "read one formula per line from FILE (blank lines and # comments skipped)");
  if (with_syntax) {
    command.add_option("--syntax,-s", options.syntax, "output syntax")
        ->check(CLI::IsMember(kSyntaxNames))
        ->capture_default_str();
  }
  command.add_flag("--json", options.json, "print one JSON object on stdout");
}

/// Runs `transform` on every input formula and prints the results one per line, or as JSON.
int run_transform(const FormulaOptions& options, Formula (*transform)(Formula)) {
  logic::Syntax syntax = logic::parse_syntax_name(options.syntax);
  json results = json::array();
  for (const FormulaInput& input : read_formulas(options.formula, options.file)) {
    Formula out = transform(input.formula);
    std::string text = logic::to_string(out, syntax);
    if (options.json) {
      results.push_back({{"input", input.text}, {"output", text}, {"syntax", options.syntax},
                         {"input_size", input.formula.size()}, {"output_size", out.size()}});
    } else {
      std::cout << text << '\n';
    }
  }
  if (options.json) print_json(options.file.empty() ? results[0] : json{{"file", options.file}, {"results", results}});
  return kSuccess;
}

Formula identity(Formula f) { return f; }
Formula nnf(Formula f) { return logic::to_nnf(f); }
Formula simplify(Formula f) { return logic::simplify(f); }

json classification_json(const FormulaInput& input) {
  const logic::Classification c = logic::classify(input.formula);
  json j = {{"formula", logic::to_string(input.formula)},
            {"size", c.size},
            {"depth", c.depth},
            {"temporal_depth", c.temporal_depth},
            {"propositions", c.propositions},
            {"boolean", c.boolean},
            {"uses_next", c.uses_next},
            {"stutter_invariant", c.stutter_invariant},
            {"nnf", c.nnf},
            {"eventual", c.eventual},
            {"universal", c.universal},
            {"safety", c.safety},
            {"guarantee", c.guarantee},
            {"obligation", c.obligation},
            {"recurrence", c.recurrence},
            {"persistence", c.persistence},
            {"class", c.hierarchy_class}};
  return j;
}

void print_classification(const json& j) {
  auto yes_no = [](const json& value) { return value.get<bool>() ? "yes" : "no"; };
  std::cout << "formula:            " << j["formula"].get<std::string>() << '\n'
            << "class:              " << j["class"].get<std::string>() << '\n'
            << "size:               " << j["size"] << " (depth " << j["depth"]
            << ", temporal depth " << j["temporal_depth"] << ")\n"
            << "propositions:       ";
  for (const auto& p : j["propositions"]) std::cout << p.get<std::string>() << ' ';
  std::cout << '\n';
  for (const char* key : {"boolean", "uses_next", "stutter_invariant", "nnf", "eventual",
                          "universal", "safety", "guarantee", "obligation", "recurrence",
                          "persistence"}) {
    std::string label = std::string(key) + ":";
    label.resize(20, ' ');
    std::cout << label << yes_no(j[key]) << '\n';
  }
}

int run_classify(const FormulaOptions& options) {
  json results = json::array();
  bool first = true;
  for (const FormulaInput& input : read_formulas(options.formula, options.file)) {
    json j = classification_json(input);
    if (options.json) {
      results.push_back(j);
      continue;
    }
    if (!first) std::cout << '\n';
    first = false;
    print_classification(j);
  }
  if (options.json) print_json(options.file.empty() ? results[0] : json{{"file", options.file}, {"results", results}});
  return kSuccess;
}

struct EvalOptions {
  std::string formula;
  std::string word;
  bool json = false;
};

int run_eval(const EvalOptions& options) {
  Formula f = read_formulas(options.formula, "").front().formula;
  auto parsed = logic::parse_lasso_word(options.word);
  if (auto* error = std::get_if<logic::ParseError>(&parsed)) {
    throw UsageError(error->to_string(options.word));
  }
  const auto& word = std::get<logic::LassoWord>(parsed);
  bool value = logic::evaluate(f, word);
  if (options.json) {
    print_json({{"formula", logic::to_string(f)}, {"word", logic::to_string(word)}, {"value", value}});
  } else {
    std::cout << (value ? "true" : "false") << '\n';
  }
  return value ? kSuccess : kNegative;
}

}  // namespace

void register_ltl_commands(CLI::App& app, int& status) {
  CLI::App* ltl = app.add_subcommand("ltl", "print, rewrite, classify and evaluate formulas");
  ltl->require_subcommand(1);

  struct Transform {
    const char* name;
    const char* help;
    Formula (*function)(Formula);
  };
  for (const Transform& t : {Transform{"print", "print the formula in another syntax", identity},
                             Transform{"nnf", "negation normal form", nnf},
                             Transform{"simplify", "simplify with equivalence-preserving rules", simplify}}) {
    auto options = std::make_shared<FormulaOptions>();
    CLI::App* command = ltl->add_subcommand(t.name, t.help);
    add_formula_options(*command, *options, true);
    command->callback([options, function = t.function, &status] { status = run_transform(*options, function); });
  }

  auto classify_options = std::make_shared<FormulaOptions>();
  CLI::App* classify = ltl->add_subcommand("classify", "size, propositions and syntactic class");
  classify->footer(wrapped("Size, propositions, stutter invariance and the syntactic class of the temporal hierarchy."));
  add_formula_options(*classify, *classify_options, false);
  classify->callback([classify_options, &status] { status = run_classify(*classify_options); });

  auto eval_options = std::make_shared<EvalOptions>();
  CLI::App* eval = ltl->add_subcommand("eval", "truth of the formula on a lasso word");
  eval->footer(wrapped("The semantics oracle on an ultimately periodic word. Exit 0 if true, 1 if false."));
  eval->add_option("FORMULA", eval_options->formula, "LTL formula")->required();
  eval->add_option("--word,-w", eval_options->word,
                   "lasso word: letters separated by ';', the cycle in parentheses, e.g. 'a; a b; (b; !a)'")
      ->required();
  eval->add_flag("--json", eval_options->json, "print one JSON object on stdout");
  eval->callback([eval_options, &status] { status = run_eval(*eval_options); });
}

}  // namespace tlmp::cli
