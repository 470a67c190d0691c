#include "experiments/plot.hpp"

#include <sys/wait.h>

#include <algorithm>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "maxinfo/core/error.hpp"
#include "maxinfo/core/signals.hpp"

namespace maxinfo::experiments {
namespace {

std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'')
      out += "'\\''";
    else
      out += c;
  }
  return out + "'";
}

}  // namespace

std::string gnuplot_line(const std::string& s) {
  std::string out = s;
  for (char& c : out)
    if (static_cast<unsigned char>(c) < 0x20 || c == '\x7f') c = ' ';
  return out;
}

std::string gnuplot_quote(const std::string& s) {
  // Single quotes: gnuplot expands backquotes (a shell command) and backslash escapes only
  // inside double quotes; inside single quotes the one special character is the quote itself,
  // written twice.
  std::string out = "'";
  for (char c : gnuplot_line(s)) {
    if (c == '\'') out += '\'';
    out += c;
  }
  return out + "'";
}

void render_plot(const core::RunFolder& folder, const std::string& stem, const std::string& body,
                 int width, int height) {
  // One script, two terminals: `term` picks the output; `outfile` lets us write to a temporary
  // name and rename, so an interrupted run never leaves a half-written picture.
  const std::string script = stem + ".gp";
  const std::string size = std::to_string(width) + "," + std::to_string(height);
  const std::string text = "# Regenerate with: gnuplot -e \"term='png'\" " + script +
                           "  (or term='svg')\n"
                           "if (!exists(\"term\")) term = 'png'\n"
                           "if (!exists(\"outfile\")) outfile = '" +
                           stem +
                           ".' . term\n"
                           "if (term eq 'svg') { set terminal svg size " +
                           size +
                           " dynamic enhanced font 'Sans,12' } "
                           "else { set terminal pngcairo size " +
                           size +
                           " enhanced font 'Sans,11' }\n"
                           "set output outfile\n" +
                           body;
  folder.write_text(script, text);
  run_plot_script(folder, stem);
}

void run_plot_script(const core::RunFolder& folder, const std::string& stem) {
  if (std::system("command -v gnuplot > /dev/null 2>&1") != 0) {
    throw Error(
        "gnuplot not found: install the Debian package gnuplot-nox (sudo bash scripts/setup.sh)");
  }
  const std::string script = stem + ".gp";
  if (gnuplot_line(stem) != stem) {
    usage_fail("plot script '" + (folder.path() / script).string() +
               "': a name with a control character cannot be drawn; rename the script");
  }
  const std::filesystem::path log = folder.path() / (stem + ".gnuplot.log");
  // The redraw hint names path(): for a failed --force run the data is in its staging folder.
  // A signal while gnuplot runs is only recorded: gnuplot finishes its picture, its temporary
  // is removed, and the command stops as interrupted (a kill would leave gnuplot's .tmp).
  const core::GracefulStop graceful;
  for (const std::string term : {"png", "svg"}) {
    const std::string final_name = stem + "." + term;
    const std::string tmp_name = final_name + ".tmp";
    const std::string cmd = "cd " + shell_quote(folder.path().string()) + " && gnuplot -e " +
                            shell_quote("term='" + term + "'; outfile=" + gnuplot_quote(tmp_name)) +
                            " " + shell_quote("./" + script) + " 2> " +
                            shell_quote(log.filename().string());
    const int rc = std::system(cmd.c_str());
    if (const int sig = core::stop_signal(); sig != 0) {
      std::error_code ec;
      std::filesystem::remove(folder.path() / tmp_name, ec);
      throw Interrupted("signal " + std::to_string(sig) + " received while drawing " + final_name +
                            "; the data files are kept: redraw with 'maxinfo plot " +
                            folder.path().string() + "'",
                        sig);
    }
    if (rc != 0) {
      std::error_code ec;
      std::filesystem::remove(folder.path() / tmp_name, ec);
      // std::system ignores SIGINT while gnuplot runs, so a Ctrl-C to the process group shows
      // up here as gnuplot's (or its shell's) death by SIGINT: stop the command as interrupted.
      const bool interrupted = (WIFSIGNALED(rc) && WTERMSIG(rc) == SIGINT) ||
                               (WIFEXITED(rc) && WEXITSTATUS(rc) == 128 + SIGINT);
      const std::string redraw =
          "; the data files are kept: redraw with 'maxinfo plot " + folder.path().string() + "'";
      if (interrupted) throw Interrupted("interrupted while drawing " + final_name + redraw);
      throw Error("gnuplot failed on " + (folder.path() / script).string() + " (exit status " +
                  std::to_string(rc) + "); see " + log.string() + redraw);
    }
    std::filesystem::rename(folder.path() / tmp_name, folder.path() / final_name);
  }
  std::filesystem::remove(folder.path() / (stem + ".gnuplot.log"));
}

std::vector<std::string> redraw_plot_scripts(const core::RunFolder& folder) {
  std::vector<std::string> stems;
  for (const auto& e : std::filesystem::directory_iterator(folder.path()))
    if (e.path().extension() == ".gp") stems.push_back(e.path().stem().string());
  std::sort(stems.begin(), stems.end());
  for (const std::string& stem : stems) run_plot_script(folder, stem);
  return stems;
}

std::string mean_se_bands(const BandStyle& style, const std::vector<std::string>& titles) {
  std::ostringstream s;
  const std::string m = std::to_string(style.mean_col), e = std::to_string(style.se_col);
  s << "plot ";
  for (std::size_t i = 0; i < titles.size(); ++i) {
    const std::string lc = style.colors.empty() ? "linecolor " + std::to_string(i + 1)
                                                : style.colors[i % style.colors.size()];
    const std::string band =
        style.upper_col > 0
            ? std::to_string(style.lower_col) + ":" + std::to_string(style.upper_col)
            : "($" + m + "-$" + e + "):($" + m + "+$" + e + ")";
    s << (i ? ", \\\n     " : "") << gnuplot_quote(style.data) << " index " << i
      << " using 1:" << band << " with filledcurves fillstyle transparent solid " << style.opacity
      << " noborder " << lc << " notitle, \\\n     '' index " << i << " using 1:" << m << " with "
      << style.line << " linewidth 2 " << lc << " title " << gnuplot_quote(titles[i])
      << (style.noenhanced_titles ? " noenhanced" : "");
  }
  s << "\n";
  return s.str();
}

}  // namespace maxinfo::experiments
