// The validation report: report.json (every figure, machine-readable; its fields in
// docs/reference/formats.md#reportjson) and report.html, one self-contained page that opens from
// disk with no network: a verdict banner first (PASS or FAIL in words, what failed, what to try),
// the verdict table, then per pack its parameters (standard errors, bound flags) and per record a
// plot of measured against modelled signal with the residual below (and the activation of each
// muscle under it for exercises), and the alignment used. Plots are SVG drawn by gnuplot
// (Debian's gnuplot-nox), inlined into the page. Both files are written atomically.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "axo/ident/validate/pack_validation.hpp"

namespace axo::ident {

struct ReportContext {
  std::string created, command;
  bool compare{false};              ///< two packs on the same data, side by side
  std::vector<std::string> inputs;  ///< every file scored (packs and data), hashed into "inputs"
  /// The documentation site's folder (its index.html) the page's references link into; empty:
  /// references shown as their paths in the repository (find_documentation_site()).
  std::string docs_site;
};

/// Where the built documentation is, for the report's links: $AXO_DOCS_SITE if set, else the
/// installed site beside the running command (PREFIX/share/doc/axo-ident/html), else this build
/// tree's site (build/site, made by the docs target) when it exists; empty when none is there.
std::string find_documentation_site();

nlohmann::json report_json(const std::vector<PackValidation>& v, const ReportContext& ctx);

/// Writes DIR/report.json and DIR/report.html (DIR is created). Throws std::runtime_error when
/// gnuplot is missing or fails, before anything is written.
void write_report(const std::string& dir, const std::vector<PackValidation>& v,
                  const ReportContext& ctx);

}  // namespace axo::ident
