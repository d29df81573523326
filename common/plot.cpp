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

void Plot::render(void* mat_ptr, int W, int H) const {
  cv::Mat& img = *static_cast<cv::Mat*>(mat_ptr);
  img = cv::Mat(H, W, CV_8UC3, cv::Scalar(255, 255, 255));
  const int ml = 70, mr = 20, mt = 36, mb = 50;
  const int pw = W - ml - mr, ph = H - mt - mb;

  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
  for (const auto& s : series_) {
    for (size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      x0 = std::min(x0, s.x[i]);
      x1 = std::max(x1, s.x[i]);
      y0 = std::min(y0, s.y[i]);
      y1 = std::max(y1, s.y[i]);
    }
  }
  for (const auto& [y, c] : hlines_) {
    y0 = std::min(y0, y);
    y1 = std::max(y1, y);
  }
  if (bg_ && !xr_ && !yr_) {  // show the whole map
    x0 = std::min(x0, bg_->origin_x);
    x1 = std::max(x1, bg_->origin_x + bg_->size_x());
    y0 = std::min(y0, bg_->origin_y);
    y1 = std::max(y1, bg_->origin_y + bg_->size_y());
  }
  if (bg_ && !std::isfinite(x0)) {
    x0 = bg_->origin_x;
    x1 = x0 + bg_->size_x();
    y0 = bg_->origin_y;
    y1 = y0 + bg_->size_y();
  }
  if (!std::isfinite(x0)) x0 = 0, x1 = 1, y0 = 0, y1 = 1;
  if (xr_) x0 = xr_->first, x1 = xr_->second;
  if (yr_) y0 = yr_->first, y1 = yr_->second;
  if (x1 - x0 < 1e-9) x0 -= 0.5, x1 += 0.5;
  if (y1 - y0 < 1e-9) y0 -= 0.5, y1 += 0.5;
  if (!xr_) {
    const double m = 0.05 * (x1 - x0);
    x0 -= m, x1 += m;
  }
  if (!yr_) {
    const double m = 0.05 * (y1 - y0);
    y0 -= m, y1 += m;
  }
  if (equal_) {  // same meters per pixel on both axes
    const double sx = (x1 - x0) / pw, sy = (y1 - y0) / ph;
    if (sx > sy) {
      const double c = 0.5 * (y0 + y1), half = 0.5 * sx * ph;
      y0 = c - half, y1 = c + half;
    } else {
      const double c = 0.5 * (x0 + x1), half = 0.5 * sy * pw;
      x0 = c - half, x1 = c + half;
    }
  }
  auto px = [&](double x, double y) {
    return cv::Point2d(ml + (x - x0) / (x1 - x0) * pw, mt + (1.0 - (y - y0) / (y1 - y0)) * ph);
  };
  constexpr int kShift = 4;  // sub-pixel drawing
  auto fix = [&](cv::Point2d p) {
    return cv::Point(static_cast<int>(std::lround(p.x * (1 << kShift))),
                     static_cast<int>(std::lround(p.y * (1 << kShift))));
  };

  if (bg_) {
    const auto& g = *bg_;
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

  // axes, ticks and grid lines
  const cv::Scalar axis(60, 60, 60), gridc(225, 225, 225);
  const double xs = nice_step(x1 - x0, 8), ys = nice_step(y1 - y0, 6);
  for (double t = std::ceil(x0 / xs) * xs; t <= x1 + 1e-12; t += xs) {
    const auto p = px(t, y0);
    if (!bg_)
      cv::line(img, {static_cast<int>(p.x), mt}, {static_cast<int>(p.x), mt + ph}, gridc, 1);
    cv::putText(img, tick_label(t, xs), {static_cast<int>(p.x) - 14, mt + ph + 18},
                cv::FONT_HERSHEY_SIMPLEX, 0.42, axis, 1, cv::LINE_AA);
  }
  for (double t = std::ceil(y0 / ys) * ys; t <= y1 + 1e-12; t += ys) {
    const auto p = px(x0, t);
    if (!bg_)
      cv::line(img, {ml, static_cast<int>(p.y)}, {ml + pw, static_cast<int>(p.y)}, gridc, 1);
    cv::putText(img, tick_label(t, ys), {4, static_cast<int>(p.y) + 5}, cv::FONT_HERSHEY_SIMPLEX,
                0.42, axis, 1, cv::LINE_AA);
  }
  cv::rectangle(img, {ml, mt}, {ml + pw, mt + ph}, axis, 1);
  cv::putText(img, title_, {ml, 24}, cv::FONT_HERSHEY_SIMPLEX, 0.6, cv::Scalar(0, 0, 0), 1,
              cv::LINE_AA);
  if (!xlabel_.empty())
    cv::putText(img, xlabel_, {ml + pw / 2 - 40, H - 10}, cv::FONT_HERSHEY_SIMPLEX, 0.5, axis, 1,
                cv::LINE_AA);
  if (!ylabel_.empty())
    cv::putText(img, ylabel_, {4, mt - 8}, cv::FONT_HERSHEY_SIMPLEX, 0.45, axis, 1, cv::LINE_AA);

  cv::Mat area = img(cv::Rect(ml, mt, pw, ph));
  auto off = [&](cv::Point p) { return p - cv::Point(ml << kShift, mt << kShift); };
  for (const auto& [y, c] : hlines_) {
    for (int x = 0; x < pw; x += 12) {
      const auto p = px(x0, y);
      cv::line(area, {x, static_cast<int>(p.y) - mt},
               {std::min(pw, x + 6), static_cast<int>(p.y) - mt}, bgr(c), 1);
    }
  }
  for (const auto& s : series_) {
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
  // legend
  int ly = mt + 16;
  for (const auto& s : series_) {
    if (s.label.empty()) continue;
    cv::line(img, {ml + pw - 190, ly - 4}, {ml + pw - 165, ly - 4}, bgr(s.color), 3);
    cv::putText(img, s.label, {ml + pw - 160, ly}, cv::FONT_HERSHEY_SIMPLEX, 0.42,
                cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
    ly += 18;
  }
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
