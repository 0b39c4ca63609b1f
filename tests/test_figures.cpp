// SPDX-License-Identifier: BSD-3-Clause
/** @file test_figures.cpp
 * @brief The PNG figures: confidence ellipses in closed form, what the map and the line plots
 * draw (read back with cv::imread), degenerate inputs and unwritable paths.
 */
#include <acslam/evaluation/Figures.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <set>

#include "test_common.h"

using namespace acslam;
using namespace acslam::test;

namespace
{
const double kNaN = std::numeric_limits<double>::quiet_NaN();

cv::Vec3b bgr(const Rgb& c)
{
    return {c.b, c.g, c.r};
}

/** Pixels of exactly colour c. */
size_t countColour(const cv::Mat& img, const Rgb& c)
{
    size_t n = 0;
    for (int r = 0; r < img.rows; r++)
        for (int k = 0; k < img.cols; k++) n += img.at<cv::Vec3b>(r, k) == bgr(c);
    return n;
}

/** True if `v` is colour c anti-aliased on white, at least half opaque: v = white - a (white -
 * c) with a >= 0.5, within 12 levels per channel. */
bool inked(const cv::Vec3b& v, const Rgb& c)
{
    const cv::Vec3d ink(255.0 - c.b, 255.0 - c.g, 255.0 - c.r);
    const cv::Vec3d got(255.0 - v[0], 255.0 - v[1], 255.0 - v[2]);
    const double a = got.dot(ink) / ink.dot(ink);
    const cv::Vec3d rest = got - a * ink;
    return a >= 0.5 && std::abs(rest[0]) <= 12 && std::abs(rest[1]) <= 12 &&
           std::abs(rest[2]) <= 12;
}

/** Pixels drawn in colour c (anti-aliased on white, see inked). */
size_t countInk(const cv::Mat& img, const Rgb& c)
{
    size_t n = 0;
    for (int r = 0; r < img.rows; r++)
        for (int k = 0; k < img.cols; k++) n += inked(img.at<cv::Vec3b>(r, k), c);
    return n;
}

/** True if a pixel drawn in colour c (exactly or anti-aliased, see inked) lies within
 * `radius` px of image point p. */
bool colourNear(const cv::Mat& img, const Vector2& p, const Rgb& c, int radius = 1)
{
    const int x = int(std::lround(p.x())), y = int(std::lround(p.y()));
    for (int r = y - radius; r <= y + radius; r++)
        for (int k = x - radius; k <= x + radius; k++)
            if (r >= 0 && k >= 0 && r < img.rows && k < img.cols &&
                inked(img.at<cv::Vec3b>(r, k), c))
                return true;
    return false;
}

size_t distinctColours(const cv::Mat& img)
{
    std::set<uint32_t> s;
    for (int r = 0; r < img.rows; r++)
        for (int k = 0; k < img.cols; k++)
        {
            const cv::Vec3b v = img.at<cv::Vec3b>(r, k);
            s.insert(uint32_t(v[0]) << 16 | uint32_t(v[1]) << 8 | v[2]);
        }
    return s.size();
}

/** Reads a PNG back, checking its signature. */
cv::Mat readPng(const std::string& path)
{
    std::ifstream f(path, std::ios::binary);
    char sig[8] = {};
    f.read(sig, 8);
    INFO(path);
    REQUIRE(std::string(sig + 1, 3) == "PNG");
    const cv::Mat img = cv::imread(path, cv::IMREAD_COLOR);
    REQUIRE_FALSE(img.empty());
    return img;
}

/** Robot on a circle of radius 10 m, truth and an estimate 1 m outside it, 12 landmarks. */
MapFigure sampleMap()
{
    MapFigure f;
    f.title = "ACSLAM, test world, seed 1";
    const int steps = 60;
    for (int i = 0; i <= steps; i++)
    {
        const double a = 1.5 * M_PI * i / steps;
        f.truePath.push_back({10 * std::cos(a), 10 * std::sin(a), a + M_PI / 2});
        f.estimatedPath.push_back({11 * std::cos(a), 11 * std::sin(a), a + M_PI / 2});
    }
    f.robot = f.truePath.back();
    for (int k = 0; k < 30; k++)
        f.particles.push_back(
            {f.robot.x + 0.3 * std::cos(k), f.robot.y + 0.3 * std::sin(2 * k), f.robot.phi});
    for (int k = 0; k < 12; k++)
    {
        const double a = 2 * M_PI * k / 12;
        f.trueLandmarks.emplace_back(15 * std::cos(a), 15 * std::sin(a));
        Landmark lm;
        lm.mean = Vector2(15 * std::cos(a) + 1.0, 15 * std::sin(a));
        lm.cov = Matrix2(Eigen::Vector2d(0.04, 0.01).asDiagonal());
        f.estimatedLandmarks.push_back(lm);
    }
    for (int k = 8; k < 11; k++) f.sensorRays.push_back(f.trueLandmarks[size_t(k)]);
    return f;
}
}  // namespace

