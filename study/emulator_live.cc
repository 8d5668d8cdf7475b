#include "study/emulator_live.h"

#include <memory>
#include <string>
#include <vector>

namespace forcesync::study {

std::unique_ptr<LiveRun> ServeEmulatorLive(const LiveRequest& request,
                                           emulation::RigEmulator& emulator,
                                           const std::function<void(const std::string&)>& say,
                                           double period) {
  auto live = std::make_unique<LiveRun>(request, nullptr, period, "forcesync emulate");
  if (!live->serving()) return live;
  using Kind = live::LiveField::Kind;
  std::vector<live::LiveField> fields;
  for (const emulation::RigPhysics::LiveField& f : emulator.physics().live_fields())
    fields.push_back({std::string(f.name), Kind::kNumber, std::string(f.unit)});
  const int channel = live->AddChannel("/world/state", "forcesync.EmulatedWorld", fields, period);
  LiveRun* run = live.get();
  // The values' buffer is made once, here: the observer runs in the emulator's loop.
  auto values = std::make_shared<std::vector<double>>(fields.size());
  emulator.SetWorldObserver([run, channel, values](const emulation::RigPhysics& physics) {
    physics.LiveValues(*values);
    run->Publish(channel, physics.time(), *values);
  });
  live->Start(say);
  return live;
}

}  // namespace forcesync::study
