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
#include <string>
#include <utility>
#include <vector>

#include "evaluation/detail/figures_internal.h"

namespace acslam
{
using namespace detail::figures;  // the canvas: figures_internal.h

namespace
{
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
/** A band edge <= 0 on a log axis, for now: below the axis. */
constexpr double kBelow = -std::numeric_limits<double>::infinity();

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

/** Draws `pts` (drawing coordinates) as a polyline of width t: solid (dash 0), dashed (1) or
 * dotted (2), the pattern carried along the whole line. */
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

/** Throws std::invalid_argument when the image is too small or a series' sizes disagree. */
void checkPlotInput(const std::vector<Series>& input, int widthPx, int heightPx)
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
}

/** One row of the legend: a series' label and swatch, or the band note. */
struct LegendRow
{
    std::string text;
    Rgb colour;
    bool line = false, band = false, marker = false, bar = false;
    int dash = 0;
    size_t series = SIZE_MAX;  //!< the series it names; SIZE_MAX: the band note
};

/** How a series is drawn: its runs of finite points; isolated points are markers with their
 * band as an error bar; a series of few points marks every point. */
struct Look
{
    std::vector<std::pair<size_t, size_t>> curve, band;
    size_t points = 0;
    bool marked = false, isolated = false, barred = false;
    int dash = 0;
};

/** A line plot being drawn (drawLinePlot): the series in plot coordinates, the sizes, axes,
 * legend and canvas, each step of the drawing a method. */
class LinePlot
{
public:
    LinePlot(std::string title, std::string xLabel, std::string yLabel,
             const std::vector<Series>& input, int widthPx, int heightPx, AxisScale xScale,
             AxisScale yScale, double yLogFloor)
        : title_(std::move(title)),
          xLabel_(std::move(xLabel)),
          yLabel_(std::move(yLabel)),
          series_(input),
          widthPx_(widthPx),
          heightPx_(heightPx),
          logX_(xScale == AxisScale::Log),
          logY_(yScale == AxisScale::Log),
          yLogFloor_(yLogFloor)
    {
    }

    /** The whole plot, as drawLinePlot documents it. */
    cv::Mat draw()
    {
        toPlotCoordinates();
        findDataRanges();
        markDenseSeries();
        chooseSizes();
        startLegend();
        layOutAxes();
        img_ = cv::Mat(heightPx_, widthPx_, CV_8UC3, kWhite);
        binDenseSeries();
        chooseLooks();
        finishLegend();
        drawGrid();
        dodgeIsolatedPoints();
        cv::Mat roi = img_(cv::Rect(left_, top_, plotW_, plotH_));
        drawBands(roi);
        for (size_t k = 0; k < series_.size(); k++) drawSeries(roi, k);
        drawPointLabels(roi);
        drawFrameAndTicks();
        drawAxisLabels();
        drawLegend();
        titleFont_.put(img_, titleFont_.fit(ascii(title_), widthPx_ - 2 * margin_), margin_,
                       titleH_ - margin_ - 2);
        return img_;
    }

private:
    /** Series k's colour: by its position, unless it sets one. */
    Rgb colourOf(size_t k) const
    {
        return seriesColour(series_[k].colour >= 0 ? size_t(series_[k].colour) : k);
    }

    /** Series k's pattern (0 solid, 1 dashed, 2 dotted): by its colour, unless it sets one. */
    int dashOf(size_t k) const
    {
        const size_t c = series_[k].colour >= 0 ? size_t(series_[k].colour) : k;
        switch (series_[k].style)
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
    }

    static double xOf(const Series& s, size_t i) { return s.x.empty() ? double(i) : s.x[i]; }
    double px(double x) const { return left_ + (x - xa_.lo) / (xa_.hi - xa_.lo) * plotW_; }
    double py(double y) const { return bottom_ - (y - ya_.lo) / (ya_.hi - ya_.lo) * plotH_; }
    /** (x, y) in drawing coordinates of the plot area. */
    cv::Point inArea(double x, double y) const { return fixedPoint(px(x) - left_, py(y) - top_); }
    /** How far point i of series k is moved sideways [px] (dodgeIsolatedPoints). */
    double shifted(size_t k, size_t i) const
    {
        const auto it = dodge_.find({k, i});
        return it == dodge_.end() ? 0.0 : it->second;
    }

