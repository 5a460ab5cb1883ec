#include "cli/option_checks.h"

#include <fmt/format.h>
#include <sched.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <vector>

#include "common/printable_text.h"
#include "spec/nearest_key.h"

namespace rheo::cli {
namespace {

CLI::Validator number_check(bool allow_zero) {
  const char* what = allow_zero ? "a finite number >= 0" : "a finite number > 0";
  return CLI::Validator(
      [allow_zero, what](std::string& text) -> std::string {
        char* end = nullptr;
        errno = 0;
        const double value = std::strtod(text.c_str(), &end);
        const bool parsed = end != text.c_str() && *end == '\0' && errno != ERANGE;
        if (parsed && std::isfinite(value) && (allow_zero ? value >= 0 : value > 0)) return "";
        return fmt::format("must be {}, not '{}'", what, printable_text(text, 40));
      },
      allow_zero ? "NUMBER >= 0" : "NUMBER > 0");
}

}  // namespace

CLI::Validator positive_number() { return number_check(false); }
CLI::Validator non_negative_number() { return number_check(true); }

int bounded_jobs(int jobs, int ranks, const char* option) {
  cpu_set_t set;
  CPU_ZERO(&set);
  const int cores = sched_getaffinity(0, sizeof(set), &set) == 0 ? CPU_COUNT(&set) : 1;
  const int most = std::max(1, cores / std::max(1, ranks));
  if (jobs <= most) return jobs;
  fmt::print(stderr,
             "rheo-campaign: warning: {} {} of {} rank(s) each exceed the {} core(s) this "
             "process may use: running {} at once\n",
             option, jobs, ranks, cores, most);
  return most;
}

bool is_command(const CLI::App& app, const std::string& name) {
  return !app.get_subcommands([&](const CLI::App* sub) { return sub->check_name(name); })
              .empty();
}

std::string unknown_command_message(const CLI::App& app, const std::string& name) {
  std::vector<std::string> names;
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; }))
    names.push_back(sub->get_name());
  std::string list;
  for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
  const std::string nearest = nearest_key(name, names);
  const bool close = !nearest.empty() && edit_distance(name, nearest) <= 3;
  return fmt::format("unknown command '{}'{}; the commands are {} (--help for more)",
                     printable_text(name, 60),
                     close ? fmt::format("; did you mean '{}'?", nearest) : "", list);
}

}  // namespace rheo::cli
