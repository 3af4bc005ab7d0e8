// `multinav view REPORT.json --out run.html`: a thin wrapper over render/viewer/viewer.hpp. The
// output location is checked before the report is read, so a bad request writes nothing.
#include <cstdio>
#include <memory>
#include <string>

#include "render/render.hpp"
#include "render/viewer/viewer.hpp"
#include "scenes/foundation/file_io.hpp"
#include "tools/admission.hpp"
#include "tools/commands.hpp"

namespace multinav::cli {
namespace {

struct ViewArgs {
  std::string report, out;
};

void run_view(const ViewArgs& a) {
  admit_files({{{"--out", a.out}}, {{"report", a.report}}, ""});
  const render::ReportView report = render::load_report(a.report);
  viewer::write_viewer(report, a.out);
  std::printf("wrote %s\n", a.out.c_str());
}

}  // namespace

void register_view(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<ViewArgs>();
  CLI::App* cmd = app.add_subcommand(
      "view",
      "Write an interactive, self-contained HTML viewer of a saved report (docs/viewer.md)");
  cmd->add_option("report", args->report, "Report JSON written by `multinav run`")->required();
  cmd->add_option("--out", args->out, "The HTML file to write (one file, works offline)")
      ->required();
  cmd->callback([args, &exit_code] {
    run_view(*args);
    exit_code = 0;
  });
}

}  // namespace multinav::cli
