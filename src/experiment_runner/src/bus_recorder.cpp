#include "experiment_runner/bus_recorder.hpp"

#include <dds/ddsi/ddsi_serdata.h>

#include <chrono>
#include <stdexcept>

#include "experiment_runner/mcap_writer.hpp"
#include "herding_dds/error.hpp"
#include "herding_dds/reader.hpp"
#include "herding_msgs/msgs.hpp"

namespace experiment_runner {

std::string ros_topic_name(const std::string& dds_topic) {
  if (dds_topic.rfind("rt/", 0) == 0) return dds_topic.substr(2);
  return dds_topic.rfind("/", 0) == 0 ? dds_topic : "/" + dds_topic;
}

namespace {
std::uint64_t wall_ns() {
  return static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                        std::chrono::system_clock::now().time_since_epoch())
                                        .count());
}
}  // namespace

struct BusRecorder::Channel {
  virtual ~Channel() = default;
  virtual dds_entity_t reader() const = 0;
  virtual std::uint32_t matched() const = 0;
  virtual void listen(std::function<void()> on_data) = 0;
  virtual bool tapped() const = 0;
  // Decodes the serialized sample and hands it to the tap.
  virtual void tap(const struct ddsi_serdata* sample) const = 0;
  std::uint16_t channel_id = 0;
};

namespace {
template <typename T>
struct TypedChannel : BusRecorder::Channel {
  TypedChannel(const herding_dds::Participant& p, const char* topic,
               herding_dds::QosProfile profile, std::function<void(const T&)> tap = {})
      : tap_(std::move(tap)), reader_(p, topic, profile, deep()) {}
  static herding_dds::QosOptions deep() {
    herding_dds::QosOptions o;
    o.depth = 256;  // the recorder must not lose samples the application keeps only 1 of
    return o;
  }
  dds_entity_t reader() const override { return reader_.handle(); }
  std::uint32_t matched() const override { return reader_.matched_writers(); }
  void listen(std::function<void()> on_data) override {
    reader_.listen(herding_dds::ReaderCallbacks{std::move(on_data), {}, {}, {}});
  }
  bool tapped() const override { return static_cast<bool>(tap_); }
  void tap(const struct ddsi_serdata* sample) const override {
    T decoded{};
    const dds_topic_descriptor_t* desc = herding_dds::TypeSupport<T>::descriptor();
    if (ddsi_serdata_to_sample(sample, &decoded, nullptr, nullptr)) tap_(decoded);
    dds_sample_free(&decoded, desc, DDS_FREE_CONTENTS);
  }
  std::function<void(const T&)> tap_;
  herding_dds::Reader<T> reader_;
};
}  // namespace

BusRecorder::BusRecorder(const herding_dds::Participant& participant, const std::string& mcap_path,
                         RecorderTaps taps)
    : taps_(std::move(taps)),
      writer_(mcap_path.empty() ? nullptr : std::make_unique<McapWriter>(mcap_path)) {
  using herding_dds::QosProfile;
  namespace t = herding_msgs::topics;
  namespace m = herding_msgs;
  auto add = [&](std::unique_ptr<Channel> ch, const char* topic,
                 const dds_topic_descriptor_t* desc) {
    if (writer_) {
      const std::string type_name = desc->m_typename;
      const std::string idl(herding_msgs::idl_schema(type_name));
      if (idl.empty()) throw std::logic_error("no omgidl schema for " + type_name);
      const auto schema = writer_->add_schema(type_name, "omgidl", idl);
      ch->channel_id =
          writer_->add_channel(schema, ros_topic_name(topic), "cdr", {{"dds_topic", topic}});
    }
    channels_.push_back(std::move(ch));
  };
  add(std::make_unique<TypedChannel<m::WorldState>>(participant, t::kWorldState, QosProfile::kState,
                                                    taps_.on_world_state),
      t::kWorldState, herding_dds::TypeSupport<m::WorldState>::descriptor());
  add(std::make_unique<TypedChannel<m::VelocityCommand>>(participant, t::kVelocityCommand,
                                                         QosProfile::kCommands),
      t::kVelocityCommand, herding_dds::TypeSupport<m::VelocityCommand>::descriptor());
  add(std::make_unique<TypedChannel<m::ImmuneSignal>>(participant, t::kImmuneSignal,
                                                      QosProfile::kSignals, taps_.on_immune_signal),
      t::kImmuneSignal, herding_dds::TypeSupport<m::ImmuneSignal>::descriptor());
  add(std::make_unique<TypedChannel<m::ArenaInfo>>(participant, t::kArenaInfo,
                                                   QosProfile::kLatched),
      t::kArenaInfo, herding_dds::TypeSupport<m::ArenaInfo>::descriptor());
  add(std::make_unique<TypedChannel<m::Clock>>(participant, t::kClock, QosProfile::kState),
      t::kClock, herding_dds::TypeSupport<m::Clock>::descriptor());
  add(std::make_unique<TypedChannel<m::EpisodeEvent>>(participant, t::kEpisodeEvent,
                                                      QosProfile::kEvents),
      t::kEpisodeEvent, herding_dds::TypeSupport<m::EpisodeEvent>::descriptor());
  add(std::make_unique<TypedChannel<m::WorldControl>>(participant, t::kWorldControl,
                                                      QosProfile::kEvents),
      t::kWorldControl, herding_dds::TypeSupport<m::WorldControl>::descriptor());
  // Listeners last: they use every member. What arrived before is taken at once.
  for (auto& ch : channels_) {
    Channel* c = ch.get();
    c->listen([this, c] { take(*c); });
  }
  drain();
}

