// Plots through gnuplot: the script is kept in the run folder so users can restyle and rerun it.
#pragma once

#include <string>
#include <vector>

#include "maxinfo/core/run_folder.hpp"

namespace maxinfo::experiments {

/// Writes stem.gp (`body` after a header that picks the terminal and output file) into the
/// folder and runs it there once for PNG (pngcairo) and once for SVG, producing stem.png and
/// stem.svg. Throws Error naming the script and gnuplot's exit status if it fails, or telling
/// the user to install gnuplot-nox if it is missing.
void render_plot(const core::RunFolder& folder, const std::string& stem, const std::string& body,
                 int width = 900, int height = 600);

/// Runs the folder's stem.gp for PNG and SVG (as render_plot does after writing it). A failure
/// keeps the data and stem.gnuplot.log and says how to redraw; a Ctrl-C throws Interrupted.
void run_plot_script(const core::RunFolder& folder, const std::string& stem);

/// Redraws every *.gp script in the folder (sorted by name); returns their stems.
std::vector<std::string> redraw_plot_scripts(const core::RunFolder& folder);

/// How mean_se_bands draws: series i is block `index i` of `data`, x in column 1, the mean in
/// mean_col and the standard error in se_col; colours are linecolor i+1 unless `colors` names
/// gnuplot colour specs (cycled).
struct BandStyle {
  std::string data;  // the gnuplot data file, e.g. "curves.dat"
  int mean_col = 2, se_col = 3;
  int lower_col = 0, upper_col = 0;  // when set, the band spans these columns (an interval)
  double opacity = 0.2;              // of the ± s.e. band
  std::string line = "lines";        // or "linespoints"
  bool noenhanced_titles = false;    // titles as typed (no gnuplot markup)
  std::vector<std::string> colors;   // e.g. "linecolor rgb '#1f77b4'"; empty: linecolor i+1
};

/// The `plot` command of mean ± standard-error bands, one band and line per title: the same
/// drawing for every command's learning and regret curves.
std::string mean_se_bands(const BandStyle& style, const std::vector<std::string>& titles);

/// `s` as a gnuplot string literal that gnuplot takes as plain text: single-quoted (no
/// backquote command substitution, no backslash escapes; a quote inside is written twice), with
/// newlines, carriage returns and other control characters as spaces (a newline would end the
/// script line). Every text that comes from the user goes into a script through it.
std::string gnuplot_quote(const std::string& s);

/// `s` with its control characters (newlines included) as spaces: a text that must stay on one
/// line of a script or data file, e.g. a `# label` comment line of a .dat file.
std::string gnuplot_line(const std::string& s);

}  // namespace maxinfo::experiments
