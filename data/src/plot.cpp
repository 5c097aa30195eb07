#include "contactcal/data/plot.h"

#include "contactcal/data/units.h"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace contactcal {

std::pair<std::string, double> display_unit(const std::string& si_unit, double largest) {
  // Pick the prefixed unit for the magnitude; its factor comes from the one unit table (units.h).
  const double a = std::abs(largest);
  std::string unit = si_unit;
  if (si_unit == "N") unit = a < 1e-6 ? "nN" : a < 1e-3 ? "uN" : a < 1.0 ? "mN" : "N";
  if (si_unit == "m") unit = a < 1e-6 ? "nm" : a < 1e-3 ? "um" : "m";
  if (si_unit == "Pa" && a >= 1e9) unit = "GPa";
  return {unit, parse_unit(unit, "display unit").factor};
}

namespace {

std::string quoted(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

}  // namespace

bool plot_png_and_svg(const PlotSpec& spec, const std::filesystem::path& stem, std::string& error) {
  const std::filesystem::path data = stem.string() + ".plotdata";
  const std::filesystem::path script = stem.string() + ".gp";
  {
    std::ofstream out(data);
    for (const auto& s : spec.series) {
      for (std::size_t i = 0; i < s.x.size(); ++i)
        out << s.x[i] << " " << s.y[i] << " " << (s.sigma.empty() ? 0.0 : s.sigma[i]) << "\n";
      out << "\n\n";
    }
  }
  std::ostringstream plot;
  plot << "plot ";
  for (std::size_t k = 0; k < spec.series.size(); ++k) {
    const auto& s = spec.series[k];
    if (k) plot << ", ";
    plot << quoted(data.string()) << " index " << k;
    if (s.line)
      plot << " using 1:2 with lines lw 2";
    else if (!s.sigma.empty())
      plot << " using 1:2:3 with yerrorbars pt 7 ps 0.5";
    else
      plot << " using 1:2 with points pt 7 ps 0.5";
    if (s.color > 0) plot << " lc " << s.color;
    plot << " title " << quoted(s.label);
  }
  {
    std::ofstream out(script);
    out << "set title " << quoted(spec.title) << "\nset xlabel " << quoted(spec.x_label)
        << "\nset ylabel " << quoted(spec.y_label)
        // Below the axes, where the key hides no curve or point.
        << "\nset key below\nset grid\n"
        << "set terminal pngcairo size 900,600 noenhanced\nset output " << quoted(stem.string() + ".png")
        << "\n" << plot.str() << "\nset terminal svg size 900,600 noenhanced\nset output "
        << quoted(stem.string() + ".svg") << "\nreplot\nunset output\n";
  }
  const std::string command = "gnuplot " + quoted(script.string()) + " 2>" +
                              quoted(stem.string() + ".gnuplot.log");
  const int status = std::system(command.c_str());
  std::error_code ignored;
  std::filesystem::remove(data, ignored);
  std::filesystem::remove(script, ignored);
  if (status != 0) {
    std::ifstream log(stem.string() + ".gnuplot.log");
    std::stringstream text;
    text << log.rdbuf();
    error = "gnuplot failed (is gnuplot-nox installed?): " + text.str();
    return false;
  }
  std::filesystem::remove(stem.string() + ".gnuplot.log", ignored);
  return true;
}

}  // namespace contactcal
