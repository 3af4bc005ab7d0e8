// The interactive HTML viewer of a run (issue 11): one self-contained page, with the report's data
// and the page's code (render/viewer/page.html, its scripts and viewer.css, inlined at build time)
// inside, that works offline from a double-click: no server, no network request (the page's
// Content-Security-Policy forbids them). Links only the report reader, never OSMesa.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "render/render.hpp"

namespace multinav::viewer {

/// Tolerances of the path decimation: a path sample is dropped only when interpolating its kept
/// neighbours reproduces it to the report's own rounding (0.1 mm, 0.01 degrees), so the page
/// draws the same motion as the report, and a straight, steady stretch costs two samples.
inline constexpr double kPositionTolerance_m = 1e-4;
inline constexpr double kHeadingTolerance_deg = 0.01;

/// The data the page reads (a compact JSON text, "multinav-viewer-data/1"): the report's header,
/// robots with decimated paths, contacts, closest approach and decisions as rows.
std::string viewer_data_json(const render::ReportView& report);

/// The tables the page shares with the path plot and the Python module (a JSON object, inlined
/// as #viewer-tables): "palette", the robots' colours of render/palette.hpp as "#rrggbb";
/// "line_styles", after how many rounds of the palette the styles repeat; "contact", the contact
/// colour; "roles", the role names of the report format, whose indices are the role codes of the
/// data's decisions, and "role_meanings", what each means in words; "model_fields", a robot
/// model's fields in order ({name, unit, doc}: the parameter of that name's unit and meaning),
/// which the data's "model" (the fleet's) and each robot's "model" (where it differs) carry.
std::string viewer_tables_json();

/// `text` compressed (zlib format) and base64-encoded: how the page carries its data, which the
/// browser inflates (DecompressionStream) before parsing. Repetitive JSON shrinks about tenfold.
std::string compressed_base64(std::string_view text);

/// The whole page for this report.
std::string viewer_html(const render::ReportView& report);

/// Writes viewer_html(report) to `out_path` atomically (FileError when it cannot be written).
void write_viewer(const render::ReportView& report, const std::string& out_path);

/// Indices of the samples of `path` that decimation keeps (always the first and the last).
std::vector<std::size_t> kept_samples(const std::vector<render::PathSampleView>& path);

}  // namespace multinav::viewer