TEST_CASE("ellipse95: axis-aligned covariance gives sqrt(5.991) times the std devs", "[figures]")
{
    const double c = std::sqrt(kChi2_95_2dof);
    CHECK(kChi2_95_2dof == Approx(-2 * std::log(0.05)).epsilon(1e-12));
    const EllipseAxes e = ellipse95(Matrix2(Eigen::Vector2d(1.0, 0.25).asDiagonal()));
    CHECK(e.major == Approx(c * 1.0).epsilon(1e-12));
    CHECK(e.minor == Approx(c * 0.5).epsilon(1e-12));
    CHECK(std::abs(e.angle) < 1e-12);
    const EllipseAxes t = ellipse95(Matrix2(Eigen::Vector2d(0.25, 1.0).asDiagonal()));
    CHECK(t.major == Approx(c * 1.0).epsilon(1e-12));
    CHECK(t.angle == Approx(M_PI / 2).epsilon(1e-12));  // (-pi/2, pi/2]
}

TEST_CASE("ellipse95: rotated covariance matches the closed form", "[figures]")
{
    const double c = std::sqrt(kChi2_95_2dof);
    for (const double theta : {0.6, -1.2, 2.0, 3.0})
    {
        INFO("theta=" << theta);
        Matrix2 R;
        R << std::cos(theta), -std::sin(theta), std::sin(theta), std::cos(theta);
        const Matrix2 cov = R * Eigen::Vector2d(1.0, 0.25).asDiagonal() * R.transpose();
        // Closed form of a symmetric 2x2 [a b; b d].
        const double a = cov(0, 0), b = cov(0, 1), d = cov(1, 1);
        const double h = std::sqrt(0.25 * (a - d) * (a - d) + b * b);
        const EllipseAxes e = ellipse95(cov);
        CHECK(e.major == Approx(c * std::sqrt(0.5 * (a + d) + h)).epsilon(1e-9));
        CHECK(e.minor == Approx(c * std::sqrt(0.5 * (a + d) - h)).epsilon(1e-9));
        CHECK(e.major == Approx(c * 1.0).epsilon(1e-9));
        CHECK(e.minor == Approx(c * 0.5).epsilon(1e-9));
        CHECK(e.angle == Approx(0.5 * std::atan2(2 * b, a - d)).margin(1e-9));
        CHECK(e.angle == Approx(wrapAngle(2 * theta) / 2).margin(1e-9));
        CHECK(e.angle > -M_PI / 2);
        CHECK(e.angle <= M_PI / 2);
    }
    const EllipseAxes zero = ellipse95(Matrix2::Zero());
    CHECK(zero.major == 0);
    CHECK(zero.minor == 0);
    const EllipseAxes iso = ellipse95(Matrix2::Identity() * 4.0);
    CHECK(iso.major == Approx(2 * c));
    CHECK(iso.minor == Approx(2 * c));
}

