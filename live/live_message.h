#pragma once

#include <cstdint>

namespace forcesync::live {

/// One message from the run to the live server, as a slot of the queue between them
/// (SpscQueue<LiveMessage>): fixed size, so that the run's thread fills it without allocating and
/// the server's thread formats the JSON. Up to kMaxNumbers numeric fields and kMaxTexts short
/// texts (a supervisor's state, a fault), in the order of their channel's fields.
struct LiveMessage {
  static constexpr int kMaxNumbers = 32;
  static constexpr int kMaxTexts = 2;
  static constexpr int kMaxTextLength = 95;  ///< longer texts are cut

  int32_t channel = 0;
  int16_t num_numbers = 0;
  int16_t num_texts = 0;
  double time = 0.0;  ///< the run's time [s]
  double numbers[kMaxNumbers];
  char texts[kMaxTexts][kMaxTextLength + 1];
};

}  // namespace forcesync::live
