#include "core/plot.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <mutex>

#include <plplot/plplot.h>

#include "core/atomic_file.h"
#include "core/errors.h"

namespace starsim::plot {
namespace {

// PLplot keeps global state per stream; one plot at a time.
std::mutex& PlotMutex() {
  static std::mutex m;
  return m;
}

// Colour-blind-safe palette (Okabe & Ito 2008), then black and grey.
constexpr std::array<std::array<int, 3>, 9> kPalette = {{{0, 114, 178},
                                                          {213, 94, 0},
                                                          {0, 158, 115},
                                                          {204, 121, 167},
                                                          {230, 159, 0},
                                                          {86, 180, 233},
                                                          {240, 228, 66},
                                                          {0, 0, 0},
                                                          {128, 128, 128}}};
constexpr int kFirstSeriesColor = 2;  // cmap0 slots 0 (background) and 1 (axes) are reserved

// Starts a white-background PNG stream of the given size on tmp_path.
void BeginPage(const std::filesystem::path& tmp_path, int width_px, int height_px) {
  plsdev("pngcairo");
  plsfnam(tmp_path.c_str());
  plspage(0, 0, width_px, height_px, 0, 0);
  plscolbg(255, 255, 255);
  plinit();
  plscol0(1, 0, 0, 0);
  for (size_t i = 0; i < kPalette.size(); ++i) {
    plscol0(kFirstSeriesColor + static_cast<int>(i), kPalette[i][0], kPalette[i][1], kPalette[i][2]);
  }
  plschr(0.0, 0.9);
  pladv(0);
}

struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void Add(double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  // A non-empty interval with a 4% margin.
  void Finish() {
    if (!std::isfinite(lo)) lo = 0, hi = 1;
    if (hi <= lo) {
      const double pad = lo == 0 ? 1.0 : std::abs(lo) * 0.1;
      lo -= pad;
      hi += pad;
    }
    const double margin = 0.04 * (hi - lo);
    lo -= margin;
    hi += margin;
  }
};

double Transform(double v, bool log_axis) {
  if (!log_axis) return v;
  return v > 0 ? std::log10(v) : std::numeric_limits<double>::quiet_NaN();
}

void DrawSeries(const Series& s, const std::vector<double>& x, const std::vector<double>& y, int color) {
  plcol0(color);
  const bool line = s.style != Style::kPoints;
  const bool points = s.style == Style::kPoints || s.style == Style::kLinePoints;
  pllsty(s.style == Style::kDashed ? 2 : 1);
  plwidth(s.style == Style::kPoints ? 1.0 : 1.6);
  // Lines break at non-finite points.
  size_t begin = 0;
  while (begin < x.size()) {
    size_t end = begin;
    while (end < x.size() && std::isfinite(x[end]) && std::isfinite(y[end])) ++end;
    if (end > begin) {
      std::vector<PLFLT> px(x.begin() + begin, x.begin() + end), py(y.begin() + begin, y.begin() + end);
      if (line && px.size() > 1) plline(static_cast<PLINT>(px.size()), px.data(), py.data());
      if (points) plpoin(static_cast<PLINT>(px.size()), px.data(), py.data(), 17);
    }
    begin = end + 1;
  }
  pllsty(1);
}

void DrawLegend(const Figure& f, const std::vector<int>& colors) {
  std::vector<PLINT> opts, text_colors, line_colors, line_styles, symbol_colors, symbol_numbers;
  std::vector<PLFLT> line_widths, symbol_scales;
  std::vector<const char*> texts, symbols;
  for (size_t i = 0; i < f.series.size(); ++i) {
    const Series& s = f.series[i];
    if (s.label.empty()) continue;
    PLINT opt = 0;
    if (s.style != Style::kPoints) opt |= PL_LEGEND_LINE;
    if (s.style == Style::kPoints || s.style == Style::kLinePoints) opt |= PL_LEGEND_SYMBOL;
    opts.push_back(opt);
    texts.push_back(s.label.c_str());
    text_colors.push_back(1);
    line_colors.push_back(colors[i]);
    line_styles.push_back(s.style == Style::kDashed ? 2 : 1);
    line_widths.push_back(1.6);
    symbol_colors.push_back(colors[i]);
    symbol_scales.push_back(1.0);
    symbol_numbers.push_back(3);
    symbols.push_back("#(727)");
  }
  if (opts.empty()) return;
  PLFLT legend_w, legend_h;
  const PLINT side = f.legend_top_left ? PL_POSITION_LEFT : PL_POSITION_RIGHT;
  pllegend(&legend_w, &legend_h, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX, PL_POSITION_TOP | side | PL_POSITION_INSIDE,
           0.02, 0.02, 0.08, 0, 1, 1, 0, 0, static_cast<PLINT>(opts.size()), opts.data(), 1.0, 0.8, 2.0, 0.0,
           text_colors.data(), texts.data(), nullptr, nullptr, nullptr, nullptr, line_colors.data(),
           line_styles.data(), line_widths.data(), symbol_colors.data(), symbol_scales.data(),
           symbol_numbers.data(), symbols.data());
}

// Colour map 1: perceptually ordered dark blue → yellow (viridis end points and midpoint).
void SetSequentialColorMap() {
  PLFLT pos[] = {0.0, 0.5, 1.0};
  PLFLT r[] = {68 / 255.0, 33 / 255.0, 253 / 255.0};
  PLFLT g[] = {1 / 255.0, 145 / 255.0, 231 / 255.0};
  PLFLT b[] = {84 / 255.0, 140 / 255.0, 37 / 255.0};
  plscmap1n(256);
  plscmap1l(1, 3, pos, r, g, b, nullptr);
}

void DrawMap(const Map& m, double vp_x0, double vp_x1, double vp_y0, double vp_y1) {
  STARSIM_CHECK(m.width > 0 && m.height > 0 && m.values.size() == static_cast<size_t>(m.width) * m.height);
  Range v;
  for (double x : m.values) v.Add(x);
  double vmin = m.value_min, vmax = m.value_max;
  if (vmin >= vmax) {
    vmin = std::isfinite(v.lo) ? v.lo : 0.0;
    vmax = std::isfinite(v.hi) ? v.hi : 1.0;
    if (vmax <= vmin) vmax = vmin + 1.0;
  }
  // plimage takes z[x][y] with y growing upwards; images grow downwards.
  std::vector<std::vector<PLFLT>> columns(m.width, std::vector<PLFLT>(m.height));
  std::vector<PLFLT*> z(m.width);
  for (int i = 0; i < m.width; ++i) {
    for (int j = 0; j < m.height; ++j) {
      const double val = m.values[static_cast<size_t>(m.height - 1 - j) * m.width + i];
      columns[i][j] = std::isfinite(val) ? std::clamp(val, vmin, vmax) : vmin;
    }
    z[i] = columns[i].data();
  }
  plvpor(vp_x0, vp_x1, vp_y0, vp_y1);
  plwind(m.x_min, m.x_max, -m.y_max, -m.y_min);
  // plimagefr, not plimage: plimage scales the colours to the data's own
  // range, so two maps on one fixed value range would not compare.
  plimagefr(z.data(), m.width, m.height, m.x_min, m.x_max, -m.y_max, -m.y_min, vmin, vmax, vmin, vmax, nullptr, nullptr);
  plcol0(1);
  plbox("bcnst", 0, 0, "bcst", 0, 0);  // y labels drawn below in image orientation
  // Label the y axis with image coordinates (growing downwards).
  plmtex("l", 5.0, 0.5, 0.5, m.y_label.c_str());
  plmtex("b", 3.0, 0.5, 0.5, m.x_label.c_str());
  plmtex("t", 1.5, 0.5, 0.5, m.title.c_str());
  for (int k = 0; k <= 4; ++k) {
    const double yv = m.y_min + (m.y_max - m.y_min) * k / 4.0;
    char text[32];
    std::snprintf(text, sizeof text, "%.4g", yv);
    plmtex("lv", 0.5, 1.0 - k / 4.0, 1.0, text);
  }
  // Colour bar: a vertical gradient to the right of the map.
  const double bar_x0 = vp_x1 + 0.015, bar_x1 = vp_x1 + 0.035;
  std::vector<PLFLT> grad(64);
  for (int j = 0; j < 64; ++j) grad[j] = vmin + (vmax - vmin) * j / 63.0;
  std::vector<PLFLT*> gz = {grad.data(), grad.data()};
  plvpor(bar_x0, bar_x1, vp_y0, vp_y1);
  plwind(0, 1, vmin, vmax);
  plimagefr(gz.data(), 2, 64, 0, 1, vmin, vmax, vmin, vmax, vmin, vmax, nullptr, nullptr);
  plcol0(1);
  plbox("bc", 0, 0, "bcmstv", 0, 0);
  plmtex("r", 3.2, 0.5, 0.5, m.value_label.c_str());
}

}  // namespace

void WriteLinePlot(const std::string& path, const Figure& f) {
  std::vector<std::vector<double>> xs(f.series.size()), ys(f.series.size());
  Range rx, ry;
  for (size_t i = 0; i < f.series.size(); ++i) {
    const Series& s = f.series[i];
    STARSIM_CHECK(s.x.size() == s.y.size());
    for (size_t k = 0; k < s.x.size(); ++k) {
      xs[i].push_back(Transform(s.x[k], f.log_x));
      ys[i].push_back(Transform(s.y[k], f.log_y));
      if (std::isfinite(xs[i].back()) && std::isfinite(ys[i].back())) {
        rx.Add(xs[i].back());
        ry.Add(ys[i].back());
      }
    }
  }
  rx.Finish();
  ry.Finish();
  if (f.x_min < f.x_max) rx.lo = Transform(f.x_min, f.log_x), rx.hi = Transform(f.x_max, f.log_x);
  if (f.y_min < f.y_max) ry.lo = Transform(f.y_min, f.log_y), ry.hi = Transform(f.y_max, f.log_y);

  std::lock_guard<std::mutex> lock(PlotMutex());
  WriteFileAtomically(path, [&](const std::filesystem::path& tmp) {
    BeginPage(tmp, f.width_px, f.height_px);
    plvpor(0.1, 0.95, 0.11, 0.92);
    plwind(rx.lo, rx.hi, ry.lo, ry.hi);
    plcol0(8 + kFirstSeriesColor);  // light grey grid
    plbox(f.log_x ? "ghl" : "g", 0, 0, f.log_y ? "ghl" : "g", 0, 0);
    plcol0(1);
    plbox(f.log_x ? "bcnstl" : "bcnst", 0, 0, f.log_y ? "bcnstvl" : "bcnstv", 0, 0);
    pllab(f.x_label.c_str(), f.y_label.c_str(), f.title.c_str());
    std::vector<int> colors(f.series.size());
    int next = 0;
    for (size_t i = 0; i < f.series.size(); ++i) {
      const int c = f.series[i].color >= 0 ? f.series[i].color : next++;
      colors[i] = kFirstSeriesColor + c % static_cast<int>(kPalette.size());
      DrawSeries(f.series[i], xs[i], ys[i], colors[i]);
    }
    DrawLegend(f, colors);
    plend1();
  });
}

void WriteMapPlot(const std::string& path, const Map& map) {
  std::lock_guard<std::mutex> lock(PlotMutex());
  WriteFileAtomically(path, [&](const std::filesystem::path& tmp) {
    BeginPage(tmp, map.width_px, map.height_px);
    SetSequentialColorMap();
    DrawMap(map, 0.1, 0.82, 0.12, 0.9);
    plend1();
  });
}

void WriteMapPanel(const std::string& path, const std::vector<Map>& maps, int width_px, int height_px) {
  STARSIM_CHECK(!maps.empty());
  std::lock_guard<std::mutex> lock(PlotMutex());
  WriteFileAtomically(path, [&](const std::filesystem::path& tmp) {
    BeginPage(tmp, width_px, height_px);
    SetSequentialColorMap();
    plschr(0.0, 0.75);
    const double panel_w = 1.0 / static_cast<double>(maps.size());
    for (size_t i = 0; i < maps.size(); ++i) {
      const double x0 = panel_w * static_cast<double>(i);
      DrawMap(maps[i], x0 + 0.2 * panel_w, x0 + 0.76 * panel_w, 0.14, 0.88);
    }
    plend1();
  });
}

}  // namespace starsim::plot