TEST_CASE("map figure: requested width, equal scale, symbols drawn where they are", "[figures]")
{
    const std::string png = tempDir("fig_map") + "/map.png";
    const MapFigure f = sampleMap();
    drawMapFigure(f, png);
    const cv::Mat img = readPng(png);
    const MapView v = mapView(f);
    CHECK(img.cols == 900);
    CHECK(img.rows == v.heightPx);
    CHECK(v.mapHeightPx >= 0.45 * v.mapWidthPx);
    CHECK(v.mapHeightPx <= 1.4 * v.mapWidthPx);
    CHECK(distinctColours(img) > 100);

    // Everything lies inside the map area.
    const auto inside = [&](const Vector2& p)
    {
        return p.x() > v.left && p.x() < v.left + v.mapWidthPx && p.y() > v.top &&
               p.y() < v.top + v.mapHeightPx;
    };
    for (const auto& p : f.truePath) CHECK(inside(v.toPixel(p.x, p.y)));
    for (const auto& p : f.estimatedPath) CHECK(inside(v.toPixel(p.x, p.y)));
    for (const auto& p : f.trueLandmarks) CHECK(inside(v.toPixel(p.x(), p.y())));

    // The true path's colour along the path (segment midpoints, away from the robot).
    size_t onPath = 0, samples = 0;
    for (size_t i = 0; i + 10 < f.truePath.size(); i++, samples++)
    {
        const auto& a = f.truePath[i];
        const auto& b = f.truePath[i + 1];
        onPath +=
            colourNear(img, v.toPixel(0.5 * (a.x + b.x), 0.5 * (a.y + b.y)), colours::kTruePath);
    }
    CHECK(onPath >= 0.9 * samples);
    size_t dots = 0;
    for (const auto& p : f.estimatedPath)
        dots += colourNear(img, v.toPixel(p.x, p.y), colours::kEstimatedPath);
    CHECK(dots >= 0.9 * f.estimatedPath.size());
    for (const auto& p : f.trueLandmarks)
    {
        const cv::Vec3b c = img.at<cv::Vec3b>(cv::Point(v.toPixel(p.x(), p.y()).cast<int>().x(),
                                                        v.toPixel(p.x(), p.y()).cast<int>().y()));
        CHECK(int(c[0]) + c[1] + c[2] < 150);  // the black dot
    }
    for (const auto& lm : f.estimatedLandmarks)
    {
        const EllipseAxes e = ellipse95(lm.cov);
        const Vector2 end = lm.mean + e.major * Vector2(std::cos(e.angle), std::sin(e.angle));
        CHECK(colourNear(img, v.toPixel(end.x(), end.y()), colours::kEstimatedLandmark, 2));
    }
    CHECK(countInk(img, colours::kParticle) > 200);
    CHECK(countColour(img, colours::kRobot) > 50);
    CHECK(countColour(img, colours::kTrueLandmarkRing) > 100);
    CHECK(countInk(img, colours::kSensorRay) > 100);

    drawMapFigure(f, png, 600);
    CHECK(readPng(png).cols == 600);
}

TEST_CASE("map figure: where loops closed is marked, and counted in the legend", "[figures]")
{
    const std::string png = tempDir("fig_map_closures") + "/map.png";
    MapFigure f = sampleMap();
    drawMapFigure(f, png);
    CHECK(countInk(readPng(png), colours::kLoopClosure) == 0);
    const TPose2D& at = f.estimatedPath[f.estimatedPath.size() / 3];
    f.loopClosures = {{at.x, at.y}};
    drawMapFigure(f, png);
    const cv::Mat img = readPng(png);
    const MapView v = mapView(f);
    const Vector2 c = v.toPixel(at.x, at.y);
    // The diamond's corners lie 7 px (at this width) from the point.
    CHECK(colourNear(img, c + Vector2(7, 0), colours::kLoopClosure, 2));
    CHECK(colourNear(img, c - Vector2(0, 7), colours::kLoopClosure, 2));
    CHECK(countInk(img, colours::kLoopClosure) > 40);  // the diamond and its legend swatch
}

