// SPDX-License-Identifier: BSD-3-Clause
/** @file figures_internal.h
 * @brief The canvas the figures of Figures.h are drawn on (OpenCV): sub-pixel drawing
 * coordinates, colours, text and fonts, nice numbers and axes, polylines, PNG files.
 * Figures.cpp defines it (and the log axes, the series colours); Figures_map.cpp draws the
 * map figure on it, Figures_plot.cpp the line plots. Private to evaluation/.
 */
#pragma once

#include <acslam/evaluation/Figures.h>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace acslam::detail::figures
{
inline constexpr int kShift = 4;  //!< fractional bits of drawing coordinates (1/16 px)
inline constexpr double kSub = 1 << kShift;
inline constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
inline constexpr int kTitleFont = cv::FONT_HERSHEY_DUPLEX;
inline const cv::Scalar kWhite(255, 255, 255);
inline const cv::Scalar kText(40, 40, 40);
inline const cv::Scalar kFrame(150, 150, 150);
inline const cv::Scalar kGrid(232, 232, 232);

inline cv::Scalar bgr(const Rgb& c)
{
    return cv::Scalar(c.b, c.g, c.r);
}

/** c blended with white: alpha 1 gives c. */
inline cv::Scalar tint(const Rgb& c, double alpha)
{
    const auto mix = [alpha](uint8_t v) { return 255.0 - alpha * (255.0 - v); };
    return cv::Scalar(mix(c.b), mix(c.g), mix(c.r));
}

inline bool finite(double x, double y)
{
    return std::isfinite(x) && std::isfinite(y);
}

/** A drawing coordinate with kShift fractional bits, clamped far outside any image. */
inline cv::Point fixedPoint(double x, double y)
{
    const auto fix = [](double v) { return int(std::lround(std::clamp(v, -1e6, 1e6) * kSub)); };
    return {fix(x), fix(y)};
}
inline cv::Point fixedPoint(const Vector2& p)
{
    return fixedPoint(p.x(), p.y());
}
inline int fixedLength(double px)
{
    return int(std::lround(std::clamp(px, 0.0, 1e6) * kSub));
}

/** The Hershey fonts are ASCII only: transliterates a few symbols, '?' for other UTF-8. */
std::string ascii(const std::string& s);

/** A font at a size. */
struct Font
{
    int face = kFont;
    double scale = 0.5;
    int thickness = 1;

    cv::Size size(const std::string& text, int* baseline = nullptr) const
    {
        int b = 0;
        const cv::Size sz = cv::getTextSize(text, face, scale, thickness, &b);
        if (baseline) *baseline = b;
        return sz;
    }
    /** Draws `text` with its baseline's left end at (x, y) [px]. */
    void put(cv::Mat& img, const std::string& text, int x, int y,
             const cv::Scalar& colour = kText) const
    {
        cv::putText(img, text, {x, y}, face, scale, colour, thickness, cv::LINE_AA);
    }
    /** `text` shortened with "..." to at most `maxWidth` px. */
    std::string fit(const std::string& text, int maxWidth) const
    {
        if (size(text).width <= maxWidth) return text;
        std::string t = text;
        while (!t.empty() && size(t + "...").width > maxWidth) t.pop_back();
        return t + "...";
    }
};

/** The largest 1, 2, 5 x 10^k not above x > 0. */
double niceFloor(double x);

/** An axis: its range, tick positions and their labels. */
struct Axis
{
    double lo = 0, hi = 1;
    std::vector<double> ticks;
    std::vector<std::string> labels;
};

/** Ticks at multiples of a nice step, about `target` of them within [lo, hi]; `extend`
 * widens [lo, hi] to whole steps. */
Axis makeAxis(double lo, double hi, int target, bool extend);

/** Encodes `img` as PNG into `path`; throws std::runtime_error naming the file. */
void writePng(const cv::Mat& img, const std::string& path);

/** Consecutive index runs [begin, end) where ok(i) holds. */
template <class Ok>
std::vector<std::pair<size_t, size_t>> runs(size_t n, Ok ok)
{
    std::vector<std::pair<size_t, size_t>> out;
    for (size_t i = 0; i < n;)
    {
        if (!ok(i))
        {
            i++;
            continue;
        }
        size_t j = i;
        while (j < n && ok(j)) j++;
        out.emplace_back(i, j);
        i = j;
    }
    return out;
}

/** Draws `pts` (drawing coordinates) as a polyline of width t; a single point as a dot. */
void drawPolyline(cv::Mat& img, const std::vector<cv::Point>& pts, const cv::Scalar& c, int t);

}  // namespace acslam::detail::figures