    /** On a log axis the log10 of each value: x <= 0 and a mean <= 0 there are gaps, a band
     * edge <= 0 runs to below the axis (kBelow for now). */
    void toPlotCoordinates()
    {
        for (auto& s : series_)
        {
            if (logX_)
            {
                if (s.x.empty())
                    for (size_t i = 0; i < s.mean.size(); i++) s.x.push_back(double(i));
                for (double& x : s.x) x = x > 0 ? std::log10(x) : kNan;
            }
            if (logY_)
            {
                for (double& v : s.mean) v = v > 0 ? std::log10(v) : kNan;
                for (auto* edge : {&s.low, &s.high})
                    for (double& v : *edge) v = v > 0 ? std::log10(v) : v <= 0 ? kBelow : kNan;
            }
        }
    }

    /** The data's ranges, y from 0 or padded; band edges below a log axis moved far below. */
    void findDataRanges()
    {
        x0_ = std::numeric_limits<double>::infinity(), x1_ = -x0_, y0_ = x0_, y1_ = -x0_;
        for (const auto& s : series_)
            for (size_t i = 0; i < s.mean.size(); i++)
            {
                const double x = xOf(s, i);
                if (!std::isfinite(x)) continue;
                for (const auto* ys : {&s.mean, &s.low, &s.high})
                {
                    if (ys->empty() || !std::isfinite((*ys)[i])) continue;
                    x0_ = std::min(x0_, x);
                    x1_ = std::max(x1_, x);
                    y0_ = std::min(y0_, (*ys)[i]);
                    y1_ = std::max(y1_, (*ys)[i]);
                }
            }
        if (!(x0_ <= x1_)) x0_ = 0, x1_ = 1, y0_ = 0, y1_ = 1;
        if (logY_ && yLogFloor_ > 0 && std::log10(yLogFloor_) < y1_)  // lower: off the bottom
            y0_ = std::max(y0_, std::log10(yLogFloor_));
        dataY0_ = y0_, dataY1_ = y1_;  // for a log axis
        if (logY_)                     // band edges <= 0: far below the axis, clipped
            for (auto& s : series_)
                for (auto* edge : {&s.low, &s.high})
                    for (double& v : *edge)
                        if (v == kBelow) v = y0_ - 10;
        const bool fromZero = !logY_ && y0_ >= 0 && y0_ < 0.5 * y1_;
        if (fromZero) y0_ = 0;
        const double pad = 0.04 * (y1_ - y0_);
        y1_ += pad;
        if (!fromZero) y0_ -= pad;
    }

    /** Series of more points than half the image is wide: drawn binned by pixel column
     * (binDenseSeries); one without a band gets the range of each bin as its band. */
    void markDenseSeries()
    {
        dense_.assign(series_.size(), false);
        for (size_t k = 0; k < series_.size(); k++)
        {
            Series& s = series_[k];
            size_t n = 0;
            for (size_t i = 0; i < s.mean.size(); i++)
                n += std::isfinite(xOf(s, i)) && std::isfinite(s.mean[i]);
            dense_[k] = n > size_t(widthPx_ / 2);
            if (dense_[k] && s.low.empty())
            {
                s.low = s.high = s.mean;
                s.bandLabel = "min..max per 3 pixel columns";
            }
        }
    }

