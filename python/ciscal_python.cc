// _ciscal: the library's calibration entry points for Python (pybind11).
// The package python/ciscal/ wraps it; this file only converts: numpy
// arrays and keywords in, numpy arrays and the library's reports out.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "ciscal/calib/calibration_output.h"
#include "ciscal/calib/digitization_report.h"
#include "ciscal/calib/landmark_options.h"
#include "ciscal/calib/pivot_calibration.h"
#include "ciscal/calib/pivot_recording.h"
#include "ciscal/calib/pivot_report.h"
#include "ciscal/calib/pivot_report_html.h"
#include "ciscal/core/calibration_writers.h"
#include "ciscal/core/error.h"
#include "ciscal/core/point_list_io.h"
#include "ciscal/core/pose_io.h"
#include "ciscal/core/pose_io_internal.h"
#include "ciscal/core/text_reader.h"
#include "ciscal/solvers/digitization/landmark_digitization.h"
#include "ciscal/solvers/estimators/pivot_sksurgery_ransac.h"
#include "ciscal/solvers/optim/robust_loss.h"
#include "ciscal/solvers/pivot/pivot_sphere.h"
#include "ciscal/solvers/pivot/pivot_types.h"
#include "ciscal/solvers/pivot/pivot_uncertainty_types.h"
#include "ciscal/solvers/registration/landmark_registration.h"
#include "ciscal/solvers/registration/registration.h"

namespace py = pybind11;

namespace ciscal {
namespace {

// A recording as Python holds it: what pivot_app would read, and the files
// it came from (what an output must not overwrite).
struct PyRecording {
  PivotRecording recording;
  std::vector<std::string> inputs;
};

struct PyCalibration {
  PivotRecording recording;
  PivotCalibration calibration;
  std::vector<std::string> inputs;
};

py::array_t<double> ToArray(const Vec3& v) {
  py::array_t<double> out(3);
  for (int i = 0; i < 3; ++i) out.mutable_at(i) = v(i);
  return out;
}

py::array_t<double> ToArray(const Eigen::Matrix3d& m) {
  py::array_t<double> out({3, 3});
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) out.mutable_at(r, c) = m(r, c);
  }
  return out;
}

template <typename T>
py::array_t<T> ToArray(const std::vector<T>& values) {
  return py::array_t<T>(static_cast<py::ssize_t>(values.size()), values.data());
}

// The uncertainty's arrays, or None when the covariance is singular (as the
// JSON report writes null).
py::object Covariance(const PointUncertainty& u) {
  return u.valid ? py::object(ToArray(u.covariance)) : py::none();
}
py::object SemiAxes(const PointUncertainty& u) {
  return u.valid ? py::object(ToArray(u.semi_axes_95_mm)) : py::none();
}

py::array_t<double> PosesToArray(const std::vector<Rigid3>& poses) {
  py::array_t<double> out(
      {static_cast<py::ssize_t>(poses.size()), py::ssize_t{4}, py::ssize_t{4}});
  auto view = out.mutable_unchecked<3>();
  for (size_t k = 0; k < poses.size(); ++k) {
    const Eigen::Matrix4d m = poses[k].matrix();
    for (int r = 0; r < 4; ++r) {
      for (int c = 0; c < 4; ++c) view(k, r, c) = m(r, c);
    }
  }
  return out;
}

// The poses of an N x 4 x 4 array, read in place through its strides (no
// copy, whatever its order), each checked as the pose readers check a
// matrix (its rotation replaced by the nearest orthonormal one, as the
// readers do). Wrong type or dtype: TypeError; wrong shape or a bad matrix:
// InputError (ValueError).
template <typename T>
std::vector<Rigid3> PosesOfArray(const py::array& array) {
  const auto view = array.unchecked<T, 3>();
  std::vector<Rigid3> poses(static_cast<size_t>(view.shape(0)));
  for (py::ssize_t k = 0; k < view.shape(0); ++k) {
    Eigen::Matrix4d m;
    for (int r = 0; r < 4; ++r) {
      for (int c = 0; c < 4; ++c) {
        m(r, c) = static_cast<double>(view(k, r, c));
        if (!std::isfinite(m(r, c))) {
          throw InputError("matrix " + std::to_string(k) + ": entry (" +
                           std::to_string(r) + ", " + std::to_string(c) +
                           ") is not a finite number");
        }
      }
    }
    const std::string problem = pose_io_internal::ToRigid(m, &poses[k]);
    if (!problem.empty()) {
      throw InputError("matrix " + std::to_string(k) + " is " + problem);
    }
  }
  return poses;
}

