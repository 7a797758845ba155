// Time-series figures as inline SVG, drawn by gnuplot (Debian's gnuplot-nox): one figure of one or
// more stacked panels sharing the time axis, each with its lines. For the HTML reports, which
// inline the SVG so the page opens from disk with no network.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace axo::ident {

struct PlotLine {
  std::string title;
  std::vector<double> y;  ///< one value per time sample
  std::string color{"#1f77b4"};
  std::string dash{};  ///< gnuplot dashtype, e.g. "2" for dashed; empty = solid
};

struct PlotPanel {
  std::string ylabel;
  std::vector<PlotLine> lines;
};

/// Renders the panels over `time_s` (at most ~2000 points a line are drawn) using `work` for the
/// scratch files; returns the `<svg>` element. Throws std::runtime_error when gnuplot fails or is
/// missing.
std::string render_svg_plot(const std::vector<double>& time_s, const std::vector<PlotPanel>& panels,
                            const std::filesystem::path& work, const std::string& tag,
                            int width_px = 960);

/// True when gnuplot can be run.
bool gnuplot_available();

/// A single-quoted string for the shell and for gnuplot file names ('...' with ' escaped).
std::string shell_quote(const std::string& s);

/// Runs gnuplot on `script`, which writes `svg`; returns its `<svg>` element. Throws
/// std::runtime_error naming `what` with gnuplot's own message (kept in `err`) when it fails or
/// writes no SVG.
std::string run_gnuplot_svg(const std::filesystem::path& script, const std::filesystem::path& svg,
                            const std::filesystem::path& err, const std::string& what);

}  // namespace axo::ident
