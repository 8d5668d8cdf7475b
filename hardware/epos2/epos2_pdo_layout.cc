#include "hardware/epos2/epos2_pdo_layout.h"

#include <stdexcept>

#include "hardware/canopen/cob_id.h"
#include "hardware/epos2/epos2_objects.h"

namespace forcesync::hardware::epos2 {

using canopen::DataType;
using canopen::PdoConfiguration;
using canopen::PdoDirection;
using canopen::PdoMap;

canopen::PdoMappedObject SetpointObject(Epos2Mode mode) {
  switch (mode) {
    case Epos2Mode::kPosition:
      return {object::kPositionModeSetting, DataType::kInteger32};
    case Epos2Mode::kVelocity:
      return {object::kVelocityModeSetting, DataType::kInteger32};
    case Epos2Mode::kCurrent:
      return {object::kCurrentModeSetting, DataType::kInteger16};
    case Epos2Mode::kProfilePosition:
      return {object::kTargetPosition, DataType::kInteger32};
  }
  throw std::invalid_argument("SetpointObject: unknown EPOS2 mode " +
                              std::to_string(static_cast<int>(mode)));
}

Epos2PdoLayout::Epos2PdoLayout(std::uint8_t node_id, Epos2Mode mode,
                               std::uint8_t status_every_n_syncs)
    : node_id_(node_id), status_every_n_syncs_(status_every_n_syncs) {
  if (!canopen::IsValidNodeId(node_id))
    throw std::invalid_argument("Epos2PdoLayout: node id " + std::to_string(node_id) +
                                " is not allowed; it must be in 1 .. 127");
  if (status_every_n_syncs < 1 || status_every_n_syncs > 240)
    throw std::invalid_argument(
        "Epos2PdoLayout: status_every_n_syncs = " + std::to_string(status_every_n_syncs) +
        " is not allowed; it must be in 1 .. 240");
  namespace cob = canopen::cob_id;
  auto rpdo = [&](int n, PdoMap map, std::uint8_t type, bool enabled) {
    PdoConfiguration p;
    p.direction = PdoDirection::kReceive;
    p.number = n;
    p.communication.cob_id = cob::kRpdoBase[n - 1] + node_id;
    p.communication.transmission_type = type;
    p.map = map;
    p.enabled = enabled;
    return p;
  };
  auto tpdo = [&](int n, PdoMap map, std::uint8_t type, bool enabled) {
    PdoConfiguration p;
    p.direction = PdoDirection::kTransmit;
    p.number = n;
    p.communication.cob_id = (cob::kTpdoBase[n - 1] + node_id) | cob::kPdoNoRtr;
    p.communication.transmission_type = type;
    p.communication.inhibit_time_100us = 0;
    p.map = map;
    p.enabled = enabled;
    return p;
  };
  pdos_.push_back(rpdo(1, PdoMap{SetpointObject(mode)}, 1, true));
  pdos_.push_back(rpdo(2, PdoMap{{object::kControlword, DataType::kUnsigned16}}, 255, true));
  pdos_.push_back(rpdo(3, PdoMap{}, 255, false));
  pdos_.push_back(rpdo(4, PdoMap{}, 255, false));
  pdos_.push_back(tpdo(1,
                       PdoMap{{object::kPositionActual, DataType::kInteger32},
                              {object::kVelocityActual, DataType::kInteger32}},
                       1, true));
  pdos_.push_back(tpdo(2,
                       PdoMap{{object::kStatusword, DataType::kUnsigned16},
                              {object::kCurrentActual, DataType::kInteger16}},
                       status_every_n_syncs, true));
  pdos_.push_back(tpdo(3, PdoMap{}, 255, false));
  pdos_.push_back(tpdo(4, PdoMap{}, 255, false));
}

std::vector<canopen::PeriodicFrame> Epos2PdoLayout::BusFrames(
    double rate, std::chrono::milliseconds master_hb, std::chrono::milliseconds drive_hb) const {
  std::vector<canopen::PeriodicFrame> f;
  f.push_back({"SYNC", 0, rate, false});
  f.push_back({"RPDO1 setpoint", setpoint_rpdo().map.size_bytes(), rate, false});
  f.push_back({"TPDO1 position+velocity", motion_tpdo().map.size_bytes(), rate, false});
  f.push_back({"TPDO2 statusword+current", status_tpdo().map.size_bytes(),
               rate / status_every_n_syncs_, false});
  if (master_hb.count() > 0)
    f.push_back({"master heartbeat", 1, 1000.0 / master_hb.count(), false});
  if (drive_hb.count() > 0) f.push_back({"drive heartbeat", 1, 1000.0 / drive_hb.count(), false});
  return f;
}

std::vector<canopen::PeriodicFrame> BusFramesOfJoints(const std::vector<Epos2PdoLayout>& joints,
                                                      double rate,
                                                      std::chrono::milliseconds master_hb,
                                                      std::chrono::milliseconds drive_hb) {
  std::vector<canopen::PeriodicFrame> all;
  for (std::size_t j = 0; j < joints.size(); ++j)
    for (canopen::PeriodicFrame f : joints[j].BusFrames(rate, master_hb, drive_hb)) {
      const bool shared = f.name == "SYNC" || f.name == "master heartbeat";
      if (shared && j > 0) continue;
      if (!shared) f.name = "node " + std::to_string(joints[j].node_id()) + " " + f.name;
      all.push_back(std::move(f));
    }
  return all;
}

}  // namespace forcesync::hardware::epos2
