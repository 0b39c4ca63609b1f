// SPDX-License-Identifier: BSD-3-Clause
/** @file RawlogReader.cpp
 * @brief Rawlog to steps, for all three layouts, with validation that names the entry.
 */
#include <acslam/data/RawlogReader.h>
#include <acslam/filter/range_bearing.h>
#include <mrpt/io/CFileGZInputStream.h>
#include <mrpt/obs/CActionRobotMovement2D.h>
#include <mrpt/obs/CObservationBearingRange.h>
#include <mrpt/obs/CObservationOdometry.h>
#include <mrpt/poses/CPosePDF.h>
#include <mrpt/serialization/CArchive.h>
#include <mrpt/system/filesystem.h>

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>
#include <algorithm>

#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <stdexcept>

namespace acslam
{
using namespace mrpt::obs;

std::string toString(RawlogLayout layout)
{
    switch (layout)
    {
        case RawlogLayout::SensoryFrameFirst:
            return "SensoryFrameFirst";
        case RawlogLayout::ActionFirst:
            return "ActionFirst";
        case RawlogLayout::ObservationOnly:
            return "ObservationOnly";
    }
    return "?";
}

namespace
{
/** Builds the error "FILE: entry N: what". */
struct EntryError
{
    const std::string& path;
    size_t entry;
    [[noreturn]] void operator()(const std::string& what) const
    {
        throw std::runtime_error(path + ": entry " + std::to_string(entry) + ": " + what);
    }
};

/** The raw bytes of a deserialized field, so that a corrupt bool or enum can be checked
 * without loading an invalid value (undefined behaviour). */
template <class T>
int64_t rawValue(const T& field)
{
    static_assert(sizeof(T) <= sizeof(int64_t));
    if constexpr (sizeof(T) == 1)
    {
        uint8_t v = 0;
        std::memcpy(&v, &field, 1);
        return v;
    }
    else
    {
        int32_t v = 0;
        static_assert(sizeof(T) == sizeof(int32_t));
        std::memcpy(&v, &field, sizeof v);
        return v;
    }
}

/** removeInvalidMeasurements(), its errors naming the entry. */
size_t strip(CObservationBearingRange& obs, const EntryError& fail)
{
    try
    {
        return removeInvalidMeasurements(obs);
    }
    catch (const std::exception& e)
    {
        fail(e.what());
    }
}

/** Validates the odometry of an action; false if it has none. */
bool checkAction(const CActionCollection& acts, const EntryError& fail)
{
    for (const auto& a : acts)
        if (!a.get()) fail("action collection with an empty (null) action");
    const auto odo = acts.getActionByClass<CActionRobotMovement2D>();
    if (!odo) return false;
    const int64_t model = rawValue(odo->motionModelConfiguration.modelSelection);
    if (model != CActionRobotMovement2D::mmGaussian && model != CActionRobotMovement2D::mmThrun)
        fail("odometry action with an unknown motion model (" + std::to_string(model) + ")");
    const int64_t method = rawValue(odo->estimationMethod);
    if (method != CActionRobotMovement2D::emOdometry &&
        method != CActionRobotMovement2D::emScan2DMatching)
        fail("odometry action with an unknown estimation method (" + std::to_string(method) + ")");
    if (!odo->poseChange) fail("odometry action without a pose change");
    const auto m = odo->poseChange->getMeanVal();
    const auto& r = odo->rawOdometryIncrementReading;
    if (!std::isfinite(m.x()) || !std::isfinite(m.y()) || !std::isfinite(m.phi()) ||
        !std::isfinite(r.x()) || !std::isfinite(r.y()) || !std::isfinite(r.phi()))
        fail("odometry increment is not finite");
    return true;
}

#if defined(__SANITIZE_ADDRESS__)
constexpr bool kAddressSanitizer = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kAddressSanitizer = true;
#else
constexpr bool kAddressSanitizer = false;
#endif
#else
constexpr bool kAddressSanitizer = false;
#endif

/** MRPT 2.5.8's deserializers trust the file: fuzzing found a null dereference in
 * CActionRobotMovement2D (a pose change of the wrong class), a null write in CMatrixD (an
 * absurd size whose allocation fails) and a CActionCollection that claims billions of actions
 * and fills all memory. So every object is first deserialized in a child process whose address
 * space is limited (except under AddressSanitizer, which reserves terabytes); a crash or the
 * limit there becomes an error naming the entry, and the parent reads only files that passed. A
 * failure of fork() skips the check. */
void probeInChild(const std::string& path)
{
    int fds[2];
    if (pipe(fds) != 0) return;
    const pid_t pid = fork();
    if (pid < 0)
    {
        close(fds[0]), close(fds[1]);
        return;
    }
    if (pid == 0)
    {
        close(fds[0]);
        if (!kAddressSanitizer)
        {
            std::error_code ec;
            const auto size = std::filesystem::file_size(path, ec);
            size_t pages = 0;
            std::ifstream("/proc/self/statm") >> pages;
            const rlim_t limit = static_cast<rlim_t>(pages) * sysconf(_SC_PAGESIZE) +
                                 (rlim_t(2) << 30) + 64 * static_cast<rlim_t>(ec ? 0 : size);
            const rlimit r{limit, limit};
            setrlimit(RLIMIT_AS, &r);
        }
        uint64_t done = 0;
        int status = 0;
        try
        {
            mrpt::io::CFileGZInputStream file(path);
            auto in = mrpt::serialization::archiveFrom(file);
            for (;; done++)
            {
                in.ReadObject();
                if (write(fds[1], &done, sizeof done) != sizeof done) break;
            }
        }
        catch (const std::bad_alloc&)
        {
            status = 3;
        }
        catch (...)
        {  // EOF, truncation, corruption: the parent's own read reports it
        }
        close(fds[1]);
        _exit(status);
    }
    close(fds[1]);
    uint64_t last = 0, v = 0;
    bool any = false;
    ssize_t n;
    while ((n = read(fds[0], &v, sizeof v)) == sizeof v) last = v, any = true;
    close(fds[0]);
    int wstatus = 0;
    while (waitpid(pid, &wstatus, 0) < 0 && errno == EINTR)
    {
    }
    const size_t entry = any ? last + 1 : 0;  // the one being read when it stopped
    const EntryError fail{path, entry};
    if (WIFSIGNALED(wstatus))
        fail("corrupt entry: MRPT's deserializer crashed on it (signal " +
             std::to_string(WTERMSIG(wstatus)) + ")");
    if (WIFEXITED(wstatus) && WEXITSTATUS(wstatus) == 3)
        fail("corrupt entry: deserializing it needs more memory than the file can justify");
    if (WIFEXITED(wstatus) && WEXITSTATUS(wstatus) != 0)
        fail("corrupt entry: MRPT's deserializer failed on it (exit status " +
             std::to_string(WEXITSTATUS(wstatus)) + ")");
}

/** The bearing-range observation of a frame, for its timestamp; null if none. */
CObservationBearingRange::Ptr bearingRangeOf(const CSensoryFrame& sf)
{
    return sf.getObservationByClass<CObservationBearingRange>();
}
}  // namespace

size_t removeInvalidMeasurements(CObservationBearingRange& obs)
{
    if (rawValue(obs.validCovariances) > 1)  // a corrupt byte: not a bool
        throw std::invalid_argument("bearing-range observation with a corrupt validCovariances");
    SensorLimits limits;
    limits.maxRange = obs.maxSensorDistance;
    limits.halfFov = 0.5 * obs.fieldOfView_yaw;
    if (!(limits.halfFov > 0)) limits.halfFov = M_PI;  // not set: no limit
    limits.stdRange = obs.sensor_std_range, limits.stdBearing = obs.sensor_std_yaw;
    const auto invalid = [&](const CObservationBearingRange::TMeasurement& d)
    {
        if (obs.validCovariances)  // the measurement's own noise
        {
            limits.stdRange = std::sqrt(std::abs(d.covariance(0, 0)));
            limits.stdBearing = std::sqrt(std::abs(d.covariance(1, 1)));
        }
        return checkMeasurement(d.range, d.yaw, limits) != MeasurementFault::None;
    };
    auto& data = obs.sensedData;
    const size_t before = data.size();
    data.erase(std::remove_if(data.begin(), data.end(), invalid), data.end());
    return before - data.size();
}

namespace
{
/** The steps of a rawlog as its entries are read: readRawlog hands each entry to the method of
 * its kind, which checks it and its place in the layout, then finish() checks the whole. */
class RawlogBuilder
{
public:
    explicit RawlogBuilder(const std::string& path) { log_.path = path; }

