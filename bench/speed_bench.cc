// speed_bench: Google Benchmark timings of the registration methods against
// Eigen::umeyama and a single pass over the data, of the algebraic pivot, of
// whole calibration trials (12 frames x 6 markers) and of the PA1 pipeline.
// Figures depend on the machine's load: see bench/results/README.md.

#include <benchmark/benchmark.h>

#include <Eigen/Geometry>
#include <cstdlib>
#include <map>
#include <string>

#include "apps/app_main.h"
#include "ciscal/core/error.h"
#include "ciscal/core/pose_io.h"
#include "ciscal/pa1/pa1_pipeline.h"
#include "ciscal/sim/random.h"
#include "ciscal/sim/synthetic.h"
#include "ciscal/solvers/estimators/pivot_joint.h"
#include "ciscal/solvers/estimators/pivot_robust.h"
#include "ciscal/solvers/methods/pivot_methods.h"
#include "ciscal/solvers/pivot/pivot_algebraic.h"
#include "ciscal/solvers/pivot/probe_poses.h"
#include "ciscal/solvers/registration/horn_registration.h"
#include "ciscal/solvers/registration/svd_registration.h"
#include "ciscal/solvers/uncertainty/tracker_error_model.h"

namespace ciscal {
namespace {

constexpr uint64_t kSeed = 2026;

struct RegistrationData {
  PointCloud from;
  PointCloud to;
};

const RegistrationData& DataOfSize(int n) {
  static std::map<int, RegistrationData> cache;
  auto it = cache.find(n);
  if (it == cache.end()) {
    RegistrationScenario scenario;
    scenario.num_points = n;
    scenario.noise_sigma_mm = 0.1;
    Rng rng = TrialRng(kSeed, n);
    const RegistrationProblem problem =
        GenerateRegistrationProblem(scenario, &rng);
    it = cache.emplace(n, RegistrationData{problem.model, problem.measured})
             .first;
  }
  return it->second;
}

void SetBytes(benchmark::State& state, int n) {
  // Both clouds are read: 2 x 3 doubles per point.
  state.SetBytesProcessed(state.iterations() * int64_t{n} * 6 *
                          static_cast<int64_t>(sizeof(double)));
  state.SetItemsProcessed(state.iterations());
}

void BM_Horn(benchmark::State& state) {
  const RegistrationData& data = DataOfSize(state.range(0));
  for (auto _ : state) {
    benchmark::DoNotOptimize(RegisterHorn(data.from, data.to));
  }
  SetBytes(state, state.range(0));
}

void BM_Svd(benchmark::State& state) {
  const RegistrationData& data = DataOfSize(state.range(0));
  for (auto _ : state) {
    benchmark::DoNotOptimize(RegisterSvd(data.from, data.to));
  }
  SetBytes(state, state.range(0));
}

void BM_EigenUmeyama(benchmark::State& state) {
  const RegistrationData& data = DataOfSize(state.range(0));
  for (auto _ : state) {
    benchmark::DoNotOptimize(Eigen::umeyama(data.from.points(),
                                            data.to.points(),
                                            /*with_scaling=*/false));
  }
  SetBytes(state, state.range(0));
}

// The floor any registration pays: one read of both clouds.
void BM_SinglePass(benchmark::State& state) {
  const RegistrationData& data = DataOfSize(state.range(0));
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        (data.from.points().rowwise().sum() + data.to.points().rowwise().sum())
            .eval());
  }
  SetBytes(state, state.range(0));
}

#define CISCAL_REGISTRATION_SIZES \
  Arg(4)->Arg(8)->Arg(64)->Arg(1000)->Arg(1000000)
BENCHMARK(BM_Horn)->CISCAL_REGISTRATION_SIZES;
BENCHMARK(BM_Svd)->CISCAL_REGISTRATION_SIZES;
BENCHMARK(BM_EigenUmeyama)->CISCAL_REGISTRATION_SIZES;
BENCHMARK(BM_SinglePass)->CISCAL_REGISTRATION_SIZES;

SyntheticPivot Recording(int frames, double sigma) {
  PivotScenario scenario;
  scenario.num_frames = frames;
  scenario.noise_sigma_mm = sigma;
  Rng rng(kSeed);
  return GeneratePivotRecording(scenario, &rng);
}

void BM_PivotAlgebraic(benchmark::State& state) {
  const SyntheticPivot rec = Recording(state.range(0), 0.3);
  const std::vector<Rigid3> poses =
      EstimateProbePoses(rec.frames, RegistrationMethod::kHorn).poses;
  for (auto _ : state) benchmark::DoNotOptimize(SolvePivotAlgebraic(poses));
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_PivotAlgebraic)->Arg(12)->Arg(100)->Arg(1000);