std::vector<Rigid3> PosesFromArray(const py::handle& object) {
  if (!py::isinstance<py::array>(object)) {
    throw py::type_error(
        "matrices must be a numpy array of shape (N, 4, 4) or a recording "
        "(ciscal.read_poses, ciscal.read_pivot_recording), got " +
        std::string(py::str(py::type::of(object))));
  }
  const py::array array = py::reinterpret_borrow<py::array>(object);
  const bool f64 = array.dtype().is(py::dtype::of<double>());
  const bool f32 = array.dtype().is(py::dtype::of<float>());
  if (!f64 && !f32) {
    throw py::type_error("matrices must be float64 or float32, got " +
                         std::string(py::str(array.dtype())));
  }
  if (array.ndim() != 3 || array.shape(1) != 4 || array.shape(2) != 4) {
    std::string shape = "(";
    for (py::ssize_t d = 0; d < array.ndim(); ++d) {
      shape += (d ? ", " : "") + std::to_string(array.shape(d));
    }
    throw InputError("matrices must have shape (N, 4, 4), got " + shape +
                     (array.ndim() == 1 ? ",)" : ")"));
  }
  return f64 ? PosesOfArray<double>(array) : PosesOfArray<float>(array);
}

// A pose recording of an array, numbered as one file of matrices is (the
// matrix number, 0-based).
PivotRecording RecordingFromPoses(std::vector<Rigid3> poses) {
  PivotRecording recording;
  recording.label = "tool";
  recording.source =
      "numpy array (" + std::to_string(poses.size()) + " matrices)";
  for (size_t k = 0; k < poses.size(); ++k) {
    recording.frame_numbers.push_back(static_cast<int>(k));
    recording.frame_ids.push_back(std::to_string(k));
  }
  recording.poses = std::move(poses);
  return recording;
}

std::string String(const py::handle& value, const std::string& name) {
  if (!py::isinstance<py::str>(value)) {
    throw py::type_error(name + " must be a str, got " +
                         std::string(py::str(py::type::of(value))));
  }
  return value.cast<std::string>();
}

double Number(const py::handle& value, const std::string& name) {
  if (py::isinstance<py::bool_>(value) ||
      !(py::isinstance<py::float_>(value) || py::isinstance<py::int_>(value))) {
    throw py::type_error(name + " must be a number, got " +
                         std::string(py::str(py::type::of(value))));
  }
  return value.cast<double>();
}

int64_t Integer(const py::handle& value, const std::string& name) {
  if (py::isinstance<py::bool_>(value) || !py::isinstance<py::int_>(value)) {
    throw py::type_error(name + " must be an int, got " +
                         std::string(py::str(py::type::of(value))));
  }
  return value.cast<int64_t>();
}

// pivot_app's flags into the options, as apps/calibration_flags.cc,
// method_flags.cc and recording_flags.cc map them; defaults are
// CalibrationOptions{}'s (the fields left alone).
CalibrationOptions OptionsFromKeywords(const py::dict& keywords,
                                       const std::string& /*function*/) {
  CalibrationOptions options;
  PivotCalibrationOptions& pivot = options.pivot;
  std::optional<double> tracker_accuracy_mm;
  for (const auto& item : keywords) {
    const std::string key = item.first.cast<std::string>();
    const py::handle value = item.second;
    if (key == "method") {
      options.method = String(value, key);
    } else if (key == "model") {
      options.model = String(value, key);
    } else if (key == "registration") {
      pivot.registration = ParseRegistrationMethod(String(value, key));
    } else if (key == "loss") {
      pivot.refine.loss.type = ParseLossType(String(value, key));
    } else if (key == "loss_scale") {
      // A number, or text as pivot_app's flag takes it.
      if (py::isinstance<py::str>(value)) {
        SetLossScale(value.cast<std::string>(), &options);
      } else {
        pivot.robust.auto_scale = false;
        pivot.refine.loss.scale_mm = Number(value, key);
      }
    } else if (key == "loss_scale2") {
      pivot.refine.loss.scale2_mm = Number(value, key);
    } else if (key == "seed") {
      const int64_t seed = Integer(value, key);
      if (seed < 0) throw InputError("--seed must be >= 0");
      pivot.robust.seed = static_cast<uint64_t>(seed);
    } else if (key == "noise_sigma") {
      pivot.refine.noise_sigma_mm = Number(value, key);
    } else if (key == "max_iterations") {
      const int64_t n = Integer(value, key);
      if (n < INT32_MIN || n > INT32_MAX) {
        throw InputError("--max_iterations is out of range");
      }
      pivot.refine.max_iterations = static_cast<int>(n);
    } else if (key == "min_rotation_deg") {
      pivot.pivot.min_rotation_deg = Number(value, key);
    } else if (key == "min_translation_mm") {
      options.min_translation_mm = Number(value, key);
    } else if (key == "tracker") {
      options.tracker = String(value, key);
    } else if (key == "tracker_accuracy_mm") {
      tracker_accuracy_mm = Number(value, key);
    } else if (key == "tracker_correlation_mm") {
      pivot.tracker.correlation_length_mm = Number(value, key);
    } else if (key == "min_spin_deg") {
      options.spin.min_spin_deg = Number(value, key);
    } else {
      throw py::type_error(
          "pivot_calibration() got an unexpected keyword "
          "argument '" +
          key + "'");
    }
  }
  if (tracker_accuracy_mm) {
    OverrideTrackerAccuracy(*tracker_accuracy_mm, &options);
  }
  options.Validate();
  return options;
}

