// SPDX-License-Identifier: BSD-3-Clause
/** @file Figures.h
 * @brief The paper's figures as PNG files: the map of one run at its last step (Fig. 2) and
 * line plots of per-step metrics over seeds (Fig. 3, particle count and ESS).
 *
 * Pure functions: each call writes one PNG and keeps no state. Drawing uses OpenCV, which stays
 * private to libacslam (this header does not include it). Text is drawn with a Hershey font,
 * which has ASCII glyphs only: a few common symbols (+-, ^2, deg, mu, sigma) are transliterated,
 * other non-ASCII characters become '?'.
 */
#pragma once

#include <acslam/filter/LandmarkEKF.h>
#include <acslam/filter/range_bearing.h>

#include <cstdint>
#include <string>
#include <vector>

namespace acslam
{
/** An sRGB colour. */
struct Rgb
{
    uint8_t r = 0, g = 0, b = 0;
};

/** The colours drawMapFigure uses: the paper's Fig. 2, darkened where needed on white. */
namespace colours
{
inline constexpr Rgb kTruePath{235, 40, 150};          //!< pink line
inline constexpr Rgb kEstimatedPath{120, 120, 120};    //!< gray points
inline constexpr Rgb kParticle{20, 160, 40};           //!< green circles
inline constexpr Rgb kRobot{255, 210, 0};              //!< yellow disc (dark outline)
inline constexpr Rgb kTrueLandmark{0, 0, 0};           //!< black dot ...
inline constexpr Rgb kTrueLandmarkRing{150, 90, 40};   //!< ... in a brown circle
inline constexpr Rgb kEstimatedLandmark{220, 20, 20};  //!< red 95 % ellipse
inline constexpr Rgb kSensorRay{110, 160, 240};        //!< light blue lines
inline constexpr Rgb kNote{190, 20, 20};               //!< the note's text
inline constexpr Rgb kLoopClosure{255, 127, 14};       //!< orange diamond
}  // namespace colours

/** The colour of series `i` in drawLinePlot: the 10 distinct colours of Tableau 10, then
 * they repeat (drawLinePlot draws colours 10 to 19 dashed, 20 on dotted, so that no two look
 * alike, unless a series sets its LineStyle). */
Rgb seriesColour(size_t i);

/** Colours seriesColour() gives before it repeats. */
inline constexpr size_t kSeriesColours = 10;

/** chi^2 quantile at 95 % for 2 degrees of freedom (-2 ln 0.05). */
inline constexpr double kChi2_95_2dof = 5.991464547107979;

/** A 2D confidence ellipse. */
struct EllipseAxes
{
    double major = 0;  //!< semi-major axis [m]
    double minor = 0;  //!< semi-minor axis [m]
    double angle = 0;  //!< direction of the major axis from +x [rad], in (-pi/2, pi/2]
};

/** The 95 % ellipse of a 2x2 position covariance [m^2]: semi-axes sqrt(5.991 lambda_i) along
 * its eigenvectors. The covariance is symmetrized first; negative eigenvalues (round-off)
 * count as 0. */
EllipseAxes ellipse95(const Matrix2& cov);

/** Everything Fig. 2 shows for one method at the last step, in the filter's world frame. Points
 * with a non-finite coordinate are skipped. */
struct MapFigure
{
    std::string title;  //!< e.g. "ACSLAM, paper-world, seed 1"
    /** True robot path, a pink line (may be empty); a NaN pose (a step without truth) breaks
     * it. */
    std::vector<TPose2D> truePath;
    /** Best particle's estimate per step: gray points, or a thin gray line where the points
     * would overlap (long runs). */
    std::vector<TPose2D> estimatedPath;
    std::string estimatedPathLabel = "estimated path (best particle)";  //!< its legend text
    std::vector<TPose2D> particles;  //!< particle poses at the last step (may be empty)
    TPose2D robot;  //!< true pose at the last step (the estimate when there is no truth)
    std::vector<Vector2> trueLandmarks;        //!< [m] (may be empty)
    std::vector<Landmark> estimatedLandmarks;  //!< drawn with their 95 % ellipses
    /** End points [m] of the last step's rays (laser hits or landmark measurements), drawn as
     * lines from `robot`. */
    std::vector<Vector2> sensorRays;
    /** Where loops closed: the estimate [m] at each step in which a particle closed one. */
    std::vector<Vector2> loopClosures;
    std::string note;  //!< e.g. "odometry only", drawn under the legend (word-wrapped) if set
};

/** The part of the world [m] a map figure frames: the run (true and estimated paths,
 * particles, robot) and the estimated map (landmark means, with their 95 % ellipses unless an
 * ellipse is larger than a quarter of the rest), plus a 6 % margin (a single point: 1 m
 * around it). True landmarks and sensor rays do not widen it: a run in a small part of a
 * large world fills the figure, and what lies outside is cut off (and counted). */
struct MapFrame
{
    double minX = 0, maxX = 0, minY = 0, maxY = 0;  //!< [m]
};
MapFrame mapFrame(const MapFigure& f);

/** Where drawMapFigure puts things: world [m] to image [px], equal scale on both axes, y up. */
struct MapView
{
    int widthPx = 0, heightPx = 0;        //!< whole image [px]
    int left = 0, top = 0;                //!< map area's top-left corner in the image [px]
    int mapWidthPx = 0, mapHeightPx = 0;  //!< map area [px]
    double minX = 0, maxY = 0;  //!< world coordinates of the map area's top-left corner [m]
    double pxPerMetre = 1;      //!< scale [px/m]
    /** True landmarks outside the map area (mapFrame() leaves them out); drawMapFigure says
     * how many in a note under the map's lower left corner (heightPx has a row for it). */
    size_t trueLandmarksOutside = 0;

