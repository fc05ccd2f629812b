// libFuzzer target: arbitrary bytes as a sample of each IDL type (docs/PROTOCOL.md, Sample
// validation). The first byte picks the type; the rest is the serialized payload (CDR encapsulation
// header first) handed to the generated PubSubType's deserialize, as Fast DDS does with a sample
// from the network. A sample that deserializes is converted to the core message and run through its
// validator (common/ipas/validate.h); the verdict must be a reason in range. Crashes, uncaught
// exceptions, hangs and undefined behaviour (ASan/UBSan) are findings.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <new>
#include <vector>

#include <fastcdr/exceptions/Exception.h>
#include <fastdds/rtps/common/SerializedPayload.h>

#include "runtime/wire.h"
#include "ipas/validate.h"
#include "transport/types.h"

namespace {

namespace msg = ipas::msg;
using eprosima::fastrtps::rtps::SerializedPayload_t;

const ipas::ValidationLimits& Limits() {
  static const ipas::ValidationLimits l = [] {
    ipas::ValidationLimits v;
    v.n_s = 10;
    v.n_r = 20;
    v.n_p = 36;
    v.min_tick = 0;
    v.max_tick = 800;
    return v;
  }();
  return l;
}

void Check(ipas::Reject r) {
  const int v = static_cast<int>(r);
  if (v < 0 || v > static_cast<int>(ipas::Reject::kNegativeVariance)) std::abort();
  (void)ipas::RejectName(r);
}

// Deserializes `data` as T with its PubSubType, as the DataReader would; false when refused.
template <class T>
bool Deserialize(const std::uint8_t* data, std::size_t size, T* out) {
  typename ipas::transport::PubSubTypeOf<T>::type type;
  SerializedPayload_t payload(static_cast<std::uint32_t>(size));
  if (size > 0) std::memcpy(payload.data, data, size);
  payload.length = static_cast<std::uint32_t>(size);
  try {
    return type.deserialize(&payload, out);
  } catch (const std::bad_alloc&) {
    // A sequence length on the wire far beyond the payload: fastcdr sizes the vector first.
    // Counted as refused (the harness runs with allocator_may_return_null=1).
    return false;
  } catch (const eprosima::fastcdr::exception::Exception&) {
    // Finding (docs/RELIABILITY.md): fastddsgen 2.3's deserialize catches only
    // NotEnoughMemoryException; a boolean byte other than 0/1 makes fastcdr 1.0.26 throw
    // BadParamException out of it. transport::Reader's listener catches and counts it.
    return false;
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1 || size > 1 << 16) return 0;
  const int which = data[0] % 8;
  const std::uint8_t* p = data + 1;
  const std::size_t n = size - 1;
  const ipas::ValidationLimits& lim = Limits();
  switch (which) {
    case 0: {
      msg::SensorReport m;
      if (!Deserialize(p, n, &m)) return 0;
      Check(ipas::ValidateReport(ipas::runtime::FromWire(m), lim));
      break;
    }
    case 1: {
      msg::SensorCommand m;
      if (!Deserialize(p, n, &m)) return 0;
      Check(ipas::ValidateCommand(ipas::runtime::FromWire(m), lim));
      break;
    }
    case 2: {
      msg::ActorTickDone m;
      if (!Deserialize(p, n, &m)) return 0;
      for (const msg::SensorCommand& c : m.commands())
        Check(ipas::ValidateCommand(ipas::runtime::FromWire(c), lim));
      break;
    }
    case 3: {
      msg::TruthSample m;
      if (!Deserialize(p, n, &m)) return 0;
      Check(ipas::ValidateTruth(ipas::runtime::ViewOf(m), 3, lim));
      break;
    }
    case 4: {
      msg::Plan m;
      if (!Deserialize(p, n, &m)) return 0;
      Check(ipas::ValidatePlan(ipas::runtime::FromWire(m), lim));
      break;
    }
    case 5: {
      msg::ClockTick m;
      if (!Deserialize(p, n, &m)) return 0;
      volatile bool ok = m.tick() >= 0 && m.tick() <= lim.max_tick && m.time_s() == m.time_s();
      (void)ok;
      break;
    }
    case 6: {
      msg::MissionStatus m;
      if (!Deserialize(p, n, &m)) return 0;
      if (m.reason().size() > 256) std::abort();  // string<256> must be bounded on the way in
      break;
    }
    default: {
      msg::Ping m;
      if (!Deserialize(p, n, &m)) return 0;
      volatile std::size_t len = m.payload().size();
      (void)len;
      break;
    }
  }
  return 0;
}