// The defaults, under pivot_app's flag names, read from the struct.
py::dict DefaultOptions() {
  const CalibrationOptions d;
  py::dict out;
  out["method"] = d.method;
  out["model"] = d.model;
  out["registration"] = RegistrationMethodName(d.pivot.registration);
  out["loss"] = LossTypeToString(d.pivot.refine.loss.type);
  if (d.pivot.robust.auto_scale) {
    out["loss_scale"] = "auto";
  } else {
    out["loss_scale"] = d.pivot.refine.loss.scale_mm;
  }
  out["loss_scale2"] = d.pivot.refine.loss.scale2_mm;
  out["seed"] = d.pivot.robust.seed;
  out["noise_sigma"] = d.pivot.refine.noise_sigma_mm;
  out["max_iterations"] = d.pivot.refine.max_iterations;
  out["min_rotation_deg"] = d.pivot.pivot.min_rotation_deg;
  out["min_translation_mm"] = d.min_translation_mm;
  out["tracker"] = d.tracker;
  out["tracker_accuracy_mm"] = -1.0;  // pivot_app's: negative, --tracker's
  out["tracker_correlation_mm"] = d.pivot.tracker.correlation_length_mm;
  out["min_spin_deg"] = d.spin.min_spin_deg;
  return out;
}

PyCalibration Calibrate(const py::object& input, const py::dict& keywords) {
  const CalibrationOptions options =
      OptionsFromKeywords(keywords, "pivot_calibration");
  PyCalibration result;
  if (py::isinstance<PyRecording>(input)) {
    const PyRecording& read = input.cast<const PyRecording&>();
    result.recording = read.recording;
    result.inputs = read.inputs;
  } else {
    result.recording = RecordingFromPoses(PosesFromArray(input));
  }
  py::gil_scoped_release release;
  result.calibration = CalibratePivot(result.recording, options);
  return result;
}

PyRecording ReadPoseFile(const std::string& path, const std::string& tool,
                         const std::string& transform,
                         const std::string& format) {
  PivotRecordingSource source;
  source.poses = path;
  source.pose.tool = tool;
  source.pose.transform_name = transform;
  source.pose.format = ParsePoseFormat(format);
  PyRecording out;
  out.inputs = source.Paths();
  py::gil_scoped_release release;
  out.recording = ReadPivotRecording(source);
  return out;
}

PyRecording ReadRecording(const std::string& empivot,
                          const std::string& optpivot,
                          const std::string& calbody,
                          const std::string& calreadings,
                          const std::string& poses, const std::string& tool,
                          const std::string& transform,
                          const std::string& format, const std::string& spin,
                          const std::string& registration) {
  PivotRecordingSource source;
  source.empivot = empivot;
  source.optpivot = optpivot;
  source.calbody = calbody;
  source.calreadings = calreadings;
  source.poses = poses;
  source.pose.tool = tool;
  source.pose.transform_name = transform;
  source.pose.format = ParsePoseFormat(format);
  source.spin = spin;
  const RegistrationMethod method = ParseRegistrationMethod(registration);
  PyRecording out;
  out.inputs = source.Paths();
  py::gil_scoped_release release;
  out.recording = ReadPivotRecording(source, method);
  return out;
}

// pivot_app --output: the same request, check and writer.
std::string WriteCalibration(const PyCalibration& result,
                             const std::string& path, const py::object& format,
                             const std::string& from_frame,
                             const std::string& to_frame) {
  OutputRequest request;
  request.path = path;
  request.format = format.is_none()
                       ? CalibrationFormatFromPath(path)
                       : ParseCalibrationFormat(String(format, "format"));
  request.from_frame = from_frame;
  request.to_frame = to_frame;
  CheckOutputRequest(request, result.inputs);
  const PivotCalibration& calibration = result.calibration;
  const std::optional<SpinCalibration>& spin = calibration.spin;
  const std::string json = request.format == CalibrationFormat::kJson
                               ? PivotReportJson(result.recording, calibration)
                               : std::string();
  return WriteOutput(
      request, calibration.estimate.pivot.tip,
      calibration.estimate.pivot.rms_mm,
      result.recording.source +
          (spin ? "; shaft axis from " + spin->source : ""),
      json, result.inputs,
      spin ? std::optional<Eigen::Matrix3d>(spin->tip_rotation) : std::nullopt);
}