    /** Image coordinates (column, row) [px] of world point (x, y) [m]. */
    Vector2 toPixel(double x, double y) const
    {
        return {left + (x - minX) * pxPerMetre, top + (maxY - y) * pxPerMetre};
    }
};

/** The layout drawMapFigure uses for `f`: mapFrame(f), a map area as wide as the image minus
 * the side panel (legend, scale bar, note), and a height [px] from the frame's aspect ratio,
 * within [0.45, 1.4] x the map width and at least the panel's height (the frame grows in the
 * short direction then). Throws std::invalid_argument below 200 px. */
MapView mapView(const MapFigure& f, int widthPx = 900);

/** Draws `f` (Fig. 2) into a PNG `widthPx` wide (height from mapView): rays, true landmarks,
 * true path, estimated path, estimated landmarks (95 % ellipses, at least 4 px), robot (with a
 * heading tick), particles, in that order, clipped to the map area; under its lower left
 * corner, when some true landmarks lie outside it, how many ("12 of 134 true landmarks
 * outside the frame"); the title above; right of the map, outside it, a legend of the symbols
 * present with counts, a scale bar (1, 2, 5 x 10^k m) and the note. Throws std::runtime_error
 * naming the file if it cannot be written (folders are not created). */
void drawMapFigure(const MapFigure& f, const std::string& pngPath, int widthPx = 900);

/** The pattern of a line plot's curve. */
enum class LineStyle
{
    Auto,  //!< by its colour index: solid, 10 to 19 dashed, from 20 on dotted
    Solid,
    Dashed,
    Dotted
};

/** One curve of a line plot, e.g. a method's mean over seeds per step with a band. */
struct Series
{
    std::string label;         //!< legend text
    std::vector<double> x;     //!< abscissae, or empty for 0, 1, 2, ...
    std::vector<double> mean;  //!< the curve; NaN leaves a gap
    std::vector<double> low;   //!< band's lower edge (same size as mean), or empty: no band
    std::vector<double> high;  //!< band's upper edge (same size as mean), or empty: no band
    /** What the band is, e.g. "min..max over 5 seeds" or "+-1 std over 5 seeds". When all
     * series with a band say the same, the legend says it once ("shaded: ..."), otherwise
     * after each label. */
    std::string bandLabel;
    /** Text beside each point (same size as mean, "" for none), e.g. the particle count N of
     * each point of an accuracy-against-CPU curve; or empty: none. */
    std::vector<std::string> pointLabels;
    /** Its colour, seriesColour(colour); or -1: its position among the series (the default),
     * e.g. two series of one method (its error and its 2 sigma) in the same colour. */
    int colour = -1;
    LineStyle style = LineStyle::Auto;  //!< its curve's (and legend swatch's) pattern
};

/** How an axis maps values to positions. */
enum class AxisScale
{
    Linear,
    Log  //!< log10 of the value; ticks and labels are the values (0.01, 0.1, 1, 10)
};

/** An axis of drawLinePlot: its range, tick positions (in values, not logarithms) and labels. */
struct AxisTicks
{
    double lo = 0, hi = 1;  //!< range [value]
    std::vector<double> at;
    std::vector<std::string> labels;
};

/** The ticks of a log axis over [lo, hi] (0 < lo <= hi): the decades 10^k in range (every
 * n-th, when more than `target`), or, when fewer than 3 decades fall in range, 1, 2, 5 x 10^k
 * (then 1, 2, 3, 5, then every integer multiple; within a factor of about 1.3, the linear
 * ticks of the range). Labels are plain
 * numbers ("0.01", "0.2", "1", "50", "1000"), with an exponent only beyond 10^-4 .. 10^6
 * ("1e-05", "1e+07"). The range is widened by 5 % of its log span on both sides (a single
 * value: a factor 2). */
AxisTicks logAxisTicks(double lo, double hi, int target = 6);

/** Draws a line plot into a PNG of exactly widthPx x heightPx: title, axes with "nice" ticks
 * (1, 2, 5 x 10^k; on a log axis, logAxisTicks()) and numbers, light grid, axis labels, the
 * bands shaded under the curves (alpha 0.2, fainter as more bands overlap), and a legend to
 * the right of the plot area, so that it never hides data. Curves and bands are clipped to
 * the plot frame. A linear y axis starts at 0 when all values are >= 0 and the smallest is
 * below half the largest. A NaN in x or mean breaks the curve, a NaN in low or high breaks
 * the band; on a log axis so do values <= 0 (a band edge <= 0 runs off the bottom).
 *
 * A series of few points (at most 30) marks each point, with its pointLabels beside them; a
 * series of isolated points (e.g. a method's single result) is drawn as markers with their
 * band as error bars, moved apart sideways (a marker width each) where they would cover each
 * other; a point between two gaps of a curve is a dot. A series of more points than half the
 * image's width in pixels (e.g. the particle count of every step of a long run) is drawn
 * binned, about three pixel columns per bin of equal counts of consecutive points: each
 * bin's mean, with the lowest and highest of its band (without a band: of its points) shaded
 * ("min..max per 3 pixel columns"), so that a series that jumps from step to step stays a
 * line instead of filling an area. Series i is drawn in seriesColour(i) unless its `colour`
 * says otherwise; with LineStyle::Auto, colours 10 to 19 are dashed, from 20 on dotted (the
 * colours repeat).
 *
 * A log y axis with `yLogFloor` > 0 goes no lower than it (when the data reach above it):
 * curves and bands below it run off the bottom of the plot frame, e.g. a filter's 2 sigma
 * collapsing to 1e-8 m, which would otherwise squash every other curve into one decade.
 *
 * Throws std::invalid_argument when a series' sizes disagree and std::runtime_error naming
 * the file if it cannot be written. */
void drawLinePlot(const std::string& title, const std::string& xLabel, const std::string& yLabel,
                  const std::vector<Series>& series, const std::string& pngPath, int widthPx = 900,
                  int heightPx = 500, AxisScale xScale = AxisScale::Linear,
                  AxisScale yScale = AxisScale::Linear, double yLogFloor = 0);

}  // namespace acslam