TEST_CASE("map figure: no truth, no particles, no landmarks, non-finite points still draw",
          "[figures]")
{
    const std::string dir = tempDir("fig_map_empty");
    MapFigure f;
    f.title = "FastSLAM 1.0, odometry only";
    f.note = "odometry only";
    for (int i = 0; i < 20; i++) f.estimatedPath.push_back({0.5 * i, 0.0, 0.0});
    f.estimatedPath.push_back({kNaN, 1.0, 0.0});
    f.robot = f.estimatedPath[19];
    drawMapFigure(f, dir + "/est_only.png");
    cv::Mat img = readPng(dir + "/est_only.png");
    CHECK(img.cols == 900);
    CHECK(countColour(img, colours::kTruePath) == 0);
    CHECK(countColour(img, colours::kEstimatedPath) > 100);
    CHECK(countInk(img, colours::kNote) > 50);  // the note's text

    drawMapFigure(MapFigure{}, dir + "/nothing.png");  // the robot at the origin, alone
    img = readPng(dir + "/nothing.png");
    CHECK(img.cols == 900);
    CHECK(countColour(img, colours::kRobot) > 50);

    MapFigure huge;  // a landmark with a huge covariance does not blow up the bounds
    huge.estimatedLandmarks.push_back({Vector2(1, 1), Matrix2::Identity() * 1e8, 0});
    huge.trueLandmarks.emplace_back(2, 2);
    const MapView v = mapView(huge);
    CHECK(v.mapWidthPx / v.pxPerMetre < 10);
    drawMapFigure(huge, dir + "/huge.png");
    CHECK(readPng(dir + "/huge.png").cols == 900);
}

TEST_CASE("map figure: the frame is the run and its map, true landmarks beyond it counted",
          "[figures]")
{
    // A 10 m run in a 1 km world of true landmarks.
    MapFigure f;
    f.title = "a small run in a large world";
    for (int i = 0; i <= 20; i++)
    {
        f.truePath.push_back({0.5 * i, 0.1 * i, 0.0});
        f.estimatedPath.push_back({0.5 * i, 0.1 * i + 0.2, 0.0});
    }
    f.robot = f.truePath.back();
    size_t far = 0;
    for (int i = -5; i <= 5; i++)
        for (int j = -5; j <= 5; j++)
        {
            f.trueLandmarks.emplace_back(100.0 * i, 100.0 * j);
            far += i != 0 || j != 0;
        }
    for (int k = 0; k < 5; k++)
    {
        f.trueLandmarks.emplace_back(2.0 * k, 3.0);  // near the path, seen
        Landmark lm;
        lm.mean = Vector2(2.0 * k + 0.1, 3.0);
        lm.cov = Matrix2::Identity() * 0.01;
        f.estimatedLandmarks.push_back(lm);
    }
    f.sensorRays.emplace_back(500.0, 500.0);  // a long ray does not widen the frame either
    const MapFrame b = mapFrame(f);
    CHECK(b.minX < -0.3);  // the path and the map, with a margin
    CHECK(b.maxX > 10.3);
    CHECK(b.maxY > 3.3);
    CHECK(b.maxX - b.minX < 13);
    CHECK(b.maxY - b.minY < 13);
    const MapView v = mapView(f);
    CHECK(v.mapWidthPx / v.pxPerMetre < 15);  // not a speck in a 1 km frame
    CHECK(v.trueLandmarksOutside == far);     // the origin's landmark and the five seen are in
    const std::string png = tempDir("fig_map_frame") + "/map.png";
    drawMapFigure(f, png);
    const cv::Mat img = readPng(png);
    for (const auto& p : f.estimatedPath)
    {
        const Vector2 q = v.toPixel(p.x, p.y);
        CHECK(q.x() > v.left);
        CHECK(q.x() < v.left + v.mapWidthPx);
    }
    // The note, in the true landmarks' ring colour, under the map's lower left corner.
    CHECK(img.rows == v.heightPx);
    const cv::Rect corner(v.left, v.top + v.mapHeightPx + 1, v.mapWidthPx / 2,
                          v.heightPx - v.top - v.mapHeightPx - 1);
    CHECK(countInk(img(corner), colours::kTrueLandmarkRing) > 100);

    // Everything in the frame: no note.
    MapFigure inside = f;
    inside.trueLandmarks.resize(0);
    for (const auto& lm : f.estimatedLandmarks) inside.trueLandmarks.push_back(lm.mean);
    const MapView all = mapView(inside);
    CHECK(all.trueLandmarksOutside == 0);
    CHECK(all.mapHeightPx == v.mapHeightPx);
    CHECK(all.heightPx < v.heightPx);  // no row for a note
}