BusRecorder::~BusRecorder() {
  try {
    stop();
  } catch (...) {
  }
}

void BusRecorder::take(Channel& ch) {
  std::vector<struct ddsi_serdata*> to_tap;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!open_) return;
    try {
      constexpr uint32_t kBatch = 64;
      for (;;) {
        struct ddsi_serdata* samples[kBatch] = {};
        dds_sample_info_t infos[kBatch];
        const dds_return_t n = dds_takecdr(ch.reader(), samples, kBatch, infos, DDS_ANY_STATE);
        if (n < 0) herding_dds::check(n, "dds_takecdr");
        if (n <= 0) break;
        const std::uint64_t now = wall_ns();
        for (dds_return_t i = 0; i < n; ++i) {
          if (infos[i].valid_data && samples[i]) {
            const uint32_t size = ddsi_serdata_size(samples[i]);
            if (writer_) {
              bytes_.resize(size);
              ddsi_serdata_to_ser(samples[i], 0, size, bytes_.data());
              const auto publish = infos[i].source_timestamp > 0
                                       ? static_cast<std::uint64_t>(infos[i].source_timestamp)
                                       : now;
              writer_->write_message(ch.channel_id, now, publish, bytes_.data(), bytes_.size());
            }
            ++stats_.messages;
            stats_.bytes += size;
            if (ch.tapped()) to_tap.push_back(ddsi_serdata_ref(samples[i]));
          }
          if (samples[i]) ddsi_serdata_unref(samples[i]);
        }
        if (static_cast<uint32_t>(n) < kBatch) break;
      }
    } catch (const std::exception& e) {
      // Never into Cyclone's thread; flush() and stop() report it.
      if (error_.empty()) error_ = e.what();
    }
  }
  if (to_tap.empty()) return;  // untapped topics never wait for a running tap
  {
    std::lock_guard<std::recursive_mutex> lock(tap_mutex_);
    for (struct ddsi_serdata* sd : to_tap) {
      if (taps_on_) {
        try {
          ch.tap(sd);
        } catch (const std::exception& e) {
          std::lock_guard<std::mutex> l(mutex_);
          if (error_.empty()) error_ = std::string("recorder tap: ") + e.what();
        }
      }
      ddsi_serdata_unref(sd);
    }
  }
}

void BusRecorder::drain() {
  for (auto& ch : channels_) take(*ch);
}

void BusRecorder::flush() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!error_.empty()) throw std::runtime_error("bus recorder: " + error_);
  if (writer_) writer_->flush();
}

void BusRecorder::stop() {
  {
    std::lock_guard<std::recursive_mutex> lock(tap_mutex_);
    if (!taps_on_ && !open_) return;
    taps_on_ = false;
  }
  drain();
  std::lock_guard<std::mutex> lock(mutex_);
  if (!open_) return;
  open_ = false;
  if (writer_) writer_->close();
  writer_.reset();
  if (!error_.empty()) throw std::runtime_error("bus recorder: " + error_);
}

std::uint32_t BusRecorder::matched_writers() const {
  std::uint32_t total = 0;
  for (const auto& ch : channels_) total += ch->matched();
  return total;
}

RecorderStats BusRecorder::stats() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return stats_;
}

}  // namespace experiment_runner
