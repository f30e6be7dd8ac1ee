#include "rnea_pass.hpp"

namespace crisp {

const VectorX& rnea(const Model& model, Data& data, ConstVectorRef q, ConstVectorRef qd,
                    ConstVectorRef qdd, const Vector6* external_wrenches) {
  data.tau.resize(model.dof());
  detail::rneaPass(model, data, q, qd, qdd.data(), true, external_wrenches);
  return data.tau;
}

}  // namespace crisp