TEST_CASE("log axis: ticks and labels are the quantities, 1-2-5 within few decades", "[figures]")
{
    const auto labels = [](double lo, double hi)
    {
        const AxisTicks t = logAxisTicks(lo, hi);
        REQUIRE(t.at.size() == t.labels.size());
        CHECK(t.lo < lo);
        CHECK(t.hi > hi);
        for (size_t i = 0; i < t.at.size(); i++)
        {
            INFO(t.labels[i]);
            CHECK(t.at[i] >= t.lo);
            CHECK(t.at[i] <= t.hi);
            CHECK(std::stod(t.labels[i]) == Approx(t.at[i]).epsilon(1e-9));  // the value itself
        }
        return t.labels;
    };
    // fig_accuracy_cpu: filter CPU from 4 ms to 30 s.
    CHECK(labels(0.004, 30) == std::vector<std::string>{"0.01", "0.1", "1", "10"});
    CHECK(labels(0.02, 0.3) == std::vector<std::string>{"0.02", "0.05", "0.1", "0.2"});
    CHECK(labels(3, 600) == std::vector<std::string>{"5", "10", "20", "50", "100", "200", "500"});
    CHECK(labels(0.3, 4000) == std::vector<std::string>{"1", "10", "100", "1000"});
    CHECK(labels(1.2, 1.3).size() >= 2);       // within a factor 1.1: linear ticks
    const AxisTicks one = logAxisTicks(5, 5);  // a single value: a factor 2 around it
    CHECK(one.lo == Approx(2.5));
    CHECK(one.hi == Approx(10));
    const std::vector<std::string> wide = labels(1e-6, 1e6);  // many decades: every n-th
    CHECK(wide.size() <= 7);
    CHECK(wide.size() >= 4);
    CHECK(std::find(wide.begin(), wide.end(), "1") != wide.end());
    CHECK_THROWS_AS(logAxisTicks(0, 1), std::invalid_argument);
    CHECK_THROWS_AS(logAxisTicks(2, 1), std::invalid_argument);

    // Drawn: points at 0.01 .. 10 s spread over the width; x <= 0 is a gap, not an error.
    Series s;
    s.label = "FastSLAM2@N, N at the points";
    s.x = {0.01, 0.1, 1, 10, 0};
    s.mean = {1.0, 0.8, 0.6, 0.5, 0.4};
    s.low = {0.9, 0.7, 0.5, 0.4, 0.3};
    s.high = {1.1, 0.9, 0.7, 0.6, 0.5};
    s.pointLabels = {"5", "10", "20", "50", "100"};
    Series point;
    point.label = "ACSLAM";
    point.x = {0.3};
    point.mean = {0.7};
    point.low = {0.6};
    point.high = {0.8};
    const std::string png = tempDir("fig_log") + "/log.png";
    drawLinePlot("t", "filter CPU [s]", "RMSE [m]", {s, point}, png, 900, 500, AxisScale::Log);
    const cv::Mat img = readPng(png);
    CHECK(countColour(img, seriesColour(0)) > 300);
    CHECK(countColour(img, seriesColour(1)) > 40);  // the marker and its error bar
    s.pointLabels = {"5"};
    CHECK_THROWS_AS(drawLinePlot("t", "x", "y", {s}, png), std::invalid_argument);
}

