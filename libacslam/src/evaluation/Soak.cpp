// SPDX-License-Identifier: BSD-3-Clause
/** @file Soak.cpp
 * @brief runSoak(): simulate a step, filter it, forget it.
 */
#include <acslam/data/Simulator.h>
#include <acslam/evaluation/Metrics.h>
#include <acslam/evaluation/SlamRun.h>
#include <acslam/evaluation/Soak.h>

#include <cmath>
#include <stdexcept>

namespace acslam
{
void runSoak(const mrpt::config::CConfigFileBase& ini, const std::string& iniDir, size_t steps,
             size_t every, std::optional<uint32_t> seed,
             const std::function<void(const SoakReport&)>& report)
{
    if (every == 0) throw std::invalid_argument("--report-every must be > 0");
    SimulatorOptions so = loadSimulatorOptions(ini, iniDir);
    so.laser = false;
    SlamConfig config = SlamConfig::fromIni(ini, iniDir);
    if (seed) so.random_seed = *seed, config.run.random_seed = *seed;
    const Simulator sim(so);
    const std::vector<TPose2D> path = sim.truePath();
    const TPose2D gap = between(path.front(), path.back());
    if (path.size() < 2 || std::hypot(gap.x, gap.y) > 1e-6 || std::abs(gap.phi) > 1e-9)
        throw std::invalid_argument(
            "[Simulator] commands / waypoints: a soak drives the path over and over, so it must "
            "end where it starts (it ends " +
            std::to_string(std::hypot(gap.x, gap.y)) + " m away)");
    const size_t period = path.size() - 1;

    ConfiguredFilter filter(config);
    FastSlamPdf& pdf = filter.pdf;

    mrpt::random::CRandomGenerator rng(so.random_seed);
    mrpt::random::CRandomGenerator clutterRng = sim.clutterRandom();
    double sumSq = 0, cpu = 0;
    size_t inWindow = 0;
    for (size_t k = 0; k < steps; k++)
    {
        const TPose2D& truth = path[k % period];
        const TPose2D* previous = k > 0 ? &path[(k - 1) % period] : nullptr;
        const DatasetStep step = sim.simulateStep(
            previous, truth, so.start_time + k * sim.stepPeriod(), rng, clutterRng);
        const StepRecord rec = filter.step(k > 0 ? step.action.get() : nullptr, step.frame.get());
        cpu += rec.cpu_s;
        sumSq += std::pow(rec.pose.x - truth.x, 2) + std::pow(rec.pose.y - truth.y, 2);
        inWindow++;
        if ((k + 1) % every == 0 || k + 1 == steps)
        {
            SoakReport r;
            r.step = k + 1;
            r.resident_mib = residentMemoryMiB();
            r.landmarks = pdf.bestParticle().landmarks.size();
            r.particles = pdf.particlesCount();
            r.pruned = pdf.prunedLandmarks();
            r.invalid = pdf.invalidMeasurements();
            r.underflow_steps = pdf.underflowSteps();
            r.window_rmse_m = std::sqrt(sumSq / inWindow);
            r.window_cpu_s = cpu;
            report(r);
            sumSq = 0, cpu = 0, inWindow = 0;
        }
    }
}

}  // namespace acslam
