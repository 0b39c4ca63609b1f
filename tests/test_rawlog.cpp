// SPDX-License-Identifier: BSD-3-Clause
/** @file test_rawlog.cpp
 * @brief Rawlog layouts give the same steps; bad rawlogs give errors naming file and entry.
 */
#include <acslam/data/RawlogReader.h>
#include <mrpt/poses/CPose2D.h>
#include <mrpt/poses/CPosePDF.h>

#include <cmath>
#include <fstream>
#include <limits>

#include "rawlog_fixtures.h"
#include "test_common.h"

using namespace acslam;
using namespace acslam::test;
using mrpt::serialization::CSerializable;

namespace
{
mrpt::poses::CPose2D meanOf(const Step& s)
{
    return s.action->getBestMovementEstimation()->poseChange->getMeanVal();
}
void checkSameMeasurements(const Step& a, const Step& b)
{
    const auto oa = a.frame->getObservationByClass<mrpt::obs::CObservationBearingRange>();
    const auto ob = b.frame->getObservationByClass<mrpt::obs::CObservationBearingRange>();
    REQUIRE(oa);
    REQUIRE(ob);
    REQUIRE(oa->sensedData.size() == ob->sensedData.size());
    for (size_t i = 0; i < oa->sensedData.size(); i++)
    {
        CHECK(oa->sensedData[i].range == ob->sensedData[i].range);
        CHECK(oa->sensedData[i].yaw == ob->sensedData[i].yaw);
        CHECK(oa->sensedData[i].landmarkID == ob->sensedData[i].landmarkID);
    }
}
std::string errorOf(const std::string& path)
{
    try
    {
        readRawlog(path);
    }
    catch (const std::exception& e)
    {
        return e.what();
    }
    return "";
}
}  // namespace

TEST_CASE("kf-slam_demo (SF first): one step per frame, step 0 without odometry", "[rawlog]")
{
    requireDemoDataset();
    const Rawlog log = readRawlog(kDemoRawlog);
    CHECK(log.layout == RawlogLayout::SensoryFrameFirst);
    CHECK(log.entries == 500);
    REQUIRE(log.steps.size() == 250);  // = ground-truth rows: MRPT's reader gives 249
    CHECK(log.measurements == 3607);
    CHECK(!log.steps[0].action);
    for (size_t k = 1; k < log.steps.size(); k++) CHECK(log.steps[k].action);
    CHECK(log.steps[1].entry == 2);
}

TEST_CASE("action-first and observation-only rawlogs give the same steps", "[rawlog]")
{
    requireDemoDataset();
    const Rawlog sfFirst = readRawlog(kDemoRawlog);
    const std::string dir = tempDir("layouts");

    // Action first: ACT0 SF1 ACT1 SF2 ... (the demo without its leading frame).
    std::vector<CSerializable::Ptr> actionFirst;
    // Observation only: cumulative odometry then the bearing-range observation, per step.
    std::vector<CSerializable::Ptr> obsOnly;
    mrpt::poses::CPose2D odo;
    for (size_t k = 0; k < sfFirst.steps.size(); k++)
    {
        const Step& s = sfFirst.steps[k];
        if (k > 0)
        {
            actionFirst.push_back(s.action);
            actionFirst.push_back(s.frame);
            odo = odo + meanOf(s);
        }
        auto o = mrpt::obs::CObservationOdometry::Create();
        o->odometry = odo;
        obsOnly.push_back(o);
        obsOnly.push_back(s.frame->getObservationByClass<mrpt::obs::CObservationBearingRange>());
    }
    writeRawlog(dir + "/action_first.rawlog", actionFirst);
    writeRawlog(dir + "/obs_only.rawlog", obsOnly);

    const Rawlog af = readRawlog(dir + "/action_first.rawlog");
    CHECK(af.layout == RawlogLayout::ActionFirst);
    REQUIRE(af.steps.size() == sfFirst.steps.size() - 1);
    for (size_t k = 0; k < af.steps.size(); k++)
    {
        REQUIRE(af.steps[k].action);
        const auto a = meanOf(af.steps[k]), b = meanOf(sfFirst.steps[k + 1]);
        CHECK(a.x() == b.x());
        CHECK(a.phi() == b.phi());
        checkSameMeasurements(af.steps[k], sfFirst.steps[k + 1]);
    }

    const Rawlog oo = readRawlog(dir + "/obs_only.rawlog");
    CHECK(oo.layout == RawlogLayout::ObservationOnly);
    REQUIRE(oo.steps.size() == sfFirst.steps.size());
    CHECK(!oo.steps[0].action);
    CHECK(oo.measurements == sfFirst.measurements);
    for (size_t k = 1; k < oo.steps.size(); k++)
    {
        REQUIRE(oo.steps[k].action);
        const auto a = meanOf(oo.steps[k]), b = meanOf(sfFirst.steps[k]);
        CHECK(a.x() == Approx(b.x()).margin(1e-9));
        CHECK(a.y() == Approx(b.y()).margin(1e-9));
        CHECK(a.phi() == Approx(b.phi()).margin(1e-9));
        checkSameMeasurements(oo.steps[k], sfFirst.steps[k]);
    }
}