TEST_CASE("line plot: a series' own colour and line style, a log axis' floor", "[figures]")
{
    const std::string dir = tempDir("fig_style");
    // Two series of one colour (a method's error and its 2 sigma): the second in colour 3 as
    // the first, dashed; nothing in the colour of its position (1).
    Series a, b;
    a.label = "error";
    b.label = "2 sigma";
    for (int i = 0; i <= 100; i++) a.mean.push_back(1), b.mean.push_back(2);
    a.colour = b.colour = 3;
    b.style = LineStyle::Dashed;
    drawLinePlot("pair", "step", "error [m]", {a, b}, dir + "/pair.png");
    const cv::Mat pair = readPng(dir + "/pair.png");
    CHECK(countColour(pair, seriesColour(0)) == 0);
    CHECK(countColour(pair, seriesColour(1)) == 0);
    CHECK(countColour(pair, seriesColour(3)) > 3000);  // both curves
    // The second alone, dashed and solid.
    drawLinePlot("dashed", "step", "error [m]", {b}, dir + "/dashed.png");
    b.style = LineStyle::Solid;
    drawLinePlot("solid", "step", "error [m]", {b}, dir + "/solid.png");
    const size_t dashed = countColour(readPng(dir + "/dashed.png"), seriesColour(3));
    const size_t solid = countColour(readPng(dir + "/solid.png"), seriesColour(3));
    CHECK(dashed > solid / 2);
    CHECK(dashed < solid * 0.85);

    // A curve falling to 1e-8 and a constant 0.01: with a floor of 1e-3 the axis spans three
    // decades instead of eight, so the constant is drawn far lower in the image (the falling
    // curve runs off the bottom, inside the frame's clip).
    Series fall, flat;
    fall.label = "falls";
    flat.label = "0.01";
    for (int i = 0; i <= 100; i++)
        fall.mean.push_back(std::pow(10.0, -0.08 * i)), flat.mean.push_back(0.01);
    const auto rowOfFlat = [&](double floor, const std::string& png)
    {
        drawLinePlot("floor", "step", "m", {fall, flat}, png, 900, 500, AxisScale::Linear,
                     AxisScale::Log, floor);
        const cv::Mat img = readPng(png);
        std::vector<int> rows(img.rows, 0);  // pixels of the flat curve's colour per row
        for (int r = 0; r < img.rows; r++)
            for (int k = 0; k < img.cols / 2; k++)
                rows[r] += img.at<cv::Vec3b>(r, k) == bgr(seriesColour(1));
        return int(std::max_element(rows.begin(), rows.end()) - rows.begin());
    };
    const int unfloored = rowOfFlat(0, dir + "/nofloor.png");
    const int floored = rowOfFlat(1e-3, dir + "/floor.png");
    CHECK(floored > unfloored + 100);
    CHECK(rowOfFlat(10, dir + "/above.png") == unfloored);  // above all the data: no floor
}

TEST_CASE("line plot: a dense jumpy series is its mean per pixel column, its range shaded",
          "[figures]")
{
    // 5000 steps jumping between 10 and 50 (a KLD particle count): drawn point by point, a
    // solid block from 10 to 50.
    Series s;
    s.label = "particles";
    for (int i = 0; i < 5000; i++) s.mean.push_back(i % 2 ? 10.0 : 50.0);
    const std::string png = tempDir("fig_dense") + "/dense.png";
    drawLinePlot("dense", "step", "particles", {s}, png);
    const cv::Mat img = readPng(png);
    // Rows holding the curve's colour left of the legend: a line near 30, not 10..50.
    const cv::Vec3b c = bgr(seriesColour(0));
    int first = img.rows, last = -1;
    size_t tinted = 0;
    const cv::Vec3d tint(255 - 0.2 * (255 - c[0]), 255 - 0.2 * (255 - c[1]),
                         255 - 0.2 * (255 - c[2]));
    for (int r = 0; r < img.rows; r++)
        for (int k = 0; k < img.cols / 2; k++)  // the plot, not the legend
        {
            const cv::Vec3b v = img.at<cv::Vec3b>(r, k);
            if (v == c) first = std::min(first, r), last = r;
            tinted += cv::norm(cv::Vec3d(v[0], v[1], v[2]) - tint) < 3;
        }
    REQUIRE(last >= first);
    CHECK(last - first < 20);  // of the ~300 rows from 10 to 50
    CHECK(countColour(img, seriesColour(0)) > 300);
    CHECK(tinted > 50000);  // the range, 10..50, shaded
}

