// SPDX-License-Identifier: BSD-3-Clause
/** @file test_equivalence.cpp
 * @brief Golden records, and SharedLandmarkMap against brute force. Golden records: each algorithm
 * on a fixed seed reproduces, bit for bit, the trajectory and final landmark count recorded in
 * tests/data/golden_<dataset>_<algorithm>.txt. They guard every change that must not change
 * what the filter computes: speed-ups (spatial gating, copy-on-write maps, 3c728ed), refactors
 * (the one update loop of 2fc5bd8), new options that are off by default.
 *
 * Equality criterion: bit equality of every x, y, phi (written with %.17g, which round-trips a
 * double exactly) and equality of the landmark count. Such changes alter which landmarks are
 * evaluated and how state is stored, never the arithmetic on the evaluated ones nor its order,
 * so any difference is a bug, not rounding.
 *
 * When the records may be re-recorded: only in a commit whose purpose is to change the filter's
 * output under the options these tests use (the defaults or preset Paper), which says so in its
 * message with the figures that moved (as d4b25dc, the pose estimate, and 332d0f2, the resampling
 * defaults, did), never to make a refactor or a speed-up pass. Then:
 * ACSLAM_UPDATE_GOLDEN=1 acslam_tests "golden*", and review the diff of tests/data/.
 */
#include <acslam/data/RawlogReader.h>
#include <acslam/evaluation/SlamRun.h>
#include <acslam/filter/SharedLandmarkMap.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "test_common.h"

using namespace acslam;
using namespace acslam::test;

namespace
{
/** What a golden file holds. */
struct Golden
{
    size_t landmarks = 0;
    std::vector<TPose2D> path;
};

std::string goldenPath(const std::string& dataset, Algorithm a, Preset preset)
{
    return std::string(ACSLAM_SOURCE_DIR) + "/tests/data/golden_" + dataset + "_" +
           mrpt::typemeta::TEnumType<Algorithm>::value2name(a) +
           (preset == Preset::Paper ? "-Paper" : "") + ".txt";
}

void writeGolden(const std::string& path, const Golden& g)
{
    std::ofstream f(path);
    f << "# acslam golden record (tests/test_equivalence.cpp): final landmark count, then the\n"
         "# estimated pose x y phi [m, m, rad] of every step, %.17g\n";
    f << "landmarks " << g.landmarks << "\n";
    char buf[128];
    for (const TPose2D& p : g.path)
    {
        std::snprintf(buf, sizeof(buf), "%.17g %.17g %.17g\n", p.x, p.y, p.phi);
        f << buf;
    }
}

Golden readGolden(const std::string& path)
{
    std::ifstream f(path);
    Golden g;
    std::string line;
    while (std::getline(f, line))
    {
        if (line.empty() || line[0] == '#') continue;
        if (line.rfind("landmarks ", 0) == 0)
        {
            g.landmarks = std::stoul(line.substr(10));
            continue;
        }
        const char* s = line.c_str();
        char* end = nullptr;
        TPose2D p;
        p.x = std::strtod(s, &end);
        p.y = std::strtod(end, &end);
        p.phi = std::strtod(end, &end);
        g.path.push_back(p);
    }
    return g;
}

Golden run(const Rawlog& log, Algorithm a, Preset preset, bool ids)
{
    SlamConfig c;
    c.slam.algorithm = a;
    c.slam.applyPreset(preset);
    c.slam.use_landmark_ids = ids;
    // The records are of the filter without loop closure (a change of behaviour, not of speed).
    c.slam.closure.mode = LoopClosureMode::None;
    c.run.random_seed = 7;
    const SlamResult r = runSlam(c, log, {});
    Golden g;
    g.landmarks = r.landmarks.size();
    for (const StepRecord& s : r.steps) g.path.push_back(s.pose);
    return g;
}

void checkGolden(const std::string& rawlog, const std::string& dataset, bool ids)
{
    const Rawlog log = readRawlog(rawlog);
    const bool update = std::getenv("ACSLAM_UPDATE_GOLDEN") != nullptr;
    // ACSLAM's Paper preset is the ACSLAM of the records made before the accuracy work.
    for (const auto& [a, preset] : {std::pair{Algorithm::FastSLAM1, Preset::None},
                                    {Algorithm::FastSLAM2, Preset::None},
                                    {Algorithm::CESLAM, Preset::None},
                                    {Algorithm::ACSLAM, Preset::None},
                                    {Algorithm::ACSLAM, Preset::Paper}})
    {
        const std::string path = goldenPath(dataset, a, preset);
        INFO(path);
        const Golden now = run(log, a, preset, ids);
        if (update) writeGolden(path, now);
        const Golden ref = readGolden(path);
        REQUIRE(ref.path.size() == now.path.size());
        CHECK(ref.landmarks == now.landmarks);
        size_t firstDiff = now.path.size();
        for (size_t k = 0; k < now.path.size() && firstDiff == now.path.size(); k++)
            if (ref.path[k].x != now.path[k].x || ref.path[k].y != now.path[k].y ||
                ref.path[k].phi != now.path[k].phi)
                firstDiff = k;
        INFO("first differing step " << firstDiff);
        CHECK(firstDiff == now.path.size());
    }
}
}  // namespace