    /** Fonts and sizes [px], in proportion to the image. */
    void chooseSizes()
    {
        sc_ = std::clamp(std::min(widthPx_ / 900.0, heightPx_ / 500.0), 0.5, 3.0);
        margin_ = int(std::lround(12 * sc_));
        tickLen_ = int(std::lround(5 * sc_));
        titleFont_ = Font{kTitleFont, 0.65 * sc_, 1};
        font_ = Font{kFont, 0.45 * sc_, 1};
        smallFont_ = Font{kFont, 0.38 * sc_, 1};
        labelFont_ = Font{kFont, 0.5 * sc_, 1};
        textH_ = font_.size("0").height;
        labelH_ = labelFont_.size("Ag").height + labelFont_.size("Ag").height / 2;
        lineW_ = std::max(1, int(std::lround(2 * sc_)));
        markerR_ = 3.5 * sc_, isolatedR_ = 4.5 * sc_;
        swatch_ = int(std::lround(30 * sc_));
        rowH_ = int(std::lround(22 * sc_));
    }

    /** Legend rows: one per labelled series, plus the band note when common to all bands
     * (at its longest for now: finishLegend words it); the legend's width. */
    void startLegend()
    {
        for (const auto& s : series_)
        {
            if (s.low.empty()) continue;
            if (commonBand_.empty()) commonBand_ = s.bandLabel;
            bandsAgree_ = bandsAgree_ && s.bandLabel == commonBand_;
        }
        for (size_t i = 0; i < series_.size(); i++)
        {
            const Series& s = series_[i];
            if (s.label.empty()) continue;
            std::string text = ascii(s.label);
            if (!bandsAgree_ && !s.low.empty() && !s.bandLabel.empty())
                text += " (" + ascii(s.bandLabel) + ")";
            LegendRow r;
            r.text = text;
            r.colour = colourOf(i);
            r.series = i;
            rows_.push_back(r);
        }
        if (bandsAgree_ && !commonBand_.empty())
        {
            LegendRow r;
            r.text = "shaded and bars: " + ascii(commonBand_);  // the longest it can be
            r.colour = Rgb{120, 120, 120};
            rows_.push_back(r);
        }
        if (rows_.empty()) return;
        int tw = 0;
        for (const auto& r : rows_) tw = std::max(tw, font_.size(r.text).width);
        const int maxText = int(0.4 * widthPx_) - swatch_ - 3 * margin_;
        tw = std::min(tw, maxText);
        for (auto& r : rows_) r.text = font_.fit(r.text, maxText);
        legendW_ = swatch_ + tw + 3 * margin_;
    }

    /** The plot area and its axes: y first (its labels set the left margin), then x. */
    void layOutAxes()
    {
        titleH_ = titleFont_.size("Ag").height + 2 * margin_;
        top_ = titleH_;
        bottom_ = heightPx_ - margin_ - labelH_ - textH_ - 2 * tickLen_;
        plotH_ = bottom_ - top_;
        if (plotH_ < 40) throw std::invalid_argument("drawLinePlot: image too short");
        const int yTarget = std::max(2, plotH_ / int(55 * sc_));
        ya_ = logY_ ? logAxis(dataY0_, dataY1_, yTarget) : makeAxis(y0_, y1_, yTarget, true);
        int yTickW = 0;
        for (const auto& l : ya_.labels) yTickW = std::max(yTickW, font_.size(l).width);
        left_ = margin_ + (yLabel_.empty() ? 0 : labelH_) + yTickW + 2 * tickLen_;
        right_ = widthPx_ - margin_ - (legendW_ > 0 ? legendW_ + margin_ : 0);
        plotW_ = right_ - left_;
        if (plotW_ < 60) throw std::invalid_argument("drawLinePlot: image too narrow");
        const int xTarget = std::max(2, plotW_ / int(90 * sc_));
        xa_ = logX_ ? logAxis(x0_, x1_, xTarget) : makeAxis(x0_, x1_, xTarget, false);
    }

