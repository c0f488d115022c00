// The `dec` command-line program: subcommands over the public API.

#include "commands.hpp"
#include "mesh_input.hpp"
#include "output_paths.hpp"

#include <dec/error.hpp>
#ifdef DEC_CLI_PETSC
#include <dec/petsc.hpp>
#endif

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <new>
#include <regex>
#include <string>

namespace {

// A number of a message printed short: %g, 6 digits.
std::string short_number(const std::string& number) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", std::strtod(number.c_str(), nullptr));  // strtod: never throws
  return text;
}

// CLI11 prints the bounds of a Range with std::to_string ("0.000000 to
// 179769313486231570814527423731704356798070567525844996598917476803157..."):
// every number in its message is printed short ("0 to 0.45"; the
// open-ended checks are option_checks.hpp's), and a value that is no number
// of the range's type says so (CLI11: "Value abc not in range 1 to 1000").
std::string short_numbers(const std::string& message) {
  static const std::regex range(R"(Value (.*) not in range (-?[0-9.]+) to (-?[0-9.]+))");
  std::smatch m;
  if (std::regex_search(message, m, range)) {
    const std::string low = m[2], high = m[3], value = m[1].length() > 0 ? m[1].str() : "''";
    // std::to_string prints a double with 6 decimals, an integer without
    // (which stays exact: "0 to 2147483647").
    const bool integers = low.find('.') == std::string::npos && high.find('.') == std::string::npos;
    const auto bound = [&](const std::string& b) { return integers && b.size() < 16 ? b : short_number(b); };
    const std::string bounds = bound(low) + " to " + bound(high);
    char* end = nullptr;
    std::strtod(value.c_str(), &end);
    const bool number = m[1].length() > 0 && *end == '\0';
    std::string why = "Value " + value + " not in range " + bounds;
    if (integers && !std::regex_match(value, std::regex("[+-]?[0-9]+")))
      why = "Value " + value + " is not an integer (the range is " + bounds + ")";
    else if (!integers && !number)
      why = "Value " + value + " is not a number (the range is " + bounds + ")";
    return m.prefix().str() + why + m.suffix().str();
  }
  static const std::regex number(R"(-?[0-9]+\.[0-9]+|-?[0-9]{16,})");
  std::string out;
  auto last = message.cbegin();
  for (std::sregex_iterator it(message.begin(), message.end(), number), end; it != end; ++it) {
    out.append(last, (*it)[0].first);
    out += short_number(it->str());
    last = (*it)[0].second;
  }
  out.append(last, message.cend());
  return out;
}

// A usage error as one line, like every other failure (docs/cli-json.md):
// `dec: error: --n: Value 0 not in range 1 to 1000 (dec generate --help)`,
// exit status 2. --help and --version still go through CLI11 (status 0).
int usage_error(const CLI::App& app, const CLI::ParseError& e) {
  std::string message = short_numbers(e.what());
  for (char& c : message)
    if (c == '\n') c = ' ';
  while (!message.empty() && message.back() == ' ') message.pop_back();
  std::string command = "dec";
  const CLI::App* deepest = &app;
  for (const CLI::App* sub = &app; sub != nullptr;) {
    const auto subs = sub->get_subcommands();
    sub = subs.empty() ? nullptr : subs.front();
    if (sub != nullptr) command += " " + sub->get_name(), deepest = sub;
  }
  std::smatch m;
  // CLI11's CheckedTransformer: "Check bogus value in {algebraic->1,extrusion->0} OR {1,0} FAILED".
  static const std::regex member(R"(Check (.*) value in \{([^}]*)\} OR \{[^}]*\} FAILED)");
  if (std::regex_search(message, m, member)) {
    std::string names = m[2];
    names = std::regex_replace(names, std::regex("->[^,]*"), "");
    names = std::regex_replace(names, std::regex(","), ", ");
    message = m.prefix().str() + "Value " + m[1].str() + " is not one of " + names + m.suffix().str();
  }
  // CLI::IsMember: "--domain: bogus not in {cube,square}", as the CheckedTransformer above.
  static const std::regex in_set(R"(^(\S+): (.*) not in \{([^}]*)\}$)");
  if (std::regex_match(message, m, in_set)) {
    const std::string value = m[2].length() > 0 ? m[2].str() : "''";
    message = m[1].str() + ": Value " + value + " is not one of " +
              std::regex_replace(m[3].str(), std::regex(","), ", ");
  }
  // A failed conversion: "Could not convert: --seed = -1", said with the option's type.
  static const std::regex convert(R"(Could not convert: (\S+) = (.*))");
  if (std::regex_match(message, m, convert)) {
    const CLI::Option* option = deepest->get_option_no_throw(m[1]);
    const std::string type = option != nullptr ? option->get_type_name() : std::string();
    const std::string kind = type.rfind("UINT", 0) == 0  ? "a non-negative integer the option can hold"
                             : type.rfind("INT", 0) == 0 ? "an integer the option can hold"
                             : type.rfind("FLOAT", 0) == 0 ? "a number"
                                                          : "a value of this option";
    message = m[1].str() + ": Value " + m[2].str() + " is not " + kind;
  }
  std::cerr << "dec: error: " << message << " (" << command << " --help)\n";
  return 2;
}