TEST_CASE("golden: kf-slam_demo without IDs, all four algorithms, bit-equal", "[golden]")
{
    requireDemoDataset();
    checkGolden(kDemoRawlog, "kf-slam-demo", false);
}

TEST_CASE("golden: kf-slam_demo with known IDs, all four algorithms, bit-equal", "[golden]")
{
    requireDemoDataset();
    checkGolden(kDemoRawlog, "kf-slam-demo-ids", true);
}

TEST_CASE("golden: paper-world, all four algorithms, bit-equal", "[golden]")
{
    checkGolden(std::string(ACSLAM_SOURCE_DIR) + "/datasets/paper-world.rawlog", "paper-world",
                false);
}

namespace
{
Landmark randomLandmark(mrpt::random::CRandomGenerator& rng, double half)
{
    Landmark lm;
    lm.mean = {rng.drawUniform(-half, half), rng.drawUniform(-half, half)};
    const double s = std::pow(10.0, rng.drawUniform(-3.0, 0.5));  // 1 mm .. 3 m
    lm.cov << s * s, 0.3 * s * s, 0.3 * s * s, 2 * s * s;
    return lm;
}
}  // namespace

TEST_CASE("SharedLandmarkMap: copies share chunks until written, then differ", "[map]")
{
    mrpt::random::CRandomGenerator rng(5);
    SharedLandmarkMap a;
    a.setCellSize(1.0);
    for (int i = 0; i < 200; i++) a.push_back(randomLandmark(rng, 20));
    SharedLandmarkMap b = a;
    b.modify(17, [](Landmark& lm) { lm.mean[0] += 5; });
    b.push_back(randomLandmark(rng, 20));
    REQUIRE(a.size() == 200);
    REQUIRE(b.size() == 201);
    CHECK(b[17].mean[0] == a[17].mean[0] + 5);
    for (size_t i = 0; i < a.size(); i++)
        if (i != 17) CHECK(a[i].mean == b[i].mean);
    const std::vector<Landmark> v = b.toVector();
    CHECK(v.size() == 201);
    CHECK(v[17].mean == b[17].mean);
    SharedLandmarkMap c = std::move(b);
    CHECK(c.size() == 201);
    CHECK(b.empty());  // NOLINT: moved-from is empty by contract
}

