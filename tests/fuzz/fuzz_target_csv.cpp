// The CSV of timed targets (crisp run --targets FILE; firmware_loop/src/target_csv.cpp) for
// the FR3: any text either gives a schedule of finite targets in time order, with unit
// rotations and joints within their limits, or throws TargetError naming the file.
#include <cmath>
#include <cstdint>
#include <string>

#include "crisp/loop/target_schedule.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const crisp::Model& model = crisp::fuzz::fr3Model();
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const crisp::loop::TargetSchedule schedule =
        crisp::loop::parseTargetCsv(text, "fuzz.csv", model);
    CRISP_FUZZ_CHECK(!schedule.empty());
    double previous = 0.0;
    for (const crisp::loop::ScheduledTarget& target : schedule.samples()) {
      CRISP_FUZZ_CHECK(std::isfinite(target.t) && target.t >= previous);
      previous = target.t;
      CRISP_FUZZ_CHECK(target.has_pose);
      CRISP_FUZZ_CHECK(target.pose.translation.allFinite() && target.pose.rotation.allFinite());
      const crisp::Matrix3d r = target.pose.rotation;
      CRISP_FUZZ_CHECK((r * r.transpose() - crisp::Matrix3d::Identity()).norm() < 1e-9);
      if (target.has_joint) {
        CRISP_FUZZ_CHECK(target.q.size() == model.dof() && target.q.allFinite());
        for (int i = 0; i < model.dof(); ++i) {
          const crisp::JointLimits& l = model.joints[i].limits;
          if (!l.continuous) CRISP_FUZZ_CHECK(target.q[i] >= l.lower && target.q[i] <= l.upper);
        }
      }
    }
    std::size_t cursor = 0;
    schedule.at(previous, cursor);
  } catch (const crisp::loop::TargetError& error) {
    CRISP_FUZZ_CHECK(std::string(error.what()).rfind("fuzz.csv", 0) == 0);
  }
  return 0;
}
