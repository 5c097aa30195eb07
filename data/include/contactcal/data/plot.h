// Plots with gnuplot (Debian's gnuplot-nox): points with error bars for data, lines for models,
// axes labelled with their units; PNG and SVG of the same figure.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace contactcal {

struct PlotSeries {
  std::string label;
  std::vector<double> x, y, sigma;  // already in the display units
  bool line = false;
  int color = 0;  // gnuplot's line type whose colour to take; 0: the next in turn
};

struct PlotSpec {
  std::string title;
  std::string x_label, y_label;  // with units, e.g. "normal load [uN]"
  std::vector<PlotSeries> series;
};

// A display unit for SI values of `si_unit` spanning up to `largest` (N -> uN or mN, m -> nm or
// um, ...): {unit text, factor to divide the SI value by}.
std::pair<std::string, double> display_unit(const std::string& si_unit, double largest);

// Writes `stem`.png and `stem`.svg. Returns false (and leaves a message in `error`) when gnuplot
// is missing or fails; the caller reports it as a warning.
bool plot_png_and_svg(const PlotSpec& spec, const std::filesystem::path& stem, std::string& error);

}  // namespace contactcal