TEST_CASE("SharedLandmarkMap: candidatesNear equals brute force, after moves and copies", "[map]")
{
    mrpt::random::CRandomGenerator rng(9);
    SharedLandmarkMap map;
    for (int i = 0; i < 50; i++) map.push_back(randomLandmark(rng, 30));
    map.setCellSize(2.0);  // files the landmarks pushed before
    for (int i = 0; i < 1500; i++) map.push_back(randomLandmark(rng, 30));
    SharedLandmarkMap copy = map;
    for (int k = 0; k < 3000; k++)  // moves across cells and tiers, some in the shared copy
    {
        SharedLandmarkMap& m = k % 3 ? map : copy;
        const size_t i = rng.drawUniform32bit() % m.size();
        m.modify(i,
                 [&](Landmark& lm)
                 {
                     lm.mean += Vector2(rng.drawGaussian1D(0, 1.5), rng.drawGaussian1D(0, 1.5));
                     lm.cov *= rng.drawUniform(0.2, 1.5);
                 });
    }
    for (const SharedLandmarkMap* m : {&map, &copy})
        for (int q = 0; q < 200; q++)
        {
            const double cx = rng.drawUniform(-35, 35), cy = rng.drawUniform(-35, 35);
            std::array<double, SharedLandmarkMap::kTiers> radius{};
            for (double& r : radius) r = rng.drawUniform(0.0, 8.0);
            if (q % 50 == 0) radius[SharedLandmarkMap::kTiers - 1] = 1e300;  // whole tier
            std::vector<uint32_t> got, want;
            m->candidatesNear(cx, cy, radius, got);
            for (size_t i = 0; i < m->size(); i++)
            {
                const Landmark& lm = (*m)[i];
                const int t = SharedLandmarkMap::tierOf(lm.cov);
                CHECK(eigenvalueBound(lm.cov) <= m->tierBound(t));
                if ((lm.mean - Vector2(cx, cy)).norm() <= radius[t])
                    want.push_back(static_cast<uint32_t>(i));
            }
            INFO("query " << q);
            CHECK(got == want);
        }
}

TEST_CASE("SharedLandmarkMap: eraseByMovingLast keeps contents and grid equal to a plain vector",
          "[map]")
{
    mrpt::random::CRandomGenerator rng(21);
    SharedLandmarkMap map;
    map.setCellSize(2.0);
    std::vector<Landmark> ref;
    for (int i = 0; i < 300; i++)
    {
        ref.push_back(randomLandmark(rng, 30));
        map.push_back(ref.back());
    }
    // Random disc queries of `m` find what a scan of `r` finds.
    const auto checkQueries = [&](const SharedLandmarkMap& m, const std::vector<Landmark>& r)
    {
        for (int q = 0; q < 100; q++)
        {
            const double cx = rng.drawUniform(-35, 35), cy = rng.drawUniform(-35, 35);
            std::array<double, SharedLandmarkMap::kTiers> radius{};
            radius.fill(rng.drawUniform(0.0, 8.0));
            std::vector<uint32_t> got, want;
            m.candidatesNear(cx, cy, radius, got);
            for (size_t i = 0; i < r.size(); i++)
                if ((r[i].mean - Vector2(cx, cy)).norm() <= radius[0])
                    want.push_back(static_cast<uint32_t>(i));
            CHECK(got == want);
        }
    };
    const SharedLandmarkMap before = map;  // shares chunks: erasing must not touch it
    const std::vector<Landmark> refBefore = ref;
    for (int k = 0; k < 400; k++)
    {
        if (k % 3 == 0 || ref.empty())
        {
            ref.push_back(randomLandmark(rng, 30));
            map.push_back(ref.back());
            continue;
        }
        const size_t i = rng.drawUniform32bit() % ref.size();
        ref[i] = ref.back();
        ref.pop_back();
        map.eraseByMovingLast(i);
    }
    REQUIRE(map.size() == ref.size());
    for (size_t i = 0; i < ref.size(); i++) REQUIRE(map[i].mean == ref[i].mean);
    // The copy kept its own contents and grid, though it shared every chunk the erasures wrote.
    REQUIRE(before.size() == refBefore.size());
    for (size_t i = 0; i < refBefore.size(); i++)
    {
        REQUIRE(before[i].mean == refBefore[i].mean);
        REQUIRE(before[i].cov == refBefore[i].cov);
    }
    checkQueries(before, refBefore);
    checkQueries(map, ref);
    while (!ref.empty())
    {
        map.eraseByMovingLast(0);
        ref[0] = ref.back();
        ref.pop_back();
    }
    CHECK(map.empty());
    std::vector<uint32_t> none;
    map.candidatesNear(0, 0, std::array<double, SharedLandmarkMap::kTiers>{}, none);
    CHECK(none.empty());
}