    /** Counts one entry read. */
    void countEntry() { log_.entries++; }

    /** A sensory frame: a step, with the action before it (frame layouts). */
    void addSensoryFrame(const CSensoryFrame::Ptr& sf, size_t entry, const EntryError& fail)
    {
        for (const auto& o : *sf)
            if (!o) fail("sensory frame with an empty (null) observation");
        setLayout(pendingAction_ || sawOdometry_ ? RawlogLayout::ActionFirst
                                                 : RawlogLayout::SensoryFrameFirst,
                  fail);
        size_t n = 0;
        for (const auto& o : *sf)
            if (auto br = std::dynamic_pointer_cast<CObservationBearingRange>(o))
            {
                log_.invalid_measurements += strip(*br, fail);
                n += br->sensedData.size();
            }
        Step step;
        step.action = std::move(pendingAction_);
        step.frame = sf;
        const auto br = bearingRangeOf(*sf);
        step.timestamp = br ? br->timestamp
                            : (sf->size() ? (*sf->begin())->timestamp : mrpt::Clock::time_point{});
        step.entry = entry;
        log_.measurements += n;
        log_.steps.push_back(std::move(step));
        pendingAction_.reset();
    }

    /** An action collection: the odometry of the next sensory frame's step. */
    void addActions(const CActionCollection::Ptr& acts, const EntryError& fail)
    {
        setLayout(layout_.value_or(RawlogLayout::ActionFirst), fail);
        if (pendingAction_) fail("two actions without a sensory frame between them");
        if (checkAction(*acts, fail)) sawOdometry_ = true;
        pendingAction_ = acts;
    }