py::tuple SksurgeryRansac(const py::object& matrices, int iterations,
                          double threshold_mm, double consensus_fraction,
                          uint64_t seed) {
  const std::vector<Rigid3> poses = PosesFromArray(matrices);
  SksurgeryRansacOptions options;
  options.iterations = iterations;
  options.threshold_mm = threshold_mm;
  options.consensus_fraction = consensus_fraction;
  options.seed = seed;
  SksurgeryRansacResult result;
  {
    py::gil_scoped_release release;
    result = SolvePivotSksurgeryRansac(poses, options);
  }
  return py::make_tuple(ToArray(result.pivot.tip), ToArray(result.pivot.post),
                        ToArray(result.inlier_frames),
                        ToArray(result.pivot.frame_residuals_mm));
}

// The sphere fit on the tool origins' trajectory (one "marker" per frame,
// the pose's translation), as scikit-surgery fits the matrices'
// translations.
py::tuple OriginSphere(const py::object& matrices) {
  const std::vector<Rigid3> poses = PosesFromArray(matrices);
  std::vector<PointCloud> frames;
  for (const Rigid3& pose : poses) {
    frames.emplace_back(Eigen::Matrix3Xd(pose.translation()));
  }
  PivotResult result;
  {
    py::gil_scoped_release release;
    result = SolvePivotSphere(frames, poses, PivotOptions{});
  }
  return py::make_tuple(ToArray(result.tip), ToArray(result.post),
                        ToArray(result.frame_residuals_mm));
}

// The C++ call alone, for the overhead benchmark: seconds per call of
// CalibratePivot on the array's poses (converted once), the fastest of
// `repeats` calls.
double TimeCppCalibration(const py::object& matrices, int repeats) {
  const PivotRecording recording = RecordingFromPoses(PosesFromArray(matrices));
  const CalibrationOptions options;
  py::gil_scoped_release release;
  double best = 1e300;
  for (int i = 0; i < repeats; ++i) {
    const auto start = std::chrono::steady_clock::now();
    const PivotCalibration calibration = CalibratePivot(recording, options);
    const std::chrono::duration<double> took =
        std::chrono::steady_clock::now() - start;
    if (calibration.estimate.pivot.frame_residuals_mm.empty()) return -1.0;
    best = std::min(best, took.count());
  }
  return best;
}

// pivot_app --pivots: one tip and every post of a landmark-digitizing
// recording, its options mapped as pivot_app maps its flags.
struct PyDigitization {
  PivotRecording recording;
  DigitizationOptions options;
  LandmarkDigitization result;
};

PyDigitization Digitize(const py::object& input, const py::object& posts,
                        const py::object& tip, const py::object& frame_rate_hz,
                        const py::object& pivot_gate_mm,
                        const py::object& min_shaft_motion_mm,
                        const py::dict& keywords) {
  const CalibrationOptions calibration =
      OptionsFromKeywords(keywords, "digitize");
  PyDigitization out;
  PivotRecording read;
  if (py::isinstance<PyRecording>(input)) {
    read = input.cast<const PyRecording&>().recording;
  } else {
    read = RecordingFromPoses(PosesFromArray(input));
  }
  const bool pose_recording = read.is_pose_recording();
  DigitizationOptions& options = out.options;
  if (!(py::isinstance<py::str>(posts) &&
        posts.cast<std::string>() == "auto")) {
    const int64_t n =
        py::isinstance<py::str>(posts) ? 0 : Integer(posts, "posts");
    if (n < 1 || n > 10000) {
      throw InputError(
          "--pivots must be auto or a number of posts >= 1, got \"" +
          std::string(py::str(posts)) + "\"");
    }
    options.required_posts = static_cast<int>(n);
  }
  if (!tip.is_none()) {
    const std::vector<double> xyz = tip.cast<std::vector<double>>();
    if (xyz.size() != 3 || !std::isfinite(xyz[0]) || !std::isfinite(xyz[1]) ||
        !std::isfinite(xyz[2])) {
      throw InputError("--tip must be x,y,z in mm, got \"" +
                       std::string(py::str(tip)) + "\"");
    }
    options.solve.known_tip = Vec3(xyz[0], xyz[1], xyz[2]);
  }
  if (!frame_rate_hz.is_none()) {
    options.episodes.frame_rate_hz = Number(frame_rate_hz, "frame_rate_hz");
  }
  if (!pivot_gate_mm.is_none()) {
    options.episodes.gate_mm = Number(pivot_gate_mm, "pivot_gate_mm");
  }
  if (!min_shaft_motion_mm.is_none()) {
    options.episodes.min_shaft_motion_mm =
        Number(min_shaft_motion_mm, "min_shaft_motion_mm");
  }
  ApplyCalibrationToDigitization(calibration, pose_recording, &options);
  py::gil_scoped_release release;
  const bool markers = options.model == DigitizationModel::kMarkers;
  if (pose_recording) CheckPoseRecordingQuality(read.poses, calibration);
  out.recording = DigitizationRecording(std::move(read), markers,
                                        calibration.pivot.registration);
  out.result = DigitizeLandmarks(
      out.recording.poses, options,
      markers ? out.recording.frames : std::vector<PointCloud>());
  return out;
}

