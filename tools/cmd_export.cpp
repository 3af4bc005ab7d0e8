// `multinav export REPORT.json --csv PATHS.csv [--decisions-csv D.csv] [--contacts-csv C.csv]`:
// a thin wrapper over render/report_csv.hpp. Every output is admitted before the report is read,
// so a bad request exits 2 and leaves no file behind.
#include <cstdio>
#include <memory>
#include <string>

#include "render/render.hpp"
#include "render/report_csv.hpp"
#include "tools/admission.hpp"
#include "tools/cli_common.hpp"
#include "tools/commands.hpp"

namespace multinav::cli {
namespace {

struct ExportArgs {
  std::string report;
  render::CsvOutputs csv;
};

void run_export(const ExportArgs& a) {
  if (a.csv.paths.empty() && a.csv.decisions.empty() && a.csv.contacts.empty()) {
    throw UsageError("export: nothing to do; give --csv, --decisions-csv or --contacts-csv");
  }
  FileRequest files;
  if (!a.csv.paths.empty()) files.outputs.push_back({"--csv", a.csv.paths});
  if (!a.csv.decisions.empty()) files.outputs.push_back({"--decisions-csv", a.csv.decisions});
  if (!a.csv.contacts.empty()) files.outputs.push_back({"--contacts-csv", a.csv.contacts});
  files.inputs.push_back({"report", a.report});
  admit_files(files);
  const render::ReportView report = render::load_report(a.report);
  render::write_report_csvs(report, a.csv);
  for (const NamedPath& output : files.outputs) std::printf("wrote %s\n", output.path.c_str());
}

}  // namespace

void register_export(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<ExportArgs>();
  CLI::App* cmd = app.add_subcommand(
      "export",
      "Write a saved report's paths, decisions and contacts as CSV (docs/report-format.md)");
  cmd->add_option("report", args->report, "Report JSON written by `multinav run`")->required();
  cmd->add_option("--csv", args->csv.paths,
                  "Paths: one row per robot per path sample (robot, t_s, x_m, y_m, heading_deg, "
                  "speed_m_s)")
      ->check(file_name());
  cmd->add_option("--decisions-csv", args->csv.decisions, "Decisions: one row per decision")
      ->check(file_name());
  cmd->add_option("--contacts-csv", args->csv.contacts, "Contacts: one row per recorded contact")
      ->check(file_name());
  cmd->callback([args, &exit_code] {
    run_export(*args);
    exit_code = 0;
  });
}

}  // namespace multinav::cli