    /** A top-level observation (observation-only layout): odometry is remembered, others
     * gathered into a frame that each bearing-range observation ends as a step, with the
     * odometry since the step before as its action. */
    void addObservation(const CObservation::Ptr& o, size_t entry, const EntryError& fail)
    {
        setLayout(RawlogLayout::ObservationOnly, fail);
        if (auto odo = std::dynamic_pointer_cast<CObservationOdometry>(o))
        {
            const auto& p = odo->odometry;
            if (!std::isfinite(p.x()) || !std::isfinite(p.y()) || !std::isfinite(p.phi()))
                fail("odometry reading is not finite");
            lastOdometry_ = p;
            sawOdometry_ = true;
            return;
        }
        pendingFrame_->insert(o);
        auto br = std::dynamic_pointer_cast<CObservationBearingRange>(o);
        if (!br) return;
        Step step;
        if (lastOdometry_ && odometryAtLastStep_)
        {
            auto move = CActionRobotMovement2D::Create();
            move->timestamp = br->timestamp;
            move->computeFromOdometry(*lastOdometry_ - *odometryAtLastStep_,
                                      CActionRobotMovement2D::TMotionModelOptions());
            step.action = CActionCollection::Create();
            step.action->insert(*move);
        }
        if (lastOdometry_) odometryAtLastStep_ = lastOdometry_;
        log_.invalid_measurements += strip(*br, fail);
        log_.measurements += br->sensedData.size();
        step.frame = pendingFrame_;
        step.timestamp = br->timestamp;
        step.entry = entry;
        log_.steps.push_back(std::move(step));
        pendingFrame_ = CSensoryFrame::Create();
    }