// The joint marker model's Ceres solve alone, from the closed form.
void BM_PivotJoint(benchmark::State& state) {
  const SyntheticPivot rec = Recording(state.range(0), 0.3);
  const ProbePoses probe =
      EstimateProbePoses(rec.frames, RegistrationMethod::kHorn);
  const PivotResult initial = SolvePivotAlgebraic(probe.poses);
  RefineOptions options;
  options.compute_covariance = false;
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        RefinePivotJoint(rec.frames, probe, initial, options));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_PivotJoint)
    ->Arg(12)
    ->Arg(100)
    ->Arg(1000)
    ->Unit(benchmark::kMicrosecond);

// A whole closed-form trial from raw markers (12 frames x 6 markers): Horn
// per frame, then the algebraic pivot. items/s = trials/s; with 2 threads
// the figure is the machine's total.
void BM_ClosedFormTrial(benchmark::State& state) {
  const SyntheticPivot rec = Recording(12, 0.3);
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        CalibrateMarkerPivot(rec.frames, RegistrationMethod::kHorn));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_ClosedFormTrial)->Threads(1)->Threads(2)->UseRealTime();

// A whole joint-model trial from raw markers: closed form, then the Ceres
// joint refinement (least squares, no covariance).
void BM_JointTrial(benchmark::State& state) {
  const SyntheticPivot rec = Recording(12, 0.3);
  RefineOptions options;
  options.compute_covariance = false;
  for (auto _ : state) {
    const ProbePoses probe =
        EstimateProbePoses(rec.frames, RegistrationMethod::kHorn);
    benchmark::DoNotOptimize(RefinePivotJoint(
        rec.frames, probe, SolvePivotAlgebraic(probe.poses), options));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_JointTrial)->Threads(1)->Threads(2)->UseRealTime();

void BM_Pa1Pipeline(benchmark::State& state) {
  const Pa1Input input = ReadPa1Input(CISCAL_SYNTH_A_ROOT);
  for (auto _ : state) {
    benchmark::DoNotOptimize(RunPa1(input));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_Pa1Pipeline);

void BM_Pa1PipelineWithFiles(benchmark::State& state) {
  for (auto _ : state) {
    benchmark::DoNotOptimize(RunPa1(ReadPa1Input(CISCAL_SYNTH_A_ROOT)));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_Pa1PipelineWithFiles);

// The shared real recording (1151 NDI poses): the closed form and
// the default robust estimate (consensus, auto scale, arctan, covariance).
// Skipped without the shared data.
const std::vector<Rigid3>* RealPoses() {
  static const std::vector<Rigid3>* poses = []() -> std::vector<Rigid3>* {
    const char* env = std::getenv("CISCAL_DATA_DIR");
    const std::string dir =
        env != nullptr ? std::string(env) + "/../real/sksurgery-pivot-1151"
                       : CISCAL_REAL_PIVOT_DIR;
    try {
      return new std::vector<Rigid3>(ReadPoseRecording(dir).poses);
    } catch (const InputError&) {
      return nullptr;
    }
  }();
  return poses;
}

void BM_RealClosedForm(benchmark::State& state) {
  const std::vector<Rigid3>* poses = RealPoses();
  if (poses == nullptr) {
    state.SkipWithError("no shared real recording");
    return;
  }
  for (auto _ : state) benchmark::DoNotOptimize(SolvePivotAlgebraic(*poses));
}
BENCHMARK(BM_RealClosedForm)->Unit(benchmark::kMillisecond);

void BM_RealRobustDefault(benchmark::State& state) {
  const std::vector<Rigid3>* poses = RealPoses();
  if (poses == nullptr) {
    state.SkipWithError("no shared real recording");
    return;
  }
  RobustPivotOptions options;  // told the tracker, as pivot_app runs it
  options.tracker.accuracy_mm = TrackerAccuracyMm("polaris_spectra");
  for (auto _ : state) {
    benchmark::DoNotOptimize(EstimatePivotRobustFromPoses(*poses, options));
  }
}
BENCHMARK(BM_RealRobustDefault)->Unit(benchmark::kMillisecond);

// The default as pivot_app runs it on a pose recording, the headline
// uncertainty included: the registry's robust pose model, the loss scale
// from the data, told the tracker (correlation-aware covariance and the
// tracker's field).
void BM_RealRobustDefaultHonest(benchmark::State& state) {
  const std::vector<Rigid3>* poses = RealPoses();
  if (poses == nullptr) {
    state.SkipWithError("no shared real recording");
    return;
  }
  PivotCalibrationOptions options;
  options.refine.loss = RobustPivotOptions().loss;  // arctan, pivot_app's
  options.robust.auto_scale = true;
  options.tracker.accuracy_mm = TrackerAccuracyMm("polaris_spectra");
  const PivotMethodInfo& method = FindPivotMethod("robust_pose");
  for (auto _ : state) {
    benchmark::DoNotOptimize(EstimatePivotFromPoses(method, *poses, options));
  }
}
BENCHMARK(BM_RealRobustDefaultHonest)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace ciscal

// BENCHMARK_MAIN, with a bad input reported as every program does.
int main(int argc, char** argv) {
  return ciscal::RunReportingInputErrors([&] {
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
  });
}
