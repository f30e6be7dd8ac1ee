#pragma once
// The simulator's contacts for a viewer (crisp run --view draws them as arrows): where two
// bodies touch and the force there, in crisp's base frame. The plant stores them from its
// loop's thread (MujocoPlant::enableContactSnapshots) into a seqlock: plain arrays, copied
// as words.
#include <cstdint>

namespace crisp::sim {

struct PlantContact {
  double position[3] = {};  // m, base frame
  // N, base axes: the force on `body` (the scene's object when it is one of the two, else the
  // arm when it is, else MuJoCo's second geom's body); `other` feels its opposite.
  double force[3] = {};
  std::int32_t body = 0;  // MuJoCo body ids (PlantGeometry::bodies' indices)
  std::int32_t other = 0;
};

struct PlantContacts {
  static constexpr int kMax = 16;  // more are left out (the largest are not chosen)
  double t = 0.0;                  // the plant's time (s)
  std::int32_t count = 0;
  std::int32_t left_out = 0;  // contacts beyond kMax
  PlantContact contacts[kMax];
};

}  // namespace crisp::sim
