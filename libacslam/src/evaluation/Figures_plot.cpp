// SPDX-License-Identifier: BSD-3-Clause
/** @file Figures_plot.cpp
 * @brief Line plots (Fig. 3, particle counts, accuracy against CPU): series, bands, markers,
 * binning, axes and legend.
 */
#include <acslam/evaluation/Figures.h>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <stdexcept>

#include "evaluation/detail/figures_internal.h"

namespace acslam
{
using namespace detail::figures;  // the canvas: figures_internal.h

namespace
{
/** Draws `pts` (drawing coordinates) as a polyline of width t: solid (dash 0), dashed (1) or
 * dotted (2), the pattern carried along the whole line. */
/** An axis over the log10 values [lo, hi]: ticks at the decades (and between them) of
 * logAxisTicks, labelled in the quantity. */
Axis logAxis(double lo, double hi, int target)
{
    const AxisTicks t = logAxisTicks(std::pow(10.0, lo), std::pow(10.0, hi), target);
    Axis a;
    a.lo = std::log10(t.lo);
    a.hi = std::log10(t.hi);
    for (double v : t.at) a.ticks.push_back(std::log10(v));
    a.labels = t.labels;
    return a;
}

void drawStyledPolyline(cv::Mat& img, const std::vector<cv::Point>& pts, const cv::Scalar& c, int t,
                        int dash, double sc)
{
    if (dash == 0 || pts.size() < 2)
    {
        drawPolyline(img, pts, c, t);
        return;
    }
    const double on = (dash == 1 ? 9 : 2) * sc * kSub, off = (dash == 1 ? 5 : 4) * sc * kSub;
    double phase = 0;  // position in the pattern [drawing units]
    for (size_t i = 1; i < pts.size(); i++)
    {
        const cv::Point2d a(pts[i - 1]), b(pts[i]);
        const double len = cv::norm(b - a);
        double s = 0;
        while (s < len)
        {
            const bool drawing = phase < on;
            const double step = std::min(len - s, drawing ? on - phase : on + off - phase);
            if (drawing)
            {
                const cv::Point2d p = a + (b - a) * (s / len), q = a + (b - a) * ((s + step) / len);
                cv::line(img, cv::Point(int(p.x), int(p.y)), cv::Point(int(q.x), int(q.y)), c, t,
                         cv::LINE_AA, kShift);
            }
            s += step;
            phase += step;
            if (phase >= on + off - 1e-9) phase = 0;
        }
    }
}
}  // namespace

void drawLinePlot(const std::string& title, const std::string& xLabel, const std::string& yLabel,
                  const std::vector<Series>& input, const std::string& pngPath, int widthPx,
                  int heightPx, AxisScale xScale, AxisScale yScale, double yLogFloor)
{
    if (widthPx < 200 || heightPx < 150)
        throw std::invalid_argument("drawLinePlot: image below 200 x 150 px");
    for (const auto& s : input)
    {
        const auto bad = [&](const std::string& what)
        { throw std::invalid_argument("drawLinePlot: series '" + s.label + "': " + what); };
        if (!s.x.empty() && s.x.size() != s.mean.size()) bad("x and mean differ in size");
        if (s.low.size() != s.high.size()) bad("low and high differ in size");
        if (!s.low.empty() && s.low.size() != s.mean.size()) bad("band and mean differ in size");
        if (!s.pointLabels.empty() && s.pointLabels.size() != s.mean.size())
            bad("pointLabels and mean differ in size");
    }
    // Each series' colour and pattern (0 solid, 1 dashed, 2 dotted): by its position, unless
    // it sets them.
    const auto colourOf = [&](size_t k)
    { return seriesColour(input[k].colour >= 0 ? size_t(input[k].colour) : k); };
    const auto dashOf = [&](size_t k)
    {
        const size_t c = input[k].colour >= 0 ? size_t(input[k].colour) : k;
        switch (input[k].style)
        {
            case LineStyle::Solid:
                return 0;
            case LineStyle::Dashed:
                return 1;
            case LineStyle::Dotted:
                return 2;
            case LineStyle::Auto:
                break;
        }
        return c < kSeriesColours ? 0 : c < 2 * kSeriesColours ? 1 : 2;
    };
    const bool logX = xScale == AxisScale::Log, logY = yScale == AxisScale::Log;
    // The series in plot coordinates: on a log axis the log10 of each value; x <= 0 and a
    // mean <= 0 there are gaps, a band edge <= 0 runs to below the axis (-inf for now).
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double below = -std::numeric_limits<double>::infinity();
    std::vector<Series> series = input;
    for (auto& s : series)
    {
        if (logX)
        {
            if (s.x.empty())
                for (size_t i = 0; i < s.mean.size(); i++) s.x.push_back(double(i));
            for (double& x : s.x) x = x > 0 ? std::log10(x) : nan;
        }
        if (logY)
        {
            for (double& v : s.mean) v = v > 0 ? std::log10(v) : nan;
            for (auto* edge : {&s.low, &s.high})
                for (double& v : *edge) v = v > 0 ? std::log10(v) : v <= 0 ? below : nan;
        }
    }
    const auto xOf = [&](const Series& s, size_t i) { return s.x.empty() ? double(i) : s.x[i]; };

    // Data ranges.
    double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
    for (const auto& s : series)
        for (size_t i = 0; i < s.mean.size(); i++)
        {
            const double x = xOf(s, i);
            if (!std::isfinite(x)) continue;
            for (const auto* ys : {&s.mean, &s.low, &s.high})
            {
                if (ys->empty() || !std::isfinite((*ys)[i])) continue;
                x0 = std::min(x0, x);
                x1 = std::max(x1, x);
                y0 = std::min(y0, (*ys)[i]);
                y1 = std::max(y1, (*ys)[i]);
            }
        }
    if (!(x0 <= x1)) x0 = 0, x1 = 1, y0 = 0, y1 = 1;
    if (logY && yLogFloor > 0 && std::log10(yLogFloor) < y1)  // lower: off the bottom
        y0 = std::max(y0, std::log10(yLogFloor));
    const double dataY0 = y0, dataY1 = y1;  // for a log axis
    if (logY)                               // band edges <= 0: far below the axis, clipped
        for (auto& s : series)
            for (auto* edge : {&s.low, &s.high})
                for (double& v : *edge)
                    if (v == below) v = y0 - 10;
    const bool fromZero = !logY && y0 >= 0 && y0 < 0.5 * y1;
    if (fromZero) y0 = 0;
    const double pad = 0.04 * (y1 - y0);
    y1 += pad;
    if (!fromZero) y0 -= pad;

    // Series of more points than half the image is wide: drawn binned by pixel column (see
    // below); one without a band gets the range of each bin as its band.
    std::vector<bool> dense(series.size(), false);
    for (size_t k = 0; k < series.size(); k++)
    {
        Series& s = series[k];
        size_t n = 0;
        for (size_t i = 0; i < s.mean.size(); i++)
            n += std::isfinite(xOf(s, i)) && std::isfinite(s.mean[i]);
        dense[k] = n > size_t(widthPx / 2);
        if (dense[k] && s.low.empty())
        {
            s.low = s.high = s.mean;
            s.bandLabel = "min..max per 3 pixel columns";
        }
    }

    // Fonts and sizes [px].
    const double sc = std::clamp(std::min(widthPx / 900.0, heightPx / 500.0), 0.5, 3.0);
    const int margin = int(std::lround(12 * sc));
    const int tickLen = int(std::lround(5 * sc));
    const Font titleFont{kTitleFont, 0.65 * sc, 1};
    const Font font{kFont, 0.45 * sc, 1};
    const Font smallFont{kFont, 0.38 * sc, 1};
    const Font labelFont{kFont, 0.5 * sc, 1};
    const int textH = font.size("0").height;
    const int labelH = labelFont.size("Ag").height + labelFont.size("Ag").height / 2;
    const int lineW = std::max(1, int(std::lround(2 * sc)));
    const double markerR = 3.5 * sc, isolatedR = 4.5 * sc;

    // Legend rows: one per labelled series, plus the band note when common to all bands.
    std::string commonBand;
    bool bandsAgree = true;
    for (const auto& s : series)
    {
        if (s.low.empty()) continue;
        if (commonBand.empty()) commonBand = s.bandLabel;
        bandsAgree = bandsAgree && s.bandLabel == commonBand;
    }
    struct Row
    {
        std::string text;
        Rgb colour;
        bool line = false, band = false, marker = false, bar = false;
        int dash = 0;
        size_t series = SIZE_MAX;  //!< the series it names; SIZE_MAX: the band note
    };
    std::vector<Row> rows;
    for (size_t i = 0; i < series.size(); i++)
    {
        const Series& s = series[i];
        if (s.label.empty()) continue;
        std::string text = ascii(s.label);
        if (!bandsAgree && !s.low.empty() && !s.bandLabel.empty())
            text += " (" + ascii(s.bandLabel) + ")";
        Row r;
        r.text = text;
        r.colour = colourOf(i);
        r.series = i;
        rows.push_back(r);
    }
    if (bandsAgree && !commonBand.empty())  // its text once the looks are known, below
    {
        Row r;
        r.text = "shaded and bars: " + ascii(commonBand);  // the longest it can be
        r.colour = Rgb{120, 120, 120};
        rows.push_back(r);
    }
    const int swatch = int(std::lround(30 * sc));
    const int rowH = int(std::lround(22 * sc));
    int legendW = 0;
    if (!rows.empty())
    {
        int tw = 0;
        for (const auto& r : rows) tw = std::max(tw, font.size(r.text).width);
        const int maxText = int(0.4 * widthPx) - swatch - 3 * margin;
        tw = std::min(tw, maxText);
        for (auto& r : rows) r.text = font.fit(r.text, maxText);
        legendW = swatch + tw + 3 * margin;
    }

    // Plot area: y axis first (its labels set the left margin), then x.
    const int titleH = titleFont.size("Ag").height + 2 * margin;
    const int top = titleH;
    const int bottom = heightPx - margin - labelH - textH - 2 * tickLen;
    const int plotH = bottom - top;
    if (plotH < 40) throw std::invalid_argument("drawLinePlot: image too short");
    const int yTarget = std::max(2, plotH / int(55 * sc));
    const Axis ya = logY ? logAxis(dataY0, dataY1, yTarget) : makeAxis(y0, y1, yTarget, true);
    int yTickW = 0;
    for (const auto& l : ya.labels) yTickW = std::max(yTickW, font.size(l).width);
    const int left = margin + (yLabel.empty() ? 0 : labelH) + yTickW + 2 * tickLen;
    const int right = widthPx - margin - (legendW > 0 ? legendW + margin : 0);
    const int plotW = right - left;
    if (plotW < 60) throw std::invalid_argument("drawLinePlot: image too narrow");
    const int xTarget = std::max(2, plotW / int(90 * sc));
    const Axis xa = logX ? logAxis(x0, x1, xTarget) : makeAxis(x0, x1, xTarget, false);

    cv::Mat img(heightPx, widthPx, CV_8UC3, kWhite);
    const cv::Rect area(left, top, plotW, plotH);
    const auto px = [&](double x) { return left + (x - xa.lo) / (xa.hi - xa.lo) * plotW; };
    const auto py = [&](double y) { return bottom - (y - ya.lo) / (ya.hi - ya.lo) * plotH; };

    // Dense series binned: runs of k consecutive entries (k = 3 x entries / plot width,
    // rounded up: about three pixel columns each), each drawn at the mean of its points, with
    // its lowest and highest band edge (or point) as the band. The mean of a bin of k steps
    // that jump between two values wanders by 1/k of their difference: a line, not an area.
    for (size_t k = 0; k < series.size(); k++)
    {
        if (!dense[k]) continue;
        Series& s = series[k];
        const size_t per =
            std::max<size_t>(2, (3 * s.mean.size() + size_t(plotW) - 1) / size_t(plotW));
        Series b;
        b.label = s.label;
        b.bandLabel = s.bandLabel;
        b.colour = s.colour;
        b.style = s.style;
        for (size_t first = 0; first < s.mean.size(); first += per)
        {
            double sx = 0, sy = 0, lo = nan, hi = nan;
            size_t n = 0;
            for (size_t i = first; i < std::min(s.mean.size(), first + per); i++)
            {
                const double x = xOf(s, i);
                if (!std::isfinite(x)) continue;
                if (std::isfinite(s.mean[i])) sx += x, sy += s.mean[i], n++;
                if (std::isfinite(s.low[i]) && std::isfinite(s.high[i]))
                {
                    lo = std::isnan(lo) ? s.low[i] : std::min(lo, s.low[i]);
                    hi = std::isnan(hi) ? s.high[i] : std::max(hi, s.high[i]);
                }
            }
            b.x.push_back(n ? sx / double(n) : nan);
            b.mean.push_back(n ? sy / double(n) : nan);
            b.low.push_back(n ? lo : nan);
            b.high.push_back(n ? hi : nan);
        }
        s = b;
    }

    // How each series is drawn: its runs of finite points; isolated points are markers with
    // their band as an error bar; a series of few points marks every point.
    struct Look
    {
        std::vector<std::pair<size_t, size_t>> curve, band;
        size_t points = 0;
        bool marked = false, isolated = false, barred = false;
        int dash = 0;
    };
    std::vector<Look> looks(series.size());
    size_t bands = 0;
    bool anyBar = false;
    for (size_t k = 0; k < series.size(); k++)
    {
        const Series& s = series[k];
        Look& l = looks[k];
        l.curve = runs(s.mean.size(), [&](size_t i)
                       { return std::isfinite(xOf(s, i)) && std::isfinite(s.mean[i]); });
        for (const auto& [b, e] : l.curve) l.points += e - b;
        l.isolated = !l.curve.empty() && l.points == l.curve.size();
        l.marked = l.points <= 30;
        l.dash = dashOf(k);
        if (!s.low.empty())
        {
            l.band = runs(s.mean.size(),
                          [&](size_t i) {
                              return std::isfinite(xOf(s, i)) && std::isfinite(s.low[i]) &&
                                     std::isfinite(s.high[i]);
                          });
            bool wide = false;
            for (const auto& [b, e] : l.band) wide = wide || e - b > 1;
            bands += wide;
            l.barred = !l.band.empty();
            anyBar = anyBar || (l.barred && l.isolated);
        }
    }
    const double bandAlpha = bands <= 2 ? 0.2 : std::max(0.07, 0.45 / double(bands));

    for (auto& r : rows)
    {
        if (r.series == SIZE_MAX)  // the band note
        {
            r.text = std::string(bands > 0 && anyBar ? "shaded and bars: "
                                 : bands > 0         ? "shaded: "
                                                     : "bars: ") +
                     ascii(commonBand);
            r.text = font.fit(r.text, legendW - swatch - 3 * margin);
            r.band = bands > 0;
            r.bar = bands == 0;
            continue;
        }
        const Look& l = looks[r.series];
        r.line = !l.isolated;
        r.band = !series[r.series].low.empty() && !l.isolated;
        r.marker = l.marked;
        r.bar = l.isolated && l.barred;
        r.dash = l.dash;
    }
    if (!rows.empty() && rows.back().series == SIZE_MAX && bands == 0 && !anyBar)
        rows.pop_back();  // no band drawn after all

    for (double t : xa.ticks)
        cv::line(img, fixedPoint(px(t), top), fixedPoint(px(t), bottom), kGrid, 1, cv::LINE_AA,
                 kShift);
    for (double t : ya.ticks)
        cv::line(img, fixedPoint(left, py(t)), fixedPoint(right, py(t)), kGrid, 1, cv::LINE_AA,
                 kShift);

    // Isolated points (a method's single result) that would cover each other, close in x with
    // overlapping bars, are moved apart sideways, a marker width each, around where they were.
    std::map<std::pair<size_t, size_t>, double> dodge;  // (series, index) -> dx [px]
    {
        struct Point
        {
            size_t k, i;
            double x, lo, hi;  // [px]
        };
        std::vector<Point> pts;
        for (size_t k = 0; k < series.size(); k++)
        {
            if (!looks[k].isolated) continue;
            const Series& s = series[k];
            for (const auto& [b, e] : looks[k].curve)
            {
                const bool bar =
                    !s.low.empty() && std::isfinite(s.low[b]) && std::isfinite(s.high[b]);
                const double y = py(s.mean[b]);
                pts.push_back({k, b, px(xOf(s, b)),
                               std::min(y, bar ? py(s.high[b]) : y) - isolatedR,
                               std::max(y, bar ? py(s.low[b]) : y) + isolatedR});
            }
        }
        std::sort(pts.begin(), pts.end(), [](const Point& a, const Point& b) { return a.x < b.x; });
        const double gap = 2 * isolatedR + 2 * sc;
        for (size_t g = 0; g < pts.size();)
        {
            size_t h = g + 1;  // the group: each close to the one before and overlapping it
            while (h < pts.size() && pts[h].x - pts[h - 1].x < gap && pts[h].lo < pts[h - 1].hi &&
                   pts[h - 1].lo < pts[h].hi)
                h++;
            double mean = 0;
            for (size_t j = g; j < h; j++) mean += pts[j].x;
            mean /= double(h - g);
            for (size_t j = g; j < h; j++)
                dodge[{pts[j].k, pts[j].i}] =
                    h - g == 1 ? 0
                               : mean + gap * (double(j - g) - 0.5 * double(h - g - 1)) - pts[j].x;
            g = h;
        }
    }
    const auto shifted = [&](size_t k, size_t i)
    {
        const auto it = dodge.find({k, i});
        return it == dodge.end() ? 0.0 : it->second;
    };

    // Data, clipped to the plot frame (drawn into the plot area only).
    cv::Mat roi = img(area);
    const auto at = [&](double x, double y) { return fixedPoint(px(x) - left, py(y) - top); };
    for (size_t k = 0; k < series.size(); k++)
    {
        const Series& s = series[k];
        if (s.low.empty()) continue;
        cv::Mat overlay = roi.clone();
        bool any = false;
        for (const auto& [b, e] : looks[k].band)
        {
            if (e - b == 1 && looks[k].isolated) continue;  // an error bar, drawn later
            std::vector<cv::Point> poly;
            for (size_t i = b; i < e; i++) poly.push_back(at(xOf(s, i), s.high[i]));
            for (size_t i = e; i-- > b;) poly.push_back(at(xOf(s, i), s.low[i]));
            if (e - b == 1)  // a band of one point between gaps: a line
                cv::line(overlay, poly[0], poly[1], bgr(colourOf(k)), lineW, cv::LINE_AA, kShift);
            else
                cv::fillPoly(overlay, std::vector<std::vector<cv::Point>>{poly}, bgr(colourOf(k)),
                             cv::LINE_AA, kShift);
            any = true;
        }
        if (any) cv::addWeighted(overlay, bandAlpha, roi, 1 - bandAlpha, 0, roi);
    }
    for (size_t k = 0; k < series.size(); k++)
    {
        const Series& s = series[k];
        const Look& l = looks[k];
        const cv::Scalar c = bgr(colourOf(k));
        const int w = lineW;
        for (const auto& [b, e] : l.curve)
        {
            std::vector<cv::Point> pts;
            for (size_t i = b; i < e; i++) pts.push_back(at(xOf(s, i), s.mean[i]));
            if (pts.size() > 1) drawStyledPolyline(roi, pts, c, w, l.dash, sc);
        }
        for (const auto& [b, e] : l.band)  // error bars of isolated points
        {
            if (e - b != 1 || !l.isolated || !std::isfinite(s.mean[b])) continue;
            const double x = xOf(s, b);
            const int cap = fixedLength(3.5 * sc);
            const cv::Point dx(fixedLength(std::abs(shifted(k, b))) * (shifted(k, b) < 0 ? -1 : 1),
                               0);
            const cv::Point hi = at(x, s.high[b]) + dx, lo = at(x, s.low[b]) + dx;
            const int t = std::max(1, int(std::lround(1.5 * sc)));
            cv::line(roi, lo, hi, c, t, cv::LINE_AA, kShift);
            cv::line(roi, hi - cv::Point(cap, 0), hi + cv::Point(cap, 0), c, t, cv::LINE_AA,
                     kShift);
            cv::line(roi, lo - cv::Point(cap, 0), lo + cv::Point(cap, 0), c, t, cv::LINE_AA,
                     kShift);
        }
        for (const auto& [b, e] : l.curve)
            for (size_t i = b; i < e; i++)
            {
                const cv::Point p =
                    fixedPoint(px(xOf(s, i)) - left + shifted(k, i), py(s.mean[i]) - top);
                if (l.marked || l.isolated)
                {
                    const double r = l.isolated ? isolatedR : markerR;
                    cv::circle(roi, p, fixedLength(r), c, cv::FILLED, cv::LINE_AA, kShift);
                    cv::circle(roi, p, fixedLength(r), kWhite, 1, cv::LINE_AA, kShift);
                }
                else if (e - b == 1)  // a point between two gaps of a curve: a dot
                    cv::circle(roi, p, fixedLength(w), c, cv::FILLED, cv::LINE_AA, kShift);
            }
    }
    // Point labels beside their points, right of them unless that leaves the frame.
    for (size_t k = 0; k < series.size(); k++)
    {
        const Series& s = series[k];
        for (size_t i = 0; i < s.pointLabels.size(); i++)
        {
            if (s.pointLabels[i].empty() || !std::isfinite(xOf(s, i)) || !std::isfinite(s.mean[i]))
                continue;
            const std::string t = ascii(s.pointLabels[i]);
            const cv::Size ts = smallFont.size(t);
            const double gap = markerR + 3 * sc;
            const double at = px(xOf(s, i)) - left + shifted(k, i);
            double x = at + gap;
            if (x + ts.width > plotW - 2) x = at - gap - ts.width;
            const double y = py(s.mean[i]) - top - gap;
            smallFont.put(roi, t, int(std::lround(x)),
                          int(std::lround(std::max(y, double(ts.height + 2)))), bgr(colourOf(k)));
        }
    }

    // Frame, ticks, numbers, axis labels.
    cv::rectangle(img, area, kFrame, 1);
    for (size_t i = 0; i < xa.ticks.size(); i++)
    {
        const int x = int(std::lround(px(xa.ticks[i])));
        cv::line(img, {x, bottom}, {x, bottom + tickLen}, kFrame, 1);
        const int w = font.size(xa.labels[i]).width;
        font.put(img, xa.labels[i], x - w / 2, bottom + 2 * tickLen + textH);
    }
    for (size_t i = 0; i < ya.ticks.size(); i++)
    {
        const int y = int(std::lround(py(ya.ticks[i])));
        cv::line(img, {left - tickLen, y}, {left, y}, kFrame, 1);
        const int w = font.size(ya.labels[i]).width;
        font.put(img, ya.labels[i], left - 2 * tickLen - w, y + textH / 2);
    }
    if (!xLabel.empty())
    {
        const std::string t = labelFont.fit(ascii(xLabel), plotW);
        labelFont.put(img, t, left + (plotW - labelFont.size(t).width) / 2, heightPx - margin);
    }
    if (!yLabel.empty())
    {
        // Drawn horizontally into a strip, then turned 90 degrees counter-clockwise.
        const std::string t = labelFont.fit(ascii(yLabel), plotH);
        int base = 0;
        const cv::Size ts = labelFont.size(t, &base);
        cv::Mat strip(ts.height + base + 2, ts.width + 2, CV_8UC3, kWhite);
        labelFont.put(strip, t, 1, ts.height + 1);
        cv::Mat turned;
        cv::rotate(strip, turned, cv::ROTATE_90_COUNTERCLOCKWISE);
        const cv::Rect dst(margin, top + (plotH - turned.rows) / 2, turned.cols, turned.rows);
        const cv::Rect inside = dst & cv::Rect(0, 0, widthPx, heightPx);
        turned(cv::Rect(inside.x - dst.x, inside.y - dst.y, inside.width, inside.height))
            .copyTo(img(inside));
    }

    // Legend to the right of the plot area.
    if (!rows.empty())
    {
        const cv::Rect box(right + margin, top, legendW, int(rows.size()) * rowH + margin);
        cv::rectangle(img, box, kFrame, 1);
        for (size_t i = 0; i < rows.size(); i++)
        {
            const Row& r = rows[i];
            const int x = box.x + margin;
            const int yMid = box.y + margin / 2 + int(i) * rowH + rowH / 2;
            const cv::Scalar c = bgr(r.colour);
            if (r.band)
                cv::rectangle(img, cv::Rect(x, yMid - rowH / 4, swatch, rowH / 2),
                              tint(r.colour, r.line ? 0.2 : 0.35), cv::FILLED);
            if (r.line)
                drawStyledPolyline(img, {fixedPoint(x, yMid), fixedPoint(x + swatch, yMid)}, c,
                                   lineW, r.dash, sc);
            if (r.bar)
            {
                const int h = rowH / 2 - 1, cap = int(std::lround(3.5 * sc));
                const int t = std::max(1, int(std::lround(1.5 * sc)));
                const int xm = x + swatch / 2;
                cv::line(img, {xm, yMid - h}, {xm, yMid + h}, c, t, cv::LINE_AA);
                cv::line(img, {xm - cap, yMid - h}, {xm + cap, yMid - h}, c, t, cv::LINE_AA);
                cv::line(img, {xm - cap, yMid + h}, {xm + cap, yMid + h}, c, t, cv::LINE_AA);
            }
            if (r.marker || (!r.line && !r.band && !r.bar))
            {
                const double rr = r.line ? markerR : isolatedR;
                cv::circle(img, fixedPoint(x + swatch / 2.0, yMid), fixedLength(rr), c, cv::FILLED,
                           cv::LINE_AA, kShift);
            }
            font.put(img, r.text, x + swatch + margin, yMid + textH / 2);
        }
    }
    titleFont.put(img, titleFont.fit(ascii(title), widthPx - 2 * margin), margin,
                  titleH - margin - 2);
    writePng(img, pngPath);
}

}  // namespace acslam