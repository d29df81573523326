// PNG plotting on OpenCV drawing primitives.
#include "common/plot.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace mbot {

namespace {
cv::Scalar bgr(Color c) { return cv::Scalar(c.b, c.g, c.r); }

double nice_step(double range, int target_ticks) {
  const double raw = range / std::max(1, target_ticks);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0})
    if (m * mag >= raw) return m * mag;
  return 10 * mag;
}

std::string tick_label(double v, double step) {
  if (std::abs(v) < step * 1e-6) v = 0.0;
  const int decimals =
      std::max(0, static_cast<int>(-std::floor(std::log10(step)) + (step < 1 ? 0 : 0)));
  return fmt::format("{:.{}f}", v, std::min(decimals, 4));
}
}  // namespace

void Plot::add_line(std::vector<double> x, std::vector<double> y, Color c, std::string label,
                    bool dashed) {
  Series s;
  s.x = std::move(x);
  s.y = std::move(y);
  s.color = c;
  s.label = std::move(label);
  s.dashed = dashed;
  series_.push_back(std::move(s));
}

void Plot::hline(double y, Color c, bool /*dashed*/) { hlines_.push_back({y, c}); }

// Draws one plot: the view (data range to pixels) once, then each layer.
struct Plot::Painter {
  static constexpr int kShift = 4;  // sub-pixel drawing
  const Plot& p;
  cv::Mat& img;
  int W, H, ml = 70, mr = 20, mt = 36, mb = 50, pw, ph;
  double x0, x1, y0, y1;

  Painter(const Plot& plot, cv::Mat& image, int w, int h)
      : p(plot), img(image), W(w), H(h), pw(w - 70 - 20), ph(h - 36 - 50) {
    img = cv::Mat(H, W, CV_8UC3, cv::Scalar(255, 255, 255));
    range();
  }
  cv::Point2d px(double x, double y) const {
    return cv::Point2d(ml + (x - x0) / (x1 - x0) * pw, mt + (1.0 - (y - y0) / (y1 - y0)) * ph);
  }
  static cv::Point fix(cv::Point2d q) {
    return cv::Point(static_cast<int>(std::lround(q.x * (1 << kShift))),
                     static_cast<int>(std::lround(q.y * (1 << kShift))));
  }

  /// The data range: every finite point, the horizontal lines, the whole background map unless a
  /// range is set; 5% margins; equal aspect when asked.
  void range() {
    x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
    for (const auto& s : p.series_) {
      for (size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
        if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
        x0 = std::min(x0, s.x[i]);
        x1 = std::max(x1, s.x[i]);
        y0 = std::min(y0, s.y[i]);
        y1 = std::max(y1, s.y[i]);
      }
    }
    for (const auto& [y, c] : p.hlines_) {
      y0 = std::min(y0, y);
      y1 = std::max(y1, y);
    }
    const auto& bg = p.bg_;
    if (bg && !p.xr_ && !p.yr_) {  // show the whole map
      x0 = std::min(x0, bg->origin_x);
      x1 = std::max(x1, bg->origin_x + bg->size_x());
      y0 = std::min(y0, bg->origin_y);
      y1 = std::max(y1, bg->origin_y + bg->size_y());
    }
    if (bg && !std::isfinite(x0)) {
      x0 = bg->origin_x;
      x1 = x0 + bg->size_x();
      y0 = bg->origin_y;
      y1 = y0 + bg->size_y();
    }
    if (!std::isfinite(x0)) x0 = 0, x1 = 1, y0 = 0, y1 = 1;
    if (p.xr_) x0 = p.xr_->first, x1 = p.xr_->second;
    if (p.yr_) y0 = p.yr_->first, y1 = p.yr_->second;
    if (x1 - x0 < 1e-9) x0 -= 0.5, x1 += 0.5;
    if (y1 - y0 < 1e-9) y0 -= 0.5, y1 += 0.5;
    if (!p.xr_) {
      const double m = 0.05 * (x1 - x0);
      x0 -= m, x1 += m;
    }
    if (!p.yr_) {
      const double m = 0.05 * (y1 - y0);
      y0 -= m, y1 += m;
    }
    if (p.equal_) {  // same meters per pixel on both axes
      const double sx = (x1 - x0) / pw, sy = (y1 - y0) / ph;
      if (sx > sy) {
        const double c = 0.5 * (y0 + y1), half = 0.5 * sx * ph;
        y0 = c - half, y1 = c + half;
      } else {
        const double c = 0.5 * (x0 + x1), half = 0.5 * sy * pw;
        x0 = c - half, x1 = c + half;
      }
    }
  }

  void background() {
    if (!p.bg_) return;
    const auto& g = *p.bg_;
    cv::Mat plot_area = img(cv::Rect(ml, mt, pw, ph));
    for (int r = 0; r < ph; ++r) {
      const double wy = y1 - (r + 0.5) / ph * (y1 - y0);
      const int cy = g.cell_y(wy);
      for (int c = 0; c < pw; ++c) {
        const double wx = x0 + (c + 0.5) / pw * (x1 - x0);
        const int cx = g.cell_x(wx);
        cv::Vec3b v(235, 235, 235);
        if (g.in_bounds(cx, cy)) {
          const int8_t lo = g.at(cx, cy);
          const int shade = lo > 0 ? 40 : (lo < 0 ? 255 : 200);
          v = cv::Vec3b(shade, shade, shade);
        }
        plot_area.at<cv::Vec3b>(r, c) = v;
      }
    }
  }

