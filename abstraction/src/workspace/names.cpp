// The names of the regions (names.hpp).

#include "names.hpp"

#include <map>
#include <string>

#include "tlmp/abstraction/world_names.hpp"

namespace tlmp::abstraction::detail {

void check_region_names(const std::vector<Region>& regions, const Reporter& report) {
  std::map<std::string, std::size_t, std::less<>> seen;
  for (std::size_t i = 0; i < regions.size(); ++i) {
    const std::string path = region_path(i) + ".name";
    const std::string& name = regions[i].name;
    if (const auto problem = region_name_problem(name))
      report.fail(path, quote_name(name) + " cannot name an atomic proposition: " + *problem);
    const auto [it, inserted] = seen.emplace(name, i);
    if (!inserted)
      report.fail(path, "duplicate region name " + quote_name(name) + " (also " + region_path(it->second) + ".name)");
  }
}

}  // namespace tlmp::abstraction::detail
