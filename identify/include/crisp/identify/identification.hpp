#pragma once
// The identification as `crisp identify-friction` runs it: split the residuals in time
// (the first part trains, the rest is held out), check each joint's excitation, fit its
// friction (or evaluate given parameters) and measure how much of the residual it
// explains on both parts.
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "crisp/identify/excitation.hpp"
#include "crisp/identify/friction_fit.hpp"
#include "crisp/identify/friction_model.hpp"
#include "crisp/identify/joint_log.hpp"
#include "crisp/identify/residuals.hpp"

namespace crisp::identify {

struct IdentificationOptions {
  std::vector<int> joints;  // 0-based; empty: every joint
  FitOptions fit;
  double train_fraction = 0.7;  // in (0, 1)
  ExcitationCriteria excitation;
  // Share of the residual's variance (train) the model must explain to be called a fit.
  double minimum_r2 = 0.1;
  // A fitted gravity scale beyond this (|c|) is reported as a model error in the note.
  double gravity_note = 0.05;
  // Evaluate these parameters (one per joint) instead of fitting.
  std::optional<std::vector<JointFriction>> evaluate;
  ProgressCallback progress;
};

struct ResidualStats {
  std::size_t samples = 0;
  double mean_before = 0.0;  // Nm: a large mean hints at a sensor offset
  double rms_before = 0.0;   // Nm, residual without friction
  double rms_after = 0.0;    // Nm, residual minus the friction model
  double r2 = 0.0;           // share of the residual's variance the model explains
};

enum class Verdict {
  kFitted,      // parameters fitted, the model explains the training residual
  kWeakFit,     // fitted, but it explains little (R^2 below minimum_r2)
  kNotExcited,  // too little motion: no parameters
  kEvaluated,   // given parameters evaluated (no fit)
};
std::string verdictName(Verdict verdict);

struct JointReport {
  int joint = 0;  // 0-based
  Verdict verdict = Verdict::kNotExcited;
  std::string reason;  // for kWeakFit, kNotExcited and a poorly excited kEvaluated
  std::optional<JointFriction> parameters;
  ExcitationCheck excitation;  // on the training part
  ResidualStats train, test;
  std::optional<FitResult> fit;
  // The fit's gravity nuisance scale, when it is large enough to say the rigid-body model
  // is off on this joint: a hint for the engineer, empty otherwise.
  std::string note;
};

struct IdentificationReport {
  std::size_t train_samples = 0, test_samples = 0;
  std::vector<JointReport> joints;
};

IdentificationReport identifyFriction(const Residuals& residuals,
                                      const IdentificationOptions& options);

// Residual statistics of joint j over samples [begin, end) for the given friction.
ResidualStats residualStats(const Residuals& residuals, int joint, std::size_t begin,
                            std::size_t end, const JointFriction* friction);

}  // namespace crisp::identify