  /// Axes, ticks, grid lines (without a background map), title and labels.
  void axes() {
    const cv::Scalar axis(60, 60, 60), gridc(225, 225, 225);
    const double xs = nice_step(x1 - x0, 8), ys = nice_step(y1 - y0, 6);
    for (double t = std::ceil(x0 / xs) * xs; t <= x1 + 1e-12; t += xs) {
      const auto q = px(t, y0);
      if (!p.bg_)
        cv::line(img, {static_cast<int>(q.x), mt}, {static_cast<int>(q.x), mt + ph}, gridc, 1);
      cv::putText(img, tick_label(t, xs), {static_cast<int>(q.x) - 14, mt + ph + 18},
                  cv::FONT_HERSHEY_SIMPLEX, 0.42, axis, 1, cv::LINE_AA);
    }
    for (double t = std::ceil(y0 / ys) * ys; t <= y1 + 1e-12; t += ys) {
      const auto q = px(x0, t);
      if (!p.bg_)
        cv::line(img, {ml, static_cast<int>(q.y)}, {ml + pw, static_cast<int>(q.y)}, gridc, 1);
      cv::putText(img, tick_label(t, ys), {4, static_cast<int>(q.y) + 5}, cv::FONT_HERSHEY_SIMPLEX,
                  0.42, axis, 1, cv::LINE_AA);
    }
    cv::rectangle(img, {ml, mt}, {ml + pw, mt + ph}, axis, 1);
    cv::putText(img, p.title_, {ml, 24}, cv::FONT_HERSHEY_SIMPLEX, 0.6, cv::Scalar(0, 0, 0), 1,
                cv::LINE_AA);
    if (!p.xlabel_.empty())
      cv::putText(img, p.xlabel_, {ml + pw / 2 - 40, H - 10}, cv::FONT_HERSHEY_SIMPLEX, 0.5, axis,
                  1, cv::LINE_AA);
    if (!p.ylabel_.empty())
      cv::putText(img, p.ylabel_, {4, mt - 8}, cv::FONT_HERSHEY_SIMPLEX, 0.45, axis, 1,
                  cv::LINE_AA);
  }

  void series() {
    cv::Mat area = img(cv::Rect(ml, mt, pw, ph));
    auto off = [&](cv::Point q) { return q - cv::Point(ml << kShift, mt << kShift); };
    for (const auto& [y, c] : p.hlines_) {
      for (int x = 0; x < pw; x += 12) {
        const auto q = px(x0, y);
        cv::line(area, {x, static_cast<int>(q.y) - mt},
                 {std::min(pw, x + 6), static_cast<int>(q.y) - mt}, bgr(c), 1);
      }
    }
    for (const auto& s : p.series_) {
      const size_t n = std::min(s.x.size(), s.y.size());
      for (size_t i = 1; s.lines && i < n; ++i) {
        if (s.dashed && (i / 4) % 2) continue;
        if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i]) || !std::isfinite(s.x[i - 1]) ||
            !std::isfinite(s.y[i - 1]))
          continue;
        cv::line(area, off(fix(px(s.x[i - 1], s.y[i - 1]))), off(fix(px(s.x[i], s.y[i]))),
                 bgr(s.color), s.thickness, cv::LINE_AA, kShift);
      }
      if (s.markers || !s.lines || n == 1) {
        for (size_t i = 0; i < n; ++i)
          if (std::isfinite(s.x[i]) && std::isfinite(s.y[i]))
            cv::circle(area, off(fix(px(s.x[i], s.y[i]))), 3 << kShift, bgr(s.color), cv::FILLED,
                       cv::LINE_AA, kShift);
      }
    }
  }

  void legend() {
    int ly = mt + 16;
    for (const auto& s : p.series_) {
      if (s.label.empty()) continue;
      cv::line(img, {ml + pw - 190, ly - 4}, {ml + pw - 165, ly - 4}, bgr(s.color), 3);
      cv::putText(img, s.label, {ml + pw - 160, ly}, cv::FONT_HERSHEY_SIMPLEX, 0.42,
                  cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
      ly += 18;
    }
  }
};

void Plot::render(void* mat_ptr, int W, int H) const {
  Painter painter(*this, *static_cast<cv::Mat*>(mat_ptr), W, H);
  painter.background();
  painter.axes();
  painter.series();
  painter.legend();
}

void Plot::save(const std::string& path, int width, int height) const {
  cv::Mat img;
  render(&img, width, height);
  if (!cv::imwrite(path, img)) throw std::runtime_error(fmt::format("{}: cannot write PNG", path));
}

void save_grid(const std::vector<Plot>& plots, int cols, const std::string& path, int cw, int ch) {
  if (plots.empty()) return;
  const int rows = (static_cast<int>(plots.size()) + cols - 1) / cols;
  cv::Mat all(rows * ch, cols * cw, CV_8UC3, cv::Scalar(255, 255, 255));
  for (size_t i = 0; i < plots.size(); ++i) {
    cv::Mat cell;
    plots[i].render(&cell, cw, ch);
    cell.copyTo(
        all(cv::Rect(static_cast<int>(i % cols) * cw, static_cast<int>(i / cols) * ch, cw, ch)));
  }
  if (!cv::imwrite(path, all)) throw std::runtime_error(fmt::format("{}: cannot write PNG", path));
}

}  // namespace mbot
