// SPDX-License-Identifier: BSD-3-Clause
/** @file Figures_map.cpp
 * @brief The map figure (Fig. 2): its frame, layout, symbols, legend and scale bar.
 */
#include <acslam/evaluation/Figures.h>

#include <Eigen/Eigenvalues>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "evaluation/detail/figures_internal.h"

namespace acslam
{
using namespace detail::figures;  // the canvas: figures_internal.h

namespace
{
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

namespace
{
/** Whether the estimated path is drawn as a thin line: when its dots would overlap (on average
 * closer than 2.5 dot radii, e.g. thousands of steps) and pave over the true path. */
bool estimatedPathAsLine(const MapFigure& f, const MapView& v, const MapStyle& st)
{
    double pathPx = 0;
    size_t segments = 0;
    for (size_t i = 1; i < f.estimatedPath.size(); i++)
    {
        const auto &a = f.estimatedPath[i - 1], &b = f.estimatedPath[i];
        if (!finite(a.x, a.y) || !finite(b.x, b.y)) continue;
        pathPx += std::hypot(b.x - a.x, b.y - a.y) * v.pxPerMetre;
        segments++;
    }
    return segments > 0 && pathPx / double(segments) < 2.5 * st.px(2.2);
}

/** The map itself into `map` (the map area: draws clip to it): sensor rays, true landmarks,
 * paths, estimated landmarks with their ellipses, loop closures, the robot and particles. */
void drawMapContents(cv::Mat& map, const MapFigure& f, const MapView& v, const MapStyle& st,
                     bool pathAsLine)
{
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
        cv::line(map, fixedPoint(robot), fixedPoint(q), bgr(colours::kSensorRay), 1, cv::LINE_AA,
                 kShift);
        cv::circle(map, fixedPoint(q), fixedLength(st.px(1.8)), bgr(colours::kSensorRay),
                   cv::FILLED, cv::LINE_AA, kShift);
    }
    for (const auto& p : f.trueLandmarks)
        if (finite(p.x(), p.y())) drawSymbol(map, Symbol::TrueLandmark, px(p.x(), p.y()), st);

    const auto& tp = f.truePath;
    for (const auto& [b, e] : runs(tp.size(), [&](size_t i) { return finite(tp[i].x, tp[i].y); }))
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

/** The legend box at (panelX, top) of the side panel. */
void drawMapLegend(cv::Mat& img, const SidePanel& panel, const MapStyle& st, int panelX, int top,
                   bool pathAsLine)
{
    const cv::Rect box(panelX, top, panel.width, panel.legendHeight);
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

/** The scale bar of the side panel: a nice length of at most a quarter of the map's width. */
void drawScaleBar(cv::Mat& img, const SidePanel& panel, const MapStyle& st, const MapView& v,
                  const cv::Rect& area, int panelX)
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
}  // namespace

void drawMapFigure(const MapFigure& f, const std::string& pngPath, int widthPx)
{
    const MapView v = mapView(f, widthPx);
    const MapStyle st(widthPx);
    const bool pathAsLine = estimatedPathAsLine(f, v, st);
    cv::Mat img(v.heightPx, v.widthPx, CV_8UC3, kWhite);
    const cv::Rect area(v.left, v.top, v.mapWidthPx, v.mapHeightPx);
    {
        cv::Mat map = img(area);  // draws clip to the map area
        drawMapContents(map, f, v, st, pathAsLine);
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
    drawMapLegend(img, panel, st, panelX, area.y, pathAsLine);
    drawScaleBar(img, panel, st, v, area, panelX);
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

}  // namespace acslam