TEST_CASE("line plot: curves and bands stay inside the plot frame", "[figures]")
{
    // A curve along the bottom (0, where the y axis starts) and through both ends of the x
    // range, with a band: nothing of it may cross the frame.
    Series s;  // no label: no legend swatch in the series' colour
    for (int i = 0; i <= 100; i++)
    {
        s.mean.push_back(i < 50 ? 0.0 : 0.1 * (i - 50));
        s.low.push_back(std::max(0.0, s.mean.back() - 1));
        s.high.push_back(s.mean.back() + 1);
    }
    const std::string png = tempDir("fig_clip") + "/clip.png";
    drawLinePlot("clipped", "step", "error [m]", {s}, png);
    const cv::Mat img = readPng(png);
    // The frame: the longest rows and columns of its colour (150, 150, 150).
    const cv::Vec3b frame(150, 150, 150);
    std::vector<int> rows, cols;
    for (int r = 0; r < img.rows; r++)
    {
        int n = 0;
        for (int k = 0; k < img.cols; k++) n += img.at<cv::Vec3b>(r, k) == frame;
        if (n > img.cols / 2) rows.push_back(r);
    }
    for (int k = 0; k < img.cols; k++)
    {
        int n = 0;
        for (int r = 0; r < img.rows; r++) n += img.at<cv::Vec3b>(r, k) == frame;
        if (n > img.rows / 2) cols.push_back(k);
    }
    REQUIRE(rows.size() >= 2);
    REQUIRE(cols.size() >= 2);
    const int top = rows.front(), bottom = rows.back(), left = cols.front(), right = cols.back();
    size_t inside = 0, outside = 0;
    for (int r = 0; r < img.rows; r++)
        for (int k = 0; k < img.cols; k++)
        {
            const cv::Vec3b v = img.at<cv::Vec3b>(r, k);
            // The curve's colour, or the band's tint of it (alpha 0.2 on white), +-2 levels.
            const cv::Vec3b c = bgr(seriesColour(0));
            bool ink = v == c;
            const cv::Vec3d tinted(255 - 0.2 * (255 - c[0]), 255 - 0.2 * (255 - c[1]),
                                   255 - 0.2 * (255 - c[2]));
            ink = ink || cv::norm(cv::Vec3d(v[0], v[1], v[2]) - tinted) < 3;
            if (!ink) continue;
            (r > top && r < bottom && k > left && k < right ? inside : outside)++;
        }
    CHECK(inside > 1000);
    CHECK(outside == 0);
}

TEST_CASE("line plot: requested size, every series colour, bands and legend", "[figures]")
{
    const std::string dir = tempDir("fig_plot");
    std::vector<Series> series;
    for (int k = 0; k < 8; k++)
    {
        Series s;
        s.label = "method " + std::to_string(k);
        s.bandLabel = "min..max over 5 seeds";
        for (int i = 0; i <= 100; i++)
        {
            const double m = 0.1 * k + 0.02 * i * (1 + 0.1 * k);
            s.x.push_back(i);
            s.mean.push_back(m);
            s.low.push_back(0.8 * m);
            s.high.push_back(1.2 * m);
        }
        series.push_back(s);
    }
    drawLinePlot("Localization error", "step", "error [m]", series, dir + "/fig3.png");
    const cv::Mat img = readPng(dir + "/fig3.png");
    CHECK(img.cols == 900);
    CHECK(img.rows == 500);
    CHECK(distinctColours(img) > 100);
    for (size_t k = 0; k < series.size(); k++)
    {
        INFO("series " << k);
        CHECK(countColour(img, seriesColour(k)) > 300);  // far more than the legend swatch
    }
    std::set<uint32_t> palette;
    for (size_t k = 0; k < 8; k++)
        palette.insert(uint32_t(seriesColour(k).r) << 16 | seriesColour(k).g << 8 |
                       seriesColour(k).b);
    CHECK(palette.size() == 8);
    for (size_t k = 8; k < kSeriesColours; k++)
        palette.insert(uint32_t(seriesColour(k).r) << 16 | seriesColour(k).g << 8 |
                       seriesColour(k).b);
    CHECK(palette.size() == kSeriesColours);  // then they repeat, dashed
    CHECK(seriesColour(kSeriesColours).r == seriesColour(0).r);

    // Twelve series: the eleventh and twelfth repeat the first two colours, dashed (fewer
    // pixels of the colour than a solid line of the same data).
    std::vector<Series> twelve;
    for (int k = 0; k < 12; k++)
    {
        Series t;
        t.label = "method " + std::to_string(k);
        for (int i = 0; i <= 100; i++) t.mean.push_back(k + 0.01 * i);
        twelve.push_back(t);
    }
    drawLinePlot("twelve", "step", "error [m]", twelve, dir + "/twelve.png");
    std::vector<Series> ten(twelve.begin(), twelve.begin() + 10);
    drawLinePlot("ten", "step", "error [m]", ten, dir + "/ten.png");
    const size_t solid = countColour(readPng(dir + "/ten.png"), seriesColour(0));
    const size_t both = countColour(readPng(dir + "/twelve.png"), seriesColour(0));
    CHECK(both > solid * 1.2);  // the dashed one adds pixels of that colour
    CHECK(both < solid * 1.9);  // but fewer than a second solid line would

    drawLinePlot("small", "x", "y", series, dir + "/small.png", 640, 360);
    const cv::Mat small = readPng(dir + "/small.png");
    CHECK(small.cols == 640);
    CHECK(small.rows == 360);
}

