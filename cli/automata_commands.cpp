// `tlmp translate | accepts | emptiness`: the automata module on the command line.
#include "automata_commands.hpp"

#include <chrono>
#include <fstream>
#include <iostream>
#include <iterator>
#include <memory>
#include <sstream>
#include <variant>

#include "common.hpp"
#include "planning_options.hpp"
#include "tlmp/automata/emptiness.hpp"
#include "tlmp/automata/io.hpp"
#include "tlmp/automata/translate.hpp"
#include "tlmp/logic/print.hpp"

namespace tlmp::cli {

namespace {

using nlohmann::json;

struct TranslateArgs {
  std::string formula;
  std::string format = "hoa";
  bool stats = false;
  std::vector<std::string> exclusive;  // one comma-separated group per occurrence
  std::size_t max_states = automata::TranslateOptions{}.max_states;
  AutomatonSource source;  // --translator (and --automaton: converts a file)
};

std::vector<std::string> split_names(const std::string& list) {
  std::vector<std::string> names;
  std::stringstream in(list);
  for (std::string name; std::getline(in, name, ',');) {
    if (name.empty()) throw UsageError("--exclusive '" + list + "': empty proposition name");
    names.push_back(name);
  }
  if (names.size() < 2) throw UsageError("--exclusive '" + list + "': a group needs at least two propositions");
  return names;
}

automata::TranslateOptions translate_options(const TranslateArgs& args) {
  automata::TranslateOptions options;
  options.max_states = args.max_states;
  for (const auto& group : args.exclusive) options.exclusive.push_back(split_names(group));
  return options;
}

std::string format_automaton(const automata::Buchi& a, const std::string& format) {
  if (format == "hoa") return automata::to_hoa(a);
  if (format == "never") return automata::to_never_claim(a);
  return automata::to_dot(a);
}

/// Translation with the limits turned into usage errors (exit 2), as the contract asks.
automata::Buchi translate_or_usage_error(logic::Formula f, const automata::TranslateOptions& options,
                                         automata::TranslationStats* stats) {
  try {
    return automata::translate(f, options, stats);
  } catch (const automata::TranslationLimit& e) {
    throw UsageError(e.what());
  }
}

/// The automaton of --translator or --automaton, printed as tlmp prints its own.
int run_external_translate(const TranslateArgs& args) {
  if (!args.exclusive.empty()) throw UsageError("--exclusive is an option of tlmp's own translator, not of --translator/--automaton");
  if (!args.source.translator.empty() && !args.source.automaton.empty()) {
    throw UsageError("give --translator CMD or --automaton FILE, not both");
  }
  std::optional<logic::Formula> f;
  if (!args.formula.empty()) f = read_formulas(args.formula, "").front().formula;
  if (!args.source.translator.empty() && !f) throw UsageError("--translator translates FORMULA: give one");
  auto start = std::chrono::steady_clock::now();
  automata::Buchi a = args.source.automaton.empty()
                          ? run_translator(args.source.translator, *f, args.source.timeout)
                          : read_automaton_file(args.source.automaton);
  double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (args.stats) {
    print_json({{"formula", f ? json(logic::to_string(*f)) : json(nullptr)},
                {"states", a.num_states()},
                {"edges", a.num_edges()},
                {"merged_edges", a.num_merged_edges()},
                {"accepting", a.num_accepting()},
                {"propositions", a.propositions()},
                {"seconds", seconds},
                {"stages", nullptr}});
  } else {
    std::cout << format_automaton(a, args.format);
  }
  return kSuccess;
}

int run_translate(const TranslateArgs& args) {
  if (!args.source.translator.empty() || !args.source.automaton.empty()) return run_external_translate(args);
  logic::Formula f = read_formulas(args.formula, "").front().formula;
  automata::TranslateOptions options = translate_options(args);
  automata::TranslationStats stages;
  auto start = std::chrono::steady_clock::now();
  automata::Buchi a = translate_or_usage_error(f, options, &stages);
  double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (args.stats) {
    print_json({{"formula", logic::to_string(f)},
                {"states", a.num_states()},
                {"edges", a.num_edges()},
                {"merged_edges", a.num_merged_edges()},
                {"accepting", a.num_accepting()},
                {"propositions", a.propositions()},
                {"seconds", seconds},
                {"stages", {{"vwaa_states", stages.vwaa_states},
                            {"gba_states", stages.gba_states},
                            {"gba_edges", stages.gba_edges},
                            {"gba_sets", stages.gba_sets},
                            {"ba_states_before_simulation", stages.ba_states_before_simulation}}}});
  } else {
    std::cout << format_automaton(a, args.format);
  }
  return kSuccess;
}

struct AcceptsArgs {
  std::string formula;
  std::string word;
  std::vector<std::string> exclusive;
  bool json = false;
};

logic::LassoWord parse_word_or_usage_error(const std::string& text) {
  auto parsed = logic::parse_lasso_word(text);
  if (auto* error = std::get_if<logic::ParseError>(&parsed)) throw UsageError(error->to_string(text));
  return std::get<logic::LassoWord>(parsed);
}

int run_accepts(const AcceptsArgs& args) {
  logic::Formula f = read_formulas(args.formula, "").front().formula;
  logic::LassoWord w = parse_word_or_usage_error(args.word);
  TranslateArgs t;
  t.exclusive = args.exclusive;
  automata::Buchi a = translate_or_usage_error(f, translate_options(t), nullptr);
  bool accepted = automata::accepts(a, w);
  if (args.json) {
    print_json({{"formula", logic::to_string(f)}, {"word", logic::to_string(w)}, {"accepted", accepted},
                {"states", a.num_states()}});
  } else {
    std::cout << (accepted ? "accepted" : "rejected") << '\n';
  }
  return accepted ? kSuccess : kNegative;
}

struct EmptinessArgs {
  std::string file;
  bool json = false;
};

std::string read_text(const std::string& file) {
  if (file == "-") return std::string(std::istreambuf_iterator<char>(std::cin), {});
  std::ifstream in(file, std::ios::binary);
  if (!in) throw UsageError(file + ": cannot open file");
  return std::string(std::istreambuf_iterator<char>(in), {});
}

std::string states_text(const std::vector<automata::StateId>& states) {
  std::string s;
  for (auto id : states) s += (s.empty() ? "" : " ") + std::to_string(id.value());
  return s;
}

int emptiness_of(const EmptinessArgs& args, const automata::Buchi& a) {
  std::optional<automata::Lasso> lasso = automata::find_accepting_lasso(a);
  if (args.json) {
    json j = {{"file", args.file}, {"states", a.num_states()}, {"edges", a.num_edges()}, {"empty", !lasso}};
    if (lasso) {
      j["prefix"] = json::array();
      for (auto s : lasso->prefix) j["prefix"].push_back(s.value());
      j["cycle"] = json::array();
      for (auto s : lasso->cycle) j["cycle"].push_back(s.value());
      j["word"] = logic::to_string(automata::word_of(a, *lasso));
    }
    print_json(j);
  } else if (lasso) {
    std::cout << "non-empty\n"
              << "prefix: " << states_text(lasso->prefix) << '\n'
              << "cycle:  " << states_text(lasso->cycle) << '\n'
              << "word:   " << logic::to_string(automata::word_of(a, *lasso)) << '\n';
  } else {
    std::cout << "empty\n";
  }
  return lasso ? kSuccess : kNegative;
}

/// Every automaton of the file (a HOA stream holds several): exit 0 when all are non-empty.
int run_emptiness(const EmptinessArgs& args) {
  automata::ReadStreamResult read = automata::read_automata(read_text(args.file));
  if (auto* error = std::get_if<logic::ParseError>(&read)) throw UsageError(error->to_string(args.file));
  const auto& all = std::get<std::vector<automata::Buchi>>(read);
  if (all.empty()) throw UsageError(args.file + ": no automaton");
  int status = kSuccess;
  for (std::size_t i = 0; i < all.size(); ++i) {
    if (all.size() > 1 && !args.json) std::cout << "automaton " << i + 1 << (all[i].name.empty() ? "" : " (" + all[i].name + ")") << ": ";
    if (emptiness_of(args, all[i]) != kSuccess) status = kNegative;
  }
  return status;
}

}  // namespace

void register_automata_commands(CLI::App& app, int& status) {
  auto t = std::make_shared<TranslateArgs>();
  CLI::App* translate = app.add_subcommand("translate", "translate an LTL formula into a Büchi automaton");
  translate->footer(wrapped("The automaton as HOA (default), a SPIN never claim or DOT; --stats for its size."));
  translate->add_option("FORMULA", t->formula, "LTL formula (may be omitted with --automaton)");
  translate->add_option("--format,-f", t->format, "output format")
      ->check(CLI::IsMember({"hoa", "never", "dot"}))
      ->capture_default_str();
  translate->add_flag("--stats", t->stats, "print one JSON object: states, edges, accepting, seconds");
  translate->add_option("--exclusive,-e", t->exclusive,
                        "a group of mutually exclusive propositions, comma separated (repeatable)");
  translate->add_option("--max-states", t->max_states, "state limit of every stage")
      ->check(at_least_one())
      ->capture_default_str();
  add_automaton_options(*translate, t->source);
  translate->callback([t, &status] {
    if (t->formula.empty() && t->source.automaton.empty()) throw UsageError("give FORMULA (or --automaton FILE)");
    status = run_translate(*t);
  });

  auto a = std::make_shared<AcceptsArgs>();
  CLI::App* accepts = app.add_subcommand("accepts", "does the formula's automaton accept a lasso word?");
  accepts->footer(wrapped("Translates FORMULA and runs the automaton on the lasso word. Exit 0 if it accepts, 1 if not."));
  accepts->add_option("FORMULA", a->formula, "LTL formula")->required();
  accepts->add_option("--word,-w", a->word, "lasso word, e.g. 'a; a b; (b; !a)'")->required();
  accepts->add_option("--exclusive,-e", a->exclusive, "a group of mutually exclusive propositions (repeatable)");
  accepts->add_flag("--json", a->json, "print one JSON object on stdout");
  accepts->callback([a, &status] { status = run_accepts(*a); });

  auto e = std::make_shared<EmptinessArgs>();
  CLI::App* emptiness = app.add_subcommand("emptiness", "is an automaton (HOA or never claim) empty?");
  emptiness->footer(wrapped("Exit 0 with an accepting lasso of the automaton, 1 if its language is empty."));
  emptiness->add_option("FILE", e->file, "automaton file, or - for standard input")->required();
  emptiness->add_flag("--json", e->json, "print one JSON object on stdout");
  emptiness->callback([e, &status] { status = run_emptiness(*e); });
}

}  // namespace tlmp::cli
