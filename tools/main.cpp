// multinav: the command-line entry point. Thin: subcommands live in cmd_*.cpp.
#include <cstdio>
#include <exception>
#include <stdexcept>

#include <CLI/CLI.hpp>

#include "coordination/studies/rank_group.hpp"
#include "scenes/foundation/version.hpp"
#include "tools/cli_common.hpp"
#include "tools/commands.hpp"

int main(int argc, char** argv) {
  CLI::App app{"multinav: coordinated motion planning of many wheeled robots, verified in Box2D"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "multinav " + std::string(multinav::version_text()),
                       "Print the version (and the git commit it was configured from) and exit");
  int exit_code = 0;
  multinav::cli::register_run(app, exit_code);
  multinav::cli::register_scene(app, exit_code);
  multinav::cli::register_render(app, exit_code);
  multinav::cli::register_train(app, exit_code);
  multinav::cli::register_compare(app, exit_code);
  multinav::cli::register_view(app, exit_code);
  multinav::cli::register_export(app, exit_code);
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {  // --help, --version
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // A mistyped command or option gets a suggestion; other syntax errors CLI11's own message.
    const std::string unknown = multinav::cli::unknown_name_message(app, argc, argv);
    if (!unknown.empty()) {
      std::fprintf(stderr, "multinav: error: %s\n", unknown.c_str());
    } else {
      app.exit(e);
    }
    return 2;
  } catch (const multinav::PeerRankFailed& e) {
    // Another rank of the MPI job failed and printed why; this one ends with the same status.
    return e.exit_status();
  } catch (const std::invalid_argument& e) {
    // multinav::InputError (every input file, the command line, file access) is one; so are the
    // libraries' argument checks the user's input reaches (an unknown planner name, ...).
    std::fprintf(stderr, "multinav: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "multinav: internal error: %s\n", e.what());
    return 3;
  }
  return exit_code;
}
