// Minimal line plots as standalone SVG (no plotting dependency): axes with ticks, labelled
// series, optional shaded band (a corridor), legend.
#pragma once

#include <string>
#include <vector>

namespace mjm {

struct PlotSeries {
  std::string label;
  std::vector<double> x, y;
  std::string color = "#1f77b4";
  bool markers = false;
  bool dashed = false;
};

struct PlotBand {  // filled region between lower and upper over x
  std::string label;
  std::vector<double> x, lower, upper;
  std::string color = "#cccccc";
};

struct Plot {
  std::string title, x_label, y_label;
  std::vector<PlotSeries> series;
  std::vector<PlotBand> bands;
};

std::string RenderSvg(const Plot& plot, int width = 720, int height = 480);

}  // namespace mjm