    /** Dense series binned: runs of k consecutive entries (k = 3 x entries / plot width,
     * rounded up: about three pixel columns each), each drawn at the mean of its points, with
     * its lowest and highest band edge (or point) as the band. The mean of a bin of k steps
     * that jump between two values wanders by 1/k of their difference: a line, not an area. */
    void binDenseSeries()
    {
        for (size_t k = 0; k < series_.size(); k++)
        {
            if (!dense_[k]) continue;
            Series& s = series_[k];
            const size_t per =
                std::max<size_t>(2, (3 * s.mean.size() + size_t(plotW_) - 1) / size_t(plotW_));
            Series b;
            b.label = s.label;
            b.bandLabel = s.bandLabel;
            b.colour = s.colour;
            b.style = s.style;
            for (size_t first = 0; first < s.mean.size(); first += per)
            {
                double sx = 0, sy = 0, lo = kNan, hi = kNan;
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
                b.x.push_back(n ? sx / double(n) : kNan);
                b.mean.push_back(n ? sy / double(n) : kNan);
                b.low.push_back(n ? lo : kNan);
                b.high.push_back(n ? hi : kNan);
            }
            s = b;
        }
    }

    /** Each series' Look; how many bands are wide (their shading's alpha) and whether any
     * isolated point has an error bar. */
    void chooseLooks()
    {
        looks_.assign(series_.size(), Look{});
        size_t bands = 0;
        for (size_t k = 0; k < series_.size(); k++)
        {
            const Series& s = series_[k];
            Look& l = looks_[k];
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
                anyBar_ = anyBar_ || (l.barred && l.isolated);
            }
        }
        bands_ = bands;
        bandAlpha_ = bands <= 2 ? 0.2 : std::max(0.07, 0.45 / double(bands));
    }

    /** The legend rows' swatches from the looks; the band note worded (or dropped). */
    void finishLegend()
    {
        for (auto& r : rows_)
        {
            if (r.series == SIZE_MAX)  // the band note
            {
                r.text = std::string(bands_ > 0 && anyBar_ ? "shaded and bars: "
                                     : bands_ > 0          ? "shaded: "
                                                           : "bars: ") +
                         ascii(commonBand_);
                r.text = font_.fit(r.text, legendW_ - swatch_ - 3 * margin_);
                r.band = bands_ > 0;
                r.bar = bands_ == 0;
                continue;
            }
            const Look& l = looks_[r.series];
            r.line = !l.isolated;
            r.band = !series_[r.series].low.empty() && !l.isolated;
            r.marker = l.marked;
            r.bar = l.isolated && l.barred;
            r.dash = l.dash;
        }
        if (!rows_.empty() && rows_.back().series == SIZE_MAX && bands_ == 0 && !anyBar_)
            rows_.pop_back();  // no band drawn after all
    }

    /** The light grid at the ticks. */
    void drawGrid()
    {
        for (double t : xa_.ticks)
            cv::line(img_, fixedPoint(px(t), top_), fixedPoint(px(t), bottom_), kGrid, 1,
                     cv::LINE_AA, kShift);
        for (double t : ya_.ticks)
            cv::line(img_, fixedPoint(left_, py(t)), fixedPoint(right_, py(t)), kGrid, 1,
                     cv::LINE_AA, kShift);
    }

