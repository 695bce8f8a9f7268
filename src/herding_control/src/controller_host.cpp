#include "herding_control/controller_host.hpp"

#include <algorithm>
#include <exception>
#include <utility>

#include "herding_control/dog_brain.hpp"
#include "herding_control/perception_model.hpp"
#include "herding_control/sheep_brain.hpp"

namespace herding_control {

namespace {
std::uint32_t first_id(const RobotController& c) {
  return c.robot_ids().empty() ? 0 : c.robot_ids().front();
}

std::string behaviour_of(const AgentConfig& config, const RobotController& c) {
  if (dynamic_cast<const DogBrain*>(&c) != nullptr)
    return "dog strategy '" + config.strategy.name + "'";
  if (dynamic_cast<const SheepBrain*>(&c) != nullptr)
    return "sheep model '" + config.sheep_model.name + "'";
  return "controller";
}

std::string robots_text(const std::vector<std::uint32_t>& ids) {
  std::string text = ids.size() == 1 ? "robot " : "robots ";
  for (std::size_t i = 0; i < ids.size(); ++i) text += (i ? "," : "") + std::to_string(ids[i]);
  return text;
}
}  // namespace

ControllerHost::ControllerHost(const AgentConfig& config,
                               std::unique_ptr<RobotController> controller)
    : controller_(std::move(controller)),
      behaviour_(behaviour_of(config, *controller_)),
      self_id_(first_id(*controller_)),
      // Its own stream (salt 2): the brains draw perception with salts 0 and 1.
      faults_(config.perception, config.faults, mix_seed(config.seed, self_id_, 2)),
      tracker_(self_id_) {}

bool ControllerHost::hear(const immune_core::PeerSignal& signal, double tick_time_s) {
  if (signal.sender == self_id_) return false;
  const bool delivered = !faults_.drop_signal(
      signal.sender, static_cast<std::uint8_t>(signal.level), signal.tick, tick_time_s);
  return tracker_.add(signal, delivered);
}

bool ControllerHost::forget(std::uint32_t sender) { return tracker_.remove(sender); }

void ControllerHost::start_session(std::uint64_t tick) {
  controller_->reset();
  tracker_.forget_after(tick);  // signals of the old session's later ticks
}

ControllerHost::Answer ControllerHost::answer(const WorldSnapshot& world,
                                              const ArenaConfig& arena) {
  Answer out;
  // Reused from tick to tick: signals_for copies into its elements, keeping their capacity.
  std::vector<immune_core::PeerSignal>& peers = peers_;
  if (!controller_->exchanges_signals()) {
    peers.clear();
  } else {
    tracker_.forget_after(world.tick);  // stale future ticks (e.g. of a previous session)
    tracker_.signals_for(world.tick, &peers);
    // Peers are the dogs of this world: a signal from any other id (a stray process, a wrong
    // --robot-id) never reaches the strategy. Checked against this tick's state, which holds
    // every dog that could have sent a tick k-1 signal.
    peers.erase(std::remove_if(peers.begin(), peers.end(),
                               [&](const immune_core::PeerSignal& p) {
                                 const RobotSnapshot* r = world.find(p.sender);
                                 if (r != nullptr && r->role == Role::kDog) return false;
                                 out.unknown_senders.push_back(p.sender);
                                 return true;
                               }),
                peers.end());
  }
  for (std::uint32_t id : controller_->robot_ids()) {
    if (world.find(id) == nullptr) out.absent_robots.push_back(id);
  }
  try {
    out.commands = controller_->decide(world, arena, peers, &out.signals);
  } catch (const std::exception& e) {
    out.error = behaviour_ + " (" + robots_text(controller_->robot_ids()) + ") threw at tick " +
                std::to_string(world.tick) + ": " + e.what();
    out.commands.clear();
    out.signals.clear();
    for (std::uint32_t id : controller_->robot_ids()) out.commands.push_back({id, {}});
  }
  for (immune_core::PeerSignal& s : out.signals) {
    s.sender = self_id_;
    s.tick = world.tick;
  }
  return out;
}

}  // namespace herding_control