TEST_CASE("bad rawlogs: errors name the file and the entry", "[rawlog][bad-input]")
{
    const std::string dir = tempDir("bad_rawlogs");
    const auto br = bearingRange({{2.0f, 0.1f}});
    const auto act = odometry(0.1, 0, 0);

    SECTION("missing file")
    {
        const std::string e = errorOf(dir + "/nope.rawlog");
        CHECK(contains(e, dir + "/nope.rawlog"));
        CHECK(contains(e, "no such file"));
    }
    SECTION("not a rawlog")
    {
        std::ofstream(dir + "/text.rawlog") << "this is not a rawlog\n";
        const std::string e = errorOf(dir + "/text.rawlog");
        CHECK(contains(e, "text.rawlog: entry 0"));
        CHECK(contains(e, "not an MRPT rawlog"));
    }
    SECTION("truncated file")
    {
        writeRawlog(dir + "/full.rawlog", {act, frameOf(br), act, frameOf(br), act, frameOf(br)});
        std::ifstream in(dir + "/full.rawlog", std::ios::binary);
        std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        std::ofstream(dir + "/cut.rawlog", std::ios::binary) << bytes.substr(0, bytes.size() - 9);
        const std::string e = errorOf(dir + "/cut.rawlog");
        CHECK(contains(e, "cut.rawlog: entry 5"));
    }
    SECTION("no odometry")
    {
        writeRawlog(dir + "/no_odo.rawlog", {frameOf(br), frameOf(br)});
        CHECK(contains(errorOf(dir + "/no_odo.rawlog"), "no odometry"));
    }
    SECTION("no bearing-range observations")
    {
        auto odoObs = mrpt::obs::CObservationOdometry::Create();
        writeRawlog(dir + "/no_br.rawlog", {act, frameOf(odoObs), act, frameOf(odoObs)});
        CHECK(contains(errorOf(dir + "/no_br.rawlog"), "no CObservationBearingRange"));
    }
    SECTION("every measurement invalid")
    {
        writeRawlog(dir + "/allbad.rawlog", {act, frameOf(bearingRange({{-1.0f, 0.1f}}))});
        CHECK(contains(errorOf(dir + "/allbad.rawlog"),
                       "allbad.rawlog: every bearing-range measurement is invalid (1 NaN"));
    }
    SECTION("wrong class")
    {
        auto pose = std::make_shared<mrpt::poses::CPose2D>(1, 2, 3);
        writeRawlog(dir + "/pose.rawlog", {act, frameOf(br), pose});
        const std::string e = errorOf(dir + "/pose.rawlog");
        CHECK(contains(e, "pose.rawlog: entry 2: unexpected class mrpt::poses::CPose2D"));
    }
    SECTION("two actions in a row")
    {
        writeRawlog(dir + "/two.rawlog", {act, act, frameOf(br)});
        CHECK(contains(errorOf(dir + "/two.rawlog"), "entry 1: two actions"));
    }
    SECTION("non-finite odometry")
    {
        writeRawlog(dir + "/inf.rawlog",
                    {odometry(std::numeric_limits<double>::infinity(), 0, 0), frameOf(br)});
        INFO(errorOf(dir + "/inf.rawlog"));
        CHECK(contains(errorOf(dir + "/inf.rawlog"), "entry 0: odometry increment is not finite"));
    }
}

