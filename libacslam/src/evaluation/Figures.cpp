// SPDX-License-Identifier: BSD-3-Clause
/** @file Figures.cpp
 * @brief The canvas of the PNG figures (OpenCV): text, nice numbers, axes (linear and log),
 * colours, polylines, PNG files. The figure kinds: Figures_map.cpp (the map of a run, Fig. 2)
 * and Figures_plot.cpp (line plots, Fig. 3).
 */
#include <acslam/evaluation/Figures.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <initializer_list>
#include <stdexcept>

#include "evaluation/detail/figures_internal.h"

namespace acslam
{
namespace detail::figures
{
namespace
{
/** Heckbert's "nice number": 1, 2, 5 (or 10) x 10^k near x, rounded or not below x. */
double niceNumber(double x, bool round)
{
    const double e = std::floor(std::log10(x));
    const double f = x / std::pow(10.0, e);
    double n;
    if (round)
        n = f < 1.5 ? 1 : f < 3 ? 2 : f < 7 ? 5 : 10;
    else
        n = f <= 1 ? 1 : f <= 2 ? 2 : f <= 5 ? 5 : 10;
    return n * std::pow(10.0, e);
}

/** `v` with `decimals` decimals, without "-0". */
std::string formatNumber(double v, int decimals)
{
    char buf[64];
    if (std::abs(v) >= 1e7)
        std::snprintf(buf, sizeof(buf), "%.3g", v);
    else
        std::snprintf(buf, sizeof(buf), "%.*f", decimals, v);
    std::string s = buf;
    if (s.find_first_not_of("-0.") == std::string::npos) s = decimals > 0 ? "0." : "0";
    if (s == "0.") s += std::string(size_t(decimals), '0');
    return s;
}
}  // namespace

/** The Hershey fonts are ASCII only: transliterates a few symbols, '?' for other UTF-8. */
std::string ascii(const std::string& s)
{
    static const std::pair<const char*, const char*> kMap[] = {
        {"\u00b1", "+-"}, {"\u00b2", "^2"},    {"\u00b0", " deg"}, {"\u00b5", "u"},
        {"\u03bc", "mu"}, {"\u03c3", "sigma"}, {"\u2013", "-"},    {"\u2014", "-"}};
    std::string out;
    for (size_t i = 0; i < s.size();)
    {
        const auto ch = static_cast<unsigned char>(s[i]);
        if (ch < 0x80)
        {
            out += char(ch);
            i++;
            continue;
        }
        const size_t len = ch >= 0xF0 ? 4 : ch >= 0xE0 ? 3 : ch >= 0xC0 ? 2 : 1;
        const std::string seq = s.substr(i, len);
        std::string rep = "?";
        for (const auto& [from, to] : kMap)
            if (seq == from) rep = to;
        out += rep;
        i += len;
    }
    return out;
}

/** The largest 1, 2, 5 x 10^k not above x > 0. */
double niceFloor(double x)
{
    const double p = std::pow(10.0, std::floor(std::log10(x)));
    const double f = x / p;
    return (f >= 5 ? 5 : f >= 2 ? 2 : 1) * p;
}

/** Ticks at multiples of a nice step, about `target` of them within [lo, hi]; `extend`
 * widens [lo, hi] to whole steps. */
Axis makeAxis(double lo, double hi, int target, bool extend)
{
    Axis a;
    if (!(hi - lo > 1e-12 * std::max(1.0, std::abs(hi))))
    {
        const double d = std::abs(hi) > 0 ? 0.1 * std::abs(hi) : 0.5;
        lo -= d;
        hi += d;
    }
    const double step = niceNumber(niceNumber(hi - lo, false) / std::max(1, target - 1), true);
    if (extend)
    {
        lo = std::floor(lo / step + 1e-9) * step;
        hi = std::ceil(hi / step - 1e-9) * step;
    }
    a.lo = lo;
    a.hi = hi;
    const int decimals = std::max(0, int(-std::floor(std::log10(step) + 1e-9)));
    for (double k = std::ceil(lo / step - 1e-9); k * step <= hi + 1e-9 * step; k += 1)
    {
        a.ticks.push_back(k * step);
        a.labels.push_back(formatNumber(k * step, decimals));
    }
    return a;
}

/** Encodes `img` as PNG into `path`; throws std::runtime_error naming the file. */
void writePng(const cv::Mat& img, const std::string& path)
{
    std::vector<uchar> buf;
    try
    {
        if (!cv::imencode(".png", img, buf)) throw std::runtime_error("PNG encoding failed");
    }
    catch (const std::exception& e)
    {
        throw std::runtime_error(path + ": cannot encode PNG: " + e.what());
    }
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error(path + ": cannot write");
    out.write(reinterpret_cast<const char*>(buf.data()), std::streamsize(buf.size()));
    out.close();
    if (!out) throw std::runtime_error(path + ": cannot write");
}

void drawPolyline(cv::Mat& img, const std::vector<cv::Point>& pts, const cv::Scalar& c, int t)
{
    if (pts.size() == 1)
        cv::circle(img, pts[0], fixedLength(t), c, cv::FILLED, cv::LINE_AA, kShift);
    else if (pts.size() > 1)
        cv::polylines(img, pts, false, c, t, cv::LINE_AA, kShift);
}
}  // namespace detail::figures

using namespace detail::figures;  // the canvas: figures_internal.h

Rgb seriesColour(size_t i)
{
    // Tableau 10, in the order the first eight always had.
    static constexpr Rgb kPalette[kSeriesColours] = {
        {31, 119, 180}, {255, 127, 14},  {44, 160, 44},  {214, 39, 40},   {148, 103, 189},
        {140, 86, 75},  {227, 119, 194}, {23, 190, 207}, {127, 127, 127}, {188, 189, 34}};
    return kPalette[i % kSeriesColours];
}

AxisTicks logAxisTicks(double lo, double hi, int target)
{
    if (!(lo > 0) || !(hi >= lo) || !std::isfinite(hi))
        throw std::invalid_argument("logAxisTicks: needs 0 < lo <= hi");
    double a = std::log10(lo), b = std::log10(hi);
    if (b - a < 1e-9)
        a -= std::log10(2.0), b += std::log10(2.0);
    else
    {
        const double pad = 0.05 * (b - a);
        a -= pad, b += pad;
    }
    AxisTicks t;
    t.lo = std::pow(10.0, a);
    t.hi = std::pow(10.0, b);
    const auto inRange = [&](double v) { return v >= t.lo * (1 - 1e-9) && v <= t.hi * (1 + 1e-9); };
    const int k0 = int(std::floor(a)), k1 = int(std::ceil(b));
    const auto ticks = [&](std::initializer_list<int> mantissas)
    {
        std::vector<double> v;
        for (int k = k0; k <= k1; k++)
            for (int q : mantissas)
                if (inRange(q * std::pow(10.0, k))) v.push_back(q * std::pow(10.0, k));
        return v;
    };
    const size_t most = size_t(std::max(2, target));
    t.at = ticks({1});  // decades; every n-th when there are many
    if (t.at.size() > most)
    {
        const int n = int((t.at.size() + most - 1) / most);
        std::vector<double> kept;
        for (double v : t.at)
            if (int(std::lround(std::log10(v))) % n == 0) kept.push_back(v);
        t.at = kept;
    }
    // Within few decades, 1, 2, 5 x 10^k (then 1, 2, 3, 5, then every integer multiple).
    for (const auto& finer :
         {ticks({1, 2, 5}), ticks({1, 2, 3, 5}), ticks({1, 2, 3, 4, 5, 6, 7, 8, 9})})
        if (t.at.size() < 3 && finer.size() > t.at.size()) t.at = finer;
    if (t.at.size() < 3)  // within a factor 1.3 or so: the linear ticks of the range
    {
        const Axis lin = makeAxis(t.lo, t.hi, target, false);
        t.at.clear();
        t.labels.clear();
        for (size_t i = 0; i < lin.ticks.size(); i++)
            if (lin.ticks[i] > 0) t.at.push_back(lin.ticks[i]), t.labels.push_back(lin.labels[i]);
        return t;
    }
    for (double v : t.at)
    {
        char buf[32];
        std::snprintf(buf, sizeof(buf), "%g", v);
        t.labels.push_back(buf);
    }
    return t;
}

}  // namespace acslam
