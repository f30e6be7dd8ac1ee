#pragma once
// Takes every sample waiting on one of Cyclone's builtin discovery readers (DCPSParticipant,
// DCPSPublication, DCPSSubscription), batch by batch, handing each to `each` with its info
// (valid data or not, instance state) before the loan goes back.
#include <dds/dds.h>

namespace crisp::dds::detail {

template <typename Sample, typename Each>
void takeDiscoverySamples(dds_entity_t reader, Each&& each) {
  constexpr int kBatch = 64;
  for (;;) {
    void* samples[kBatch] = {};
    dds_sample_info_t infos[kBatch];
    const dds_return_t got = dds_take(reader, samples, infos, kBatch, kBatch);
    if (got <= 0) return;
    for (int i = 0; i < got; ++i) each(*static_cast<const Sample*>(samples[i]), infos[i]);
    dds_return_loan(reader, samples, got);
    if (got < kBatch) return;
  }
}

}  // namespace crisp::dds::detail