TEST_CASE("Invalid measurements are removed from a rawlog and counted")
{
    const std::string dir = tempDir("acslam_rawlog_invalid");
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const float inf = std::numeric_limits<float>::infinity();
    // Limits: 10 m (noise 0.01 m), 180 deg field of view (noise 0.002 rad).
    auto obs = bearingRange({{2.0f, 0.1f},
                             {nan, 0.1f},        // NaN range
                             {3.0f, inf},        // infinite bearing
                             {-1.0f, 0.1f},      // negative range
                             {0.0f, 0.1f},       // zero range
                             {10.2f, 0.0f},      // 20 sigma beyond the maximum
                             {10.04f, 0.0f},     // 4 sigma beyond: noise, kept
                             {4.0f, 1.7f},       // 129 sigma outside the field of view
                             {4.0f, -1.575f}});  // 2 sigma outside: noise, kept
    obs->fieldOfView_yaw = static_cast<float>(M_PI);
    writeRawlog(dir + "/mixed.rawlog", {odometry(1, 0, 0), frameOf(obs)});
    const Rawlog log = readRawlog(dir + "/mixed.rawlog");
    CHECK(log.invalid_measurements == 6);
    CHECK(log.measurements == 3);
    const auto kept =
        log.steps.at(0).frame->getObservationByClass<mrpt::obs::CObservationBearingRange>();
    REQUIRE(kept->sensedData.size() == 3);
    CHECK(kept->sensedData[0].range == 2.0f);
    CHECK(kept->sensedData[1].range == 10.04f);
    CHECK(kept->sensedData[2].yaw == -1.575f);
}

TEST_CASE("corrupt rawlogs found by fuzzing are errors naming the entry and never crashes",
          "[rawlog][bad-input]")
{
    // Each crashed MRPT 2.5.8's deserializer, exhausted memory or loaded an invalid bool or enum
    // before the reader deserialized in a child process and checked the raw bytes.
    struct Case
    {
        const char* file;
        const char* message;
    };
    std::vector<Case> cases = {
        // "crashed on it (signal 11)"; under AddressSanitizer the child reports and exits:
        // "failed on it (exit status 1)".
        {"null-pose-change.rawlog",
         "null-pose-change.rawlog: entry 1: corrupt entry: MRPT's deserializer "},
        {"huge-matrix.rawlog", "huge-matrix.rawlog: entry 1: corrupt entry: MRPT's deserializer "},
        {"corrupt-bool.rawlog",
         "entry 3: bearing-range observation with a corrupt validCovariances"},
        {"corrupt-enum.rawlog",
         "entry 2: odometry action with an unknown motion model (1936674883)"},
        {"abstract-class.rawlog", "entry 3: empty entry (a null or abstract object)"},
        {"null-observation.rawlog", "entry 2: sensory frame with an empty (null) observation"}};
#if !defined(__SANITIZE_ADDRESS__)
    // AddressSanitizer reserves terabytes of address space: no limit for the child there.
    cases.push_back({"huge-action-count.rawlog",
                     "entry 3: corrupt entry: deserializing it needs more memory than the file"});
#endif
    for (const Case& c : cases)
    {
        INFO(c.file);
        const std::string e =
            errorOf(std::string(ACSLAM_SOURCE_DIR) + "/tests/data/corrupt/" + c.file);
        CHECK(contains(e, c.message));
    }
}
