#include "axo/ident/validate/svg_plot.hpp"

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace axo::ident {

namespace {

/// A gnuplot string literal for labels and titles (double quotes; no shell involved).
std::string label(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') o += '\\';
    o += c;
  }
  return o + "\"";
}

}  // namespace

std::string shell_quote(const std::string& s) {
  std::string o = "'";
  for (char c : s) o += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return o + "'";
}

std::string run_gnuplot_svg(const std::filesystem::path& script, const std::filesystem::path& svg,
                            const std::filesystem::path& err, const std::string& what) {
  const std::string cmd =
      "gnuplot " + shell_quote(script.string()) + " 2>" + shell_quote(err.string());
  if (std::system(cmd.c_str()) != 0) {
    std::ifstream e(err);
    std::stringstream es;
    es << e.rdbuf();
    throw std::runtime_error("gnuplot failed on " + what + ": " + es.str());
  }
  std::ifstream in(svg);
  std::stringstream s;
  s << in.rdbuf();
  const std::string text = s.str();
  const auto start = text.find("<svg");
  if (start == std::string::npos) throw std::runtime_error("gnuplot wrote no SVG for " + what);
  return text.substr(start);
}

bool gnuplot_available() { return std::system("command -v gnuplot >/dev/null 2>&1") == 0; }

std::string render_svg_plot(const std::vector<double>& t, const std::vector<PlotPanel>& panels,
                            const std::filesystem::path& work, const std::string& tag,
                            int width_px) {
  const auto data = work / (tag + ".dat");
  const auto script = work / (tag + ".gp");
  const auto svg = work / (tag + ".svg");
  const auto err = work / (tag + ".err");
  const std::size_t n = t.size();
  const std::size_t stride = std::max<std::size_t>(1, n / 2000);
  {
    std::ofstream d(data);
    for (std::size_t k = 0; k < n; k += stride) {
      d << t[k];
      for (const auto& p : panels)
        for (const auto& l : p.lines) d << ' ' << (k < l.y.size() ? l.y[k] : 0.0);
      d << '\n';
    }
  }
  std::ostringstream g;
  g << "set terminal svg size " << width_px << "," << 80 + 220 * panels.size()
    << " font 'DejaVu Sans,11' background rgb 'white'\n"
    << "set output " << shell_quote(svg.string()) << "\n"
    << "set multiplot layout " << panels.size() << ",1\n"
    << "set grid\nset key outside right top\nset lmargin 12\nset rmargin 24\n"
    << "set autoscale xfix\n";
  int col = 2;
  for (std::size_t p = 0; p < panels.size(); ++p) {
    g << "set ylabel " << label(panels[p].ylabel) << "\n";
    if (p + 1 == panels.size()) g << "set xlabel 'time [s]'\n";
    g << "plot ";
    for (std::size_t l = 0; l < panels[p].lines.size(); ++l) {
      const PlotLine& line = panels[p].lines[l];
      g << (l ? ", " : "") << shell_quote(data.string()) << " using 1:" << col++
        << " with lines lw 1.5 lc rgb '" << line.color << "'"
        << (line.dash.empty() ? "" : " dt " + line.dash) << " title " << label(line.title);
    }
    g << "\n";
  }
  g << "unset multiplot\n";
  std::ofstream(script) << g.str();
  return run_gnuplot_svg(script, svg, err, "the figure '" + tag + "'");
}

}  // namespace axo::ident