// CLI11's number checks (CLI::Range) let nan through
// (every comparison with it is false) and inf through an open end: every
// floating-point option of every subcommand is also checked finite, with
// the flag named.
void require_finite_numbers(CLI::App& app) {
  const CLI::Validator finite(
      [](std::string& text) -> std::string {
        double value = 0;
        if (CLI::detail::lexical_cast(text, value) && !std::isfinite(value))
          return "Value " + text + " is not a finite number";
        return {};
      },
      "");
  for (CLI::Option* option : app.get_options([](CLI::Option*) { return true; }))
    if (option->get_type_name().rfind("FLOAT", 0) == 0) option->check(finite);
  for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) require_finite_numbers(*sub);
}

}  // namespace

int main(int argc, char** argv) {
#ifdef DEC_CLI_PETSC
  // Under mpirun every rank runs the whole command (the PETSc solvers
  // share the work); rank 0 speaks for them all. The files they write
  // are the same, each renamed into place whole.
  if (dec::petsc::launch_rank() != 0) {
    if (!std::freopen("/dev/null", "w", stdout) || !std::freopen("/dev/null", "w", stderr)) return 1;
  }
#endif
  CLI::App app{"dec: discrete exterior calculus on simplicial meshes"};
  app.require_subcommand(0, 1);
  dec::cli::Run run;
  try {
    dec::cli::register_component_formats();
  } catch (const std::exception& e) {
    std::cerr << "dec: error: " << e.what() << "\n";
    return 1;
  }
  const auto info = dec::cli::add_info(app);
  const auto generate = dec::cli::add_generate(app);
  const auto demo = dec::cli::add_demo(app);
  const auto verify = dec::cli::add_verify(app);
  const auto export_ = dec::cli::add_export(app);
  const auto tetrahedralize = dec::cli::add_tetrahedralize(app);
  const auto formats = dec::cli::add_formats(app);
  const auto harmonic = dec::cli::add_harmonic(app);
  const auto maxwell = dec::cli::add_maxwell(app);
  const auto transport = dec::cli::add_transport(app);
  require_finite_numbers(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {  // --help
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    return usage_error(app, e);
  }
  if (app.get_subcommands().empty()) {
    std::cerr << app.help();
    return 2;
  }
  try {
    dec::cli::check_outputs(argc, argv);  // before any computation or output
    for (const auto* sub : app.get_subcommands()) {
      if (sub->get_name() == "info") return info();
      if (sub->get_name() == "generate") return generate();
      if (sub->get_name() == "demo") return demo();
      if (sub->get_name() == "verify") return verify();
      if (sub->get_name() == "export") return export_();
      if (sub->get_name() == "tetrahedralize") return tetrahedralize();
      if (sub->get_name() == "formats") return formats();
      if (sub->get_name() == "harmonic") return harmonic();
      if (sub->get_name() == "maxwell") return maxwell();
      if (sub->get_name() == "transport") return transport();
    }
  } catch (const std::bad_alloc&) {  // past the estimate (resources.hpp), or with --force
    std::cerr << "dec: error: out of memory (std::bad_alloc): the job needs more than the machine could give it; try a "
                 "smaller mesh or fewer --refine levels\n";
    // Out of memory, the libraries' exit handlers may not finish: under an
    // address-space limit OpenBLAS's shutdown waits for a worker thread
    // that cannot allocate (measured: 10 minutes at full CPU). Every file
    // is written whole or not at all (AtomicFile), so nothing is lost by
    // leaving at once.
    std::cout.flush();
    std::cerr.flush();
    std::_Exit(1);
  } catch (const std::exception& e) {
    std::cerr << "dec: error: " << e.what() << "\n";
    return 1;
  }
  return 1;
}
