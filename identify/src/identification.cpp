#include "crisp/identify/identification.hpp"

#include <fmt/core.h>
#include <cmath>
#include <stdexcept>

namespace crisp::identify {

std::string verdictName(Verdict verdict) {
  switch (verdict) {
    case Verdict::kFitted:
      return "fitted";
    case Verdict::kWeakFit:
      return "weak_fit";
    case Verdict::kNotExcited:
      return "not_excited";
    case Verdict::kEvaluated:
      return "evaluated";
  }
  return "unknown";
}

ResidualStats residualStats(const Residuals& residuals, int joint, std::size_t begin,
                            std::size_t end, const JointFriction* friction) {
  ResidualStats stats;
  stats.samples = end - begin;
  if (end <= begin) return stats;
  const double* qd = residuals.qd.col(joint).data();
  const double* r = residuals.r.col(joint).data();
  double sum = 0.0, sum_squares = 0.0, sum_after = 0.0;
  for (std::size_t k = begin; k < end; ++k) {
    const double after = friction != nullptr ? r[k] - friction->torque(qd[k]) : r[k];
    sum += r[k];
    sum_squares += r[k] * r[k];
    sum_after += after * after;
  }
  const double count = static_cast<double>(stats.samples);
  stats.mean_before = sum / count;
  stats.rms_before = std::sqrt(sum_squares / count);
  stats.rms_after = std::sqrt(sum_after / count);
  const double variance = sum_squares - sum * sum / count;
  stats.r2 = variance > 0.0 ? 1.0 - sum_after / variance : 0.0;
  return stats;
}

IdentificationReport identifyFriction(const Residuals& residuals,
                                      const IdentificationOptions& options) {
  const int n = static_cast<int>(residuals.r.cols());
  if (!(options.train_fraction > 0.0 && options.train_fraction < 1.0))
    throw std::invalid_argument("the train fraction must be in (0, 1)");
  if (options.evaluate && static_cast<int>(options.evaluate->size()) != n)
    throw std::invalid_argument("evaluate: one set of friction parameters per joint needed");
  std::vector<int> joints = options.joints;
  if (joints.empty())
    for (int j = 0; j < n; ++j) joints.push_back(j);

  IdentificationReport report;
  const std::size_t total = residuals.samples();
  const auto split = static_cast<std::size_t>(std::llround(options.train_fraction * total));
  report.train_samples = split;
  report.test_samples = total - split;
  if (split < 2 || total - split < 2) {
    throw std::invalid_argument(fmt::format(
        "{} samples split at {:.0f} % leave {} for training and {} held out; give a longer log "
        "or another --train-fraction",
        total, 100 * options.train_fraction, split, total - split));
  }
  for (std::size_t index = 0; index < joints.size(); ++index) {
    const int j = joints[index];
    if (options.progress) options.progress("fitting", static_cast<double>(index) / joints.size());
    JointReport joint;
    joint.joint = j;
    joint.excitation = checkExcitation(residuals.qd.col(j).data(), split, options.excitation);
    if (options.evaluate) {
      joint.verdict = Verdict::kEvaluated;
      joint.parameters = (*options.evaluate)[j];
      if (!joint.excitation.excited) joint.reason = "poorly excited: " + joint.excitation.reason;
    } else if (!joint.excitation.excited) {
      joint.verdict = Verdict::kNotExcited;
      joint.reason = joint.excitation.reason;
    } else {
      const double* gravity =
          residuals.gravity.size() > 0 ? residuals.gravity.col(j).data() : nullptr;
      joint.fit = fitJointFriction(residuals.qd.col(j).data(), residuals.r.col(j).data(), gravity,
                                   split, options.fit);
      joint.parameters = joint.fit->parameters;
      joint.verdict = Verdict::kFitted;
      if (joint.fit->gravity_fitted && std::abs(joint.fit->gravity_scale) > options.gravity_note) {
        joint.note = fmt::format(
            "the measured torque holds {:+.0f} % of the model's gravity torque on this joint: "
            "mass, centre of mass or payload differ from the robot description",
            100 * joint.fit->gravity_scale);
      }
    }
    const JointFriction* friction = joint.parameters ? &*joint.parameters : nullptr;
    joint.train = residualStats(residuals, j, 0, split, friction);
    joint.test = residualStats(residuals, j, split, total, friction);
    if (joint.verdict == Verdict::kFitted && joint.train.r2 < options.minimum_r2) {
      joint.verdict = Verdict::kWeakFit;
      joint.reason = fmt::format(
          "the model explains only {:.0f} % of the training residual's variance (rms {:.3g} -> "
          "{:.3g} Nm): friction is not what this residual is made of; check the inertials, "
          "the payload and the torque signal",
          100 * joint.train.r2, joint.train.rms_before, joint.train.rms_after);
    }
    report.joints.push_back(std::move(joint));
  }
  if (options.progress) options.progress("fitting", 1.0);
  return report;
}

}  // namespace crisp::identify