    /** The rawlog read; throws when it has no steps, no odometry or no valid measurement. */
    Rawlog finish()
    {
        const std::string& path = log_.path;
        log_.layout = layout_.value_or(RawlogLayout::SensoryFrameFirst);
        if (log_.steps.empty())
            throw std::runtime_error(path + ": no sensory frames or observations (" +
                                     std::to_string(log_.entries) + " entries)");
        if (!sawOdometry_)
            throw std::runtime_error(
                path + ": no odometry (CActionRobotMovement2D or CObservationOdometry)");
        if (log_.measurements == 0)
            throw std::runtime_error(
                path +
                (log_.invalid_measurements
                     ? ": every bearing-range measurement is invalid (" +
                           std::to_string(log_.invalid_measurements) +
                           " NaN, infinite, <= 0 or outside the sensor's range or field of view)"
                     : std::string(": no CObservationBearingRange measurements: acslam needs "
                                   "range-bearing landmark observations")));
        return std::move(log_);
    }

private:
    /** The layout is the first entry's; an entry of another layout is an error. */
    void setLayout(RawlogLayout l, const EntryError& fail)
    {
        if (!layout_) layout_ = l;
        const bool obsOnly = *layout_ == RawlogLayout::ObservationOnly;
        if (obsOnly != (l == RawlogLayout::ObservationOnly))
            fail("mixes top-level observations with sensory frames and actions");
    }

    Rawlog log_;
    std::optional<RawlogLayout> layout_;
    CActionCollection::Ptr pendingAction_;  //!< frame layouts: odometry since the last step
    bool sawOdometry_ = false;
    // Observation-only layout: latest odometry, odometry at the last step, frame being built.
    std::optional<mrpt::poses::CPose2D> lastOdometry_, odometryAtLastStep_;
    CSensoryFrame::Ptr pendingFrame_ = CSensoryFrame::Create();
};
}  // namespace

Rawlog readRawlog(const std::string& path)
{
    if (!mrpt::system::fileExists(path)) throw std::runtime_error(path + ": no such file");
    mrpt::io::CFileGZInputStream file;
    if (!file.open(path)) throw std::runtime_error(path + ": cannot open");
    probeInChild(path);
    auto in = mrpt::serialization::archiveFrom(file);

    RawlogBuilder log(path);
    for (size_t entry = 0;; entry++)
    {
        const EntryError fail{path, entry};
        mrpt::serialization::CSerializable::Ptr obj;
        const uint64_t before = file.getPosition();
        try
        {
            obj = in.ReadObject();
        }
        catch (const mrpt::serialization::CExceptionEOF&)
        {
            if (file.getPosition() != before) fail("file is truncated");
            break;
        }
        catch (const std::exception& e)
        {
            fail(entry == 0 ? "not an MRPT rawlog (cannot deserialize its first object)"
                            : "corrupt or truncated entry");
        }
        log.countEntry();
        if (!obj) fail("empty entry (a null or abstract object)");
        if (auto sf = std::dynamic_pointer_cast<CSensoryFrame>(obj))
            log.addSensoryFrame(sf, entry, fail);
        else if (auto acts = std::dynamic_pointer_cast<CActionCollection>(obj))
            log.addActions(acts, fail);
        else if (auto o = std::dynamic_pointer_cast<CObservation>(obj))
            log.addObservation(o, entry, fail);
        else
            fail(std::string("unexpected class ") + obj->GetRuntimeClass()->className +
                 " (expected CSensoryFrame, CActionCollection or CObservation)");
    }
    return log.finish();
}

}  // namespace acslam