// A point list of a path (any format register_app reads) or of an N x 3
// array (with optional labels).
PointList PointListOf(const py::object& input, const py::object& labels,
                      const std::string& name) {
  if (py::isinstance<py::str>(input)) {
    if (!labels.is_none()) {
      throw py::type_error(name + "_labels go with an array, not a file");
    }
    return ReadPointList(input.cast<std::string>());
  }
  if (!py::isinstance<py::array>(input)) {
    throw py::type_error(name + " must be a path or an (N, 3) array, got " +
                         std::string(py::str(py::type::of(input))));
  }
  const py::array array = py::reinterpret_borrow<py::array>(input);
  if (!array.dtype().is(py::dtype::of<double>()) &&
      !array.dtype().is(py::dtype::of<float>())) {
    throw py::type_error(name + " must be float64 or float32, got " +
                         std::string(py::str(array.dtype())));
  }
  if (array.ndim() != 2 || array.shape(1) != 3) {
    throw InputError(name + " must have shape (N, 3)");
  }
  const py::array_t<double> values =
      py::array_t<double>::ensure(array);  // float32: converted
  const auto view = values.unchecked<2>();
  PointList list;
  list.source = name + " (numpy array)";
  Eigen::Matrix3Xd points(3, view.shape(0));
  for (py::ssize_t i = 0; i < view.shape(0); ++i) {
    for (int a = 0; a < 3; ++a) {
      points(a, i) = view(i, a);
      if (!std::isfinite(points(a, i))) {
        throw InputError(name + " point " + std::to_string(i) +
                         " is not finite");
      }
    }
  }
  list.points = PointCloud(points);
  if (!labels.is_none()) {
    list.labels = labels.cast<std::vector<std::string>>();
    if (static_cast<py::ssize_t>(list.labels.size()) != view.shape(0)) {
      throw InputError(name + "_labels must have one label per point");
    }
  }
  return list;
}

// register_app on point lists: its options (defaults from
// LandmarkRegistrationOptions{}) and checks.
LandmarkRegistration RegisterPointLists(
    const py::object& moving, const py::object& fixed,
    const py::object& targets, const py::object& covariances,
    const py::object& moving_labels, const py::object& fixed_labels,
    const std::string& registration, bool refine, const std::string& loss,
    double loss_scale, double fle_mm, const std::string& targets_frame,
    bool exclude_outliers, double outlier_factor) {
  RegistrationRequest request;
  request.registration = registration;
  request.refine = refine;
  request.loss = loss;
  request.loss_scale_mm = loss_scale;
  request.exclude_outliers = exclude_outliers;
  request.outlier_factor = outlier_factor;
  request.fle_mm = fle_mm;
  request.targets_frame = targets_frame;
  const LandmarkRegistrationOptions options =
      MakeLandmarkRegistrationOptions(request);
  const PointList moving_list = PointListOf(moving, moving_labels, "moving");
  const PointList fixed_list = PointListOf(fixed, fixed_labels, "fixed");
  std::optional<PointList> target_list;
  if (!targets.is_none()) {
    target_list = PointListOf(targets, py::none(), "targets");
  }
  std::optional<PointCovariances> covariance_list;
  if (!covariances.is_none()) {
    covariance_list = ReadPointCovariances(String(covariances, "covariances"));
  }
  py::gil_scoped_release release;
  return RegisterLandmarks(moving_list, fixed_list,
                           covariance_list ? &*covariance_list : nullptr,
                           target_list ? &*target_list : nullptr, options);
}

py::array_t<double> ToArray(const Rigid3& pose) {
  py::array_t<double> out({4, 4});
  const Eigen::Matrix4d m = pose.matrix();
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) out.mutable_at(r, c) = m(r, c);
  }
  return out;
}

}  // namespace
}  // namespace ciscal