    /** Isolated points (a method's single result) that would cover each other, close in x with
     * overlapping bars, are moved apart sideways, a marker width each, around where they were. */
    void dodgeIsolatedPoints()
    {
        struct Point
        {
            size_t k, i;
            double x, lo, hi;  // [px]
        };
        std::vector<Point> pts;
        for (size_t k = 0; k < series_.size(); k++)
        {
            if (!looks_[k].isolated) continue;
            const Series& s = series_[k];
            for (const auto& [b, e] : looks_[k].curve)
            {
                const bool bar =
                    !s.low.empty() && std::isfinite(s.low[b]) && std::isfinite(s.high[b]);
                const double y = py(s.mean[b]);
                pts.push_back({k, b, px(xOf(s, b)),
                               std::min(y, bar ? py(s.high[b]) : y) - isolatedR_,
                               std::max(y, bar ? py(s.low[b]) : y) + isolatedR_});
            }
        }
        std::sort(pts.begin(), pts.end(), [](const Point& a, const Point& b) { return a.x < b.x; });
        const double gap = 2 * isolatedR_ + 2 * sc_;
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
                dodge_[{pts[j].k, pts[j].i}] =
                    h - g == 1 ? 0
                               : mean + gap * (double(j - g) - 0.5 * double(h - g - 1)) - pts[j].x;
            g = h;
        }
    }

    /** The bands, shaded into the plot area `roi` (error bars of isolated points: drawSeries). */
    void drawBands(cv::Mat& roi) const
    {
        for (size_t k = 0; k < series_.size(); k++)
        {
            const Series& s = series_[k];
            if (s.low.empty()) continue;
            cv::Mat overlay = roi.clone();
            bool any = false;
            for (const auto& [b, e] : looks_[k].band)
            {
                if (e - b == 1 && looks_[k].isolated) continue;  // an error bar, drawn later
                std::vector<cv::Point> poly;
                for (size_t i = b; i < e; i++) poly.push_back(inArea(xOf(s, i), s.high[i]));
                for (size_t i = e; i-- > b;) poly.push_back(inArea(xOf(s, i), s.low[i]));
                if (e - b == 1)  // a band of one point between gaps: a line
                    cv::line(overlay, poly[0], poly[1], bgr(colourOf(k)), lineW_, cv::LINE_AA,
                             kShift);
                else
                    cv::fillPoly(overlay, std::vector<std::vector<cv::Point>>{poly},
                                 bgr(colourOf(k)), cv::LINE_AA, kShift);
                any = true;
            }
            if (any) cv::addWeighted(overlay, bandAlpha_, roi, 1 - bandAlpha_, 0, roi);
        }
    }

    /** Series k into the plot area `roi`: its curves, the error bars of its isolated points,
     * its markers and dots. */
    void drawSeries(cv::Mat& roi, size_t k) const
    {
        const Series& s = series_[k];
        const Look& l = looks_[k];
        const cv::Scalar c = bgr(colourOf(k));
        const int w = lineW_;
        for (const auto& [b, e] : l.curve)
        {
            std::vector<cv::Point> pts;
            for (size_t i = b; i < e; i++) pts.push_back(inArea(xOf(s, i), s.mean[i]));
            if (pts.size() > 1) drawStyledPolyline(roi, pts, c, w, l.dash, sc_);
        }
        for (const auto& [b, e] : l.band)  // error bars of isolated points
        {
            if (e - b != 1 || !l.isolated || !std::isfinite(s.mean[b])) continue;
            drawErrorBar(roi, k, b, c);
        }
        for (const auto& [b, e] : l.curve)
            for (size_t i = b; i < e; i++)
            {
                const cv::Point p =
                    fixedPoint(px(xOf(s, i)) - left_ + shifted(k, i), py(s.mean[i]) - top_);
                if (l.marked || l.isolated)
                {
                    const double r = l.isolated ? isolatedR_ : markerR_;
                    cv::circle(roi, p, fixedLength(r), c, cv::FILLED, cv::LINE_AA, kShift);
                    cv::circle(roi, p, fixedLength(r), kWhite, 1, cv::LINE_AA, kShift);
                }
                else if (e - b == 1)  // a point between two gaps of a curve: a dot
                    cv::circle(roi, p, fixedLength(w), c, cv::FILLED, cv::LINE_AA, kShift);
            }
    }

    /** The error bar of isolated point b of series k, in colour c, moved as its marker is. */
    void drawErrorBar(cv::Mat& roi, size_t k, size_t b, const cv::Scalar& c) const
    {
        const Series& s = series_[k];
        const double x = xOf(s, b);
        const int cap = fixedLength(3.5 * sc_);
        const cv::Point dx(fixedLength(std::abs(shifted(k, b))) * (shifted(k, b) < 0 ? -1 : 1), 0);
        const cv::Point hi = inArea(x, s.high[b]) + dx, lo = inArea(x, s.low[b]) + dx;
        const int t = std::max(1, int(std::lround(1.5 * sc_)));
        cv::line(roi, lo, hi, c, t, cv::LINE_AA, kShift);
        cv::line(roi, hi - cv::Point(cap, 0), hi + cv::Point(cap, 0), c, t, cv::LINE_AA, kShift);
        cv::line(roi, lo - cv::Point(cap, 0), lo + cv::Point(cap, 0), c, t, cv::LINE_AA, kShift);
    }

    /** Point labels beside their points, right of them unless that leaves the frame. */
    void drawPointLabels(cv::Mat& roi) const
    {
        for (size_t k = 0; k < series_.size(); k++)
        {
            const Series& s = series_[k];
            for (size_t i = 0; i < s.pointLabels.size(); i++)
            {
                if (s.pointLabels[i].empty() || !std::isfinite(xOf(s, i)) ||
                    !std::isfinite(s.mean[i]))
                    continue;
                const std::string t = ascii(s.pointLabels[i]);
                const cv::Size ts = smallFont_.size(t);
                const double gap = markerR_ + 3 * sc_;
                const double at = px(xOf(s, i)) - left_ + shifted(k, i);
                double x = at + gap;
                if (x + ts.width > plotW_ - 2) x = at - gap - ts.width;
                const double y = py(s.mean[i]) - top_ - gap;
                smallFont_.put(roi, t, int(std::lround(x)),
                               int(std::lround(std::max(y, double(ts.height + 2)))),
                               bgr(colourOf(k)));
            }
        }
    }

    /** The plot frame, the ticks and their numbers. */
    void drawFrameAndTicks()
    {
        cv::rectangle(img_, cv::Rect(left_, top_, plotW_, plotH_), kFrame, 1);
        for (size_t i = 0; i < xa_.ticks.size(); i++)
        {
            const int x = int(std::lround(px(xa_.ticks[i])));
            cv::line(img_, {x, bottom_}, {x, bottom_ + tickLen_}, kFrame, 1);
            const int w = font_.size(xa_.labels[i]).width;
            font_.put(img_, xa_.labels[i], x - w / 2, bottom_ + 2 * tickLen_ + textH_);
        }
        for (size_t i = 0; i < ya_.ticks.size(); i++)
        {
            const int y = int(std::lround(py(ya_.ticks[i])));
            cv::line(img_, {left_ - tickLen_, y}, {left_, y}, kFrame, 1);
            const int w = font_.size(ya_.labels[i]).width;
            font_.put(img_, ya_.labels[i], left_ - 2 * tickLen_ - w, y + textH_ / 2);
        }
    }

    /** The axis labels: x below the numbers, y turned up along the left edge. */
    void drawAxisLabels()
    {
        if (!xLabel_.empty())
        {
            const std::string t = labelFont_.fit(ascii(xLabel_), plotW_);
            labelFont_.put(img_, t, left_ + (plotW_ - labelFont_.size(t).width) / 2,
                           heightPx_ - margin_);
        }
        if (yLabel_.empty()) return;
        // Drawn horizontally into a strip, then turned 90 degrees counter-clockwise.
        const std::string t = labelFont_.fit(ascii(yLabel_), plotH_);
        int base = 0;
        const cv::Size ts = labelFont_.size(t, &base);
        cv::Mat strip(ts.height + base + 2, ts.width + 2, CV_8UC3, kWhite);
        labelFont_.put(strip, t, 1, ts.height + 1);
        cv::Mat turned;
        cv::rotate(strip, turned, cv::ROTATE_90_COUNTERCLOCKWISE);
        const cv::Rect dst(margin_, top_ + (plotH_ - turned.rows) / 2, turned.cols, turned.rows);
        const cv::Rect inside = dst & cv::Rect(0, 0, widthPx_, heightPx_);
        turned(cv::Rect(inside.x - dst.x, inside.y - dst.y, inside.width, inside.height))
            .copyTo(img_(inside));
    }

    /** The legend, boxed to the right of the plot area. */
    void drawLegend()
    {
        if (rows_.empty()) return;
        const cv::Rect box(right_ + margin_, top_, legendW_, int(rows_.size()) * rowH_ + margin_);
        cv::rectangle(img_, box, kFrame, 1);
        for (size_t i = 0; i < rows_.size(); i++)
        {
            const int yMid = box.y + margin_ / 2 + int(i) * rowH_ + rowH_ / 2;
            drawLegendRow(rows_[i], box.x + margin_, yMid);
        }
    }

    /** Legend row r: its swatch from x and its text, centred on yMid [px]. */
    void drawLegendRow(const LegendRow& r, int x, int yMid)
    {
        const cv::Scalar c = bgr(r.colour);
        if (r.band)
            cv::rectangle(img_, cv::Rect(x, yMid - rowH_ / 4, swatch_, rowH_ / 2),
                          tint(r.colour, r.line ? 0.2 : 0.35), cv::FILLED);
        if (r.line)
            drawStyledPolyline(img_, {fixedPoint(x, yMid), fixedPoint(x + swatch_, yMid)}, c,
                               lineW_, r.dash, sc_);
        if (r.bar)
        {
            const int h = rowH_ / 2 - 1, cap = int(std::lround(3.5 * sc_));
            const int t = std::max(1, int(std::lround(1.5 * sc_)));
            const int xm = x + swatch_ / 2;
            cv::line(img_, {xm, yMid - h}, {xm, yMid + h}, c, t, cv::LINE_AA);
            cv::line(img_, {xm - cap, yMid - h}, {xm + cap, yMid - h}, c, t, cv::LINE_AA);
            cv::line(img_, {xm - cap, yMid + h}, {xm + cap, yMid + h}, c, t, cv::LINE_AA);
        }
        if (r.marker || (!r.line && !r.band && !r.bar))
        {
            const double rr = r.line ? markerR_ : isolatedR_;
            cv::circle(img_, fixedPoint(x + swatch_ / 2.0, yMid), fixedLength(rr), c, cv::FILLED,
                       cv::LINE_AA, kShift);
        }
        font_.put(img_, r.text, x + swatch_ + margin_, yMid + textH_ / 2);
    }

    // What to draw.
    std::string title_, xLabel_, yLabel_;
    std::vector<Series> series_;  //!< in plot coordinates, dense ones binned
    int widthPx_, heightPx_;
    bool logX_, logY_;
    double yLogFloor_;
    // The data's ranges (findDataRanges).
    double x0_ = 0, x1_ = 1, y0_ = 0, y1_ = 1, dataY0_ = 0, dataY1_ = 1;
    std::vector<bool> dense_;
    // Fonts and sizes (chooseSizes).
    double sc_ = 1;
    int margin_ = 0, tickLen_ = 0, textH_ = 0, labelH_ = 0, lineW_ = 1, swatch_ = 0, rowH_ = 0;
    Font titleFont_, font_, smallFont_, labelFont_;
    double markerR_ = 0, isolatedR_ = 0;
    // The legend (startLegend, finishLegend).
    std::string commonBand_;
    bool bandsAgree_ = true;
    std::vector<LegendRow> rows_;
    int legendW_ = 0;
    // The plot area and axes (layOutAxes).
    int titleH_ = 0, top_ = 0, bottom_ = 0, plotH_ = 0, left_ = 0, right_ = 0, plotW_ = 0;
    Axis xa_, ya_;
    // Drawing (chooseLooks, dodgeIsolatedPoints).
    cv::Mat img_;
    std::vector<Look> looks_;
    size_t bands_ = 0;  //!< bands wider than one point
    bool anyBar_ = false;
    double bandAlpha_ = 0.2;
    std::map<std::pair<size_t, size_t>, double> dodge_;  //!< (series, index) -> dx [px]
};
}  // namespace

void drawLinePlot(const std::string& title, const std::string& xLabel, const std::string& yLabel,
                  const std::vector<Series>& input, const std::string& pngPath, int widthPx,
                  int heightPx, AxisScale xScale, AxisScale yScale, double yLogFloor)
{
    checkPlotInput(input, widthPx, heightPx);
    writePng(
        LinePlot(title, xLabel, yLabel, input, widthPx, heightPx, xScale, yScale, yLogFloor).draw(),
        pngPath);
}

}  // namespace acslam