TEST_CASE("line plot: NaN values leave gaps, degenerate input still draws", "[figures]")
{
    const std::string dir = tempDir("fig_plot_nan");
    Series full;
    full.label = "ESS";
    for (int i = 0; i < 200; i++)
    {
        full.mean.push_back(50 + 20 * std::sin(0.05 * i));  // x empty: 0, 1, 2, ...
    }
    Series gappy = full;
    for (int i = 60; i < 140; i++) gappy.mean[size_t(i)] = kNaN;
    gappy.mean[100] = 50;  // an isolated point between two gaps
    drawLinePlot("t", "step", "particles", {full}, dir + "/full.png");
    drawLinePlot("t", "step", "particles", {gappy}, dir + "/gappy.png");
    const size_t nFull = countColour(readPng(dir + "/full.png"), seriesColour(0));
    const size_t nGappy = countColour(readPng(dir + "/gappy.png"), seriesColour(0));
    CHECK(nGappy < 0.75 * nFull);
    CHECK(nGappy > 0.3 * nFull);

    Series band = full;  // NaN in the band only
    band.low.assign(full.mean.size(), 40.0);
    band.high.assign(full.mean.size(), 80.0);
    band.low[50] = kNaN;
    Series allNaN;
    allNaN.label = "nothing";
    allNaN.mean.assign(10, kNaN);
    Series single;
    single.label = "one point";
    single.x = {3.0};
    single.mean = {2.0};
    Series constant;
    constant.label = "constant";
    constant.mean.assign(5, 7.0);
    const std::vector<std::vector<Series>> cases = {
        {}, {allNaN}, {single}, {constant}, {band, allNaN, single}, {Series{}}};
    for (size_t k = 0; k < cases.size(); k++)
    {
        INFO("case " << k);
        const std::string png = dir + "/case" + std::to_string(k) + ".png";
        drawLinePlot("degenerate", "", "", cases[k], png, 400, 300);
        const cv::Mat img = readPng(png);
        CHECK(img.cols == 400);
        CHECK(img.rows == 300);
    }

    Series bad = full;
    bad.x = {1.0, 2.0};
    CHECK_THROWS_AS(drawLinePlot("t", "x", "y", {bad}, dir + "/bad.png"), std::invalid_argument);
    bad = full;
    bad.low = {1.0};
    bad.high = {2.0};
    CHECK_THROWS_AS(drawLinePlot("t", "x", "y", {bad}, dir + "/bad.png"), std::invalid_argument);
}

TEST_CASE("figures: an unwritable path throws naming the file", "[figures]")
{
    const std::string dir = tempDir("fig_unwritable");
    {
        std::ofstream(dir + "/file") << "not a folder";
    }
    for (const std::string& png : {dir + "/missing/dir/x.png", dir + "/file/x.png"})
    {
        INFO(png);
        CHECK_THROWS_WITH(drawMapFigure(sampleMap(), png), Catch::Matchers::Contains(png));
        CHECK_THROWS_WITH(drawLinePlot("t", "x", "y", {}, png), Catch::Matchers::Contains(png));
    }
}