PYBIND11_MODULE(_ciscal, m) {
  using namespace ciscal;
  m.doc() = "ciscal's calibration library (use the package ciscal).";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& error) {
      PyErr_SetString(PyExc_ValueError, error.what());
    }
  });

  py::class_<PyRecording>(m, "Recording",
                          "A recording as pivot_app reads it (opaque; pass "
                          "it to pivot_calibration).")
      .def_property_readonly(
          "matrices",
          [](const PyRecording& r) { return PosesToArray(r.recording.poses); },
          "The poses, N x 4 x 4 float64 (empty for a marker recording).")
      .def_property_readonly(
          "frame_ids",
          [](const PyRecording& r) { return r.recording.frame_ids; },
          "Each pose's frame as the user knows it (file name, frame number).")
      .def_property_readonly(
          "frame_numbers",
          [](const PyRecording& r) {
            return ToArray(r.recording.frame_numbers);
          },
          "Each pose's frame in the source (0-based).")
      .def_property_readonly(
          "source", [](const PyRecording& r) { return r.recording.source; })
      .def_property_readonly(
          "label", [](const PyRecording& r) { return r.recording.label; })
      .def_property_readonly(
          "notes", [](const PyRecording& r) { return r.recording.notes; })
      .def_property_readonly(
          "num_marker_frames",
          [](const PyRecording& r) { return r.recording.frames.size(); })
      .def("__repr__", [](const PyRecording& r) {
        return "<ciscal.Recording " + r.recording.source + ", " +
               std::to_string(r.recording.is_pose_recording()
                                  ? r.recording.poses.size()
                                  : r.recording.frames.size()) +
               " frames>";
      });

  py::class_<PyCalibration>(m, "PivotCalibration",
                            "What pivot_app reports: tip (tool frame, mm), "
                            "post (tracker frame, mm), their headline "
                            "uncertainty and the quality report.")
      .def_property_readonly("tip",
                             [](const PyCalibration& c) {
                               return ToArray(c.calibration.estimate.pivot.tip);
                             })
      .def_property_readonly(
          "post",
          [](const PyCalibration& c) {
            return ToArray(c.calibration.estimate.pivot.post);
          })
      .def_property_readonly(
          "tip_covariance",
          [](const PyCalibration& c) {
            return Covariance(HeadlineTip(c.calibration.estimate));
          })
      .def_property_readonly(
          "post_covariance",
          [](const PyCalibration& c) {
            return Covariance(HeadlinePost(c.calibration.estimate));
          })
      .def_property_readonly(
          "tip_semi_axes_95_mm",
          [](const PyCalibration& c) {
            return SemiAxes(HeadlineTip(c.calibration.estimate));
          })
      .def_property_readonly(
          "post_semi_axes_95_mm",
          [](const PyCalibration& c) {
            return SemiAxes(HeadlinePost(c.calibration.estimate));
          })
      .def_property_readonly(
          "rejected",
          [](const PyCalibration& c) {
            return ToArray(c.calibration.estimate.rejected_frames);
          })
      .def_property_readonly(
          "residuals_mm",
          [](const PyCalibration& c) {
            return ToArray(c.calibration.estimate.pivot.frame_residuals_mm);
          })
      .def_property_readonly("rms_mm",
                             [](const PyCalibration& c) {
                               return c.calibration.estimate.pivot.rms_mm;
                             })
      .def_property_readonly(
          "static",
          [](const PyCalibration& c) {
            return ToArray(c.calibration.hygiene
                               ? c.calibration.hygiene->static_frames
                               : std::vector<int>());
          })
      .def_property_readonly(
          "transit",
          [](const PyCalibration& c) {
            return ToArray(c.calibration.hygiene
                               ? c.calibration.hygiene->transit_frames
                               : std::vector<int>());
          })
      .def_property_readonly(
          "loss_scale_mm",
          [](const PyCalibration& c) {
            const PivotEstimate& e = c.calibration.estimate;
            return e.robust.used ? e.robust.loss.scale_mm
                                 : c.calibration.options.refine.loss.scale_mm;
          })
      .def_property_readonly(
          "method",
          [](const PyCalibration& c) { return c.calibration.method->id; },
          "The registry id of the method that ran.")
      .def_property_readonly(
          "notes", [](const PyCalibration& c) { return c.recording.notes; })
      .def(
          "report_json",
          [](const PyCalibration& c) {
            return PivotReportJson(c.recording, c.calibration);
          },
          "pivot_app --format=json's report.")
      .def(
          "report_text",
          [](const PyCalibration& c) {
            return PivotReportText(c.recording, c.calibration);
          },
          "pivot_app's report for people.")
      .def(
          "report_html",
          [](const PyCalibration& c) {
            return PivotReportHtml(c.recording, c.calibration);
          },
          "pivot_app --report's page: one self-contained HTML document.")
      .def_property_readonly(
          "frame_numbers",
          [](const PyCalibration& c) {
            std::vector<int> numbers = c.recording.frame_numbers;
            if (numbers.empty()) {
              numbers.resize(
                  c.calibration.estimate.pivot.frame_residuals_mm.size());
              for (size_t k = 0; k < numbers.size(); ++k) {
                numbers[k] = static_cast<int>(k);
              }
            }
            return ToArray(numbers);
          },
          "The source's number of each frame of residuals_mm (rejected, "
          "static and transit are numbered so).")
      .def(
          "to_dict",
          [](const PyCalibration& c) {
            return py::module_::import("json").attr("loads")(
                PivotReportJson(c.recording, c.calibration));
          },
          "The JSON report as a dict.")
      .def("__repr__", [](const PyCalibration& c) {
        const Vec3& t = c.calibration.estimate.pivot.tip;
        const Vec3& p = c.calibration.estimate.pivot.post;
        char text[200];
        std::snprintf(text, sizeof(text),
                      "<ciscal.PivotCalibration tip (%.4f, %.4f, %.4f) post "
                      "(%.4f, %.4f, %.4f) mm>",
                      t.x(), t.y(), t.z(), p.x(), p.y(), p.z());
        return std::string(text);
      });

  m.def(
      "pivot_calibration",
      [](const py::object& input, const py::kwargs& keywords) {
        return Calibrate(input, keywords);
      },
      py::arg("matrices"));
  m.def("default_options", &DefaultOptions);
  m.def("read_poses", &ReadPoseFile, py::arg("path"), py::arg("tool") = "",
        py::arg("transform") = "", py::arg("format") = "auto");
  m.def("read_pivot_recording", &ReadRecording, py::arg("empivot") = "",
        py::arg("optpivot") = "", py::arg("calbody") = "",
        py::arg("calreadings") = "", py::arg("poses") = "",
        py::arg("tool") = "", py::arg("transform") = "",
        py::arg("format") = "auto", py::arg("spin") = "",
        py::arg("registration") =
            RegistrationMethodName(CalibrationOptions().pivot.registration));
  m.def("write_calibration", &WriteCalibration, py::arg("result"),
        py::arg("path"), py::arg("format") = py::none(),
        py::arg("from_frame") = "StylusTip", py::arg("to_frame") = "Stylus");
  m.def("calibration_formats", [] {
    std::vector<std::string> names;
    for (const CalibrationFormatInfo& f : CalibrationFormats()) {
      names.push_back(f.name);
    }
    return names;
  });
  m.def("pose_formats", [] {
    std::vector<std::string> names = {"auto"};
    for (const PoseFormatInfo& f : PoseFormats()) names.push_back(f.name);
    return names;
  });
  py::class_<PyDigitization>(m, "Digitization",
                             "pivot_app --pivots: one tip and the posts.")
      .def_property_readonly("tip",
                             [](const PyDigitization& d) {
                               return ToArray(d.result.estimate.tip);
                             })
      .def_property_readonly(
          "posts",
          [](const PyDigitization& d) {
            const std::vector<Vec3>& posts = d.result.estimate.posts;
            py::array_t<double> out(
                {static_cast<py::ssize_t>(posts.size()), py::ssize_t{3}});
            for (size_t i = 0; i < posts.size(); ++i) {
              for (int a = 0; a < 3; ++a) out.mutable_at(i, a) = posts[i](a);
            }
            return out;
          },
          "P x 3, in order of first visit (tracker frame, mm).")
      .def_property_readonly(
          "tip_semi_axes_95_mm",
          [](const PyDigitization& d) {
            return SemiAxes(d.result.estimate.tip_uncertainty);
          })
      .def_property_readonly("post_semi_axes_95_mm",
                             [](const PyDigitization& d) {
                               py::list out;
                               for (const PointUncertainty& u :
                                    d.result.estimate.post_uncertainty) {
                                 out.append(SemiAxes(u));
                               }
                               return out;
                             })
      .def_property_readonly(
          "rejected",
          [](const PyDigitization& d) {
            return ToArray(d.result.estimate.rejected_frames);
          })
      .def_property_readonly(
          "residuals_mm",
          [](const PyDigitization& d) {
            return ToArray(d.result.estimate.frame_residuals_mm);
          })
      .def("report_json",
           [](const PyDigitization& d) {
             return DigitizationReportJson(d.recording, d.options, d.result);
           })
      .def("report_text",
           [](const PyDigitization& d) {
             return DigitizationReportText(d.recording, d.options, d.result);
           })
      .def("to_dict", [](const PyDigitization& d) {
        return py::module_::import("json").attr("loads")(
            DigitizationReportJson(d.recording, d.options, d.result));
      });

  py::class_<LandmarkRegistration>(
      m, "LandmarkRegistration",
      "register_app: moving onto fixed, FRE, leave-one-out, TRE.")
      .def_property_readonly("moving_to_fixed",
                             [](const LandmarkRegistration& r) {
                               return ToArray(r.fit.moving_to_fixed);
                             })
      .def_property_readonly(
          "fre_rms_mm",
          [](const LandmarkRegistration& r) { return r.fit.fre_rms_mm; })
      .def_property_readonly(
          "residuals_mm",
          [](const LandmarkRegistration& r) {
            return ToArray(r.fit.residuals_mm);
          },
          "Per kept pair, in the order of `kept`.")
      .def_property_readonly(
          "leave_one_out_mm",
          [](const LandmarkRegistration& r) { return r.leave_one_out_mm; },
          "Per kept pair; None where it cannot be computed.")
      .def_property_readonly(
          "kept",
          [](const LandmarkRegistration& r) {
            return ToArray(r.exclusion.kept);
          },
          "Indices into `pairs`.")
      .def_property_readonly("excluded",
                             [](const LandmarkRegistration& r) {
                               return ToArray(r.exclusion.excluded);
                             })
      .def_property_readonly(
          "pairs",
          [](const LandmarkRegistration& r) {
            py::list out;
            for (const LandmarkPair& p : r.pairs) {
              out.append(py::make_tuple(p.moving, p.fixed, p.label));
            }
            return out;
          },
          "(moving index, fixed index, label) per pair.")
      .def_property_readonly(
          "fle_rms_mm",
          [](const LandmarkRegistration& r) { return r.fle_rms_mm; })
      .def_property_readonly(
          "fle_estimated",
          [](const LandmarkRegistration& r) { return r.fle_estimated; })
      .def_property_readonly(
          "predicted_fre_rms_mm",
          [](const LandmarkRegistration& r) { return r.predicted_fre_rms_mm; })
      .def_property_readonly("targets", [](const LandmarkRegistration& r) {
        py::list out;
        for (const TargetPrediction& t : r.targets) {
          py::dict d;
          d["label"] = t.label;
          d["fixed_mm"] = ToArray(t.fixed_mm);
          d["tre_rms_mm"] = t.tre_rms_mm;
          if (t.covariance_mm2) {
            d["tre_covariance_mm2"] = ToArray(*t.covariance_mm2);
            d["tre_rms_anisotropic_mm"] = t.tre_rms_anisotropic_mm;
          }
          out.append(d);
        }
        return out;
      });

  m.def(
      "digitize",
      [](const py::object& input, const py::object& posts,
         const py::object& tip, const py::object& frame_rate_hz,
         const py::object& pivot_gate_mm, const py::object& min_shaft_motion_mm,
         const py::kwargs& keywords) {
        return Digitize(input, posts, tip, frame_rate_hz, pivot_gate_mm,
                        min_shaft_motion_mm, keywords);
      },
      py::arg("matrices"), py::arg("posts") = "auto",
      py::arg("tip") = py::none(), py::arg("frame_rate_hz") = py::none(),
      py::arg("pivot_gate_mm") = py::none(),
      py::arg("min_shaft_motion_mm") = py::none());
  {
    const RegistrationRequest d;  // register_app's defaults
    m.def("register", &RegisterPointLists, py::arg("moving"), py::arg("fixed"),
          py::arg("targets") = py::none(), py::arg("covariances") = py::none(),
          py::arg("moving_labels") = py::none(),
          py::arg("fixed_labels") = py::none(),
          py::arg("registration") = d.registration,
          py::arg("refine") = d.refine, py::arg("loss") = d.loss,
          py::arg("loss_scale") = d.loss_scale_mm, py::arg("fle_mm") = d.fle_mm,
          py::arg("targets_frame") = d.targets_frame,
          py::arg("exclude_outliers") = d.exclude_outliers,
          py::arg("outlier_factor") = d.outlier_factor);
  }
  m.def("_sksurgery_ransac", &SksurgeryRansac, py::arg("matrices"),
        py::arg("iterations"), py::arg("threshold_mm"),
        py::arg("consensus_fraction"), py::arg("seed"));
  m.def("_origin_sphere", &OriginSphere, py::arg("matrices"));
  m.def("_time_cpp_calibration", &TimeCppCalibration, py::arg("matrices"),
        py::arg("repeats"));
}
