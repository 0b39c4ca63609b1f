// SPDX-License-Identifier: BSD-3-Clause
/** @file Figures.cpp
 * @brief PNG figures drawn with OpenCV: the map of a run (Fig. 2) and line plots (Fig. 3).
 */
#include <acslam/evaluation/Figures.h>

#include <Eigen/Eigenvalues>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <initializer_list>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>

namespace acslam
{
namespace
{
constexpr int kShift = 4;  //!< fractional bits of drawing coordinates (1/16 px)
constexpr double kSub = 1 << kShift;
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
constexpr int kTitleFont = cv::FONT_HERSHEY_DUPLEX;
const cv::Scalar kWhite(255, 255, 255);
const cv::Scalar kText(40, 40, 40);
const cv::Scalar kFrame(150, 150, 150);
const cv::Scalar kGrid(232, 232, 232);

cv::Scalar bgr(const Rgb& c)
{
    return cv::Scalar(c.b, c.g, c.r);
}

/** c blended with white: alpha 1 gives c. */
cv::Scalar tint(const Rgb& c, double alpha)
{
    const auto mix = [alpha](uint8_t v) { return 255.0 - alpha * (255.0 - v); };
    return cv::Scalar(mix(c.b), mix(c.g), mix(c.r));
}

bool finite(double x, double y)
{
    return std::isfinite(x) && std::isfinite(y);
}

/** A drawing coordinate with kShift fractional bits, clamped far outside any image. */
cv::Point fixedPoint(double x, double y)
{
    const auto fix = [](double v) { return int(std::lround(std::clamp(v, -1e6, 1e6) * kSub)); };
    return {fix(x), fix(y)};
}
cv::Point fixedPoint(const Vector2& p)
{
    return fixedPoint(p.x(), p.y());
}
int fixedLength(double px)
{
    return int(std::lround(std::clamp(px, 0.0, 1e6) * kSub));
}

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

/** The largest 1, 2, 5 x 10^k not above x > 0. */
double niceFloor(double x)
{
    const double p = std::pow(10.0, std::floor(std::log10(x)));
    const double f = x / p;
    return (f >= 5 ? 5 : f >= 2 ? 2 : 1) * p;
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

/** An axis: its range, tick positions and their labels. */
struct Axis
{
    double lo = 0, hi = 1;
    std::vector<double> ticks;
    std::vector<std::string> labels;
};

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

// ------------------------------------------------------------------------------------------
// Map figure
// ------------------------------------------------------------------------------------------

/** What a legend row of the map figure shows. */
enum class Symbol
{
    TruePath,
    EstimatedPath,
    Particle,
    Robot,
    TrueLandmark,
    EstimatedLandmark,
    SensorRay,
    LoopClosure
};

struct LegendRow
{
    Symbol symbol;
    std::string text;
};

std::vector<LegendRow> legendRows(const MapFigure& f)
{
    const auto n = [](size_t k) { return " (" + std::to_string(k) + ")"; };
    std::vector<LegendRow> rows;
    if (!f.truePath.empty()) rows.push_back({Symbol::TruePath, "true path"});
    if (!f.estimatedPath.empty())
        rows.push_back({Symbol::EstimatedPath, ascii(f.estimatedPathLabel)});
    if (!f.particles.empty())
        rows.push_back({Symbol::Particle, "particles" + n(f.particles.size())});
    rows.push_back({Symbol::Robot, "robot"});
    if (!f.trueLandmarks.empty())
        rows.push_back({Symbol::TrueLandmark, "true landmarks" + n(f.trueLandmarks.size())});
    if (!f.estimatedLandmarks.empty())
        rows.push_back({Symbol::EstimatedLandmark,
                        "est. landmarks" + n(f.estimatedLandmarks.size()) + ", 95 %"});
    if (!f.sensorRays.empty())
        rows.push_back({Symbol::SensorRay, "sensor rays" + n(f.sensorRays.size())});
    if (!f.loopClosures.empty())
        rows.push_back({Symbol::LoopClosure, "loop closed" + n(f.loopClosures.size())});
    return rows;
}

/** Sizes of the map figure [px] at scale s = width / 900. */
struct MapStyle
{
    explicit MapStyle(int widthPx)
    {
        s = std::clamp(widthPx / 900.0, 0.5, 3.0);
        margin = int(std::lround(12 * s));
        title = Font{kTitleFont, 0.65 * s, 1};
        text = Font{kFont, 0.45 * s, 1};
        rowHeight = int(std::lround(22 * s));
        swatch = int(std::lround(30 * s));
        titleHeight = title.size("Ag").height + 2 * margin;
    }
    double s;
    int margin, rowHeight, swatch, titleHeight;
    Font title, text;

    double px(double v) const { return v * s; }
};

/** The panel right of the map: the legend, a scale bar under it, then the note. */
struct SidePanel
{
    SidePanel(const MapFigure& f, const MapStyle& st, int widthPx) : rows(legendRows(f))
    {
        int w = 0;
        for (const auto& r : rows) w = std::max(w, st.text.size(r.text).width);
        const int maxText = int(0.4 * widthPx) - st.swatch - 3 * st.margin;
        for (auto& r : rows) r.text = st.text.fit(r.text, maxText);
        width = st.swatch + std::min(w, maxText) + 3 * st.margin;
        legendHeight = int(rows.size()) * st.rowHeight + st.margin;
        scaleTop = legendHeight + st.margin;
        scaleHeight = 2 * st.rowHeight;
        // The note, word-wrapped to the panel's width.
        const int noteWidth = width - 2 * st.margin;
        std::string line, word;
        std::istringstream words(ascii(f.note));
        while (words >> word)
        {
            const std::string longer = line.empty() ? word : line + " " + word;
            if (line.empty() || st.text.size(longer).width <= noteWidth)
                line = longer;
            else
            {
                noteLines.push_back(st.text.fit(line, noteWidth));
                line = word;
            }
        }
        if (!line.empty()) noteLines.push_back(st.text.fit(line, noteWidth));
        noteTop = scaleTop + scaleHeight + st.margin;
        height = noteLines.empty() ? noteTop - st.margin
                                   : noteTop + int(noteLines.size()) * st.rowHeight + st.margin;
    }
    std::vector<LegendRow> rows;
    std::vector<std::string> noteLines;
    int width = 0, legendHeight = 0, scaleTop = 0, scaleHeight = 0, noteTop = 0, height = 0;
};

void drawPolyline(cv::Mat& img, const std::vector<cv::Point>& pts, const cv::Scalar& c, int t)
{
    if (pts.size() == 1)
        cv::circle(img, pts[0], fixedLength(t), c, cv::FILLED, cv::LINE_AA, kShift);
    else if (pts.size() > 1)
        cv::polylines(img, pts, false, c, t, cv::LINE_AA, kShift);
}

void drawSymbol(cv::Mat& img, Symbol sym, const Vector2& c, const MapStyle& st, double heading = 0,
                double ellipseMajorPx = 0, double ellipseMinorPx = 0, double ellipseDeg = 0)
{
    const int thin = std::max(1, int(std::lround(st.s)));
    const int thick = std::max(1, int(std::lround(2 * st.s)));
    switch (sym)
    {
        case Symbol::EstimatedPath:
            cv::circle(img, fixedPoint(c), fixedLength(st.px(2.2)), bgr(colours::kEstimatedPath),
                       cv::FILLED, cv::LINE_AA, kShift);
            break;
        case Symbol::Particle:
            cv::circle(img, fixedPoint(c), fixedLength(st.px(4.5)), bgr(colours::kParticle), thin,
                       cv::LINE_AA, kShift);
            break;
        case Symbol::Robot:
        {
            const double r = st.px(8);
            const Vector2 tip = c + 1.7 * r * Vector2(std::cos(heading), -std::sin(heading));
            cv::line(img, fixedPoint(c), fixedPoint(tip), cv::Scalar(50, 50, 50), thick,
                     cv::LINE_AA, kShift);
            cv::circle(img, fixedPoint(c), fixedLength(r), bgr(colours::kRobot), cv::FILLED,
                       cv::LINE_AA, kShift);
            cv::circle(img, fixedPoint(c), fixedLength(r), cv::Scalar(50, 50, 50), thin,
                       cv::LINE_AA, kShift);
            break;
        }
        case Symbol::TrueLandmark:
            cv::circle(img, fixedPoint(c), fixedLength(st.px(6.5)), bgr(colours::kTrueLandmarkRing),
                       thick, cv::LINE_AA, kShift);
            cv::circle(img, fixedPoint(c), fixedLength(st.px(2.2)), bgr(colours::kTrueLandmark),
                       cv::FILLED, cv::LINE_AA, kShift);
            break;
        case Symbol::EstimatedLandmark:
        {
            const double a = std::max(ellipseMajorPx, st.px(4));
            const double b = std::max(ellipseMinorPx, st.px(4));
            cv::ellipse(img, fixedPoint(c), cv::Size(fixedLength(a), fixedLength(b)), ellipseDeg, 0,
                        360, bgr(colours::kEstimatedLandmark), thin, cv::LINE_AA, kShift);
            cv::circle(img, fixedPoint(c), fixedLength(st.px(1.5)),
                       bgr(colours::kEstimatedLandmark), cv::FILLED, cv::LINE_AA, kShift);
            break;
        }
        case Symbol::LoopClosure:
        {
            const double r = st.px(7);
            const std::vector<cv::Point> diamond = {
                fixedPoint(c + Vector2(0, -r)), fixedPoint(c + Vector2(r, 0)),
                fixedPoint(c + Vector2(0, r)), fixedPoint(c + Vector2(-r, 0))};
            cv::polylines(img, diamond, true, bgr(colours::kLoopClosure), thick, cv::LINE_AA,
                          kShift);
            break;
        }
        case Symbol::TruePath:
        case Symbol::SensorRay:
            break;  // lines, drawn by the caller
    }
}

void drawLegendSwatch(cv::Mat& img, Symbol sym, int x, int yMid, const MapStyle& st)
{
    const int w = st.swatch;
    const int thick = std::max(1, int(std::lround(2 * st.s)));
    const Vector2 mid(x + w / 2.0, yMid);
    switch (sym)
    {
        case Symbol::TruePath:
            drawPolyline(img, {fixedPoint(x, yMid), fixedPoint(x + w, yMid)},
                         bgr(colours::kTruePath), thick);
            break;
        case Symbol::SensorRay:
            drawPolyline(img, {fixedPoint(x, yMid + st.px(4)), fixedPoint(x + w, yMid - st.px(4))},
                         bgr(colours::kSensorRay), 1);
            break;
        case Symbol::EstimatedPath:
            for (int k = 0; k < 3; k++)
                drawSymbol(img, sym, Vector2(x + w * (k + 0.5) / 3.0, yMid), st);
            break;
        case Symbol::EstimatedLandmark:
            drawSymbol(img, sym, mid, st, 0, st.px(11), st.px(6), -20);
            break;
        case Symbol::Robot:
            drawSymbol(img, sym, mid - Vector2(st.px(4), 0), st, 0);
            break;
        default:
            drawSymbol(img, sym, mid, st);
    }
}
}  // namespace

Rgb seriesColour(size_t i)
{
    // Tableau 10, in the order the first eight always had.
    static constexpr Rgb kPalette[kSeriesColours] = {
        {31, 119, 180}, {255, 127, 14},  {44, 160, 44},  {214, 39, 40},   {148, 103, 189},
        {140, 86, 75},  {227, 119, 194}, {23, 190, 207}, {127, 127, 127}, {188, 189, 34}};
    return kPalette[i % kSeriesColours];
}

EllipseAxes ellipse95(const Matrix2& cov)
{
    const Matrix2 sym = 0.5 * (cov + cov.transpose());
    const Eigen::SelfAdjointEigenSolver<Matrix2> es(sym);  // eigenvalues ascending
    EllipseAxes e;
    e.major = std::sqrt(kChi2_95_2dof * std::max(0.0, es.eigenvalues()[1]));
    e.minor = std::sqrt(kChi2_95_2dof * std::max(0.0, es.eigenvalues()[0]));
    const Vector2 v = es.eigenvectors().col(1);
    e.angle = std::atan2(v.y(), v.x());
    if (e.angle > M_PI / 2) e.angle -= M_PI;
    if (e.angle <= -M_PI / 2) e.angle += M_PI;
    return e;
}

MapFrame mapFrame(const MapFigure& f)
{
    // Bounds of the run and of the estimated map.
    double minX = std::numeric_limits<double>::infinity(), maxX = -minX, minY = minX, maxY = -minX;
    const auto add = [&](double x, double y)
    {
        if (!finite(x, y)) return;
        minX = std::min(minX, x);
        maxX = std::max(maxX, x);
        minY = std::min(minY, y);
        maxY = std::max(maxY, y);
    };
    for (const auto* poses : {&f.truePath, &f.estimatedPath, &f.particles})
        for (const auto& p : *poses) add(p.x, p.y);
    add(f.robot.x, f.robot.y);
    for (const auto& lm : f.estimatedLandmarks) add(lm.mean.x(), lm.mean.y());
    if (!(minX <= maxX)) minX = maxX = minY = maxY = 0;
    // Ellipses, unless much larger than the scene (those clip).
    const double cap = 0.25 * std::max({maxX - minX, maxY - minY, 1.0});
    for (const auto& lm : f.estimatedLandmarks)
    {
        const double r = ellipse95(lm.cov).major;
        if (!finite(lm.mean.x(), lm.mean.y()) || !std::isfinite(r) || r > cap) continue;
        minX = std::min(minX, lm.mean.x() - r);
        maxX = std::max(maxX, lm.mean.x() + r);
        minY = std::min(minY, lm.mean.y() - r);
        maxY = std::max(maxY, lm.mean.y() + r);
    }
    double span = std::max(maxX - minX, maxY - minY);
    if (span < 1e-9) span = 1.0;  // a single point: 1 m around it
    const double margin = 0.06 * span;
    const double halfX = 0.5 * std::max(maxX - minX, 1e-3 * span) + margin;
    const double halfY = 0.5 * std::max(maxY - minY, 1e-3 * span) + margin;
    const double cx = 0.5 * (minX + maxX), cy = 0.5 * (minY + maxY);
    return {cx - halfX, cx + halfX, cy - halfY, cy + halfY};
}

MapView mapView(const MapFigure& f, int widthPx)
{
    if (widthPx < 200) throw std::invalid_argument("drawMapFigure: width below 200 px");
    const MapStyle st(widthPx);
    const MapFrame b = mapFrame(f);
    const double spanX = b.maxX - b.minX, spanY = b.maxY - b.minY;

    MapView v;
    v.widthPx = widthPx;
    const SidePanel panel(f, st, widthPx);
    v.left = st.margin;
    v.top = st.titleHeight;
    v.mapWidthPx = widthPx - panel.width - 3 * st.margin;
    if (v.mapWidthPx < 100) throw std::invalid_argument("drawMapFigure: image too narrow");
    const double aspect = std::clamp(spanY / spanX, 0.45, 1.4);
    v.mapHeightPx = std::max(int(std::lround(v.mapWidthPx * aspect)), panel.height);
    v.heightPx = v.top + v.mapHeightPx + st.margin;
    v.pxPerMetre = std::min(v.mapWidthPx / spanX, v.mapHeightPx / spanY);
    const double cx = 0.5 * (b.minX + b.maxX), cy = 0.5 * (b.minY + b.maxY);
    v.minX = cx - 0.5 * v.mapWidthPx / v.pxPerMetre;
    v.maxY = cy + 0.5 * v.mapHeightPx / v.pxPerMetre;
    for (const auto& p : f.trueLandmarks)
    {
        if (!finite(p.x(), p.y())) continue;
        const Vector2 q = v.toPixel(p.x(), p.y());
        v.trueLandmarksOutside += q.x() < v.left || q.x() > v.left + v.mapWidthPx ||
                                  q.y() < v.top || q.y() > v.top + v.mapHeightPx;
    }
    if (v.trueLandmarksOutside > 0) v.heightPx += st.rowHeight;  // the note under the map
    return v;
}

void drawMapFigure(const MapFigure& f, const std::string& pngPath, int widthPx)
{
    const MapView v = mapView(f, widthPx);
    const MapStyle st(widthPx);
    // An estimated path whose dots would overlap (on average closer than 2.5 dot radii, e.g.
    // thousands of steps) is a thin line: dots would pave over the true path.
    double pathPx = 0;
    size_t segments = 0;
    for (size_t i = 1; i < f.estimatedPath.size(); i++)
    {
        const auto &a = f.estimatedPath[i - 1], &b = f.estimatedPath[i];
        if (!finite(a.x, a.y) || !finite(b.x, b.y)) continue;
        pathPx += std::hypot(b.x - a.x, b.y - a.y) * v.pxPerMetre;
        segments++;
    }
    const bool pathAsLine = segments > 0 && pathPx / double(segments) < 2.5 * st.px(2.2);
    cv::Mat img(v.heightPx, v.widthPx, CV_8UC3, kWhite);
    const cv::Rect area(v.left, v.top, v.mapWidthPx, v.mapHeightPx);
    {
        cv::Mat map = img(area);  // draws clip to the map area
        const auto px = [&](double x, double y) -> Vector2
        { return v.toPixel(x, y) - Vector2(v.left, v.top); };
        const int thick = std::max(1, int(std::lround(2 * st.s)));
        const int thin = std::max(1, int(std::lround(st.s)));

        const Vector2 robot = px(f.robot.x, f.robot.y);
        const bool robotOk = finite(f.robot.x, f.robot.y);
        for (const auto& p : f.sensorRays)
        {
            if (!robotOk || !finite(p.x(), p.y())) continue;
            const Vector2 q = px(p.x(), p.y());
            cv::line(map, fixedPoint(robot), fixedPoint(q), bgr(colours::kSensorRay), 1,
                     cv::LINE_AA, kShift);
            cv::circle(map, fixedPoint(q), fixedLength(st.px(1.8)), bgr(colours::kSensorRay),
                       cv::FILLED, cv::LINE_AA, kShift);
        }
        for (const auto& p : f.trueLandmarks)
            if (finite(p.x(), p.y())) drawSymbol(map, Symbol::TrueLandmark, px(p.x(), p.y()), st);

        const auto& tp = f.truePath;
        for (const auto& [b, e] :
             runs(tp.size(), [&](size_t i) { return finite(tp[i].x, tp[i].y); }))
        {
            std::vector<cv::Point> pts;
            for (size_t i = b; i < e; i++) pts.push_back(fixedPoint(px(tp[i].x, tp[i].y)));
            drawPolyline(map, pts, bgr(colours::kTruePath), thick);
        }
        if (pathAsLine)
        {
            const auto& ep = f.estimatedPath;
            for (const auto& [b, e] :
                 runs(ep.size(), [&](size_t i) { return finite(ep[i].x, ep[i].y); }))
            {
                std::vector<cv::Point> pts;
                for (size_t i = b; i < e; i++) pts.push_back(fixedPoint(px(ep[i].x, ep[i].y)));
                drawPolyline(map, pts, bgr(colours::kEstimatedPath), thin);
            }
        }
        else
            for (const auto& p : f.estimatedPath)
                if (finite(p.x, p.y)) drawSymbol(map, Symbol::EstimatedPath, px(p.x, p.y), st);
        for (const auto& lm : f.estimatedLandmarks)
        {
            if (!finite(lm.mean.x(), lm.mean.y())) continue;
            const EllipseAxes e = ellipse95(lm.cov);
            if (!std::isfinite(e.major) || !std::isfinite(e.minor)) continue;
            drawSymbol(map, Symbol::EstimatedLandmark, px(lm.mean.x(), lm.mean.y()), st, 0,
                       e.major * v.pxPerMetre, e.minor * v.pxPerMetre, -e.angle * 180 / M_PI);
        }
        for (const auto& p : f.loopClosures)
            if (finite(p.x(), p.y())) drawSymbol(map, Symbol::LoopClosure, px(p.x(), p.y()), st);
        if (robotOk) drawSymbol(map, Symbol::Robot, robot, st, f.robot.phi);
        for (const auto& p : f.particles)
            if (finite(p.x, p.y)) drawSymbol(map, Symbol::Particle, px(p.x, p.y), st);
    }
    if (v.trueLandmarksOutside > 0)  // a note under the map's lower left corner
    {
        const std::string text = std::to_string(v.trueLandmarksOutside) + " of " +
                                 std::to_string(f.trueLandmarks.size()) +
                                 " true landmarks outside the frame";
        st.text.put(img, st.text.fit(text, area.width), area.x,
                    area.y + area.height + st.rowHeight / 2 + st.text.size("A").height / 2,
                    bgr(colours::kTrueLandmarkRing));
    }
    cv::rectangle(img, area, kFrame, 1);

    // Right of the map: legend, scale bar, note.
    const SidePanel panel(f, st, widthPx);
    const int panelX = area.x + area.width + st.margin;
    {
        const cv::Rect box(panelX, area.y, panel.width, panel.legendHeight);
        cv::rectangle(img, box, kFrame, 1);
        for (size_t i = 0; i < panel.rows.size(); i++)
        {
            const int yMid = box.y + st.margin / 2 + int(i) * st.rowHeight + st.rowHeight / 2;
            if (panel.rows[i].symbol == Symbol::EstimatedPath && pathAsLine)
                drawPolyline(img,
                             {fixedPoint(box.x + st.margin, yMid),
                              fixedPoint(box.x + st.margin + st.swatch, yMid)},
                             bgr(colours::kEstimatedPath), std::max(1, int(std::lround(st.s))));
            else
                drawLegendSwatch(img, panel.rows[i].symbol, box.x + st.margin, yMid, st);
            st.text.put(img, panel.rows[i].text, box.x + 2 * st.margin + st.swatch,
                        yMid + st.text.size("A").height / 2);
        }
    }
    {
        const int room = std::min(int(0.25 * area.width), panel.width - 2 * st.margin);
        const double metres = niceFloor(room / v.pxPerMetre);
        const int len = int(std::lround(metres * v.pxPerMetre));
        char label[32];
        std::snprintf(label, sizeof(label), "%g m", metres);
        const cv::Size ts = st.text.size(label);
        const int x0 = panelX + st.margin;
        const int y0 = area.y + panel.scaleTop + panel.scaleHeight - st.margin / 2;
        const int tick = int(std::lround(st.px(5)));
        const int t = std::max(1, int(std::lround(2 * st.s)));
        cv::line(img, {x0, y0}, {x0 + len, y0}, kText, t);
        cv::line(img, {x0, y0 - tick}, {x0, y0}, kText, t);
        cv::line(img, {x0 + len, y0 - tick}, {x0 + len, y0}, kText, t);
        st.text.put(img, label, x0 + std::max(0, (len - ts.width) / 2), y0 - tick - st.margin / 2);
    }
    for (size_t i = 0; i < panel.noteLines.size(); i++)
    {
        const int y = area.y + panel.noteTop + int(i) * st.rowHeight + st.rowHeight / 2;
        st.text.put(img, panel.noteLines[i], panelX + st.margin, y + st.text.size("A").height / 2,
                    bgr(colours::kNote));
    }
    st.title.put(img, st.title.fit(ascii(f.title), v.widthPx - 2 * st.margin), st.margin,
                 st.titleHeight - st.margin - 2);
    writePng(img, pngPath);
}

// ------------------------------------------------------------------------------------------
// Line plots
// ------------------------------------------------------------------------------------------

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

namespace
{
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
}  // namespace

void drawLinePlot(const std::string& title, const std::string& xLabel, const std::string& yLabel,
                  const std::vector<Series>& input, const std::string& pngPath, int widthPx,
                  int heightPx, AxisScale xScale, AxisScale yScale)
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
        r.colour = seriesColour(i);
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
    Axis ya;
    const int yTarget = std::max(2, plotH / int(55 * sc));
    if (logY)
    {
        const AxisTicks t = logAxisTicks(std::pow(10.0, dataY0), std::pow(10.0, dataY1), yTarget);
        ya.lo = std::log10(t.lo);
        ya.hi = std::log10(t.hi);
        for (double v : t.at) ya.ticks.push_back(std::log10(v));
        ya.labels = t.labels;
    }
    else
        ya = makeAxis(y0, y1, yTarget, true);
    int yTickW = 0;
    for (const auto& l : ya.labels) yTickW = std::max(yTickW, font.size(l).width);
    const int left = margin + (yLabel.empty() ? 0 : labelH) + yTickW + 2 * tickLen;
    const int right = widthPx - margin - (legendW > 0 ? legendW + margin : 0);
    const int plotW = right - left;
    if (plotW < 60) throw std::invalid_argument("drawLinePlot: image too narrow");
    Axis xa;
    const int xTarget = std::max(2, plotW / int(90 * sc));
    if (logX)
    {
        const AxisTicks t = logAxisTicks(std::pow(10.0, x0), std::pow(10.0, x1), xTarget);
        xa.lo = std::log10(t.lo);
        xa.hi = std::log10(t.hi);
        for (double v : t.at) xa.ticks.push_back(std::log10(v));
        xa.labels = t.labels;
    }
    else
        xa = makeAxis(x0, x1, xTarget, false);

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
        l.dash = k < kSeriesColours ? 0 : k < 2 * kSeriesColours ? 1 : 2;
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
                cv::line(overlay, poly[0], poly[1], bgr(seriesColour(k)), lineW, cv::LINE_AA,
                         kShift);
            else
                cv::fillPoly(overlay, std::vector<std::vector<cv::Point>>{poly},
                             bgr(seriesColour(k)), cv::LINE_AA, kShift);
            any = true;
        }
        if (any) cv::addWeighted(overlay, bandAlpha, roi, 1 - bandAlpha, 0, roi);
    }
    for (size_t k = 0; k < series.size(); k++)
    {
        const Series& s = series[k];
        const Look& l = looks[k];
        const cv::Scalar c = bgr(seriesColour(k));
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
                          int(std::lround(std::max(y, double(ts.height + 2)))),
                          bgr(seriesColour(k)));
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
