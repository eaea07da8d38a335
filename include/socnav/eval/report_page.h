#pragma once
/// @file
/// One self-contained HTML page for a run (figures embedded as data URIs, styles inline,
/// no network): the evaluation tables, figures, configuration texts, timings and the
/// software version. A small script on the page writes the rendered size of every figure
/// into `<pre id="layout-check">` and counts script errors, so a headless browser can
/// check the page as a person sees it.

#include <nlohmann/json_fwd.hpp>

#include <string>
#include <utility>
#include <vector>

namespace socnav::eval {

struct ReportFigure {
  std::string title, caption;
  std::string png_path;  ///< embedded; a missing file is listed as missing, not an error
  /// A figure of equal panels (rows, then columns: the paper's Fig. 8): each panel's link
  /// into the viewer, an address fragment (`scenario=...&policy=...&set=test`) per panel,
  /// row by row. Empty: the figure links nowhere.
  std::vector<std::vector<std::string>> panel_links;
};

struct ReportEvaluation {
  std::string title;
  std::string summary_json_path;  ///< an evaluation's summary.json (docs/evaluation.md)
  /// The viewer's name of these episodes (`test`, `random`): each row links to its own;
  /// empty: no links.
  std::string viewer_set;
};

/// The viewer's address fragment that lists `policy`'s episodes of `scenario` in `set`
/// (`test`, `random`), e.g. `scenario=passing&policy=bc&set=test` (names escaped).
std::string viewer_fragment(const std::string& scenario, const std::string& policy, const std::string& set);

struct ReportText {
  std::string title, text;
};

struct RunReport {
  std::string title;
  std::string software_version;
  /// The outcome in words, first on the page (outcome_sentences).
  std::vector<std::string> outcome;
  /// Short facts shown as a table near the top (stage timings, data set size, ...).
  std::vector<std::pair<std::string, std::string>> facts;
  std::vector<ReportEvaluation> evaluations;
  std::vector<ReportFigure> figures;
  std::vector<ReportText> texts;
  /// Where `viewer_command` (`socnav view RUN`) serves the run's episodes: rows and panels
  /// link there. Empty: nothing links to the viewer.
  std::string viewer_url, viewer_command;
};

/// One sentence per policy of `policies` stating its outcome against the summary's
/// reference policy (the ratios'), computed from the summary, safety first, e.g. "gail
/// reaches the goal in 0.98 of its episodes against bc's 0.97 and collides with people or
/// walls in 0.02 against 0.03 (means over 6 scenarios); it keeps 23% more distance than bc
/// on average (...) and is 4% slower (...)." `where` opens it ("On the test seeds, ").
/// Throws socnav::Error naming a summary it cannot read.
/// An evaluation's summary.json (docs/formats.md), checked to be one; socnav::Error
/// naming the file otherwise.
nlohmann::json read_evaluation_summary(const std::string& path);

std::vector<std::string> outcome_sentences(const std::string& summary_json_path, const std::vector<std::string>& policies,
                                           const std::string& where);

/// The page's HTML; throws socnav::Error naming a summary.json it cannot read.
std::string report_html(const RunReport& report);

/// Writes report_html(report) to `path` atomically.
void write_report_page(const std::string& path, const RunReport& report);

}  // namespace socnav::eval
